// rostest (policy_node_lockstep.test): a closed loop policy_node <-> robot_sim in lockstep mode,
// through the standard topics, gives the same episode objectives and lengths as in-process
// evaluation of the same policy and seeds (and, for the archived policy, as run_policy prints them), bit for bit:
// trained HalfCheetah policies of the fixture (archived by weight, and interpolated on the
// continuous front, where the truth is the blend of the corners that ~active names) and fresh
// policies of Hopper-v2 (planar, clipped velocities), Ant-v2 (free root through odometry) and
// Humanoid-v2 (free root, reset noise from the seed, extra observation fields).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/UInt64.h>

#include <filesystem>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl_msgs/ActivePolicy.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/rollout.h"
#include "policy_node_support.h"

#ifndef ROBOT_SIM_BIN
#error "ROBOT_SIM_BIN must be defined"
#endif
#ifndef RUN_POLICY_BIN
#error "RUN_POLICY_BIN must be defined"
#endif

namespace fs = std::filesystem;
using policy_node_test::Child;

namespace {

struct Loop {
  std::vector<std::vector<double>> episodes;  // objective sums, length, seed
  pgmorl_msgs::ActivePolicy active;
  bool have_active = false;
  std::string robot_log, node_log;
};

// Runs robot_sim (lockstep, `episodes` episodes from `seed`) and policy_node on `run` with `args`.
Loop runLoop(const std::string& tag, const std::string& problem, const std::string& run,
             const std::vector<std::string>& node_args, int episodes, int seed) {
  ros::NodeHandle nh;
  const std::string ns = "/robot_" + tag;
  Loop loop;
  std::mutex mu;
  ros::Subscriber ep = nh.subscribe<std_msgs::Float64MultiArray>(ns + "/episode_objectives", 100,
      [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        loop.episodes.push_back(m->data);
      });
  ros::Subscriber act = nh.subscribe<pgmorl_msgs::ActivePolicy>("/policy_" + tag + "/active", 1,
      [&](const pgmorl_msgs::ActivePolicy::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        loop.active = *m;
        loop.have_active = true;
      });
  loop.robot_log = "/tmp/pgmorl_lockstep_robot_" + tag + ".log";
  loop.node_log = "/tmp/pgmorl_lockstep_policy_" + tag + ".log";
  Child robot({ROBOT_SIM_BIN, "__name:=robot_" + tag, "_problem:=" + problem, "_lockstep:=true",
               "_episodes:=" + std::to_string(episodes), "_seed:=" + std::to_string(seed),
               "_robot_namespace:=" + ns, "_wait_subscribers:=1"},
              loop.robot_log);
  std::vector<std::string> a = {POLICY_NODE_BIN, "__name:=policy_" + tag, "_problem:=" + problem, "_run:=" + run,
                                "_match_stamps:=true", "_robot_namespace:=" + ns};
  a.insert(a.end(), node_args.begin(), node_args.end());
  Child node(a, loop.node_log);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(90.0);
  while (ros::WallTime::now() < end) {
    {
      std::lock_guard<std::mutex> l(mu);
      if (static_cast<int>(loop.episodes.size()) >= episodes && loop.have_active) break;
    }
    ros::WallDuration(0.02).sleep();
  }
  std::lock_guard<std::mutex> l(mu);
  return loop;
}

void expectSame(const Loop& loop, const pgmorl_sim::EvalResult& truth, int episodes, int seed, int m) {
  ASSERT_EQ(static_cast<int>(loop.episodes.size()), episodes)
      << "episodes seen; logs " << loop.robot_log << ":\n" << policy_node_test::readText(loop.robot_log) << "\n"
      << loop.node_log << ":\n" << policy_node_test::readText(loop.node_log);
  uint32_t steps = 0;
  for (uint32_t n : truth.episode_lengths) steps += n;
  EXPECT_GE(steps, 10u) << "the episodes are too short to show anything";
  for (int k = 0; k < episodes; ++k) {
    const auto& e = loop.episodes[k];
    ASSERT_EQ(static_cast<int>(e.size()), m + 2);
    EXPECT_EQ(e[m], static_cast<double>(truth.episode_lengths[k])) << "length of episode " << k;
    EXPECT_EQ(e[m + 1], static_cast<double>(seed + k)) << "seed of episode " << k;
    for (int j = 0; j < m; ++j) {
      const double want = truth.episode_objectives[k * m + j];
      EXPECT_EQ(e[j], want) << "episode " << k << " objective " << j << ": through topics " << policy_node_test::hex(e[j])
                            << ", evaluation " << policy_node_test::hex(want);
    }
  }
}

// A problem without a trained fixture: a fresh policy in its own run folder.
void freshCase(const std::string& tag, const std::string& problem, uint64_t policy_seed, int episodes, int seed) {
  const auto& info = pgmorl_sim::problemInfo(problem);
  const pgmorl::PolicyState p =
      pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, policy_seed);
  const fs::path dir = fs::temp_directory_path() / ("pgmorl_lockstep_" + tag);
  fs::remove_all(dir);
  const pgmorl_sim::EvalResult truth = pgmorl_sim::evaluate(p, problem, episodes, static_cast<uint64_t>(seed));
  policy_node_test::writeRun(dir, problem, p, 7, truth.mean_objectives);
  const Loop loop = runLoop(tag, problem, dir.string(), {}, episodes, seed);
  expectSame(loop, truth, episodes, seed, info.obj_dim);
  EXPECT_EQ(loop.active.policy_id, 7u);
  fs::remove_all(dir);
}

