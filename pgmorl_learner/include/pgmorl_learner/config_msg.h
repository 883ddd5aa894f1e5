#pragma once
// MopgConfig <-> pgmorl_msgs/LearnerConfig (header-only: the sender, evolution_node, and the
// receiver, learner_node, share it). total_iterations travels in the goal itself.
#include <pgmorl_learner/mopg.h>
#include <pgmorl_msgs/LearnerConfig.h>

namespace pgmorl_learner
{
inline void toMsg(const MopgConfig& c, pgmorl_msgs::LearnerConfig& m)
{
  m.steps_per_env = static_cast<uint32_t>(c.steps_per_env);
  m.num_envs = static_cast<uint32_t>(c.num_envs);
  m.lr = c.lr;
  m.lr_decay_ratio = c.lr_decay_ratio;
  m.adam_beta1 = c.adam_beta1;
  m.adam_beta2 = c.adam_beta2;
  m.adam_eps = c.adam_eps;
  m.gamma = c.gamma;
  m.gae_lambda = c.gae_lambda;
  m.clip_coef = c.clip_coef;
  m.value_loss_coef = c.value_loss_coef;
  m.entropy_coef = c.entropy_coef;
  m.max_grad_norm = c.max_grad_norm;
  m.reward_clip = c.reward_clip;
  m.epochs = static_cast<uint32_t>(c.epochs);
  m.minibatches = static_cast<uint32_t>(c.minibatches);
  m.eval_episodes = static_cast<uint32_t>(c.eval_episodes);
}

inline pgmorl_msgs::LearnerConfig toMsg(const MopgConfig& c)
{
  pgmorl_msgs::LearnerConfig m;
  toMsg(c, m);
  return m;
}

// Counts above INT_MAX become -1 so that validate() refuses them instead of wrapping.
inline MopgConfig fromMsg(const pgmorl_msgs::LearnerConfig& m, uint32_t total_iterations)
{
  auto count = [](uint32_t v) { return v > 2147483647u ? -1 : static_cast<int>(v); };
  MopgConfig c;
  c.steps_per_env = count(m.steps_per_env);
  c.num_envs = count(m.num_envs);
  c.lr = m.lr;
  c.lr_decay_ratio = m.lr_decay_ratio;
  c.adam_beta1 = m.adam_beta1;
  c.adam_beta2 = m.adam_beta2;
  c.adam_eps = m.adam_eps;
  c.gamma = m.gamma;
  c.gae_lambda = m.gae_lambda;
  c.clip_coef = m.clip_coef;
  c.value_loss_coef = m.value_loss_coef;
  c.entropy_coef = m.entropy_coef;
  c.max_grad_norm = m.max_grad_norm;
  c.reward_clip = m.reward_clip;
  c.epochs = count(m.epochs);
  c.minibatches = count(m.minibatches);
  c.eval_episodes = count(m.eval_episodes);
  c.total_iterations = count(total_iterations);
  return c;
}
}  // namespace pgmorl_learner
