// rostest (sim_node_params.test, a master and nothing else): the sim_node binary started with bad
// parameters, as a user would start it, must exit with status 1 and a fatal message naming the
// parameter and the bad value, never crash or hang; with good ones it must come up with the
// documented defaults.
#include <gtest/gtest.h>

#include <ros/ros.h>

#include <string>
#include <vector>

#include <pgmorl/test_support/run_command.h>

#ifndef PGMORL_SIM_NODE
#error "PGMORL_SIM_NODE must be defined"
#endif

namespace
{
using pgmorl::test_support::CommandResult;
using pgmorl::test_support::runCommand;

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

// The node under its own name (so parameters of one case never reach another), bounded in time.
CommandResult runSimNode(const std::string& name, const std::string& args, const std::string& timeout = "30")
{
  return runCommand("timeout " + timeout + " " + std::string(PGMORL_SIM_NODE) + " __name:=" + name + " " + args);
}

struct BadCase
{
  std::string args;
  std::vector<std::string> parts;  // all must appear in the output
};
}  // namespace

TEST(SimNodeParams, BadParametersEndTheNodeWithAMessage)
{
  const std::string hopper = "_problem:=MO-Hopper-v2 ";
  const std::vector<BadCase> cases = {
      {"", {"/sim_bad_0/problem", "missing"}},
      {"_problem:=MO-Nothing-v0", {"/sim_bad_1/problem", "unknown problem 'MO-Nothing-v0'", "MO-Hopper-v2"}},
      {"_problem:=5", {"/sim_bad_2/problem", "not a string"}},
      {hopper + "_num_threads:=0", {"num_threads is 0, expected 1..256"}},
      {hopper + "_num_threads:=300", {"num_threads is 300, expected 1..256"}},
      {hopper + "_num_threads:=two", {"/sim_bad_5/num_threads", "not an integer"}},
      {hopper + "_num_threads:=1.5", {"/sim_bad_6/num_threads", "not an integer"}},
      {hopper + "_seed:=-3", {"/sim_bad_7/seed", "negative"}},
      {hopper + "_max_envs:=0", {"max_envs is 0"}},
      {hopper + "_max_steps:=-1", {"max_steps is -1"}},
      {hopper + "_max_sessions:=0", {"max_sessions is 0"}},
      {hopper + "_max_episodes:=0", {"max_episodes is 0"}},
      {hopper + "_session_idle_timeout:=0", {"session_idle_timeout is 0", "> 0"}},
      {hopper + "_session_idle_timeout:=-5", {"session_idle_timeout is -5"}},
      {hopper + "_session_idle_timeout:=soon", {"/sim_bad_14/session_idle_timeout", "not a number"}},
      {hopper + "_session_idle_timeout:=inf", {"session_idle_timeout is inf", "finite"}},
      {hopper + "_session_idle_timeout:=nan", {"session_idle_timeout is nan"}},
      {hopper + "_session_reclaim_idle:=-1", {"session_reclaim_idle is -1", ">= 0"}},
      {hopper + "_session_reclaim_idle:=true", {"/sim_bad_18/session_reclaim_idle", "not a number"}},
  };
  for (size_t i = 0; i < cases.size(); ++i)
  {
    const BadCase& c = cases[i];
    const CommandResult r = runSimNode("sim_bad_" + std::to_string(i), c.args);
    SCOPED_TRACE("case " + std::to_string(i) + ": " + c.args + "\n" + r.output);
    EXPECT_EQ(r.status, 1) << "expected exit status 1 (-1: killed by a signal, 124: still running after 30 s)";
    EXPECT_TRUE(contains(r.output, "[FATAL]"));
    for (const std::string& part : c.parts)
      EXPECT_TRUE(contains(r.output, part)) << "'" << part << "' missing";
    for (const char* crash : {"terminate called", "Segmentation", "Aborted", "core dumped"})
      EXPECT_FALSE(contains(r.output, crash)) << crash;
  }
}

TEST(SimNodeParams, GoodParametersStartTheNodeWithTheDefaults)
{
  // runs until `timeout` stops it (status 124); the start-up line lists every parameter
  const CommandResult r = runSimNode("sim_good", "_problem:=MO-Hopper-v2", "-s INT 8");
  EXPECT_EQ(r.status, 124) << r.output;
  EXPECT_TRUE(contains(r.output, "sim_node: problem MO-Hopper-v2 (obs 11, act 3, obj 2), num_threads 2, seed 0, "
                                 "max_envs 64, max_steps 32768, max_sessions 32, max_episodes 100, "
                                 "session_idle_timeout 600 s, session_reclaim_idle 60 s"))
      << r.output;
  EXPECT_FALSE(contains(r.output, "[FATAL]")) << r.output;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node_params");
  ros::NodeHandle keep;  // waits for the master rostest starts
  return RUN_ALL_TESTS();
}
