#pragma once
// The run configuration of a problem, config/<problem>.yaml: the one place that holds the run's
// settings. It fills one struct per component with the struct's own field names:
//   problem: <registry name>
//   evolution: {...}        -> EvolutionConfig (num_tasks, delta_weight, min_weight, max_weight,
//                              pbuffer_num, pbuffer_size, num_weight_candidates, sparsity_alpha;
//                              prediction_fit: multistart | reference_trf -> prediction.fit)
//   learner: {...}          -> pgmorl_learner::MopgConfig (every field but total_iterations, which
//                              is the schedule's T_total), sent to the learners with each task
//   profile_<name>: {...}   -> BudgetProfile (env_steps_per_task, warmup_iterations,
//                              update_iterations; optional steps_per_env, num_envs that replace the
//                              learner's for this profile)
//   pgmorl_plus: {learner: {...}}  optional: learner settings that replace those of `learner:` for
//                              algorithm pgmorl_plus only (any learner key, each optional); the
//                              other algorithms, and their runs' identity, ignore the section;
//                              also warmup_learner: {...} (its warm-up stage's settings) and
//                              warmup_starts: K (fresh policies per warm-up weight) and
//                              gap_fill_iterations: b (iterations per task spent on gap filling)
// The keys, types, ranges and defaults are declared once in pgmorl/settings.h; the reader checks
// each value against its declared range, then the rules across settings (the weight grid's size,
// min_weight < max_weight, each profile's schedule and learner sizes).
// Every key is required, an unknown or misspelt key is an error, and values are typed as rosparam
// (YAML 1.1) reads them, so a file that loads here loads the same way into a node's parameters.
// Errors are ConfigError: the file (and line) or parameter namespace, the full key and why.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pgmorl/limits.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_learner/mopg.h"

namespace pgmorl_evolution {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A typed value tree: YAML read with YAML 1.1's (rosparam's) scalar rules, or a ROS parameter tree.
struct ConfigValue {
  enum class Type { kNull, kBool, kInt, kDouble, kString, kMap, kList };
  Type type = Type::kNull;
  bool b = false;
  int64_t i = 0;
  double d = 0.0;
  std::string s;                                           // kString (and the scalar's text)
  std::vector<std::pair<std::string, ConfigValue>> map;    // kMap, in file order
  std::vector<ConfigValue> list;                           // kList
  int line = 0;                                            // 1-based line in the file, 0 if unknown
  const ConfigValue* find(const std::string& key) const;   // kMap entry or nullptr
  std::string typeName() const;                            // "an integer", "a string", ...
  std::string shown() const;                               // the value as text (at most 80 characters)
};

// The tree's scalars as sorted "path" -> "value" pairs: map keys joined by '/', list items as
// "path[k]", values in one canonical text (booleans true/false, integers in decimal, floats with 17
// significant digits, strings quoted), so a file and the same file loaded into ROS parameters give
// the same pairs. Top-level keys in `skip_top` are left out.
std::vector<std::pair<std::string, std::string>> flattenConfig(const ConfigValue& root,
                                                               const std::set<std::string>& skip_top = {});
// "" when two sorted flattenings are equal, else the first key that differs:
// "<key>: checkpoint <a>, this run <b>" (a side that lacks the key says "(absent)").
std::string settingsMismatch(const std::vector<std::pair<std::string, std::string>>& checkpoint,
                             const std::vector<std::pair<std::string, std::string>>& run);
// The tree as YAML (block maps, flow lists, the canonical scalars of flattenConfig), which
// parseYaml reads back to the same tree.
std::string toYaml(const ConfigValue& root);

// Parses YAML text; throws ConfigError naming `source` and the line on a syntax error.
ConfigValue parseYaml(const std::string& text, const std::string& source);
// Reads and parses a file; throws ConfigError naming it when it cannot be read.
ConfigValue readYamlFile(const std::string& path);

// Budget of one profile_<name> section: env_steps_per_task, warmup_iterations (m_w),
// update_iterations (m_t), declared in PGMORL_PROFILE_SETTINGS (pgmorl/settings.h), 0 until read;
// and the optional learner sizes of PGMORL_PROFILE_OVERRIDES (steps_per_env, num_envs), each
// replacing the learner's when > 0.
struct BudgetProfile {
#define PGMORL_PROFILE_FIELD(name, type, ...) type name = 0;
  PGMORL_PROFILE_SETTINGS(PGMORL_PROFILE_FIELD)
#undef PGMORL_PROFILE_FIELD
#define PGMORL_PROFILE_OVERRIDE_FIELD(name) decltype(pgmorl_learner::MopgConfig::name) name = 0;
  PGMORL_PROFILE_OVERRIDES(PGMORL_PROFILE_OVERRIDE_FIELD)
#undef PGMORL_PROFILE_OVERRIDE_FIELD
  // `learner` with this profile's sizes in place of its own.
  pgmorl_learner::MopgConfig sized(const pgmorl_learner::MopgConfig& learner) const;
};

