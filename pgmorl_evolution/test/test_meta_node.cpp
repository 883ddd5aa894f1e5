// rostest client of meta_node.test: a real tiny META run through the graph (run.launch with
// algorithm:=meta: sim_nodes, learners doing the tasks, meta_node doing the outer update). Checks
// the latched front (problem, algorithm, mutually non-dominated non-negative points in objective-1
// order, hypervolume and sparsity equal to a recomputation), that it is the front of the output
// folder (manifest, front.txt, run_summary.txt, loadable policies, provenance.txt and config.yaml) and that the in-process run of
// the same settings and seed writes the same adapted policies, front and meta-policy. Then the
// meta_node binary, run as a child process against this test's master, refuses bad parameters
// (exit 1, a message naming the key or file, nothing written).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <pgmorl/build_info.h>
#include <pgmorl/hypervolume.h>
#include <pgmorl/pareto.h>
#include <pgmorl/policy_pick.h>
#include <pgmorl/policy_state.h>
#include <pgmorl_evolution/output.h>
#include <pgmorl_learner/meta.h>
#include <pgmorl_msgs/ParetoFront.h>

#include "meta_test_support.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl/test_support/brute_force.h"
#include "pgmorl/test_support/wait_for.h"

namespace
{
namespace fs = std::filesystem;

using pgmorl::test_support::dominates;
using pgmorl::test_support::readFile;
}  // namespace

