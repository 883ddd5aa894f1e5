// robot_sim: a stand-in for a robot's driver. Steps one problem's MuJoCo model (the problem's own
// Env, so each step's rewards are the problem's objectives) at the problem's control rate and
// speaks the topics a real robot's driver uses, under ~robot_namespace (default /robot):
//   joint_states       sensor_msgs/JointState: every hinge/slide joint by its MuJoCo name, position
//                      and velocity (robot_io.h)
//   odom               nav_msgs/Odometry (problems with a free root only): pose in ~frame_id, twist in
//                      the root body's frame (child_frame_id), the ROS convention
//   extra_observation  pgmorl_msgs/ExtraObservation (problems that observe more, e.g. Humanoid)
//   command            (in) std_msgs/Float64MultiArray: one effort per actuator, MuJoCo actuator order
//   objectives         std_msgs/Float64MultiArray: the reward vector of each step
//   episode_objectives std_msgs/Float64MultiArray: per finished episode the objective sums, then its
//                      length [steps] and reset seed
// All state messages of one instant carry the same stamp: the start time plus steps x dt (simulated
// time), so a controller can tell that it missed a step from a stamp gap.
// Parameters: ~problem (required), ~lockstep (false: wait for each command before stepping, for
// tests), ~real_time_factor (1; free-running only), ~seed (0: episode k is reset with seed + k, as
// run_policy and evaluation do), ~episodes (0 = no end), ~frame_id (world), ~robot_namespace (/robot),
// ~wait_subscribers (0: the first state waits for that many subscribers of episode_objectives).
// Free-running, stepping starts with the first command; a step taken while no new command came
// since the previous one reuses the last command and counts in ~late_commands (std_msgs/UInt64).
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/UInt64.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl/ros/params.h"
#include "pgmorl_msgs/ExtraObservation.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/robot_msgs.h"

namespace {

using pgmorl_sim::Env;

class RobotSim {
 public:
  explicit RobotSim(ros::NodeHandle& pnh) {
    const std::string who = "robot_sim";
    std::string ns = "/robot";
    pgmorl::readParam(pnh, "problem", problem_, true, who);
    pgmorl::readParam(pnh, "lockstep", lockstep_, false, who);
    pgmorl::readParam(pnh, "real_time_factor", rtf_, false, who);
    int seed = 0, episodes = 0;
    pgmorl::readParam(pnh, "seed", seed, false, who);
    pgmorl::readParam(pnh, "episodes", episodes, false, who);
    pgmorl::readParam(pnh, "frame_id", frame_id_, false, who);
    pgmorl::readParam(pnh, "robot_namespace", ns, false, who);
    if (!(rtf_ > 0.0) || !std::isfinite(rtf_))
      throw std::invalid_argument(who + ": ~real_time_factor must be a finite number > 0, got " + std::to_string(rtf_));
    if (seed < 0) throw std::invalid_argument(who + ": ~seed must be >= 0, got " + std::to_string(seed));
    if (episodes < 0) throw std::invalid_argument(who + ": ~episodes must be >= 0, got " + std::to_string(episodes));
    seed_ = static_cast<uint64_t>(seed);
    episodes_ = episodes;
    info_ = &pgmorl_sim::problemInfo(problem_);
    model_ = pgmorl_sim::loadModel(*info_);
    layout_ = pgmorl_sim::robotLayout(*info_, model_.get());
    ros::NodeHandle rnh(ns);
    // latched, so that a controller that connects late still gets the state it must answer (in
    // lockstep mode, and free-running before the first command, nothing else would come)
    joints_pub_ = rnh.advertise<sensor_msgs::JointState>("joint_states", 1, true);
    if (layout_.has_root) odom_pub_ = rnh.advertise<nav_msgs::Odometry>("odom", 1, true);
    if (!layout_.extra_fields.empty())
      extra_pub_ = rnh.advertise<pgmorl_msgs::ExtraObservation>("extra_observation", 1, true);
    obj_pub_ = rnh.advertise<std_msgs::Float64MultiArray>("objectives", 100);
    episode_pub_ = rnh.advertise<std_msgs::Float64MultiArray>("episode_objectives", 100, true);
    late_pub_ = pnh.advertise<std_msgs::UInt64>("late_commands", 1, true);
    command_sub_ = rnh.subscribe("command", 10, &RobotSim::onCommand, this, ros::TransportHints().tcpNoDelay());
    command_.assign(info_->act_dim, 0.0);
    obs_.resize(info_->obs_dim);
    reward_.resize(info_->obj_dim);
    sum_.assign(info_->obj_dim, 0.0);
    t0_ = ros::Time::now();
    if (t0_.isZero()) t0_ = ros::Time(1.0);
    pgmorl::readParam(pnh, "wait_subscribers", wait_subscribers_, false, who);
    publishLate();
    ROS_INFO("robot_sim: %s, %zu joints%s%s, control period %g s, %s, seed %d, %s", problem_.c_str(),
             layout_.joint_names.size(), layout_.has_root ? ", free root (odometry)" : "",
             layout_.extra_fields.empty() ? "" : ", extra observation", info_->dt,
             lockstep_ ? "lockstep" : ("real_time_factor " + std::to_string(rtf_)).c_str(), seed,
             episodes_ ? (std::to_string(episodes_) + " episodes").c_str() : "episodes without end");
  }

