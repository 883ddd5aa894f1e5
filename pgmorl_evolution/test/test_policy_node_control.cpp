// rostest (policy_node_control.test): `roslaunch pgmorl control.launch` as a user runs it, on the
// quick MO-HalfCheetah-v2 fixture, free-running at twice real time. Switching the weight from
// (1, 0) to (0, 1) with `dynparam set` (before it, each free-running step equals evaluation's, as no
// command came late) lowers the mean speed objective and raises the energy one
// over the following steps, with no control step missed (policy_node's ~missed_steps, robot_sim's
// ~late_commands); ~set_preference switches back. Bad input while it runs (weights of the wrong
// size, negative, NaN, all zero; JointStates of the wrong size or joint names) is refused with a
// message and the previous policy keeps driving. The RViz markers: the front with the active point
// where the normalised objectives put it, and one marker per geom of the running robot. Bad input at start (the same weights, a run of
// another problem, a missing policy file) ends policy_node with status 2 and a message.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/UInt64.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "pgmorl_msgs/ActivePolicy.h"
#include "pgmorl_msgs/SetPreference.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/policy_controller.h"
#include "pgmorl/policy_state.h"
#include "policy_node_support.h"


namespace fs = std::filesystem;
using policy_node_test::Child;
using policy_node_test::readText;

namespace {

const std::string kRun = FIXTURE_DIR "/half_cheetah_quick";

// What the test sees of the running graph.
struct Graph {
  std::mutex mu;
  std::vector<std::vector<double>> objectives;  // per step
  pgmorl_msgs::ActivePolicy active;
  int active_count = 0;
  uint64_t missed = 0, late = 0;
  std::vector<std::string> errors;  // policy_node's error log lines
  visualization_msgs::MarkerArray front, robot;  // the last of each
  double robot_x0 = 1e300, robot_x1 = -1e300;    // range of the torso marker's x

