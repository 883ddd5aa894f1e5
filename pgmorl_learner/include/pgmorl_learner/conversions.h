#pragma once
// Converters of the pgmorl_msgs/Task action: LearnerTask <-> its goal, and one iteration's
// IterationReport -> its Snapshot and feedback (and the feedback back). Header-only, like
// config_msg.h: the sender (evolution_node) and the receiver (learner_node) share them.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_learner/mopg.h>
#include <pgmorl_learner/task.h>
#include <pgmorl_msgs/Snapshot.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_learner
{
// Copies every field; the goal's total_iterations is t.config.total_iterations.
inline void toMsg(const LearnerTask& t, pgmorl_msgs::TaskGoal& g)
{
  g.task_id = t.task_id;
  pgmorl::toMsg(t.policy, g.policy);
  g.weight = t.weight;
  g.iterations = t.iterations;
  g.global_iteration_offset = t.global_iteration_offset;
  g.total_iterations = static_cast<uint32_t>(t.config.total_iterations);
  g.seed = t.seed;
  g.snapshot_iterations = t.snapshot_iterations;
  g.feedback_policy = t.feedback_policy;
  toMsg(t.config, g.config);
  g.problem = t.problem;
}

// Rebuilds a task. The policy is checked as every policy message is (pgmorl::fromMsg: lengths,
// finite values; std::invalid_argument naming the field); whether the task fits a learner (its
// problem, sizes and limits) is validateGoal's to say.
inline LearnerTask fromMsg(const pgmorl_msgs::TaskGoal& g)
{
  LearnerTask t;
  t.task_id = g.task_id;
  t.policy = pgmorl::fromMsg(g.policy);
  t.weight = g.weight;
  t.iterations = g.iterations;
  t.global_iteration_offset = g.global_iteration_offset;
  t.seed = g.seed;
  t.snapshot_iterations = g.snapshot_iterations;
  t.feedback_policy = g.feedback_policy;
  t.config = fromMsg(g.config, g.total_iterations);
  t.problem = g.problem;
  return t;
}

// The snapshot after `iteration` (1-based within the task) without its policy: the caller adds the
// state where it is wanted (pgmorl::toMsg(learner.state(), out.policy)).
inline void toMsg(const IterationReport& r, uint32_t iteration, pgmorl_msgs::Snapshot& out)
{
  out.iteration = iteration;
  out.global_iteration = r.global_iteration;
  out.objectives = r.objectives;
  out.episode_lengths.assign(r.eval_lengths.begin(), r.eval_lengths.end());
}

// The feedback of one iteration: its snapshot (policy empty) and the update's statistics.
inline void toMsg(const IterationReport& r, uint64_t task_id, uint32_t iteration, pgmorl_msgs::TaskFeedback& out)
{
  out.task_id = task_id;
  toMsg(r, iteration, out.snapshot);
  out.policy_loss = r.policy_loss;
  out.value_loss = r.value_loss;
  out.approx_kl = r.approx_kl;
  out.clip_fraction = r.clip_fraction;
  out.env_steps_per_sec = r.env_steps_per_sec;
  out.learning_rate = r.learning_rate;
}

// What a feedback carries of an iteration's report (global_iteration, objectives, evaluation
// lengths, learning rate, losses, KL, clip fraction, throughput; the rest stays 0). Throws
// std::invalid_argument("pgmorl_learner::fromMsg: ...") when an episode length is not a whole number
// of steps in 0..2^32-1.
inline IterationReport fromMsg(const pgmorl_msgs::TaskFeedback& in)
{
  IterationReport r;
  r.global_iteration = in.snapshot.global_iteration;
  r.objectives = in.snapshot.objectives;
  r.eval_lengths.reserve(in.snapshot.episode_lengths.size());
  for (size_t k = 0; k < in.snapshot.episode_lengths.size(); ++k)
  {
    const double len = in.snapshot.episode_lengths[k];
    if (!(len >= 0.0 && len <= 4294967295.0) || std::floor(len) != len)
      throw std::invalid_argument("pgmorl_learner::fromMsg: TaskFeedback.snapshot.episode_lengths[" +
                                  std::to_string(k) + "] is " + std::to_string(len) +
                                  ", expected a whole number of steps");
    r.eval_lengths.push_back(static_cast<uint32_t>(len));
  }
  r.policy_loss = in.policy_loss;
  r.value_loss = in.value_loss;
  r.approx_kl = in.approx_kl;
  r.clip_fraction = in.clip_fraction;
  r.env_steps_per_sec = in.env_steps_per_sec;
  r.learning_rate = in.learning_rate;
  return r;
}
}  // namespace pgmorl_learner
