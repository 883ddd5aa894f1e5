#pragma once
// The one declaration of the run settings of config/<problem>.yaml: each setting's name, type,
// default, range, unit and one line of meaning, once, for the `evolution:`, `learner:` and
// `profile_<name>:` sections. Everything else is generated from these lists:
//   - the structs' fields with their defaults: pgmorl_learner::MopgConfig (learner),
//     pgmorl_evolution::EvolutionConfig (evolution), pgmorl_evolution::BudgetProfile (profile);
//   - the YAML reader (pgmorl_evolution/config.h): one typed, range-checked key per setting;
//   - the learner's message conversion (pgmorl_learner/config_msg.h): the fields of
//     pgmorl_msgs/LearnerConfig.msg carry the learner settings' names (test_learner_conversions
//     reads the .msg file and names any field it lacks or has too many);
//   - the table of limits the nodes check (pgmorl/limits.h) and MopgConfig::validate;
//   - the settings and limits tables of docs/NODES.md (settingsMarkdown, limitsMarkdown).
// Adding a learner setting: one line here, its field in LearnerConfig.msg, its key in every
// config/*.yaml.
//
// Columns of the learner and evolution lists:
//   X(name, type, default, min, max, bounds, unit, doc)
// type: int (a count: whole numbers; uint32 in a message) or double (float64); bounds, which
// ends of [min, max] the range includes:
//   kClosed   [min, max]
//   kOpenMin  (min, max]
//   kOpenMax  [min, max)
//   kNodeMax  [min, max] where max is the default of a node's max_* parameter (the learner's
//             ~max_envs, the sim_node's ~max_steps or ~max_episodes): a node started with a
//             higher one accepts more, so the learner itself (MopgConfig::validate) checks only
//             min; the evolution_node keeps to max.
// The profile list has no default (every profile gives each key): X(name, type, min, max, bounds,
// unit, doc). The profile overrides are learner settings, with the learner's range, that a
// profile may give to replace the learner's for its runs.
#include <limits>
#include <string>