  size_t steps() {
    std::lock_guard<std::mutex> l(mu);
    return objectives.size();
  }
  pgmorl_msgs::ActivePolicy current() {
    std::lock_guard<std::mutex> l(mu);
    return active;
  }
  bool errorContains(const std::string& s) {
    std::lock_guard<std::mutex> l(mu);
    for (const auto& e : errors)
      if (e.find(s) != std::string::npos) return true;
    return false;
  }
};

// Polls cond() until it holds; `seconds` only bounds a hang (the deadlines below are far above the
// time the graph needs, so a slow machine waits longer instead of failing).
bool waitFor(const std::function<bool()>& cond, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end) {
    if (cond()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return cond();
}

// Mean of objective j over steps [from, to).
double mean(Graph& g, size_t from, size_t to, int j) {
  std::lock_guard<std::mutex> l(g.mu);
  double s = 0.0;
  for (size_t k = from; k < to; ++k) s += g.objectives[k][j];
  return s / static_cast<double>(to - from);
}

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(PolicyNodeControl, SwitchingTheWeightLiveChangesTheTradeOff) {
  ros::NodeHandle nh;
  Graph g;
  auto s1 = nh.subscribe<std_msgs::Float64MultiArray>("/robot/objectives", 1000,
      [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(g.mu);
        g.objectives.push_back(m->data);
      });
  auto s2 = nh.subscribe<pgmorl_msgs::ActivePolicy>("/policy_node/active", 10,
      [&](const pgmorl_msgs::ActivePolicy::ConstPtr& m) {
        std::lock_guard<std::mutex> l(g.mu);
        g.active = *m;
        ++g.active_count;
      });
  auto s3 = nh.subscribe<std_msgs::UInt64>("/policy_node/missed_steps", 10, [&](const std_msgs::UInt64::ConstPtr& m) {
    std::lock_guard<std::mutex> l(g.mu);
    g.missed = m->data;
  });
  auto s4 = nh.subscribe<std_msgs::UInt64>("/robot_sim/late_commands", 10, [&](const std_msgs::UInt64::ConstPtr& m) {
    std::lock_guard<std::mutex> l(g.mu);
    g.late = m->data;
  });
  auto s5 = nh.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [&](const rosgraph_msgs::Log::ConstPtr& m) {
    if (m->name != "/policy_node" || m->level < rosgraph_msgs::Log::ERROR) return;
    std::lock_guard<std::mutex> l(g.mu);
    g.errors.push_back(m->msg);
  });
  auto s6 = nh.subscribe<visualization_msgs::MarkerArray>("/policy_node/front_markers", 10,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(g.mu);
        g.front = *m;
      });
  auto s7 = nh.subscribe<visualization_msgs::MarkerArray>("/robot/markers", 10,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(g.mu);
        g.robot = *m;
        for (const auto& k : m->markers)
          if (k.ns == "geoms" && k.id == 1) {  // geom 1: the torso (geom 0 is the floor)
            g.robot_x0 = std::min(g.robot_x0, k.pose.position.x);
            g.robot_x1 = std::max(g.robot_x1, k.pose.position.x);
          }
      });
  // the active point of the front markers, and the count of archive points
  auto activePoint = [&](geometry_msgs::Point* p) {
    std::lock_guard<std::mutex> l(g.mu);
    size_t points = 0;
    bool found = false;
    for (const auto& k : g.front.markers) {
      if (k.ns == "front") points = k.points.size();
      if (k.ns == "active") {
        *p = k.pose.position;
        found = true;
      }
    }
    return found && points == 5;
  };
  const std::string log = "/tmp/pgmorl_control_launch.log";
  Child launch({"roslaunch", "pgmorl", "control.launch", "problem:=MO-HalfCheetah-v2", "run:=" + kRun, "weight:=1,0",
                "real_time_factor:=2", "markers:=true"},
               log);
  ASSERT_TRUE(waitFor([&] { return g.steps() >= 80 && g.current().policy_id == 315; }, 120.0)) << readText(log);
  const pgmorl_msgs::ActivePolicy fast = g.current();
  EXPECT_EQ(fast.objectives_kind, "archived");
  EXPECT_EQ(fast.request, (std::vector<double>{1.0, 0.0}));
  // RViz: the fastest policy sits at the speed end of the normalised front (x 2 m, up 0) beside the robot (y 2 m)
  geometry_msgs::Point p;
  ASSERT_TRUE(waitFor([&] { return activePoint(&p) && std::abs(p.x - 2.0) < 1e-9; }, 30.0));
  EXPECT_NEAR(p.y, 2.0, 1e-9);
  EXPECT_NEAR(p.z, 0.0, 1e-9);

  // the user's switch: dynamic_reconfigure from the command line
  const size_t before = g.steps();
  ASSERT_EQ(sh("rosrun dynamic_reconfigure dynparam set /policy_node \"{weight_0: 0.0, weight_1: 1.0}\" "
               ">> /tmp/pgmorl_control_dynparam.log 2>&1"), 0);
  ASSERT_TRUE(waitFor([&] { return g.current().policy_id == 361; }, 30.0));
  const pgmorl_msgs::ActivePolicy slow = g.current();
  EXPECT_EQ(slow.request, (std::vector<double>{0.0, 1.0}));
  ASSERT_TRUE(waitFor([&] { return activePoint(&p) && std::abs(p.z - 2.0) < 1e-9; }, 30.0));  // energy end, up
  EXPECT_NEAR(p.x, 0.0, 1e-9);
  const size_t switched = std::max<size_t>(before, slow.step);
  ASSERT_TRUE(waitFor([&] { return g.steps() >= switched + 100; }, 60.0));
  // the speed policy's last 60 steps before the request against steps 20..100 after the switch
  const double speed_a = mean(g, before - 60, before, 0), energy_a = mean(g, before - 60, before, 1);
  const double speed_b = mean(g, switched + 20, switched + 100, 0), energy_b = mean(g, switched + 20, switched + 100, 1);
  std::printf("speed %.4f -> %.4f, energy %.4f -> %.4f per step\n", speed_a, speed_b, energy_a, energy_b);
  EXPECT_LT(speed_b, speed_a - 1.0);
  EXPECT_GT(energy_b, energy_a + 1.0);
  {
    std::lock_guard<std::mutex> l(g.mu);
    EXPECT_EQ(g.missed, 0u) << "policy_node missed control steps";
    EXPECT_EQ(g.late, 0u) << "robot_sim stepped without a fresh command";
  }
  {
    // free-running with no step late, each step before the switch is the evaluation's step
    const auto& info = pgmorl_sim::problemInfo("MO-HalfCheetah-v2");
    pgmorl_sim::PolicyController c(info);
    c.setPolicy(std::make_shared<const pgmorl::ActorPolicy>(pgmorl::PolicyState::load(kRun + "/policies/315.policy")));
    auto env = pgmorl_sim::makeEnv(info.name);
    std::vector<double> obs(info.obs_dim), act(info.act_dim), rew(info.obj_dim);
    env->reset(0, obs.data());
    std::lock_guard<std::mutex> l(g.mu);
    ASSERT_LT(before, static_cast<size_t>(info.horizon));
    double worst = 0.0;
    for (size_t k = 0; k < before; ++k) {
      c.act(obs.data(), act.data());
      env->step(act.data(), obs.data(), rew.data());
      for (int j = 0; j < info.obj_dim; ++j) worst = std::max(worst, std::abs(g.objectives[k][j] - rew[j]));
    }
    std::printf("free-running steps 0..%zu against evaluation: largest difference %g\n", before, worst);
    EXPECT_EQ(worst, 0.0);
  }

  // back through the service
  ros::ServiceClient set = nh.serviceClient<pgmorl_msgs::SetPreference>("/policy_node/set_preference");
  pgmorl_msgs::SetPreference call;
  call.request.weight = {1.0, 0.0};
  ASSERT_TRUE(set.call(call));
  EXPECT_TRUE(call.response.success) << call.response.message;
  EXPECT_EQ(call.response.active.policy_id, 315u);
  ASSERT_TRUE(waitFor([&] { return g.current().policy_id == 315; }, 30.0));
  const size_t back = g.steps();
  ASSERT_TRUE(waitFor([&] { return g.steps() >= back + 40; }, 30.0));
  {
    std::lock_guard<std::mutex> l(g.mu);
    EXPECT_EQ(g.missed, 0u) << "policy_node missed control steps around the service's switch";
    EXPECT_EQ(g.late, 0u) << "robot_sim stepped without a fresh command around the service's switch";
  }

  // bad preferences: refused, the speed policy keeps driving
  struct Bad { std::vector<double> w; std::string says; };
  const std::vector<Bad> bad = {{{0.5, 0.3, 0.2}, "has 3 entries but MO-HalfCheetah-v2 has 2 objectives"},
                                {{-1.0, 1.0}, ">= 0"},
                                {{std::nan(""), 1.0}, "not finite"},
                                {{0.0, 0.0}, "positive entry"}};
  for (const Bad& b : bad) {
    pgmorl_msgs::SetPreference c;
    c.request.weight = b.w;
    ASSERT_TRUE(set.call(c));
    EXPECT_FALSE(c.response.success);
    EXPECT_NE(c.response.message.find(b.says), std::string::npos) << c.response.message;
    EXPECT_EQ(c.response.active.policy_id, 315u);
  }
  // all-zero weight through dynamic_reconfigure
  EXPECT_EQ(sh("rosrun dynamic_reconfigure dynparam set /policy_node \"{weight_0: 0.0, weight_1: 0.0}\" "
               ">> /tmp/pgmorl_control_dynparam.log 2>&1"), 0);
  EXPECT_TRUE(waitFor([&] { return g.errorContains("dynamic_reconfigure weight refused"); }, 30.0));
  EXPECT_EQ(g.current().policy_id, 315u);

  // bad joint states on the robot's topic
  ros::Publisher js = nh.advertise<sensor_msgs::JointState>("/robot/joint_states", 10);
  ASSERT_TRUE(waitFor([&] { return js.getNumSubscribers() > 0; }, 30.0));
  sensor_msgs::JointState short_js;
  short_js.name = {"rootz"};
  short_js.position = {0.0};
  short_js.velocity = {0.0};
  // Each bad joint state is sent again until its own error line shows up: policy_node's queue holds
  // one observation (the robot's next one may replace a bad one before it is read), and the refusal's
  // error log is throttled to one a second (a repeat within it is refused in silence). The test
  // waits for the log line itself, not for a guessed delay.
  auto sendUntilLogged = [&](const sensor_msgs::JointState& m, const std::string& says) {
    return waitFor(
        [&] {
          js.publish(m);
          return waitFor([&] { return g.errorContains(says); }, 0.2);
        },
        60.0);
  };
  EXPECT_TRUE(sendUntilLogged(short_js, "joint state has 1 names"));
  sensor_msgs::JointState named;
  for (int i = 0; i < 9; ++i) {
    named.name.push_back("j" + std::to_string(i));
    named.position.push_back(0.0);
    named.velocity.push_back(0.0);
  }
  EXPECT_TRUE(sendUntilLogged(named, "names a joint 'j0'"));  // a second after the first, by the throttle
  const size_t now = g.steps();
  EXPECT_TRUE(waitFor([&] { return g.steps() >= now + 40; }, 30.0)) << "the robot is no longer driven";
  EXPECT_EQ(g.current().policy_id, 315u);
  EXPECT_GT(mean(g, now, now + 40, 0), 2.0) << "the speed policy drives";
  {
    // the robot's markers: one per geom of the model, the torso carried along by the run
    const auto model = pgmorl_sim::loadModel(pgmorl_sim::problemInfo("MO-HalfCheetah-v2"));
    std::lock_guard<std::mutex> l(g.mu);
    int geoms = 0;
    for (const auto& k : g.robot.markers) geoms += k.ns == "geoms";
    EXPECT_EQ(geoms, model->ngeom);
    EXPECT_GT(g.robot_x1 - g.robot_x0, 1.0) << "the torso marker does not move with the robot";
  }
  launch.stop();
}