const std::string kCheetah = "MO-HalfCheetah-v2";

TEST(PolicyNodeLockstep, ArchivedHalfCheetahPolicyMatchesEvaluation) {
  const std::string run = FIXTURE_DIR "/half_cheetah_quick";
  const pgmorl::Manifest man = pgmorl::readManifest(run);
  const std::vector<double> w = {1.0, 0.0};
  const auto& entry = man.entries[pgmorl::pickForPreference(man, w)];
  const pgmorl::PolicyState p = pgmorl::PolicyState::load(entry.file);
  const int episodes = 2, seed = 11;
  const pgmorl_sim::EvalResult truth = pgmorl_sim::evaluate(p, kCheetah, episodes, seed);
  const Loop loop = runLoop("cheetah", kCheetah, run, {"_weight:=1,0"}, episodes, seed);
  expectSame(loop, truth, episodes, seed, 2);
  // and as the run_policy tool prints them (%.17g, which reads back to the same double)
  const std::string log = "/tmp/pgmorl_lockstep_run_policy.log";
  Child tool({RUN_POLICY_BIN, "__name:=run_policy_lockstep", "_problem:=" + kCheetah, "_policy:=" + entry.file,
              "_episodes:=" + std::to_string(episodes), "_seed:=" + std::to_string(seed), "_in_process:=true"},
             log);
  ASSERT_EQ(tool.wait(60.0), 0) << policy_node_test::readText(log);
  const std::string out = policy_node_test::readText(log);
  for (int k = 0; k < episodes && k < static_cast<int>(loop.episodes.size()); ++k) {
    const std::string head = "episode " + std::to_string(k) + " seed " + std::to_string(seed + k);
    const size_t at = out.find(head);
    ASSERT_NE(at, std::string::npos) << out;
    std::istringstream line(out.substr(at, out.find('\n', at) - at));
    std::string w;
    int j = 0;
    while (line >> w)
      if (w.find('=') != std::string::npos) {
        EXPECT_EQ(std::stod(w.substr(w.find('=') + 1)), loop.episodes[k][j]) << "run_policy " << w;
        ++j;
      }
    EXPECT_EQ(j, 2);
  }
  EXPECT_EQ(static_cast<int64_t>(loop.active.policy_id), entry.policy_id);
  EXPECT_EQ(loop.active.objectives_kind, "archived");
  EXPECT_EQ(loop.active.objectives, entry.objectives);
}

TEST(PolicyNodeLockstep, InterpolatedHalfCheetahPolicyMatchesItsBlend) {
  const std::string run = FIXTURE_DIR "/half_cheetah_quick";
  const pgmorl::Manifest man = pgmorl::readManifest(run);
  const int episodes = 1, seed = 0;
  const Loop loop = runLoop("blend", kCheetah, run, {"_weight:=0.5,0.5", "_interpolate:=true"}, episodes, seed);
  ASSERT_TRUE(loop.have_active);
  ASSERT_TRUE(loop.active.interpolated) << loop.active.message;
  EXPECT_EQ(loop.active.objectives_kind, "predicted");
  ASSERT_EQ(loop.active.corner_ids.size(), 2u);
  // the blend of the corners it names, made here from the policy files
  std::vector<pgmorl::PolicyState> corners;
  for (uint64_t id : loop.active.corner_ids)
    for (const auto& e : man.entries)
      if (static_cast<uint64_t>(e.policy_id) == id) corners.push_back(pgmorl::PolicyState::load(e.file));
  ASSERT_EQ(corners.size(), 2u);
  const pgmorl::PolicyState blend = pgmorl::analysis::blendPolicies({&corners[0], &corners[1]}, loop.active.coefficients);
  expectSame(loop, pgmorl_sim::evaluate(blend, kCheetah, episodes, seed), episodes, seed, 2);
}