TEST(MetaNode, TinyRunThroughTheGraphPublishesAndEqualsTheInProcessRun)
{
  ros::NodeHandle nh, pnh("~");
  std::string out_dir, compare_dir;
  ASSERT_TRUE(pnh.getParam("output_dir", out_dir));
  ASSERT_TRUE(pnh.getParam("compare_dir", compare_dir));
  std::vector<pgmorl_msgs::ParetoFront> fronts;
  auto sub = nh.subscribe<pgmorl_msgs::ParetoFront>(
      "/pgmorl/pareto_front", 10, [&](const pgmorl_msgs::ParetoFront::ConstPtr& m) { fronts.push_back(*m); });
  ASSERT_TRUE(pgmorl::test_support::waitFor([&] { return !fronts.empty(); }, 150.0, true, 20))
      << "no front on /pgmorl/pareto_front";
  ASSERT_TRUE(pgmorl::test_support::waitFor([&] { return fs::exists(out_dir + "/run_summary.txt"); }, 10.0));
  const pgmorl_msgs::ParetoFront& m = fronts.back();
  EXPECT_EQ(m.problem, "MO-Swimmer-v2");
  EXPECT_EQ(m.algorithm, "meta");
  EXPECT_EQ(m.objective_names.size(), 2u);
  // 2 iterations x 3 tasks x 2 batches x 100 steps + 4 preferences x 1 batch x 100 steps
  EXPECT_EQ(m.total_env_steps, 1600u);
  EXPECT_EQ(m.budget_env_steps, 1600u);
  EXPECT_EQ(m.generation, 2u);
  ASSERT_FALSE(m.points.empty());
  EXPECT_LE(m.points.size(), 4u);
  pgmorl::Front pts;
  for (const auto& p : m.points)
  {
    ASSERT_EQ(p.objectives.size(), 2u);
    ASSERT_EQ(p.weight.size(), 2u);
    EXPECT_NEAR(p.weight[0] + p.weight[1], 1.0, 1e-12);
    for (double v : p.objectives)
      EXPECT_GE(v, 0.0);
    EXPECT_LT(p.policy_id, 4u);
    pts.push_back(p.objectives);
  }
  for (size_t i = 0; i < pts.size(); ++i)
  {
    if (i > 0)
    {
      EXPECT_LE(pts[i - 1][0], pts[i][0]) << "not in objective-1 order";
    }
    for (size_t j = 0; j < pts.size(); ++j)
      EXPECT_FALSE(dominates(pts[i], pts[j])) << i << " dominates " << j;
  }
  EXPECT_DOUBLE_EQ(m.hypervolume, pgmorl::hypervolumeBruteForce(pts));
  EXPECT_DOUBLE_EQ(m.sparsity, pgmorl::sparsity(pts));

  // the output folder holds the same front
  const pgmorl::Manifest man = pgmorl::readManifest(out_dir + "/policies/manifest.csv");
  ASSERT_EQ(man.entries.size(), m.points.size());
  for (size_t i = 0; i < man.entries.size(); ++i)
  {
    EXPECT_EQ(static_cast<uint64_t>(man.entries[i].policy_id), m.points[i].policy_id);
    EXPECT_EQ(man.entries[i].objectives, m.points[i].objectives);
    const pgmorl::PolicyState st = pgmorl::PolicyState::load(man.entries[i].file);
    EXPECT_EQ(st.shape.obs_dim, 8);
  }
  const std::string summary = readFile(out_dir + "/run_summary.txt");
  EXPECT_NE(summary.find("algorithm meta\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("env_steps 1600\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("archive_size " + std::to_string(m.points.size()) + "\n"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(out_dir + "/meta_checkpoint/state.txt"));
  // what made the run: the code (as every run folder records it) and the settings it ran with
  const std::string prov = readFile(out_dir + "/provenance.txt");
  EXPECT_NE(prov.find("code_version: " + pgmorl::buildInfo().codeVersion() + "\n"), std::string::npos) << prov;
  const std::string config = readFile(out_dir + "/config.yaml");
  for (const char* line : { "problem: 'MO-Swimmer-v2'\n", "meta:\n", "  problem: 'MO-Swimmer-v2'\n", "  seed: 3\n",
                            "  env_steps: 1600\n", "  meta_batch: 3\n", "  fast_batch: 2\n", "  rollout_steps: 50\n",
                            "  adapt_weights: 4\n" })
    EXPECT_NE(config.find(line), std::string::npos) << line << " not in\n" << config;

  // the in-process run of the same settings (the node's config: eval_episodes 1 of swimmer_v2.yaml)
  fs::remove_all(compare_dir);
  pgmorl_learner::runMeta(pgmorl::test_support::tinyMetaConfig(), compare_dir, false);
  pgmorl::test_support::expectSameMetaResults(out_dir, compare_dir);
  fs::remove_all(compare_dir);
}

namespace
{
std::string argsDir(const std::string& ns)
{
  return "/tmp/pgmorl_meta_args_" + std::to_string(getpid()) + "/" + ns;
}

// valid settings of a case under /<ns>; the case then spoils one
void setValid(const std::string& ns)
{
  ros::param::set("/" + ns + "/config_file", std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml");
  ros::param::set("/" + ns + "/output_dir", argsDir(ns));
  ros::param::set("/" + ns + "/learners", std::vector<std::string>{ "/no_learner/task" });
  ros::param::set("/" + ns + "/server_timeout", 1.0);
  // a tiny budget of one meta-iteration (given batch sizes are used as they are, never fitted)
  ros::param::set("/" + ns + "/meta_batch", 2);
  ros::param::set("/" + ns + "/fast_batch", 2);
  ros::param::set("/" + ns + "/rollout_steps", 10);
  ros::param::set("/" + ns + "/adapt_weights", 1);
  ros::param::set("/" + ns + "/env_steps", 200);
}

void expectRefused(const std::string& ns, const std::vector<std::string>& must_contain, bool dir_may_exist = false)
{
  const pgmorl::test_support::CommandResult o =
      pgmorl::test_support::runCommand(std::string(META_NODE_BIN) + " __name:=" + ns);
  EXPECT_EQ(o.status, 1) << o.output;
  for (const std::string& s : must_contain) {
    EXPECT_NE(o.output.find(s), std::string::npos) << "message lacks '" << s << "': " << o.output;
  }
  if (!dir_may_exist) {
    EXPECT_FALSE(fs::exists(argsDir(ns))) << "refused run created " << argsDir(ns);
  }
}
}  // namespace

TEST(MetaNode, BadParametersAreRefused)
{
  setValid("meta_no_config");
  ros::param::del("/meta_no_config/config_file");
  expectRefused("meta_no_config", { "/meta_no_config/config_file", "missing" });

  setValid("meta_bad_config");
  ros::param::set("/meta_bad_config/config_file", std::string("/nonexistent/swimmer.yaml"));
  expectRefused("meta_bad_config", { "/nonexistent/swimmer.yaml" });

  setValid("meta_bad_profile");
  ros::param::set("/meta_bad_profile/profile", std::string("huge"));
  expectRefused("meta_bad_profile", { "profile_huge" });

  setValid("meta_small_budget");
  ros::param::set("/meta_small_budget/env_steps", 99);  // one iteration 80, adaptation 2 x 20
  expectRefused("meta_small_budget", { "env_steps 99 is below one meta-iteration (80 steps) plus the adaptation (40 steps)" });
  // the quick profile's budget (737280) holds no meta-iteration of 40 tasks x 20 trajectories (800000 +
  // 180000); given as parameters, they are not fitted to the budget
  setValid("meta_quick_fixed");
  for (const char* k : { "rollout_steps", "adapt_weights", "env_steps" })
    ros::param::del(std::string("/meta_quick_fixed/") + k);
  ros::param::set("/meta_quick_fixed/meta_batch", 40);
  ros::param::set("/meta_quick_fixed/fast_batch", 20);
  expectRefused("meta_quick_fixed", { "env_steps 737280 is below one meta-iteration (800000 steps)", "980000" });

  setValid("meta_bad_batch");
  ros::param::set("/meta_bad_batch/meta_batch", 0);
  expectRefused("meta_bad_batch", { "meta_batch must be >= 1, got 0" });

  setValid("meta_float_batch");
  ros::param::set("/meta_float_batch/fast_batch", 2.5);
  expectRefused("meta_float_batch", { "/meta_float_batch/fast_batch" });

  setValid("meta_no_learners");
  ros::param::set("/meta_no_learners/learners", std::vector<std::string>{});
  expectRefused("meta_no_learners", { "/meta_no_learners/learners", "empty" });

  setValid("meta_both");
  ros::param::set("/meta_both/resume", true);
  ros::param::set("/meta_both/overwrite", true);
  expectRefused("meta_both", { "/meta_both/overwrite", "resume" });

  setValid("meta_resume_nothing");
  ros::param::set("/meta_resume_nothing/resume", true);
  expectRefused("meta_resume_nothing", { "resume:=true but there is no checkpoint" });

  // a folder that holds a finished run is not replaced without overwrite:=true (nor touched)
  setValid("meta_existing");
  fs::create_directories(argsDir("meta_existing"));
  {
    std::ofstream f(argsDir("meta_existing") + "/run_summary.txt");
    f << "algorithm meta\n";
  }
  expectRefused("meta_existing", { "already holds a run", "overwrite:=true" }, true);
  EXPECT_EQ(readFile(argsDir("meta_existing") + "/run_summary.txt"), "algorithm meta\n");

  // a misspelt setting is refused, not ignored
  setValid("meta_typo");
  ros::param::set("/meta_typo/meta_bach", 4);
  expectRefused("meta_typo", { "unknown parameter /meta_typo/meta_bach", "meta_batch" });

  // a folder another run holds is refused, and that run's files are left alone
  setValid("meta_locked");
  fs::create_directories(argsDir("meta_locked"));
  {
    const pgmorl_evolution::OutputDirLock held(argsDir("meta_locked"));
    expectRefused("meta_locked", { argsDir("meta_locked") }, true);
  }

  // no learner comes up: the run ends after ~server_timeout with the reason
  setValid("meta_no_server");
  expectRefused("meta_no_server", { "no learner action server came up within ~server_timeout" });
  fs::remove_all(argsDir(""));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_meta_node");
  return RUN_ALL_TESTS();
}