// What the messages say about where the values came from.
struct ConfigSource {
  std::string name;         // file path, or e.g. "parameters of /evolution_node (config FILE)"
  std::string key_prefix;   // put before every key in messages, e.g. "/evolution_node/"
};

// The settings of one run: the config with one profile applied.
struct RunConfig {
  std::string problem;
  std::string profile;
  BudgetProfile budget;
  EvolutionConfig evolution;            // schedule filled, algorithm and seed left to the caller
  pgmorl_learner::MopgConfig learner;   // sizes of the profile, total_iterations = T_total
  // what the warm-up stage's tasks carry when the algorithm has warm-up settings of its own (else `learner`)
  std::optional<pgmorl_learner::MopgConfig> warmup_learner;
};

// The top-level section of the pgmorl_plus algorithm's own settings.
constexpr const char* kPgmorlPlusSection = "pgmorl_plus";

struct ProblemConfig {
  std::string problem;                           // registry name
  EvolutionConfig evolution;                     // obj_dim from the registry; no schedule yet
  pgmorl_learner::MopgConfig learner;            // total_iterations unset (1)
  pgmorl_learner::MopgConfig plus_learner;       // `learner` with pgmorl_plus/learner's values in place
  // `plus_learner` with pgmorl_plus/warmup_learner's values in place, when that section is given
  std::optional<pgmorl_learner::MopgConfig> plus_warmup_learner;
  int plus_warmup_starts = 1;                    // pgmorl_plus/warmup_starts: fresh policies per warm-up weight
  int plus_gap_fill_iterations = 0;              // pgmorl_plus/gap_fill_iterations: per-task iterations for gap filling
  std::map<std::string, BudgetProfile> profiles; // by <name> of profile_<name>
  ConfigSource source;

  // The learner settings the tasks of `algorithm` carry (before a profile's sizes).
  const pgmorl_learner::MopgConfig& learnerOf(Algorithm algorithm) const;
  // Those of its warm-up stage (stage 0) when they differ from learnerOf's: pgmorl_plus with a
  // warmup_learner section; nullptr otherwise.
  const pgmorl_learner::MopgConfig* warmupLearnerOf(Algorithm algorithm) const;
  // The run of `profile` for `algorithm`; throws ConfigError naming profile_<name> when it is missing,
  // or pgmorl_plus/warmup_starts (and gap_fill_iterations) when pgmorl_plus's warm-up starts and gap
  // filling do not fit the profile's budget.
  RunConfig run(const std::string& profile, Algorithm algorithm = Algorithm::kPgmorl) const;
};

// Checks and converts a whole config. Top-level keys outside the config's own (problem,
// evolution, learner, profile_*) must be in `other_keys` (a node's own parameters), else they are
// errors too. Throws ConfigError naming the first bad key.
ProblemConfig parseProblemConfig(const ConfigValue& root, const ConfigSource& source,
                                 const std::set<std::string>& other_keys = {});
// readYamlFile + parseProblemConfig with the path as source.
ProblemConfig loadProblemConfig(const std::string& path);
// The run settings of a registered problem (name or file name): config/<file name>.yaml in the
// folder its package's problems manifest names (pgmorl_sim::ProblemDescription::config_path). Throws
// ConfigError naming the path when there is no such file.
std::string problemConfigPath(const std::string& problem);
// Throws ConfigError when `config` (read from `source`) is not the config of `problem` (a name or
// file name of the registry), so that nodes of one run never simulate different problems.
void checkConfigProblem(const ProblemConfig& config, const std::string& source, const std::string& problem);

// Upper bounds of the config's sizes: far above any real run, so that a typo cannot make a node
// (or the learners its goals go to) allocate without limit; the sizes are the learners' and
// sim_nodes' own default limits (64 envs, 32768 steps per rollout call).
constexpr int kMaxTasks = static_cast<int>(pgmorl::settings::evolution::num_tasks.max);
constexpr int kMaxEnvs = static_cast<int>(pgmorl::limits::num_envs.max);
constexpr int kMaxStepsPerEnv = static_cast<int>(pgmorl::limits::steps_per_env.max);
constexpr double kMaxWeightGrid = 100000.0;

}  // namespace pgmorl_evolution