TEST(PolicyNodeLockstep, FreshHopperPolicyMatchesEvaluation) { freshCase("hopper", "MO-Hopper-v2", 5, 3, 2); }

// free root: the odometry round trip (linear velocity rotated into the body frame and back) may
// differ in the last bits; the observation is rounded to float by the normaliser, which absorbs it
TEST(PolicyNodeLockstep, FreshAntPolicyMatchesEvaluation) { freshCase("ant", "MO-Ant-v2", 6, 2, 4); }
TEST(PolicyNodeLockstep, FreshHumanoidPolicyMatchesEvaluation) { freshCase("humanoid", "MO-Humanoid-v2", 8, 3, 9); }

// The missed-step count: observations stamped 0, dt, 2 dt, 5 dt, 6 dt, 10 dt (steps 3, 4, 7, 8, 9
// never seen) give six commands and ~missed_steps 5. The test stands in for the robot.
TEST(PolicyNodeLockstep, StampGapsAreReportedAsMissedSteps) {
  ros::NodeHandle nh;
  const std::string ns = "/robot_gap";
  std::mutex mu;
  int commands = 0;
  uint64_t missed = 0;
  ros::Subscriber cmd = nh.subscribe<std_msgs::Float64MultiArray>(ns + "/command", 10,
      [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        commands += m->data.size() == 6;
      });
  ros::Subscriber ms = nh.subscribe<std_msgs::UInt64>("/policy_gap/missed_steps", 10,
      [&](const std_msgs::UInt64::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        missed = m->data;
      });
  ros::Publisher js = nh.advertise<sensor_msgs::JointState>(ns + "/joint_states", 10);
  const std::string log = "/tmp/pgmorl_lockstep_policy_gap.log";
  Child node({POLICY_NODE_BIN, "__name:=policy_gap", "_problem:=" + kCheetah, "_run:=" FIXTURE_DIR "/half_cheetah_quick",
              "_robot_namespace:=" + ns},
             log);
  // every deadline below only bounds a hang: each wait ends on its event, far sooner
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < end &&
         (js.getNumSubscribers() == 0 || cmd.getNumPublishers() == 0 || ms.getNumPublishers() == 0))
    ros::WallDuration(0.01).sleep();
  ASSERT_GT(js.getNumSubscribers(), 0u) << policy_node_test::readText(log);
  ASSERT_GT(cmd.getNumPublishers(), 0u) << policy_node_test::readText(log);
  ASSERT_GT(ms.getNumPublishers(), 0u) << policy_node_test::readText(log);
  auto env = pgmorl_sim::makeEnv(kCheetah);
  const pgmorl_sim::RobotLayout l = pgmorl_sim::robotLayout(env->info(), env->model());
  std::vector<double> obs(env->info().obs_dim);
  env->reset(0, obs.data());
  const double dt = env->info().dt;
  int sent = 0;
  for (int k : {0, 1, 2, 5, 6, 10}) {
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(100.0) + ros::Duration(k * dt);
    m.name = l.joint_names;
    pgmorl_sim::readJoints(l, env->data(), m.position, m.velocity);
    js.publish(m);
    ++sent;
    // one at a time: the node's queue holds one observation, so the next is sent only once this
    // one's command is back
    bool answered = false;
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(30.0);
    while (!answered && ros::WallTime::now() < until) {
      {
        std::lock_guard<std::mutex> lk(mu);
        answered = commands >= sent;
      }
      if (!answered) ros::WallDuration(0.005).sleep();
    }
    ASSERT_TRUE(answered) << "no command for the observation of step " << k << "; "
                          << policy_node_test::readText(log);
  }
  // the count is latched and published after the command of the last gap: wait for it to reach 5,
  // then the exact values (a count past 5, or a seventh command, fails below)
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> lk(mu);
      if (missed >= 5u) break;
    }
    ros::WallDuration(0.005).sleep();
  }
  std::lock_guard<std::mutex> lk(mu);
  EXPECT_EQ(commands, 6);
  EXPECT_EQ(missed, 5u);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_policy_node_lockstep");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
