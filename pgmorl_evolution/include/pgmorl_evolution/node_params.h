#pragma once
// evolution_node's settings as plain structs, checked by a pure function, so every range and
// combination rule is unit-tested without a roscore. The node only reads the values (through
// pgmorl::readParam) into NodeSettings and converts a BadNodeParam into a message with the
// parameter's full name.
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/run.h"
#include "pgmorl_learner/mopg.h"

namespace pgmorl_evolution {

// The node's own parameters as read, before any check; defaults are the values of an absent key.
struct NodeSettings {
  std::string algorithm = "pgmorl";
  int seed = 0;
  std::string profile = "paper";
  std::optional<int> num_tasks;        // absent: the config's evolution/num_tasks
  std::string output_dir;
  std::vector<std::string> learners;   // action namespaces of the learner_nodes
  double server_timeout = 60.0;
  int wait_subscribers = 0;
  double linger = 2.0;
  bool resume = false;
  bool overwrite = false;
  double heartbeat_timeout = 600.0;
  double lost_timeout = 5.0;
  int task_attempts = 3;
  int learner_failures = 3;
  double hang_factor = 4.0;
  double hang_floor = 30.0;
  bool discover = false;
  std::string discover_namespace = "/";
  double discover_interval = 1.0;
};

// Everything the node runs with, validated.
struct NodeParams {
  std::string problem;                 // registry name
  std::string algorithm_name = "pgmorl";
  uint64_t seed = 0;                   // run seed (network inits, selection RNG, env seeds)
  std::string profile = "paper";       // budget profile section profile_<name>
  std::string output_dir;              // run folder (created once the learners are connected)
  std::vector<std::string> learners;   // action namespaces of the learner_nodes
  double env_steps_per_task = 0;       // per-task budget [env steps]
  pgmorl_learner::MopgConfig learner;  // the learner section with the profile's sizes, sent with every task
  // sent instead with the warm-up stage's tasks, when the algorithm has warm-up settings of its own
  std::optional<pgmorl_learner::MopgConfig> warmup_learner;
  double server_timeout = 60.0;        // wait for each learner's action server [s]
  int wait_subscribers = 0;            // front subscribers to wait for before starting [-]
  double linger = 2.0;                 // stay up after the last publication [s]
  bool resume = false;                 // continue from <output_dir>/checkpoint.bin
  bool overwrite = false;              // start afresh over an existing run in output_dir
  double heartbeat_timeout = 600.0;    // a running task with no feedback for this long is lost [s]
  double lost_timeout = 5.0;           // a learner whose action server is gone this long is lost [s]
  int task_attempts = 3;               // tries of a task whose learner reports failure before it is dropped [-]
  int learner_failures = 3;            // losses / failed tasks in a row that set a learner aside [-]
  double hang_factor = 4.0;            // a silent learner is lost after this many times the slowest gap seen [-]
  double hang_floor = 30.0;            // ... but never sooner than this [s]
  bool discover = false;               // learners found in the master's registry join and leave the run
  std::string discover_namespace = "/";  // only Task servers under this namespace are discovered
  double discover_interval = 1.0;      // how often the master is asked [s]
  EvolutionConfig evo;
};

// A bad node parameter: `key` is its name relative to the node's private namespace, what() says
// "<key> <why>".
struct BadNodeParam : std::invalid_argument {
  BadNodeParam(std::string k, const std::string& why) : std::invalid_argument(k + " " + why), key(std::move(k)) {}
  std::string key;
  std::string why() const { return std::string(what()).substr(key.size() + 1); }
};

// The node's own keys: the only keys besides the config's allowed in its private namespace.
const std::set<std::string>& nodeParamKeys();

// The problem config (already parsed by the strict loader) with the node's settings: the
// profile's sizes, the algorithm, seed and num_tasks override, and every range checked; the
// learner settings a task carries (profile sizes applied, T_total from the schedule) also against
// the shared table of limits (pgmorl/limits.h), which the learner_nodes and sim_nodes check with
// their default limits (BadNodeParam "learner/<key>"). Throws BadNodeParam naming the first bad
// key, std::invalid_argument from the config for an unknown profile.
NodeParams makeNodeParams(const ProblemConfig& config, const NodeSettings& s);

// The Run's settings: the problem's network shape and objective names from the registry, the
// learner's sizes.
RunSettings runSettings(const NodeParams& p);

}  // namespace pgmorl_evolution
