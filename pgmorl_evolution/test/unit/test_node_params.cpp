// evolution_node's settings without a roscore: a shipped config with the node's settings gives the
// values the config file and the profile say (read back from the file by a second loader call, and
// by hand for the overrides), and every out-of-range or conflicting setting is refused with the
// key's name. The shared table of limits (pgmorl/limits.h): for each entry, a value just outside is
// refused by makeNodeParams, by a learner's goal check and (where it applies) by a real SimServer,
// each naming the key, and the value at the bound is accepted by all three.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <vector>

#include "pgmorl/limits.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/ros/conversions.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/node_params.h"
#include "pgmorl_evolution/provenance.h"
#include "pgmorl_learner/conversions.h"
#include "pgmorl_learner/goal_validation.h"
#include "pgmorl_sim/sim_server.h"

using namespace pgmorl_evolution;

namespace {

ProblemConfig hopper() { return loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/hopper_v3.yaml"); }

NodeSettings good() {
  NodeSettings s;
  s.output_dir = "/tmp/somewhere";
  s.learners = {"/learner_0/task", "/learner_1/task"};
  return s;
}

// A run whose task settings all lie inside the table: Hopper-v3's config, `T` x `E` steps per
// iteration from the learner section (no profile override) and `iterations` iterations per task.
// Returns the settings a task of it carries (total_iterations = T_total).
pgmorl_learner::MopgConfig sizeRun(ProblemConfig& c, int T, int E, double iterations = 100) {
  BudgetProfile& b = c.profiles.at("paper");
  b.steps_per_env = 0;
  b.num_envs = 0;
  b.env_steps_per_task = iterations * T * E;
  c.learner.steps_per_env = T;
  c.learner.num_envs = E;
  // a batch of fewer steps than minibatches is refused by every side: keep them apart
  if (static_cast<int64_t>(T) * E >= 1 && static_cast<int64_t>(T) * E < c.learner.minibatches)
    c.learner.minibatches = T * E;
  pgmorl_learner::MopgConfig task = c.learner;
  task.total_iterations = static_cast<int>(iterations);
  return task;
}

// The run `c` with the table's entry `key` set to `v`, the other settings kept consistent with it
// (a batch that holds the minibatches, sizes the product allows); the task's settings it gives.
pgmorl_learner::MopgConfig withSetting(ProblemConfig& c, const std::string& key, double v) {
  pgmorl_learner::MopgConfig& l = c.learner;
  const int n = static_cast<int>(v);
  if (key == "num_envs") return sizeRun(c, 512, n);
  if (key == "steps_per_env") return sizeRun(c, n, 1);
  if (key == "batch_steps") return sizeRun(c, n / 2, 2);  // even values only
  if (key == "total_iterations") return sizeRun(c, 512, 4, v);
  pgmorl_learner::MopgConfig task = sizeRun(c, 8192, 4);  // 32768 steps: room for every minibatch count
  double* real = key == "lr"                ? &l.lr
                 : key == "lr_decay_ratio"  ? &l.lr_decay_ratio
                 : key == "gamma"           ? &l.gamma
                 : key == "gae_lambda"      ? &l.gae_lambda
                 : key == "clip_coef"       ? &l.clip_coef
                 : key == "value_loss_coef" ? &l.value_loss_coef
                 : key == "entropy_coef"    ? &l.entropy_coef
                 : key == "max_grad_norm"   ? &l.max_grad_norm
                 : key == "reward_clip"     ? &l.reward_clip
                 : key == "adam_beta1"      ? &l.adam_beta1
                 : key == "adam_beta2"      ? &l.adam_beta2
                 : key == "adam_eps"        ? &l.adam_eps
                                            : nullptr;
  int* count = key == "minibatches" ? &l.minibatches : key == "epochs" ? &l.epochs
               : key == "eval_episodes"                                 ? &l.eval_episodes
                                                                       : nullptr;
  if (real) *real = v;
  else if (count) *count = n;
  else ADD_FAILURE() << "the test does not know how to set " << key;
  const int iterations = task.total_iterations;
  task = l;
  task.total_iterations = iterations;
  return task;
}

// A learner's verdict on a one-iteration task of Hopper-v3 with settings `cfg` (default limits).
std::string learnerVerdict(const pgmorl_learner::MopgConfig& cfg) {
  pgmorl_learner::LearnerTask t;
  t.problem = "MO-Hopper-v3";
  t.policy = pgmorl::PolicyState::fresh(pgmorl::NetShape{11, 3, 3, 64}, 1);
  t.weight = {0.2, 0.3, 0.5};
  t.iterations = 1;
  t.config = cfg;
  pgmorl_msgs::TaskGoal g;
  pgmorl_learner::toMsg(t, g);
  return pgmorl_learner::validateGoal(g, pgmorl_sim::problemInfo("MO-Hopper-v3"));
}

// A sim_node's verdict (a SimServer with its default limits) on the rollout or evaluation the
// task's settings ask for; "" when accepted. Only for the entries it checks.
std::string simVerdict(pgmorl_sim::SimServer& sim, const std::string& key, const pgmorl_learner::MopgConfig& cfg) {
  const pgmorl::PolicyState policy = pgmorl::PolicyState::fresh(pgmorl::NetShape{11, 3, 3, 64}, 2);
  if (key == "eval_episodes") {
    pgmorl_msgs::Evaluate::Request rq;
    pgmorl_msgs::Evaluate::Response rs;
    rq.problem = "MO-Hopper-v3";
    pgmorl::toMsg(pgmorl::ActorPolicy(policy), rq.policy);
    rq.num_episodes = static_cast<uint32_t>(cfg.eval_episodes);
    sim.evaluate(rq, rs);
    return rs.success ? "" : rs.message;
  }
  pgmorl_msgs::Rollout::Request rq;
  pgmorl_msgs::Rollout::Response rs;
  rq.problem = "MO-Hopper-v3";
  pgmorl::toMsg(pgmorl::ActorPolicy(policy), rq.policy);
  rq.num_envs = static_cast<uint32_t>(cfg.num_envs);
  rq.steps_per_env = static_cast<uint32_t>(cfg.steps_per_env);
  sim.rollout(rq, rs);
  if (!rs.success) return rs.message;
  pgmorl_msgs::Rollout::Request close;  // close-only: steps_per_env 0
  pgmorl_msgs::Rollout::Response closed;
  close.problem = rq.problem;
  close.session_id = rs.session_id;
  close.close_session = true;
  sim.rollout(close, closed);
  EXPECT_TRUE(closed.success) << closed.message;
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(NodeParams, RunsOutsideTheSharedLimitsAreRefusedByAllThreeNodes) {
  pgmorl_sim::SimServerParams sp;
  sp.problem = "MO-Hopper-v3";
  sp.num_threads = 1;
  pgmorl_sim::SimServer sim(sp);
  // what the sim_node checks, and under which words (its requests name the fields their own way)
  const std::map<std::string, std::string> sim_words = {
      {"num_envs", "num_envs"}, {"steps_per_env", "steps_per_env"}, {"batch_steps", "steps_per_env"},
      {"eval_episodes", "num_episodes"}};
  const double inf = std::numeric_limits<double>::infinity();
  for (const pgmorl::Limit& l : pgmorl::limits::kAll) {
    const std::string key = l.name;
    SCOPED_TRACE(key);
    // the values at the bounds (the nearest inside for an open one) and just outside them
    const double low = l.min_open ? std::nextafter(l.min, inf) : l.min;
    const double high = l.max_open ? std::nextafter(l.max, -inf) : l.max;
    std::vector<double> inside = {low, high}, outside = {l.min_open ? l.min : (l.integer ? l.min - 1 : std::nextafter(l.min, -inf)),
                                                         l.max_open ? l.max : (l.integer ? l.max + 1 : std::nextafter(l.max, inf))};
    if (key == "batch_steps") {  // a product: its lowest value is 1 x 1; above, the next even one
      inside = {high};
      outside = {l.max + 2};
    }
    if (key == "total_iterations")  // a budget of less than one iteration is the schedule's error
      outside = {l.max + 1};
    const auto simWord = sim_words.find(key);
    for (double v : inside) {
      SCOPED_TRACE("at the bound " + std::to_string(v));
      ProblemConfig c = hopper();
      const pgmorl_learner::MopgConfig task = withSetting(c, key, v);
      NodeParams p;
      EXPECT_NO_THROW(p = makeNodeParams(c, good()));
      EXPECT_EQ(p.learner.total_iterations, task.total_iterations);
      EXPECT_EQ(learnerVerdict(task), "");
      if (simWord != sim_words.end()) {
        EXPECT_EQ(simVerdict(sim, key, task), "");
      }
    }
    for (double v : outside) {
      SCOPED_TRACE("just outside " + std::to_string(v));
      ProblemConfig c = hopper();
      const pgmorl_learner::MopgConfig task = withSetting(c, key, v);
      try {
        makeNodeParams(c, good());
        ADD_FAILURE() << "evolution_node accepted " << key << " = " << v;
      } catch (const BadNodeParam& e) {
        EXPECT_EQ(e.key, "learner/" + key);
        EXPECT_TRUE(has(e.why(), pgmorl::formatRange(l))) << e.what();
      }
      const std::string learner = learnerVerdict(task);
      EXPECT_TRUE(has(learner, key)) << learner;
      if (simWord != sim_words.end()) {
        const std::string why = simVerdict(sim, key, task);
        EXPECT_TRUE(has(why, simWord->second)) << why;
      }
    }
  }
  // the sim_node's default limits are the table's
  EXPECT_EQ(sp.max_envs, pgmorl::limits::num_envs.max);
  EXPECT_EQ(sp.max_steps, pgmorl::limits::batch_steps.max);
  EXPECT_EQ(sp.max_episodes, pgmorl::limits::eval_episodes.max);
}

TEST(NodeParams, ValuesComeFromTheConfigTheProfileAndTheOverrides) {
  const ProblemConfig c = hopper();
  NodeSettings s = good();
  s.algorithm = "moead";
  s.seed = 7;
  s.profile = "quick";
  s.num_tasks = 9;
  s.task_attempts = 5;
  s.linger = 0.0;
  const NodeParams p = makeNodeParams(c, s);
  const RunConfig quick = c.run("quick");
  EXPECT_EQ(p.problem, "MO-Hopper-v3");
  EXPECT_EQ(p.algorithm_name, "moead");
  EXPECT_EQ(p.evo.algorithm, Algorithm::kMoead);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.evo.seed, 7u);
  EXPECT_EQ(p.evo.num_tasks, 9);
  EXPECT_EQ(p.evo.schedule.total_iters, quick.evolution.schedule.total_iters);
  EXPECT_EQ(p.learner.steps_per_env, quick.learner.steps_per_env);
  EXPECT_EQ(p.learner.num_envs, quick.learner.num_envs);
  EXPECT_EQ(p.env_steps_per_task, quick.budget.env_steps_per_task);
  EXPECT_EQ(p.learners, s.learners);
  EXPECT_EQ(p.output_dir, "/tmp/somewhere");
  EXPECT_EQ(p.task_attempts, 5);
  EXPECT_EQ(p.linger, 0.0);
  // the quick profile replaces the learner's sizes (512 x 4 env steps per iteration)
  EXPECT_EQ(p.learner.steps_per_env, 512);
  EXPECT_EQ(p.learner.num_envs, 4);
  // without the override, the config's num_tasks and the defaults
  const NodeParams d = makeNodeParams(c, good());
  EXPECT_EQ(d.evo.num_tasks, c.evolution.num_tasks);
  EXPECT_EQ(d.profile, "paper");
  EXPECT_EQ(d.evo.algorithm, Algorithm::kPgmorl);
  EXPECT_EQ(d.server_timeout, 60.0);
  EXPECT_EQ(d.heartbeat_timeout, 600.0);
  const RunSettings rs = runSettings(p);
  EXPECT_EQ(rs.shape.obs_dim, 11);
  EXPECT_EQ(rs.shape.act_dim, 3);
  EXPECT_EQ(rs.shape.obj_dim, 3);  // MO-Hopper-v3: speed, jump height, energy
  EXPECT_EQ(rs.steps_per_env, 512);
  EXPECT_EQ(rs.objective_names.size(), 3u);
  EXPECT_EQ(p.evo.obj_dim, 3);
}

// algorithm:=pgmorl_plus trains with the config's pgmorl_plus/learner settings; the other algorithms
// neither use them nor count them in their run's identity (the checkpoint's settings).
TEST(NodeParams, PgmorlPlusCarriesItsOwnLearnerSettingsAndOnlyItsRunsRecordThem) {
  const ConfigValue plain = readYamlFile(std::string(PGMORL_CONFIG_DIR) + "/hopper_v3.yaml");
  ConfigValue with = plain;
  with.map.emplace_back("pgmorl_plus", parseYaml("learner: {gamma: 0.999, lr: 1.0e-4}", "plus"));
  const ProblemConfig c = parseProblemConfig(with, {"with", ""});
  NodeSettings s = good();
  s.profile = "quick";
  s.algorithm = "pgmorl_plus";
  const NodeParams plus = makeNodeParams(c, s);
  EXPECT_EQ(plus.evo.algorithm, Algorithm::kPgmorlPlus);
  EXPECT_EQ(plus.algorithm_name, "pgmorl_plus");
  EXPECT_DOUBLE_EQ(plus.learner.gamma, 0.999);
  EXPECT_DOUBLE_EQ(plus.learner.lr, 1.0e-4);
  EXPECT_EQ(plus.learner.steps_per_env, 512);  // the profile's sizes still apply
  s.algorithm = "pgmorl";
  const NodeParams pg = makeNodeParams(c, s);
  EXPECT_DOUBLE_EQ(pg.learner.gamma, c.learner.gamma);
  EXPECT_DOUBLE_EQ(pg.learner.lr, c.learner.lr);
  EXPECT_NE(c.learner.gamma, 0.999);
  // identity: a pgmorl run of the config with the section is the run of the config without it
  const auto key = [](const RunRecord& r, const std::string& k) {
    for (const auto& kv : r.settings)
      if (kv.first == k) return kv.second;
    return std::string("(absent)");
  };
  const RunRecord pg_with = runRecord(with, pg, nodeParamKeys(), false);
  const RunRecord pg_plain = runRecord(plain, makeNodeParams(parseProblemConfig(plain, {"plain", ""}), s), nodeParamKeys(), false);
  EXPECT_EQ(pg_with.settings, pg_plain.settings);
  EXPECT_EQ(key(pg_with, "pgmorl_plus/learner/gamma"), "(absent)");
  // while a pgmorl_plus run's identity holds its settings and its algorithm
  const RunRecord plus_rec = runRecord(with, plus, nodeParamKeys(), false);
  EXPECT_EQ(std::stod(key(plus_rec, "pgmorl_plus/learner/gamma")), 0.999);
  EXPECT_EQ(key(plus_rec, "algorithm"), "'pgmorl_plus'");
  EXPECT_NE(plus_rec.settings, pg_with.settings);
}

TEST(NodeParams, BadSettingsNameTheirKey) {
  const ProblemConfig c = hopper();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::function<void(NodeSettings&)> change;
    std::string key, must;
  };
  const std::vector<Case> cases = {
      {[](NodeSettings& s) { s.algorithm = "nsga"; }, "algorithm", "'nsga' is unknown"},
      {[](NodeSettings& s) { s.seed = -1; }, "seed", "must be >= 0, got -1"},
      {[](NodeSettings& s) { s.num_tasks = 0; }, "num_tasks", "1..1024, got 0"},
      {[](NodeSettings& s) { s.num_tasks = 1025; }, "num_tasks", "got 1025"},
      {[](NodeSettings& s) { s.output_dir.clear(); }, "output_dir", "must not be empty"},
      {[](NodeSettings& s) { s.learners.clear(); }, "learners", "at least one"},
      {[](NodeSettings& s) { s.learners = {"/a", ""}; }, "learners", "empty action name"},
      {[](NodeSettings& s) { s.learners.assign(4097, "/l"); }, "learners", "names 4097 learners, at most 4096"},
      {[](NodeSettings& s) { s.server_timeout = 0.0; }, "server_timeout", "(0, 1e6]"},
      {[nan](NodeSettings& s) { s.server_timeout = nan; }, "server_timeout", "(0, 1e6]"},
      {[](NodeSettings& s) { s.wait_subscribers = -1; }, "wait_subscribers", "0..1000, got -1"},
      {[](NodeSettings& s) { s.wait_subscribers = 1001; }, "wait_subscribers", "got 1001"},
      {[](NodeSettings& s) { s.linger = 3600.5; }, "linger", "[0, 3600]"},
      {[](NodeSettings& s) { s.linger = -0.1; }, "linger", "[0, 3600]"},
      {[](NodeSettings& s) { s.resume = s.overwrite = true; }, "overwrite", "both true"},
      {[](NodeSettings& s) { s.heartbeat_timeout = -1.0; }, "heartbeat_timeout", "(0, 1e6]"},
      {[](NodeSettings& s) { s.lost_timeout = 2e6; }, "lost_timeout", "(0, 1e6]"},
      {[](NodeSettings& s) { s.task_attempts = 0; }, "task_attempts", "1..100, got 0"},
      {[](NodeSettings& s) { s.task_attempts = 101; }, "task_attempts", "got 101"},
      {[](NodeSettings& s) { s.learner_failures = 0; }, "learner_failures", "1..1000, got 0"},
      {[](NodeSettings& s) { s.hang_factor = 0.5; }, "hang_factor", "must be in [1, 1e6]"},
      {[](NodeSettings& s) { s.hang_floor = 0.0; }, "hang_floor", "must be in (0, 1e6] s"},
      {[](NodeSettings& s) { s.discover_interval = 0.0; }, "discover_interval", "(0, 3600]"},
      {[](NodeSettings& s) { s.discover_interval = 3600.5; }, "discover_interval", "(0, 3600]"},
      {[nan](NodeSettings& s) { s.discover_interval = nan; }, "discover_interval", "(0, 3600]"},
      {[](NodeSettings& s) { s.discover = true, s.learners = {"/a", ""}; }, "learners", "empty action name"},
  };
  for (const Case& k : cases) {
    NodeSettings s = good();
    k.change(s);
    try {
      makeNodeParams(c, s);
      ADD_FAILURE() << "accepted a bad " << k.key;
    } catch (const BadNodeParam& e) {
      EXPECT_EQ(e.key, k.key);
      EXPECT_NE(e.why().find(k.must), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()), e.key + " " + e.why());
    }
  }
  // with discovery, the run may start with no learner of its own
  {
    NodeSettings d = good();
    d.discover = true;
    d.learners.clear();
    d.discover_namespace = "/hostb";
    d.discover_interval = 3600.0;
    const NodeParams p = makeNodeParams(c, d);
    EXPECT_TRUE(p.discover);
    EXPECT_TRUE(p.learners.empty());
    EXPECT_EQ(p.discover_namespace, "/hostb");
    EXPECT_EQ(p.discover_interval, 3600.0);
  }
  // the boundaries themselves are accepted
  NodeSettings s = good();
  s.num_tasks = 1024;
  s.linger = 3600.0;
  s.wait_subscribers = 1000;
  s.server_timeout = s.heartbeat_timeout = s.lost_timeout = 1e6;
  s.task_attempts = 100;
  s.learner_failures = 1000;
  s.hang_factor = 1.0;
  s.hang_floor = 1e6;
  s.learners.assign(4096, "/l");
  EXPECT_NO_THROW(makeNodeParams(c, s));
  // an unknown profile is the config's error
  s = good();
  s.profile = "huge";
  EXPECT_THROW(makeNodeParams(c, s), std::invalid_argument);
}

TEST(NodeParams, TheNodeKeysAreTheOnlyOthersAllowed) {
  const auto& k = nodeParamKeys();
  for (const char* key : {"algorithm", "seed", "num_tasks", "profile", "output_dir", "learners", "server_timeout",
                          "linger", "resume", "overwrite", "wait_subscribers", "heartbeat_timeout", "lost_timeout",
                          "task_attempts", "learner_failures", "hang_factor", "hang_floor", "config_file",
                          "config_problem", "discover", "discover_namespace", "discover_interval"})
    EXPECT_EQ(k.count(key), 1u) << key;
  EXPECT_EQ(k.size(), 22u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
