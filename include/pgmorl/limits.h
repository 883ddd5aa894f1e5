#pragma once
// The one table of the settings a learner_node or a sim_node refuses: every entry is a closed or
// half-open range [min, max] with its unit and one line of meaning. The learner's goal check, the
// sim_node's request checks and the evolution_node's parameter check (before the run starts) all
// read it, so a run the evolution_node accepts is never refused later by a learner or a sim_node
// that runs with its default limits. Entries whose maximum is a node's max_* parameter give that
// parameter's default; a node started with a lower value refuses more.
// docs/NODES.md carries the table as limitsMarkdown() prints it (test_limits compares the two).
#include <array>
#include <cstddef>
#include <string>

namespace pgmorl
{
struct Limit
{
  const char* name;    // the setting's key (a LearnerConfig / learner section field, or a goal field)
  double min;          // smallest allowed value (excluded when min_open)
  double max;          // largest allowed value (excluded when max_open)
  bool min_open;       // the range excludes min
  bool max_open;       // the range excludes max
  bool integer;        // a count: whole numbers only
  const char* unit;    // unit of the value, "-" when none
  const char* doc;     // one line: what the setting is and who refuses it
};

namespace limits
{
// clang-format off
inline constexpr Limit kNumEnvs       {"num_envs",         1, 64,     false, false, true,  "envs",       "env copies of one task's rollouts; default of learner ~max_envs and sim_node ~max_envs"};
inline constexpr Limit kStepsPerEnv   {"steps_per_env",    1, 32768,  false, false, true,  "steps",      "rollout length per env per iteration"};
inline constexpr Limit kBatchSteps    {"batch_steps",      1, 32768,  false, false, true,  "steps",      "steps_per_env x num_envs of one rollout call; default of sim_node ~max_steps"};
inline constexpr Limit kMinibatches   {"minibatches",      1, 32768,  false, false, true,  "-",          "minibatches per PPO epoch (at most batch_steps)"};
inline constexpr Limit kEpochs        {"epochs",           1, 1000,   false, false, true,  "-",          "PPO epochs per iteration"};
inline constexpr Limit kEvalEpisodes  {"eval_episodes",    1, 100,    false, false, true,  "episodes",   "evaluation episodes per snapshot; default of sim_node ~max_episodes"};
inline constexpr Limit kTotalIterations{"total_iterations", 1, 100000, false, false, true,  "iterations", "T_total of the run's lr decay, and so of every task; default of learner ~max_iterations"};
inline constexpr Limit kLr            {"lr",               0, 1,      true,  false, false, "-",          "initial Adam learning rate"};
inline constexpr Limit kLrDecayRatio  {"lr_decay_ratio",   0, 1,      false, false, false, "-",          "share of lr removed linearly over T_total (0: constant)"};
inline constexpr Limit kGamma         {"gamma",            0, 1,      true,  false, false, "-",          "discount factor"};
inline constexpr Limit kGaeLambda     {"gae_lambda",       0, 1,      false, false, false, "-",          "GAE lambda"};
inline constexpr Limit kClipCoef      {"clip_coef",        0, 10,     true,  false, false, "-",          "PPO ratio clip and value clip"};
inline constexpr Limit kValueLossCoef {"value_loss_coef",  0, 1000,   false, false, false, "-",          "weight of the value loss"};
inline constexpr Limit kEntropyCoef   {"entropy_coef",     0, 1000,   false, false, false, "-",          "weight of the entropy bonus"};
inline constexpr Limit kMaxGradNorm   {"max_grad_norm",    0, 1e6,    true,  false, false, "-",          "gradient norm clip"};
inline constexpr Limit kRewardClip    {"reward_clip",      0, 1e6,    true,  false, false, "-",          "clip of the scaled objective rewards"};
inline constexpr Limit kAdamBeta1     {"adam_beta1",       0, 1,      false, true,  false, "-",          "Adam first-moment decay"};
inline constexpr Limit kAdamBeta2     {"adam_beta2",       0, 1,      false, true,  false, "-",          "Adam second-moment decay"};
inline constexpr Limit kAdamEps       {"adam_eps",         0, 1,      true,  false, false, "-",          "Adam denominator epsilon"};
// clang-format on

// Every entry, in the order of the documented table.
inline constexpr std::array<Limit, 19> kAll = {
    kNumEnvs, kStepsPerEnv, kBatchSteps,  kMinibatches,  kEpochs,       kEvalEpisodes,   kTotalIterations,
    kLr,      kLrDecayRatio, kGamma,      kGaeLambda,    kClipCoef,     kValueLossCoef, kEntropyCoef,
    kMaxGradNorm, kRewardClip, kAdamBeta1, kAdamBeta2,   kAdamEps};
}  // namespace limits

// Whether `value` lies in the range (finite, whole for a count).
bool withinLimit(const Limit& limit, double value);
// "" when `value` lies in the range, otherwise "<prefix><name> is <value>, expected <range> [<unit>]".
std::string checkLimit(const Limit& limit, double value, const std::string& prefix = "");
// The range as written in messages and in the docs: "1..64", "(0, 1]", "[0, 1)".
std::string formatRange(const Limit& limit);
// The entry called `name`; nullptr when there is none.
const Limit* findLimit(const std::string& name);
// The docs' table (a Markdown header and one row per entry, in kAll's order).
std::string limitsMarkdown();
}  // namespace pgmorl
