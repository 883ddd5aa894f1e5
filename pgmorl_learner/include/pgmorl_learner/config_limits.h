// The learner's settings (MopgConfig) against the shared table of limits (pgmorl/limits.h). The
// learner_node checks every goal's settings with it, the evolution_node its run's settings before
// the run starts: both refuse the same values with the same words.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <pgmorl/limits.h>
#include <pgmorl_learner/mopg.h>

namespace pgmorl_learner
{
// Each table entry a MopgConfig carries, with its value in `c`, in the table's order
// (batch_steps: steps_per_env x num_envs; total_iterations: T_total).
inline std::vector<std::pair<const pgmorl::Limit*, double>> configLimitValues(const MopgConfig& c)
{
  namespace L = pgmorl::limits;
  return {{&L::kNumEnvs, c.num_envs},
          {&L::kStepsPerEnv, c.steps_per_env},
          {&L::kBatchSteps, static_cast<double>(static_cast<int64_t>(c.steps_per_env) * c.num_envs)},
          {&L::kMinibatches, c.minibatches},
          {&L::kEpochs, c.epochs},
          {&L::kEvalEpisodes, c.eval_episodes},
          {&L::kTotalIterations, c.total_iterations},
          {&L::kLr, c.lr},
          {&L::kLrDecayRatio, c.lr_decay_ratio},
          {&L::kGamma, c.gamma},
          {&L::kGaeLambda, c.gae_lambda},
          {&L::kClipCoef, c.clip_coef},
          {&L::kValueLossCoef, c.value_loss_coef},
          {&L::kEntropyCoef, c.entropy_coef},
          {&L::kMaxGradNorm, c.max_grad_norm},
          {&L::kRewardClip, c.reward_clip},
          {&L::kAdamBeta1, c.adam_beta1},
          {&L::kAdamBeta2, c.adam_beta2},
          {&L::kAdamEps, c.adam_eps}};
}

// "" when every setting of `c` lies in the table, otherwise pgmorl::checkLimit's message for the
// first one outside ("<prefix><key> is <value>, expected <range> [<unit>]"); `key`, when given,
// receives that entry's name. Entries in `skip` are left to the caller (a node checks those
// against its own max_* parameter, whose default is the table's).
inline std::string checkConfigLimits(const MopgConfig& c, const std::string& prefix = "", std::string* key = nullptr,
                                     const std::vector<const pgmorl::Limit*>& skip = {})
{
  for (const auto& [limit, value] : configLimitValues(c))
  {
    bool skipped = false;
    for (const pgmorl::Limit* s : skip)
      skipped = skipped || s == limit;
    if (skipped)
      continue;
    std::string why = pgmorl::checkLimit(*limit, value, prefix);
    if (!why.empty())
    {
      if (key != nullptr)
        *key = limit->name;
      return why;
    }
  }
  return "";
}
}  // namespace pgmorl_learner