// policy_node started with bad input: status 2 and a message naming the problem.
struct StartCase {
  std::string name;
  std::vector<std::string> args;
  std::string says;
};

TEST(PolicyNodeControl, BadInputAtStartEndsWithAMessage) {
  const fs::path tmp = fs::temp_directory_path() / "pgmorl_policy_node_bad";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  fs::copy(kRun, tmp / "missing", fs::copy_options::recursive);
  fs::remove(tmp / "missing" / "policies" / "249.policy");
  const std::vector<StartCase> cases = {
      {"size", {"_problem:=MO-HalfCheetah-v2", "_run:=" + kRun, "_weight:=0.5,0.3,0.2"},
       "has 3 entries but MO-HalfCheetah-v2 has 2 objectives"},
      {"negative", {"_problem:=MO-HalfCheetah-v2", "_run:=" + kRun, "_weight:=-1,2"}, ">= 0"},
      {"nan", {"_problem:=MO-HalfCheetah-v2", "_run:=" + kRun, "_weight:=nan,1"}, "not finite"},
      {"text", {"_problem:=MO-HalfCheetah-v2", "_run:=" + kRun, "_weight:=fast"}, "'fast' is not a number"},
      {"problem", {"_problem:=MO-Swimmer-v2", "_run:=" + kRun}, "is a run of MO-HalfCheetah-v2, not of MO-Swimmer-v2"},
      {"missing", {"_problem:=MO-HalfCheetah-v2", "_run:=" + (tmp / "missing").string()}, "249.policy"},
      {"nofolder", {"_problem:=MO-HalfCheetah-v2", "_run:=" + (tmp / "none").string()}, (tmp / "none").string()},
      {"unknown", {"_problem:=MO-Teapot-v1", "_run:=" + kRun}, "MO-Teapot-v1"},
  };
  for (const StartCase& c : cases) {
    const std::string log = (tmp / (c.name + ".log")).string();
    std::vector<std::string> argv = {POLICY_NODE_BIN, "__name:=policy_bad_" + c.name};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    Child node(argv, log);
    EXPECT_EQ(node.wait(30.0), 2) << c.name << ": " << readText(log);
    EXPECT_NE(readText(log).find(c.says), std::string::npos) << c.name << ": " << readText(log);
  }
  fs::remove_all(tmp);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_policy_node_control");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
