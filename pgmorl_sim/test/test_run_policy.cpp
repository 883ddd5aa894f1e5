// rostest (run_policy.test): run_policy on a fresh saved MO-Hopper-v2 policy, via the sim_node of
// the test, in process, and through `roslaunch pgmorl run_policy.launch`; the printed objectives
// per episode must equal pgmorl_sim::evaluate() of the same policy and seeds. Bad parameters and
// an unreachable sim_node end with status 2 / 3 and a message.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

#ifndef PGMORL_RUN_POLICY
#error "PGMORL_RUN_POLICY must be defined"
#endif

namespace fs = std::filesystem;

namespace {

struct CmdRun { int rc; std::string out; };

CmdRun sh(const std::string& cmd, const fs::path& log) {
  const int st = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

// Objective values of the printed line starting with `prefix` ("episode 1 " / "mean:").
std::vector<double> values(const std::string& out, const std::string& prefix) {
  std::vector<double> v;
  const auto pos = out.find(prefix);
  if (pos == std::string::npos) return v;
  std::istringstream line(out.substr(pos, out.find('\n', pos) - pos));
  std::string w;
  while (line >> w)
    if (w.find('=') != std::string::npos) v.push_back(std::stod(w.substr(w.find('=') + 1)));
  return v;
}

class RunPolicy : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pgmorl_run_policy_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    const auto& info = pgmorl_sim::problemInfo("MO-Hopper-v2");
    policy_ = pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 21);
    path_ = (dir_ / "p.policy").string();
    policy_.save(path_);
    truth_ = pgmorl_sim::evaluate(policy_, "MO-Hopper-v2", 2, 5);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void expectTruth(const CmdRun& r) {
    ASSERT_EQ(r.rc, 0) << r.out;
    for (int k = 0; k < 2; ++k) {
      const auto v = values(r.out, "episode " + std::to_string(k) + " seed " + std::to_string(5 + k));
      ASSERT_EQ(v.size(), 2u) << r.out;
      EXPECT_EQ(v[0], truth_.episode_objectives[2 * k]) << r.out;
      EXPECT_EQ(v[1], truth_.episode_objectives[2 * k + 1]) << r.out;
      EXPECT_NE(r.out.find("length " + std::to_string(truth_.episode_lengths[k])), std::string::npos) << r.out;
    }
    const auto mean = values(r.out, "mean:");
    ASSERT_EQ(mean.size(), 2u) << r.out;
    EXPECT_EQ(mean[0], truth_.mean_objectives[0]);
    EXPECT_EQ(mean[1], truth_.mean_objectives[1]);
  }
  // a new node name per call: private parameters stay on the master after a node exits
  std::string node(const std::string& extra, const std::string& problem = "MO-Hopper-v2") {
    return std::string(PGMORL_RUN_POLICY) + " __name:=run_policy_t" + std::to_string(calls_++) + " _problem:=" + problem +
           " _episodes:=2 _seed:=5 " + extra;
  }
  int calls_ = 0;
  fs::path dir_;
  std::string path_;
  pgmorl::PolicyState policy_;
  pgmorl_sim::EvalResult truth_;
};

TEST_F(RunPolicy, ViaSimNodeAndInProcess) {
  expectTruth(sh(node("_policy:=" + path_ + " _sim_node:=/test_sim"), dir_ / "log1"));
  expectTruth(sh(node("_policy:=" + path_ + " _in_process:=true"), dir_ / "log2"));
}

TEST_F(RunPolicy, LaunchFile) {
  // run_policy.launch starts its own /sim_node and exits when run_policy is done
  expectTruth(sh("roslaunch pgmorl run_policy.launch problem:=MO-Hopper-v2 episodes:=2 seed:=5 policy:=" + path_,
                 dir_ / "log3"));
}

TEST_F(RunPolicy, BadInput) {
  CmdRun r = sh(node("_policy:=" + (dir_ / "none.policy").string() + " _in_process:=true"), dir_ / "log4");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("none.policy"), std::string::npos) << r.out;
  r = sh(node("_policy:=" + path_ + " _in_process:=true", "MO-Hopper-v3"), dir_ / "log5");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("MO-Hopper-v3 has"), std::string::npos) << r.out;
  r = sh(node("_policy:=" + path_ + " _episodes:=0 _in_process:=true"), dir_ / "log6");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("episodes must be >= 1"), std::string::npos) << r.out;
  r = sh(node("_policy:=" + path_ + " _sim_node:=/no_such_sim _service_timeout:=1"), dir_ / "log7");
  EXPECT_EQ(r.rc, 3) << r.out;
  EXPECT_NE(r.out.find("/no_such_sim/evaluate not available"), std::string::npos) << r.out;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_run_policy");
  ros::NodeHandle keep;
  if (!ros::service::waitForService("/test_sim/evaluate", ros::Duration(30.0))) {
    std::fprintf(stderr, "test_run_policy: /test_sim/evaluate did not come up\n");
    return 1;
  }
  return RUN_ALL_TESTS();
}
