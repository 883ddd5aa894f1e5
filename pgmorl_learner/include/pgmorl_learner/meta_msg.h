#pragma once
// MetaTaskSpec / MetaTaskOutcome <-> the META modes of pgmorl_msgs/Task (header-only: the sender,
// meta_node, and the receiver, learner_node, share it). Every value travels at full precision
// (observations and actions are floats where they were collected), so a task run by a learner
// gives the outer update the same numbers as the same task run in process.
#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/meta.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_learner
{
inline bool isMetaGoal(const pgmorl_msgs::TaskGoal& g)
{
  return g.mode == pgmorl_msgs::TaskGoal::MODE_META_TRAIN || g.mode == pgmorl_msgs::TaskGoal::MODE_META_ADAPT;
}

inline void toGoal(const MetaTaskSpec& s, pgmorl_msgs::TaskGoal& g)
{
  g.mode = s.kind == MetaTaskSpec::Kind::kTrain ? pgmorl_msgs::TaskGoal::MODE_META_TRAIN
                                                : pgmorl_msgs::TaskGoal::MODE_META_ADAPT;
  g.problem = s.problem;
  g.weight = s.weight;
  pgmorl::toMsg(s.policy, g.policy);
  g.meta.iteration = static_cast<uint32_t>(s.iteration);
  g.meta.index = static_cast<uint32_t>(s.index);
  g.meta.fast_batch = static_cast<uint32_t>(s.fast_batch);
  g.meta.rollout_steps = static_cast<uint32_t>(s.rollout_steps);
  g.meta.steps = static_cast<uint32_t>(s.steps);
  g.meta.fast_lr = s.fast_lr;
  g.meta.gamma = s.gamma;
  g.meta.gae_lambda = s.gae_lambda;
  g.meta.noise_seeds = s.noise_seeds;
  g.meta.env_seeds = s.env_seeds;
  g.meta.eval_episodes = static_cast<uint32_t>(s.eval_episodes);
  g.meta.eval_seed = s.eval_seed;
}

// Throws std::invalid_argument for a goal that is not a META goal or whose policy does not convert;
// the spec's own check (MetaTaskSpec::check) is the caller's.
inline MetaTaskSpec specFromGoal(const pgmorl_msgs::TaskGoal& g)
{
  if (!isMetaGoal(g))
    throw std::invalid_argument("mode is " + std::to_string(g.mode) + ", not a META mode");
  MetaTaskSpec s;
  s.kind = g.mode == pgmorl_msgs::TaskGoal::MODE_META_TRAIN ? MetaTaskSpec::Kind::kTrain : MetaTaskSpec::Kind::kAdapt;
  s.problem = g.problem;
  s.weight = g.weight;
  s.policy = pgmorl::fromMsg(g.policy);
  // sizes beyond int are refused by MetaTaskSpec::check's ranges once clamped here
  const auto asInt = [](uint32_t v) { return v > 0x7fffffffu ? 0x7fffffff : static_cast<int>(v); };
  s.iteration = asInt(g.meta.iteration);
  s.index = asInt(g.meta.index);
  s.fast_batch = asInt(g.meta.fast_batch);
  s.rollout_steps = asInt(g.meta.rollout_steps);
  s.steps = asInt(g.meta.steps);
  s.fast_lr = g.meta.fast_lr;
  s.gamma = g.meta.gamma;
  s.gae_lambda = g.meta.gae_lambda;
  s.noise_seeds = g.meta.noise_seeds;
  s.env_seeds = g.meta.env_seeds;
  s.eval_episodes = asInt(g.meta.eval_episodes);
  s.eval_seed = g.meta.eval_seed;
  return s;
}

inline void toResult(const MetaTaskOutcome& o, pgmorl_msgs::TaskResult& r)
{
  r.meta_batches.resize(o.batches.size());
  for (size_t k = 0; k < o.batches.size(); ++k)
  {
    r.meta_batches[k].observations = o.batches[k].observations;
    r.meta_batches[k].actions = o.batches[k].actions;
    r.meta_batches[k].advantages = o.batches[k].advantages;
    r.meta_batches[k].mean_return = o.batches[k].mean_return;
  }
  pgmorl::toMsg(o.obs_rms, r.meta_obs_stats);
  r.meta_actor = o.actor;
  r.meta_objectives = o.objectives;
  r.env_steps = o.env_steps;
}

// Sizes are checked by MetaTaskOutcome::check against the spec; throws std::invalid_argument when
// the normaliser does not convert.
inline MetaTaskOutcome outcomeFromResult(const pgmorl_msgs::TaskResult& r, int obs_dim)
{
  MetaTaskOutcome o;
  o.batches.resize(r.meta_batches.size());
  for (size_t k = 0; k < r.meta_batches.size(); ++k)
  {
    o.batches[k].observations = r.meta_batches[k].observations;
    o.batches[k].actions = r.meta_batches[k].actions;
    o.batches[k].advantages = r.meta_batches[k].advantages;
    o.batches[k].mean_return = r.meta_batches[k].mean_return;
  }
  o.obs_rms = pgmorl::fromMsg(r.meta_obs_stats, obs_dim);
  o.actor = r.meta_actor;
  o.objectives = r.meta_objectives;
  o.env_steps = r.env_steps;
  return o;
}
}  // namespace pgmorl_learner
