// rostest client of learner_args.test: learner_node (the real binary, run as a child process
// against this test's master) must refuse bad parameters at start: exit status 1 and a message
// naming the offending key and its value or limit. A valid case starts and serves until stopped.
#include <sys/sysinfo.h>

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "pgmorl/test_support/run_command.h"

namespace
{
using Outcome = pgmorl::test_support::CommandResult;  // exit status of the node, its stdout + stderr

// Runs learner_node as /<ns> (its private namespace = the case's namespace); a node that does not
// exit by itself is stopped with SIGINT after `seconds` (exit status 124).
Outcome runNode(const std::string& ns, int seconds = 20)
{
  return pgmorl::test_support::runCommand("timeout -s INT " + std::to_string(seconds) + " " +
                                          std::string(LEARNER_NODE_BIN) + " __name:=" + ns);
}

// A valid service-mode learner for MO-Hopper-v2 (no sim_node is needed until a goal arrives).
void setValid(const std::string& ns)
{
  ros::param::set("/" + ns + "/problem", std::string("MO-Hopper-v2"));
}

template <typename T>
void expectRefused(const std::string& ns, const std::string& key, const T& value,
                   std::initializer_list<std::string> must_contain)
{
  setValid(ns);
  ros::param::set("/" + ns + "/" + key, value);
  const Outcome o = runNode(ns);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("/" + ns + "/" + key), std::string::npos) << "message lacks the key: " << o.output;
  for (const auto& s : must_contain)
    EXPECT_NE(o.output.find(s), std::string::npos) << "message lacks '" << s << "': " << o.output;
  ros::param::del("/" + ns);
}
}  // namespace

TEST(LearnerNodeArgs, MissingProblem)
{
  const Outcome o = runNode("learner_no_problem");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("/learner_no_problem/problem is missing"), std::string::npos) << o.output;
}

TEST(LearnerNodeArgs, UnknownProblem)
{
  expectRefused("learner_bad_problem", "problem", std::string("MO-Foo-v0"), { "unknown problem 'MO-Foo-v0'" });
}

TEST(LearnerNodeArgs, BadNumThreads)
{
  expectRefused("learner_bad_threads", "num_threads", 0, { "num_threads is 0", "1..256" });
  expectRefused("learner_bad_threads", "num_threads", 1000, { "num_threads is 1000", "1..256" });
  expectRefused("learner_bad_threads", "num_threads", std::string("two"), { "wrong type" });
}

TEST(LearnerNodeArgs, BadTimeouts)
{
  expectRefused("learner_bad_timeout", "sim_call_timeout", 0.0, { "sim_call_timeout is 0", "> 0" });
  expectRefused("learner_bad_timeout", "sim_call_timeout", -5.0, { "sim_call_timeout is -5", "> 0" });
  expectRefused("learner_bad_timeout", "sim_call_timeout", std::string("soon"), { "wrong type" });
  expectRefused("learner_bad_timeout", "service_timeout", 0.0, { "service_timeout is 0" });
}

TEST(LearnerNodeArgs, BadGoalLimits)
{
  expectRefused("learner_bad_limits", "max_envs", 0, { "max_envs is 0", "1..1024" });
  expectRefused("learner_bad_limits", "max_envs", 5000, { "max_envs is 5000", "1..1024" });
  expectRefused("learner_bad_limits", "max_iterations", -3, { "max_iterations is -3", ">= 1" });
  expectRefused("learner_bad_limits", "max_batch_mib", 0, { "max_batch_mib is 0", ">= 1" });
  expectRefused("learner_bad_limits", "max_result_mib", 1000, { "max_result_mib is 1000", "1..900" });
  expectRefused("learner_bad_limits", "max_result_mib", 0, { "max_result_mib is 0" });
  expectRefused("learner_bad_limits", "max_batch_mib", 2.5, { "wrong type", "not an integer" });
  expectRefused("learner_bad_limits", "max_retries", std::string("3"), { "wrong type", "not an integer" });
}

TEST(LearnerNodeArgs, BatchLimitAboveThisMachinesMemory)
{
  struct sysinfo si;
  ASSERT_EQ(sysinfo(&si), 0);
  const unsigned long long memory_mib = (static_cast<unsigned long long>(si.totalram) * si.mem_unit) >> 20;
  ASSERT_LT(memory_mib + 1, 2147483647ull);
  const int too_much = static_cast<int>(memory_mib + 1);
  expectRefused("learner_big_batch", "max_batch_mib", too_much,
                { "max_batch_mib is " + std::to_string(too_much), "more than this machine's " +
                                                                      std::to_string(memory_mib) + " MiB" });
}

TEST(LearnerNodeArgs, ValidCaseStarts)
{
  // control: the same settings with the limits set explicitly start and serve until SIGINT
  setValid("learner_ok");
  ros::param::set("/learner_ok/max_batch_mib", 1024);
  ros::param::set("/learner_ok/max_result_mib", 900);
  ros::param::set("/learner_ok/sim_call_timeout", 60);  // an int is read as a double
  const Outcome o = runNode("learner_ok", 5);
  EXPECT_EQ(o.status, 124) << o.output;
  EXPECT_NE(o.output.find("learner_node: problem MO-Hopper-v2"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("sim_call_timeout 60.0 s"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("max_batch_mib 1024, max_result_mib 900"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("invalid"), std::string::npos) << o.output;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_args");
  ros::NodeHandle nh;  // starts the connection to the master for ros::param
  return RUN_ALL_TESTS();
}
