// bench_policy_latency: time from observation to action of a policy controller, median and 99th
// percentile, in process (the messages' contents made into the problem's observation, the policy's
// normaliser and forward pass, the action bounds) and through topics (a real policy_node started as a
// child process: JointState [+ Odometry + ExtraObservation] published here, the command received
// here; two TCPROS hops). States are those of a real trajectory of the problem.
//   .ws/devel/lib/pgmorl_evolution/bench_policy_latency [steps]    (a roscore must be running)
// Problems: MO-HalfCheetah-v2 with the trained test fixture, MO-Humanoid-v2 with a fresh policy
// (376 observations, free root, extra fields).
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>
#include <string>
#include <vector>

#include "../test/policy_node_support.h"
#include "pgmorl_evolution/policy_set.h"
#include "pgmorl_msgs/ExtraObservation.h"
#include "pgmorl_sim/policy_controller.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/robot_msgs.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct State {
  std::vector<double> pos, vel;
  pgmorl_sim::RootState root;
  std::vector<std::vector<double>> extras;
};

// `n` states of a trajectory with random actions (reset when it ends).
std::vector<State> trajectory(const std::string& problem, int n) {
  auto env = pgmorl_sim::makeEnv(problem);
  const auto& info = env->info();
  const pgmorl_sim::RobotLayout l = pgmorl_sim::robotLayout(info, env->model());
  std::vector<double> obs(info.obs_dim), rew(info.obj_dim), act(info.act_dim);
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  env->reset(0, obs.data());
  std::vector<State> out;
  for (int t = 0; t < n; ++t) {
    State s;
    pgmorl_sim::readJoints(l, env->data(), s.pos, s.vel);
    s.root = pgmorl_sim::readRoot(l, env->data());
    s.extras = pgmorl_sim::readExtras(l, env->model(), const_cast<mjData*>(env->data()));
    out.push_back(std::move(s));
    for (int i = 0; i < info.act_dim; ++i) act[i] = u(gen) * info.action_high[i];
    const auto r = env->step(act.data(), obs.data(), rew.data());
    if (r.terminated || r.truncated) env->reset(static_cast<uint64_t>(t), obs.data());
  }
  return out;
}

void report(const char* what, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  const double med = us[us.size() / 2], p99 = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  std::printf("  %-36s median %9.1f us   p99 %9.1f us   (%zu steps)\n", what, med, p99, us.size());
}