  void spin() {
    // a test that counts episodes subscribes first (episode_objectives keeps only the last one)
    ros::WallRate poll(100.0);
    while (ros::ok() && static_cast<int>(episode_pub_.getNumSubscribers()) < wait_subscribers_) poll.sleep();
    resetEpisode();
    if (lockstep_) {
      ros::spin();
      return;
    }
    // free-running: the clock starts with the first command
    ros::Rate wait(100.0);
    while (ros::ok() && !have_command_) {
      ros::spinOnce();
      wait.sleep();
    }
    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration<double>(info_->dt / rtf_);
    auto next = Clock::now();
    while (ros::ok() && !done_) {
      next += std::chrono::duration_cast<Clock::duration>(period);
      std::this_thread::sleep_until(next);
      ros::spinOnce();
      if (!fresh_) {
        ++late_;
        publishLate();
      }
      fresh_ = false;
      step();
    }
    while (ros::ok()) {  // finished: keep the latched topics served
      ros::spinOnce();
      wait.sleep();
    }
  }

 private:
  void onCommand(const std_msgs::Float64MultiArray::ConstPtr& msg) {
    if (static_cast<int>(msg->data.size()) != info_->act_dim) {
      ROS_ERROR_THROTTLE(1.0, "robot_sim: command has %zu values but %s has %d actuators; ignored", msg->data.size(),
                         problem_.c_str(), info_->act_dim);
      return;
    }
    for (size_t i = 0; i < msg->data.size(); ++i)
      if (!std::isfinite(msg->data[i])) {
        ROS_ERROR_THROTTLE(1.0, "robot_sim: command[%zu] is not finite; ignored", i);
        return;
      }
    command_ = msg->data;
    have_command_ = true;
    fresh_ = true;
    if (lockstep_ && !done_) step();
  }

  void resetEpisode() {
    env_ = pgmorl_sim::makeEnv(problem_, model_);  // a fresh env per episode, as evaluation uses
    episode_seed_ = seed_ + static_cast<uint64_t>(episode_);
    env_->reset(episode_seed_, obs_.data());
    std::fill(sum_.begin(), sum_.end(), 0.0);
    length_ = 0;
    publishState();
  }

  void step() {
    const pgmorl_sim::StepResult r = env_->step(command_.data(), obs_.data(), reward_.data());
    ++steps_;
    ++length_;
    for (int j = 0; j < info_->obj_dim; ++j) sum_[j] += reward_[j];
    std_msgs::Float64MultiArray o;
    o.layout.dim.resize(1);
    o.layout.dim[0].label = "objectives";
    o.layout.dim[0].size = info_->obj_dim;
    o.layout.dim[0].stride = info_->obj_dim;
    o.data = reward_;
    obj_pub_.publish(o);
    if (r.terminated || r.truncated || r.unstable || env_->episodeStep() >= info_->horizon) {
      std_msgs::Float64MultiArray e;
      e.layout.dim.resize(1);
      e.layout.dim[0].label = "objective sums, then length and seed";
      e.layout.dim[0].size = info_->obj_dim + 2;
      e.layout.dim[0].stride = info_->obj_dim + 2;
      e.data = sum_;
      e.data.push_back(static_cast<double>(length_));
      e.data.push_back(static_cast<double>(episode_seed_));
      episode_pub_.publish(e);
      ROS_INFO("robot_sim: episode %d (seed %lu) ended after %d steps%s", episode_,
               static_cast<unsigned long>(episode_seed_), length_, r.unstable ? " (unstable)" : "");
      ++episode_;
      if (episodes_ > 0 && episode_ >= episodes_) {
        done_ = true;
        ROS_INFO("robot_sim: %d episodes done", episodes_);
        return;
      }
      resetEpisode();
      return;
    }
    publishState();
  }

  void publishState() {
    const ros::Time stamp = t0_ + ros::Duration(static_cast<double>(steps_) * info_->dt);
    sensor_msgs::JointState js;
    js.header.stamp = stamp;
    js.name = layout_.joint_names;
    pgmorl_sim::readJoints(layout_, env_->data(), js.position, js.velocity);
    if (layout_.has_root) {
      const pgmorl_sim::RootState root = pgmorl_sim::readRoot(layout_, env_->data());
      nav_msgs::Odometry od;
      od.header.stamp = stamp;
      od.header.frame_id = frame_id_;
      od.child_frame_id = layout_.root_body;
      pgmorl_sim::toMsg(root, od);
      odom_pub_.publish(od);
    }
    if (!layout_.extra_fields.empty()) {
      pgmorl_msgs::ExtraObservation ex;
      ex.header.stamp = stamp;
      // the data is only read here; readExtras takes mjData* because dataField serves both directions
      pgmorl_sim::toMsg(layout_, pgmorl_sim::readExtras(layout_, model_.get(), const_cast<mjData*>(env_->data())), ex);
      extra_pub_.publish(ex);
    }
    // joint states last: a controller that acts on the joint state then finds the rest already there
    joints_pub_.publish(js);
  }

  void publishLate() {
    std_msgs::UInt64 m;
    m.data = late_;
    late_pub_.publish(m);
  }

  std::string problem_, frame_id_ = "world";
  bool lockstep_ = false;
  double rtf_ = 1.0;
  uint64_t seed_ = 0, episode_seed_ = 0, late_ = 0;
  int episodes_ = 0, episode_ = 0, length_ = 0, wait_subscribers_ = 0;
  int64_t steps_ = 0;
  bool have_command_ = false, fresh_ = false, done_ = false;
  const pgmorl_sim::ProblemInfo* info_ = nullptr;
  std::shared_ptr<const mjModel> model_;
  pgmorl_sim::RobotLayout layout_;
  std::unique_ptr<Env> env_;
  std::vector<double> command_, obs_, reward_, sum_;
  ros::Time t0_;
  ros::Publisher joints_pub_, odom_pub_, extra_pub_, obj_pub_, episode_pub_, late_pub_;
  ros::Subscriber command_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "robot_sim");
  ros::NodeHandle pnh("~");
  try {
    pgmorl_sim::installMujocoHandlers();
    RobotSim sim(pnh);
    sim.spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
