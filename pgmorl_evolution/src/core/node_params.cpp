// evolution_node's settings and their checks (node_params.h).
#include "pgmorl_evolution/node_params.h"

#include <cmath>

#include "pgmorl/limits.h"
#include "pgmorl_learner/config_limits.h"
#include "pgmorl_sim/problem_catalog.h"

namespace pgmorl_evolution {

namespace {
[[noreturn]] void bad(const std::string& key, const std::string& why) { throw BadNodeParam(key, why); }

bool inRange(double x, double lo, double hi) { return x >= lo && x <= hi; }
bool positiveUpTo(double x, double hi) { return x > 0.0 && x <= hi; }

// where a value the config does not hold itself comes from
std::string limitOrigin(const std::string& key) {
  if (key == pgmorl::limits::batch_steps.name) return "steps_per_env x num_envs of one rollout; ";
  if (key == pgmorl::limits::total_iterations.name)
    return "T_total = env_steps_per_task / (steps_per_env x num_envs); ";
  return "";
}

// The learner settings a task carries against the shared table (pgmorl/limits.h): what the
// learner_nodes and sim_nodes refuse with their default limits. BadNodeParam "learner/<key>".
void checkTaskLimits(const pgmorl_learner::MopgConfig& c, const std::string& profile,
                     const std::vector<const pgmorl::Limit*>& skip) {
  std::string key;
  const std::string why = pgmorl_learner::checkConfigLimits(c, "", &key, skip);
  if (!why.empty())
    bad("learner/" + key, why.substr(key.size() + 1) + " (with profile '" + profile + "'; " + limitOrigin(key) +
                              "the learner_nodes and sim_nodes refuse it)");
}
}  // namespace

const std::set<std::string>& nodeParamKeys() {
  static const std::set<std::string> keys = {
      "algorithm", "seed",      "num_tasks",         "profile",      "output_dir",    "learners",   "server_timeout",
      "linger",    "resume",    "overwrite",         "wait_subscribers", "heartbeat_timeout", "lost_timeout",
      "task_attempts", "learner_failures", "hang_factor", "hang_floor", "config_file", "config_problem", "discover", "discover_namespace", "discover_interval"};
  return keys;
}

NodeParams makeNodeParams(const ProblemConfig& config, const NodeSettings& s) {
  NodeParams p;
  p.problem = config.problem;
  p.algorithm_name = s.algorithm;
  Algorithm alg;
  try {
    alg = parseAlgorithm(s.algorithm);
  } catch (const std::exception&) {
    bad("algorithm", "= '" + s.algorithm + "' is unknown (" + algorithmNames("|") + ")");
  }
  if (s.seed < 0) bad("seed", "must be >= 0, got " + std::to_string(s.seed));
  p.seed = static_cast<uint64_t>(s.seed);

  // budget profile: the config's evolution and learner settings with the profile's sizes
  p.profile = s.profile;
  // the sizes first (the schedule is built from them), then T_total, which the schedule gives
  const auto profile = config.profiles.find(p.profile);
  if (profile != config.profiles.end()) {
    checkTaskLimits(profile->second.sized(config.learnerOf(alg)), p.profile, {&pgmorl::limits::total_iterations});
  }
  const RunConfig run = config.run(p.profile, alg);
  p.evo = run.evolution;
  p.evo.algorithm = alg;
  p.evo.seed = p.seed;
  p.learner = run.learner;
  p.env_steps_per_task = run.budget.env_steps_per_task;
  // every setting a task carries, against the table the learners and sim_nodes check (their
  // default limits): refused here, before the run starts, not by the first learner it reaches
  checkTaskLimits(p.learner, p.profile, {});
  p.warmup_learner = run.warmup_learner;
  if (p.warmup_learner) checkTaskLimits(*p.warmup_learner, p.profile, {});
  if (s.num_tasks) {
    if (*s.num_tasks < 1 || *s.num_tasks > kMaxTasks)
      bad("num_tasks", "must be in 1.." + std::to_string(kMaxTasks) + ", got " + std::to_string(*s.num_tasks));
    p.evo.num_tasks = *s.num_tasks;
  }

  if (s.output_dir.empty()) bad("output_dir", "must not be empty");
  p.output_dir = s.output_dir;
  if (!positiveUpTo(s.discover_interval, 3600.0)) bad("discover_interval", "must be in (0, 3600] s");
  if (s.learners.empty() && !s.discover)
    bad("learners", "must name at least one learner action (or set discover: true)");
  for (const auto& l : s.learners)
    if (l.empty()) bad("learners", "contains an empty action name");
  if (!positiveUpTo(s.server_timeout, 1e6)) bad("server_timeout", "must be in (0, 1e6] s");
  if (s.learners.size() > 4096)
    bad("learners", "names " + std::to_string(s.learners.size()) + " learners, at most 4096");
  p.learners = s.learners;
  p.discover = s.discover;
  p.discover_namespace = s.discover_namespace;
  p.discover_interval = s.discover_interval;
  p.server_timeout = s.server_timeout;
  if (s.wait_subscribers < 0 || s.wait_subscribers > 1000)
    bad("wait_subscribers", "must be in 0..1000, got " + std::to_string(s.wait_subscribers));
  p.wait_subscribers = s.wait_subscribers;
  if (!inRange(s.linger, 0.0, 3600.0)) bad("linger", "must be in [0, 3600] s");
  p.linger = s.linger;
  if (s.resume && s.overwrite)
    bad("overwrite", "and resume are both true: continue the run (resume) or start over (overwrite)");
  p.resume = s.resume;
  p.overwrite = s.overwrite;
  if (!positiveUpTo(s.heartbeat_timeout, 1e6)) bad("heartbeat_timeout", "must be in (0, 1e6] s");
  p.heartbeat_timeout = s.heartbeat_timeout;
  if (!positiveUpTo(s.lost_timeout, 1e6)) bad("lost_timeout", "must be in (0, 1e6] s");
  p.lost_timeout = s.lost_timeout;
  if (s.task_attempts < 1 || s.task_attempts > 100)
    bad("task_attempts", "must be in 1..100, got " + std::to_string(s.task_attempts));
  p.task_attempts = s.task_attempts;
  if (s.learner_failures < 1 || s.learner_failures > 1000)
    bad("learner_failures", "must be in 1..1000, got " + std::to_string(s.learner_failures));
  p.learner_failures = s.learner_failures;
  if (!(s.hang_factor >= 1.0 && s.hang_factor <= 1e6))
    bad("hang_factor", "must be in [1, 1e6], got " + std::to_string(s.hang_factor));
  p.hang_factor = s.hang_factor;
  if (!(s.hang_floor > 0.0 && s.hang_floor <= 1e6))
    bad("hang_floor", "must be in (0, 1e6] s, got " + std::to_string(s.hang_floor));
  p.hang_floor = s.hang_floor;
  return p;
}

RunSettings runSettings(const NodeParams& p) {
  const pgmorl_sim::ProblemDescription& info = pgmorl_sim::describe(p.problem);
  RunSettings s;
  s.evo = p.evo;
  s.problem = p.problem;
  s.shape = pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64};
  s.steps_per_env = p.learner.steps_per_env;
  s.num_envs = p.learner.num_envs;
  s.eval_episodes = p.learner.eval_episodes;
  s.horizon = info.horizon;
  s.objective_names = info.objective_names;
  return s;
}

}  // namespace pgmorl_evolution