std::vector<double> inProcess(const std::string& problem, const std::string& run, const std::vector<State>& states) {
  pgmorl_evolution::PolicySet set(run, problem);
  pgmorl_evolution::PickRequest req;
  req.weight.assign(set.info().obj_dim, 1.0);
  const auto pick = set.choose(req);
  if (!pick.success) throw std::runtime_error(pick.message);
  pgmorl_sim::PolicyController c(set.info());
  c.setPolicy(std::make_shared<const pgmorl::ActorPolicy>(pick.policy));
  pgmorl_sim::ObservationBuilder b(problem);
  const auto& l = b.layout();
  std::vector<unsigned> sizes(l.extra_sizes.begin(), l.extra_sizes.end());
  std::vector<double> obs(set.info().obs_dim), act(set.info().act_dim), flat;
  std::vector<double> us;
  for (const State& s : states) {
    flat.clear();
    for (const auto& f : s.extras) flat.insert(flat.end(), f.begin(), f.end());
    const auto t0 = Clock::now();
    b.setJoints(l.joint_names, s.pos, s.vel);
    if (l.has_root) b.setRoot(s.root);
    if (!l.extra_fields.empty()) b.setExtras(l.extra_fields, sizes, flat);
    b.observe(obs.data());
    c.act(obs.data(), act.data());
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  return us;
}

std::vector<double> throughTopics(const std::string& problem, const std::string& run, const std::vector<State>& states) {
  ros::NodeHandle nh;
  const std::string ns = "/bench_latency";
  pgmorl_sim::ObservationBuilder b(problem);
  const auto& l = b.layout();
  std::atomic<uint64_t> received{0};
  Clock::time_point got;
  ros::Publisher js = nh.advertise<sensor_msgs::JointState>(ns + "/joint_states", 1);
  ros::Publisher od = nh.advertise<nav_msgs::Odometry>(ns + "/odom", 1);
  ros::Publisher ex = nh.advertise<pgmorl_msgs::ExtraObservation>(ns + "/extra_observation", 1);
  ros::Subscriber cmd = nh.subscribe<std_msgs::Float64MultiArray>(ns + "/command", 10,
      [&](const std_msgs::Float64MultiArray::ConstPtr&) {
        got = Clock::now();
        received.fetch_add(1);
      }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  policy_node_test::Child node({POLICY_NODE_BIN, "__name:=bench_policy_node", "_problem:=" + problem, "_run:=" + run,
                                "_match_stamps:=true", "_robot_namespace:=" + ns},
                               "/tmp/pgmorl_bench_policy_node.log");
  const auto ready = [&] {
    return js.getNumSubscribers() > 0 && (!l.has_root || od.getNumSubscribers() > 0) &&
           (l.extra_fields.empty() || ex.getNumSubscribers() > 0) && cmd.getNumPublishers() > 0;
  };
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (!ready() && Clock::now() < deadline) ros::WallDuration(0.01).sleep();
  if (!ready()) throw std::runtime_error("policy_node did not connect (log /tmp/pgmorl_bench_policy_node.log)");
  ros::WallDuration(0.3).sleep();
  std::vector<double> us;
  ros::Time stamp(1.0);
  for (size_t k = 0; k < states.size(); ++k) {
    const State& s = states[k];
    stamp += ros::Duration(0.01);
    if (l.has_root) {
      nav_msgs::Odometry o;
      o.header.stamp = stamp;
      pgmorl_sim::toMsg(s.root, o);
      od.publish(o);
    }
    if (!l.extra_fields.empty()) {
      pgmorl_msgs::ExtraObservation e;
      e.header.stamp = stamp;
      pgmorl_sim::toMsg(l, s.extras, e);
      ex.publish(e);
    }
    sensor_msgs::JointState j;
    j.header.stamp = stamp;
    j.name = l.joint_names;
    j.position = s.pos;
    j.velocity = s.vel;
    // the observation is complete once its last part leaves: timed from the joint state
    const uint64_t before = received.load();
    const auto t0 = Clock::now();
    js.publish(j);
    const auto until = t0 + std::chrono::seconds(2);
    while (received.load() == before && Clock::now() < until) std::this_thread::yield();
    if (received.load() == before) throw std::runtime_error("no command within 2 s at step " + std::to_string(k));
    us.push_back(std::chrono::duration<double, std::micro>(got - t0).count());
  }
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bench_policy_latency", ros::init_options::AnonymousName);
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  if (steps < 10) {
    std::fprintf(stderr, "usage: bench_policy_latency [steps >= 10]\n");
    return 2;
  }
  if (!ros::master::check()) {
    std::fprintf(stderr, "bench_policy_latency: no ROS master at %s (start roscore)\n", ros::master::getURI().c_str());
    return 2;
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const fs::path tmp = fs::temp_directory_path() / "pgmorl_bench_latency";
  fs::remove_all(tmp);
  const std::string humanoid = "MO-Humanoid-v2";
  const auto& hi = pgmorl_sim::problemInfo(humanoid);
  policy_node_test::writeRun(tmp, humanoid,
                             pgmorl::PolicyState::fresh(pgmorl::NetShape{hi.obs_dim, hi.act_dim, hi.obj_dim, 64}, 3),
                             1, std::vector<double>(hi.obj_dim, 0.0));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"MO-HalfCheetah-v2", FIXTURE_DIR "/half_cheetah_quick"}, {humanoid, tmp.string()}};
  std::printf("bench_policy_latency: observation in -> action out, %d steps per case\n", steps);
  try {
    for (const auto& [problem, run] : cases) {
      const auto& info = pgmorl_sim::problemInfo(problem);
      std::printf("%s (obs %d, act %d):\n", problem.c_str(), info.obs_dim, info.act_dim);
      const std::vector<State> states = trajectory(problem, steps);
      report("in process", inProcess(problem, run, states));
      report("through topics (policy_node)", throughTopics(problem, run, states));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_policy_latency: %s\n", e.what());
    return 1;
  }
  fs::remove_all(tmp);
  return 0;
}