namespace pgmorl {

// A setting's range, unit and meaning: the row of a table that a reader or a node checks values
// against (withinLimit, checkLimit in pgmorl/limits.h).
struct Limit {
  const char* name;  // the setting's key (a config key, a LearnerConfig field, or a goal field)
  double min;        // smallest allowed value (excluded when min_open)
  double max;        // largest allowed value (excluded when max_open)
  bool min_open;     // the range excludes min
  bool max_open;     // the range excludes max
  bool integer;      // a count: whole numbers only
  const char* unit;  // unit of the value, "-" when none
  const char* doc;   // one line: what the setting is and who refuses it
  bool node_max;     // max is the default of a node's max_* parameter (kNodeMax above)
};

enum class Bounds { kClosed, kOpenMin, kOpenMax, kNodeMax };

constexpr Limit makeLimit(const char* name, double min, double max, Bounds b, bool integer, const char* unit,
                          const char* doc) {
  return Limit{name, min, max, b == Bounds::kOpenMin, b == Bounds::kOpenMax, integer, unit, doc, b == Bounds::kNodeMax};
}

// clang-format off
#define PGMORL_LEARNER_SETTINGS(X) \
  X(num_envs,        int,    4,      1, 64,     kNodeMax, "envs",     "env copies of one task's rollouts; default of learner ~max_envs and sim_node ~max_envs") \
  X(steps_per_env,   int,    2048,   1, 32768,  kNodeMax, "steps",    "rollout length per env per iteration (at most batch_steps)") \
  X(minibatches,     int,    32,     1, 32768,  kClosed,  "-",        "minibatches per PPO epoch, of steps_per_env x num_envs / minibatches steps (drop-last; at most batch_steps)") \
  X(epochs,          int,    10,     1, 1000,   kClosed,  "-",        "PPO epochs per iteration") \
  X(eval_episodes,   int,    1,      1, 100,    kNodeMax, "episodes", "deterministic evaluation episodes per snapshot; default of sim_node ~max_episodes") \
  X(lr,              double, 3e-4,   0, 1,      kOpenMin, "-",        "initial Adam learning rate") \
  X(lr_decay_ratio,  double, 1.0,    0, 1,      kClosed,  "-",        "share of lr removed linearly over T_total: lr_j = lr (1 - j lr_decay_ratio / T_total); 0: constant") \
  X(gamma,           double, 0.995,  0, 1,      kOpenMin, "-",        "discount factor (also of the objective normaliser's return)") \
  X(gae_lambda,      double, 0.95,   0, 1,      kClosed,  "-",        "GAE lambda") \
  X(clip_coef,       double, 0.2,    0, 10,     kOpenMin, "-",        "PPO ratio clip and value clip (normalised units)") \
  X(value_loss_coef, double, 0.5,    0, 1000,   kClosed,  "-",        "weight of the (already 0.5-scaled) value loss") \
  X(entropy_coef,    double, 0.0,    0, 1000,   kClosed,  "-",        "weight of the entropy bonus") \
  X(max_grad_norm,   double, 0.5,    0, 1e6,    kOpenMin, "-",        "global gradient-norm clip") \
  X(reward_clip,     double, 10.0,   0, 1e6,    kOpenMin, "-",        "clip of the scaled objective rewards") \
  X(adam_beta1,      double, 0.9,    0, 1,      kOpenMax, "-",        "Adam first-moment decay") \
  X(adam_beta2,      double, 0.999,  0, 1,      kOpenMax, "-",        "Adam second-moment decay") \
  X(adam_eps,        double, 1e-5,   0, 1,      kOpenMin, "-",        "Adam denominator epsilon")

#define PGMORL_EVOLUTION_SETTINGS(X) \
  X(num_tasks,             int,    6,   1, 1024,   kClosed,  "tasks", "n: tasks of each stage (RA and PFA: the warm-up grid's size)") \
  X(delta_weight,          double, 0.2, 0, 1,      kOpenMin, "-",     "step of the warm-up weight grid (3 objectives: of the candidate grid, halved); at most 100000 grid points") \
  X(min_weight,            double, 0.0, 0, 1,      kOpenMax, "-",     "smallest weight component of the grids and of RANDOM (below max_weight)") \
  X(max_weight,            double, 1.0, 0, 1,      kOpenMin, "-",     "largest weight component of the grids and of RANDOM") \
  X(pbuffer_num,           int,    100, 1, 100000, kClosed,  "-",     "P_num: sectors of the performance buffer") \
  X(pbuffer_size,          int,    2,   1, 10000,  kClosed,  "-",     "P_size: policies kept per sector") \
  X(num_weight_candidates, int,    7,   2, 1000,   kClosed,  "-",     "K: candidate weights per population member") \
  X(sparsity_alpha,        double, 1.0, 0, std::numeric_limits<double>::infinity(), kOpenMax, "-", "alpha of the selection score HV - alpha S (S: sparsity)")

#define PGMORL_PROFILE_SETTINGS(X) \
  X(env_steps_per_task, double, 0, 1e11,    kOpenMin, "env steps",  "the budget: environment steps of each task over the whole run") \
  X(warmup_iterations,  int,    1, 1000000, kClosed,  "iterations", "m_w: PPO iterations of the warm-up stage") \
  X(update_iterations,  int,    1, 1000000, kClosed,  "iterations", "m_t: PPO iterations of each generation")

// pgmorl_plus's own settings beside its learner maps (docs/BEYOND.md)
#define PGMORL_PLUS_SETTINGS(X) \
  X(warmup_starts, int, 1, 1, 16, kClosed, "policies", "fresh policies per warm-up weight, each trained for m_w iterations; the extra warm-up's env steps are taken from the generations, so the budget is the same") \
  X(gap_fill_iterations, int, 0, 0, 1000000, kClosed, "iterations", "iterations per task taken from the end of the generations; their env steps evaluate policies blended between neighbouring archive points, largest gaps first, after the last generation (0: none)")

#define PGMORL_PROFILE_OVERRIDES(X) \
  X(steps_per_env) \
  X(num_envs)
// clang-format on

// The evolution section's one setting that is a name, not a number (EvolutionConfig::prediction.fit).
struct Choice {
  const char* name;
  const char* options;  // the accepted names, '|'-separated
  const char* default_value;
  const char* doc;
};

namespace settings {
// the Limit of each evolution and profile setting, named as the setting (the learner's are in
// pgmorl::limits, with the node limits they are)
#define PGMORL_SETTINGS_LIMIT_D(name, type, def, min, max, bounds, unit, doc) \
  inline constexpr Limit name =                                               \
      makeLimit(#name, min, max, Bounds::bounds, std::numeric_limits<type>::is_integer, unit, doc);
#define PGMORL_SETTINGS_LIMIT(name, type, min, max, bounds, unit, doc) \
  PGMORL_SETTINGS_LIMIT_D(name, type, 0, min, max, bounds, unit, doc)
namespace evolution {
PGMORL_EVOLUTION_SETTINGS(PGMORL_SETTINGS_LIMIT_D)
inline constexpr Choice prediction_fit{
    "prediction_fit", "multistart|reference_trf", "multistart",
    "how the prediction model is fitted: multistart, the lowest cost of several starts; reference_trf, the "
    "authors' single trust-region-reflective solve from (1,1,1,1)"};
}  // namespace evolution
namespace profile {
PGMORL_PROFILE_SETTINGS(PGMORL_SETTINGS_LIMIT)
}  // namespace profile
namespace plus {
PGMORL_PLUS_SETTINGS(PGMORL_SETTINGS_LIMIT_D)
}  // namespace plus
#undef PGMORL_SETTINGS_LIMIT
#undef PGMORL_SETTINGS_LIMIT_D
}  // namespace settings

// The docs' table of every config setting (docs/NODES.md, between its "settings table" markers):
// a Markdown header and one row per setting, section by section in the lists' order.
std::string settingsMarkdown();

}  // namespace pgmorl
