// rostest client of shipped_faults.test: faults injected into the graph as users start it, through
// scripts/run.sh and the shipped launch files (hopper_v3.launch, learner_pair.launch.xml), against
// this test's master. (1) A learner and a sim_node SIGKILLed mid-run: roslaunch starts them again,
// the lost task goes to another learner, the run finishes with its full env-step budget and run.sh
// exits 0. (2) evolution_node SIGKILLed mid-run: run.sh exits non-zero.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <pgmorl_msgs/TaskActionFeedback.h>

#include "pgmorl/test_support/run_command.h"
#include "pgmorl_evolution/experiment.h"
#include "pgmorl/test_support/wait_for.h"

namespace
{
std::string g_repo, g_tmp;

std::string slurp(const std::string& path)
{
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The pid of a node of this test's graph (the master's view, so processes of other graphs on the
// machine with the same node names are never touched); -1 if it is not up.
int nodePid(const std::string& node)
{
  const auto r = pgmorl::test_support::runCommand("rosnode info " + node);
  const auto at = r.output.find("Pid: ");
  if (r.status != 0 || at == std::string::npos)
    return -1;
  return std::atoi(r.output.c_str() + at + 5);
}

// The tiny hopper_v3 profile: 15 warm-up tasks of 4 iterations, then 4 generations of 2, at 512 x 2
// env steps per iteration on the two learners of the shipped launch file.
std::string tinyConfig()
{
  const std::string cfg = g_tmp + "/tiny_hopper_v3.yaml";
  std::ofstream(cfg) << slurp(g_repo + "/config/hopper_v3.yaml")
                     << "\nprofile_tiny: {env_steps_per_task: 12288, warmup_iterations: 4, update_iterations: 2, "
                        "steps_per_env: 512, num_envs: 2}\n";
  return cfg;
}

struct Started
{
  std::string log, rc_file, out;
};

// scripts/run.sh in the background (no build: the tree is built), output to a log
Started startRun(const std::string& name)
{
  Started s{ g_tmp + "/" + name + ".log", g_tmp + "/" + name + ".rc", g_tmp + "/" + name };
  const std::string cmd = "(PGMORL_SKIP_BUILD=1 " + g_repo + "/scripts/run.sh profile:=tiny config:=" + tinyConfig() +
                          " output_dir:=" + s.out + " markers:=false record:=false > " + s.log +
                          " 2>&1; echo $? > " + s.rc_file + ") &";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return s;
}

bool exists(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

int waitExit(const Started& s, double seconds)
{
  if (!pgmorl::test_support::waitFor([&] { return exists(s.rc_file) && !slurp(s.rc_file).empty(); }, seconds))
    return -1000;
  return std::atoi(slurp(s.rc_file).c_str());
}

// waits until evolution_node has started training (its start line is in the log)
bool waitTraining(const Started& s)
{
  return pgmorl::test_support::waitFor(
      [&] { return slurp(s.log).find("evolution_node: MO-Hopper-v3, pgmorl") != std::string::npos; }, 120.0);
}

// Waits until `learner` reports the first iteration of a task (its action feedback): the task then
// has iterations left, so a kill now loses it. A fixed delay after the start is not enough: on a
// loaded machine the learner can be between tasks at that moment, and nothing is lost.
bool waitInsideTask(const std::string& learner, double seconds)
{
  ros::NodeHandle nh;
  std::atomic<bool> inside{ false };
  const ros::Subscriber sub = nh.subscribe<pgmorl_msgs::TaskActionFeedback>(
      learner + "/task/feedback", 10, [&](const pgmorl_msgs::TaskActionFeedback::ConstPtr& m) {
        if (m->feedback.snapshot.iteration == 1)
          inside = true;
      });
  return pgmorl::test_support::waitFor([&] { return inside.load(); }, seconds, /*spin=*/true);
}

// whether a line of `text` holds both `a` and `b`, a before b
bool hasLine(const std::string& text, const std::string& a, const std::string& b)
{
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
  {
    const auto at = line.find(a);
    if (at != std::string::npos && line.find(b, at + a.size()) != std::string::npos)
      return true;
  }
  return false;
}

// run_summary.txt as the experiment runner reads it; empty when the run did not finish
std::map<std::string, std::string> summary(const std::string& dir)
{
  try
  {
    return pgmorl_evolution::readRunSummary(dir);
  }
  catch (const std::exception&)
  {
    return {};
  }
}
}  // namespace

TEST(ShippedFaults, KilledLearnerAndSimNodeAreRestartedAndTheRunCompletes)
{
  const Started s = startRun("learner_sim_killed");
  ASSERT_TRUE(waitTraining(s)) << slurp(s.log);
  const int learner = nodePid("/learner_1"), sim = nodePid("/sim_0");
  // killed one iteration into a warm-up task (4 iterations), so that the task is lost for certain
  ASSERT_TRUE(waitInsideTask("/learner_1", 120.0)) << slurp(s.log);
  ASSERT_GT(learner, 0);
  ASSERT_GT(sim, 0);
  ASSERT_EQ(::kill(learner, SIGKILL), 0);
  // the second fault once roslaunch has seen the first (its "process has died" line for the
  // learner), so that the two are handled one after the other
  ASSERT_TRUE(pgmorl::test_support::waitFor([&] { return hasLine(slurp(s.log), "[learner_1-", "process has died"); },
                                            120.0))
      << slurp(s.log);
  ASSERT_EQ(::kill(sim, SIGKILL), 0);
  const int rc = waitExit(s, 400.0);
  const std::string log = slurp(s.log);
  EXPECT_EQ(rc, 0) << log;
  // roslaunch restarted both, and the killed learner's task went elsewhere
  EXPECT_NE(log.find("[learner_1-"), std::string::npos);
  EXPECT_NE(log.find("restarting process"), std::string::npos) << log;
  EXPECT_NE(log.find("learner /learner_1/task lost"), std::string::npos) << log;
  const auto kv = summary(s.out);
  ASSERT_FALSE(kv.empty()) << log;
  // every selected task ran to its end despite the faults (the lost one on another learner)
  EXPECT_EQ(kv.at("env_steps"), kv.at("selected_env_steps"));
  EXPECT_EQ(kv.at("selected_env_steps"), kv.at("budget_env_steps"));
  EXPECT_EQ(kv.at("failed_tasks"), "0");
  EXPECT_GE(std::atoi(kv.at("lost_learners").c_str()), 1);
  // restarted processes are new ones
  EXPECT_NE(nodePid("/learner_1"), learner);
}

TEST(ShippedFaults, KilledEvolutionNodeMakesRunShFail)
{
  const Started s = startRun("evolution_killed");
  ASSERT_TRUE(waitTraining(s)) << slurp(s.log);
  // killed mid-run: once a learner works on one of its tasks
  ASSERT_TRUE(waitInsideTask("/learner_0", 120.0)) << slurp(s.log);
  const int evo = nodePid("/evolution_node");
  ASSERT_GT(evo, 0);
  ASSERT_EQ(::kill(evo, SIGKILL), 0);
  const int rc = waitExit(s, 120.0);
  const std::string log = slurp(s.log);
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(rc, -1000) << "run.sh did not end after evolution_node was killed:\n" << log;
  EXPECT_NE(log.find("launch_checked: evolution_node failed"), std::string::npos) << log;
  EXPECT_FALSE(exists(s.out + "/run_summary.txt"));
  // the graph is gone: roslaunch stopped the learners with the required evolution_node
  EXPECT_TRUE(pgmorl::test_support::waitFor([] { return nodePid("/learner_0") < 0; }, 30.0));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_shipped_faults");
  ros::NodeHandle pnh("~");
  if (!pnh.getParam("repo", g_repo))
  {
    fprintf(stderr, "test_shipped_faults: ~repo must be set\n");
    return 1;
  }
  char tmpl[] = "/tmp/pgmorl_shipped_faults_XXXXXX";
  g_tmp = mkdtemp(tmpl);
  return RUN_ALL_TESTS();
}
