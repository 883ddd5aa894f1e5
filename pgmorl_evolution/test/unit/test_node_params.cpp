// evolution_node's settings without a roscore: a shipped config with the node's settings gives the
// values the config file and the profile say (read back from the file by a second loader call, and
// by hand for the overrides), and every out-of-range or conflicting setting is refused with the
// key's name.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/node_params.h"

using namespace pgmorl_evolution;

namespace {

ProblemConfig hopper() { return loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/hopper_v3.yaml"); }

NodeSettings good() {
  NodeSettings s;
  s.output_dir = "/tmp/somewhere";
  s.learners = {"/learner_0/task", "/learner_1/task"};
  return s;
}

}  // namespace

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
                          "task_attempts", "config_file", "config_problem", "discover", "discover_namespace",
                          "discover_interval"})
    EXPECT_EQ(k.count(key), 1u) << key;
  EXPECT_EQ(k.size(), 19u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
