// rostest client of evolution_args.test: evolution_node (the real binary, run as a child
// process against this test's master) must refuse bad parameters at start: exit status 1, a
// message naming the offending key, and no output folder created.
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "pgmorl/test_support/run_command.h"

namespace
{
using Outcome = pgmorl::test_support::CommandResult;  // exit status of the node, its stdout + stderr

// Runs evolution_node as /<ns> (its private namespace = the case's namespace).
Outcome runNode(const std::string& ns)
{
  return pgmorl::test_support::runCommand(std::string(EVOLUTION_NODE_BIN) + " __name:=" + ns);
}

bool exists(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

std::string outDir(const std::string& ns)
{
  return "/tmp/pgmorl_evolution_args_" + std::to_string(getpid()) + "/" + ns;
}

// Common valid settings of a case (the config itself is loaded by the .test file).
void setValid(const std::string& ns)
{
  ros::param::set("/" + ns + "/output_dir", outDir(ns));
  ros::param::set("/" + ns + "/profile", std::string("quick"));
  ros::param::set("/" + ns + "/learners", std::vector<std::string>{ "/learner_0/task" });
  ros::param::set("/" + ns + "/server_timeout", 1.0);
}

void expectRefused(const std::string& ns, const std::vector<std::string>& must_contain)
{
  const Outcome o = runNode(ns);
  EXPECT_EQ(o.status, 1) << o.output;
  for (const auto& s : must_contain)
    EXPECT_NE(o.output.find(s), std::string::npos) << "message lacks '" << s << "': " << o.output;
  EXPECT_FALSE(exists(outDir(ns))) << "refused run created " << outDir(ns);
}
}  // namespace

TEST(EvolutionNodeArgs, UnknownProblem)
{
  setValid("evo_unknown_problem");
  ros::param::set("/evo_unknown_problem/problem", std::string("MO-Foo-v0"));
  expectRefused("evo_unknown_problem", { "/evo_unknown_problem/problem", "MO-Foo-v0" });
}

TEST(EvolutionNodeArgs, NegativeBudget)
{
  setValid("evo_negative_budget");
  ros::param::set("/evo_negative_budget/profile_quick/env_steps_per_task", -5000.0);
  expectRefused("evo_negative_budget", { "/evo_negative_budget/profile_quick/env_steps_per_task", "positive" });
}

TEST(EvolutionNodeArgs, UnknownAlgorithm)
{
  setValid("evo_bad_algorithm");
  ros::param::set("/evo_bad_algorithm/algorithm", std::string("nsga2"));
  expectRefused("evo_bad_algorithm", { "/evo_bad_algorithm/algorithm", "nsga2" });
}

TEST(EvolutionNodeArgs, MissingProfile)
{
  setValid("evo_missing_profile");
  ros::param::set("/evo_missing_profile/profile", std::string("fast"));
  expectRefused("evo_missing_profile", { "/evo_missing_profile/profile_fast", "missing" });
}

TEST(EvolutionNodeArgs, NegativeTaskCount)
{
  setValid("evo_negative_tasks");
  ros::param::set("/evo_negative_tasks/num_tasks", -2);
  expectRefused("evo_negative_tasks", { "/evo_negative_tasks/num_tasks", "-2" });
}

TEST(EvolutionNodeArgs, PfaNeedsTheGridSize)
{
  // PFA/RA need n = warm-up grid size (6 for m = 2): the library's check reaches the user
  setValid("evo_pfa_tasks");
  ros::param::set("/evo_pfa_tasks/algorithm", std::string("pfa"));
  ros::param::set("/evo_pfa_tasks/num_tasks", 4);
  expectRefused("evo_pfa_tasks", { "num_tasks" });
}

TEST(EvolutionNodeArgs, MissingConfigKey)
{
  setValid("evo_missing_key");
  ros::param::del("/evo_missing_key/evolution/pbuffer_size");
  expectRefused("evo_missing_key", { "/evo_missing_key/evolution/pbuffer_size", "missing" });
}

TEST(EvolutionNodeArgs, WrongType)
{
  // YAML 1.1 reads "1.0e6" as a string: the message names the key and shows the value
  setValid("evo_wrong_type");
  ros::param::set("/evo_wrong_type/evolution/sparsity_alpha", std::string("1.0e6"));
  expectRefused("evo_wrong_type", { "/evo_wrong_type/evolution/sparsity_alpha", "wrong type", "1.0e6" });
}

TEST(EvolutionNodeArgs, UnknownConfigKey)
{
  // a key of no component (the old name of sparsity_alpha; a misspelt learner setting) is refused,
  // naming the key and where the config came from, with the nearest known key
  setValid("evo_unknown_key");
  ros::param::set("/evo_unknown_key/evolution/sparsity_weight", 1.0);
  expectRefused("evo_unknown_key", { "/evo_unknown_key/evolution/sparsity_weight", "not a known key",
                                     "did you mean sparsity_alpha", "parameters of /evo_unknown_key" });
  ros::param::del("/evo_unknown_key/evolution/sparsity_weight");
  ros::param::set("/evo_unknown_key/learner/gama", 0.99);
  expectRefused("evo_unknown_key", { "/evo_unknown_key/learner/gama", "did you mean gamma" });
  ros::param::del("/evo_unknown_key/learner/gama");
  ros::param::set("/evo_unknown_key/ppo/num_steps", 2048);
  expectRefused("evo_unknown_key", { "/evo_unknown_key/ppo", "not a known key" });
}

TEST(EvolutionNodeArgs, LearnerNotRunning)
{
  // valid parameters, but nobody serves the action: refused before anything is written
  setValid("evo_no_learner");
  ros::param::set("/evo_no_learner/learners", std::vector<std::string>{ "/nobody/task" });
  expectRefused("evo_no_learner", { "/nobody/task", "did not appear" });
}

TEST(EvolutionNodeArgs, NoLearnersWithoutDiscoveryAndABadDiscoveryInterval)
{
  setValid("evo_no_learner");
  ros::param::set("/evo_no_learner/learners", std::vector<std::string>{});
  expectRefused("evo_no_learner", { "/evo_no_learner/learners", "or set discover: true" });
  ros::param::set("/evo_no_learner/discover", true);
  ros::param::set("/evo_no_learner/discover_interval", 0.0);
  expectRefused("evo_no_learner", { "/evo_no_learner/discover_interval", "must be in (0, 3600] s" });
  ros::param::set("/evo_no_learner/discover_interval", 1.0);
  ros::param::set("/evo_no_learner/discover", std::string("yes"));
  expectRefused("evo_no_learner", { "/evo_no_learner/discover" });
  ros::param::del("/evo_no_learner/discover");
  ros::param::del("/evo_no_learner/discover_interval");
}

TEST(EvolutionNodeArgs, ResumeWithoutCheckpoint)
{
  // resume:=true into a folder without a checkpoint: refused before the learners are contacted
  setValid("evo_resume_missing");
  ros::param::set("/evo_resume_missing/resume", true);
  expectRefused("evo_resume_missing", { "resume:=true but there is no checkpoint", "checkpoint.bin" });
}

TEST(EvolutionNodeArgs, NonPositiveTimeouts)
{
  setValid("evo_bad_timeout");
  ros::param::set("/evo_bad_timeout/heartbeat_timeout", 0.0);
  expectRefused("evo_bad_timeout", { "/evo_bad_timeout/heartbeat_timeout", "must be in (0, 1e6] s" });
  setValid("evo_bad_timeout");
  ros::param::set("/evo_bad_timeout/heartbeat_timeout", 10.0);
  ros::param::set("/evo_bad_timeout/lost_timeout", -1.0);
  expectRefused("evo_bad_timeout", { "/evo_bad_timeout/lost_timeout", "must be in (0, 1e6] s" });
}

TEST(EvolutionNodeArgs, SizesAreBounded)
{
  // each size that would make the node or its learners allocate without limit is refused, naming
  // the key and the limit (a delta_weight of 1e-9 would be a billion-point grid; one below 1e-17
  // used to loop forever)
  struct Case
  {
    std::string ns, key;
    XmlRpc::XmlRpcValue value;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
    { "evo_size_delta", "evolution/delta_weight", 1e-9, { "/evo_size_delta/evolution/delta_weight", "at most 100000" } },
    { "evo_size_tiny_delta", "evolution/delta_weight", 1e-18, { "evolution/delta_weight", "at most 100000" } },
    { "evo_size_pbuf", "evolution/pbuffer_num", 1000000000, { "/evo_size_pbuf/evolution/pbuffer_num", "1..100000" } },
    { "evo_size_cand", "evolution/num_weight_candidates", 1, { "evolution/num_weight_candidates", ">= 2" } },
    { "evo_size_steps", "learner/steps_per_env", 200000000, { "/evo_size_steps/learner/steps_per_env", "1..32768" } },
    { "evo_size_envs", "learner/num_envs", 100000, { "/evo_size_envs/learner/num_envs", "1..64" } },
    { "evo_size_tasks", "num_tasks", 5000, { "/evo_size_tasks/num_tasks", "1..1024" } },
    { "evo_size_budget", "profile_quick/env_steps_per_task", 1e15, { "env_steps_per_task", "at most 1e11" } },
    { "evo_size_product", "profile_quick/steps_per_env", 40000, { "/evo_size_product/profile_quick/steps_per_env", "1..32768" } },
  };
  for (const Case& c : cases)
  {
    setValid(c.ns);
    ros::param::set("/" + c.ns + "/" + c.key, c.value);
    expectRefused(c.ns, c.expect);
  }
}

TEST(EvolutionNodeArgs, AnEarlierRunIsNotOverwrittenSilently)
{
  // a folder with a checkpoint (or a finished run): refused without resume:=true or overwrite:=true,
  // and the checkpoint is left as it was
  setValid("evo_existing_run");
  const std::string dir = outDir("evo_existing_run");
  ASSERT_EQ(pgmorl::test_support::runCommand("mkdir -p " + dir + " && printf old > " + dir + "/checkpoint.bin").status, 0);
  const Outcome o = runNode("evo_existing_run");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("already holds the checkpoint of a run"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("overwrite:=true"), std::string::npos) << o.output;
  EXPECT_EQ(pgmorl::test_support::runCommand("cat " + dir + "/checkpoint.bin").output, "old");
  // both flags at once is a contradiction
  setValid("evo_overwrite_both");
  ros::param::set("/evo_overwrite_both/resume", true);
  ros::param::set("/evo_overwrite_both/overwrite", true);
  expectRefused("evo_overwrite_both", { "/evo_overwrite_both/overwrite", "both true" });
}

TEST(EvolutionNodeArgs, ValidCaseIsAccepted)
{
  // control: the same settings pass validation (the node then fails only on the missing learner)
  setValid("evo_no_learner");
  const Outcome o = runNode("evo_no_learner");
  EXPECT_EQ(o.output.find("invalid"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("parameter"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("did not appear"), std::string::npos) << o.output;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_evolution_args");
  ros::NodeHandle nh;  // starts the connection to the master for ros::param
  return RUN_ALL_TESTS();
}
