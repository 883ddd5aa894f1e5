// policy_node: runs a finished run's Pareto set as a robot controller on standard topics. Each
// observation in gives one action out (pgmorl_sim::PolicyController: the policy's normaliser, the
// actor's mean and the problem's action bounds, as evaluation computes them); the observation is
// made by the problem itself from the robot's messages (pgmorl_sim::ObservationBuilder), so nothing
// here is specific to simulation.
// Topics under ~robot_namespace (default /robot): joint_states (sensor_msgs/JointState), odom
// (nav_msgs/Odometry; problems with a free root), extra_observation (pgmorl_msgs/ExtraObservation;
// problems that observe more) in; command (std_msgs/Float64MultiArray, one effort per actuator) out.
// The node's own: ~active (pgmorl_msgs/ActivePolicy, latched), ~missed_steps (std_msgs/UInt64,
// latched: observations whose stamps show control steps between them that this node never saw),
// service ~set_preference (pgmorl_msgs/SetPreference), dynamic_reconfigure weight_0..2, interpolate,
// blend_across.
// Parameters: ~problem, ~run (required); ~weight or ~objectives ("w1,w2[,w3]" or a list; default
// the uniform weight), ~interpolate, ~blend_across (false), ~match_stamps (false: act on each joint
// state with the latest odometry / extra observation; true: only with those of the same stamp, as
// robot_sim gives them), ~control_period (the problem's dt [s], for missed steps), ~robot_namespace;
// for RViz ~front_markers (visualization_msgs/MarkerArray, latched: the front with the active point
// highlighted) in ~frame_id (world) at ~front_origin ("0,2,0": beside the robot).
// The preference is changed on its own thread (service and dynamic_reconfigure), so a slow choice
// (families computed on the first interpolated request) never delays a control step; the new
// policy takes over between two steps. A refused request leaves the previous policy driving.
#include <dynamic_reconfigure/server.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/UInt64.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/ros/params.h"
#include "pgmorl_evolution/PolicyNodeConfig.h"
#include "pgmorl_evolution/policy_set.h"
#include "pgmorl_msgs/ActivePolicy.h"
#include "pgmorl_msgs/ExtraObservation.h"
#include "pgmorl_msgs/SetPreference.h"
#include "pgmorl_sim/policy_controller.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/robot_msgs.h"

namespace {

using pgmorl_evolution::PickRequest;
using pgmorl_evolution::PickResult;

const char* kWho = "policy_node";

// A vector parameter given as "1,0" (roslaunch arguments) or as a YAML list; empty when missing.
std::vector<double> vectorParam(const ros::NodeHandle& pnh, const std::string& key) {
  XmlRpc::XmlRpcValue v;
  std::vector<double> out;
  if (!pnh.getParam(key, v)) return out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::stringstream ss(static_cast<std::string>(v));
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (tok.empty() || *end != '\0')
        throw std::invalid_argument(std::string(kWho) + ": parameter " + pnh.resolveName(key) + ": '" + tok +
                                    "' is not a number (expected e.g. 0.5,0.5)");
      out.push_back(x);
    }
    return out;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return {static_cast<double>(v)};
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return {static_cast<double>(static_cast<int>(v))};
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) out.push_back(static_cast<double>(v[i]));
      else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) out.push_back(static_cast<int>(v[i]));
      else throw std::invalid_argument(std::string(kWho) + ": parameter " + pnh.resolveName(key) + "[" +
                                       std::to_string(i) + "] is not a number");
    }
    return out;
  }
  throw std::invalid_argument(std::string(kWho) + ": parameter " + pnh.resolveName(key) +
                              " is neither a list of numbers nor a string like 0.5,0.5");
}

class PolicyNode {
 public:
  PolicyNode(ros::NodeHandle& pnh) : pnh_(pnh) {
    std::string problem, run, ns = "/robot";
    pgmorl::readParam(pnh, "problem", problem, true, kWho);
    pgmorl::readParam(pnh, "run", run, true, kWho);
    pgmorl::readParam(pnh, "robot_namespace", ns, false, kWho);
    pgmorl::readParam(pnh, "match_stamps", match_stamps_, false, kWho);
    PickRequest first;
    pgmorl::readParam(pnh, "interpolate", first.interpolate, false, kWho);
    pgmorl::readParam(pnh, "blend_across", first.blend_across, false, kWho);
    first.weight = vectorParam(pnh, "weight");
    first.objectives = vectorParam(pnh, "objectives");
    set_ = std::make_unique<pgmorl_evolution::PolicySet>(run, problem);
    const pgmorl_sim::ProblemInfo& info = set_->info();
    period_ = info.dt;
    pgmorl::readParam(pnh, "control_period", period_, false, kWho);
    if (!(period_ > 0.0)) throw std::invalid_argument(std::string(kWho) + ": ~control_period must be > 0");
    if (first.weight.empty() && first.objectives.empty()) first.weight.assign(info.obj_dim, 1.0 / info.obj_dim);
    controller_ = std::make_unique<pgmorl_sim::PolicyController>(info);
    builder_ = std::make_unique<pgmorl_sim::ObservationBuilder>(info.name);
    obs_.resize(info.obs_dim);
    ros::NodeHandle rnh(ns);
    command_pub_ = rnh.advertise<std_msgs::Float64MultiArray>("command", 1);
    active_pub_ = pnh.advertise<pgmorl_msgs::ActivePolicy>("active", 1, true);
    missed_pub_ = pnh.advertise<std_msgs::UInt64>("missed_steps", 1, true);
    front_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("front_markers", 1, true);
    const std::vector<double> origin = vectorParam(pnh, "front_origin");
    if (!origin.empty()) {
      if (origin.size() != 3) throw std::invalid_argument(std::string(kWho) + ": ~front_origin needs x,y,z");
      std::copy(origin.begin(), origin.end(), front_origin_);
    }
    pgmorl::readParam(pnh, "frame_id", frame_id_, false, kWho);
    publishMissed();
    std::string why;
    if (!apply(first, &why)) throw std::invalid_argument(std::string(kWho) + ": initial preference refused: " + why);
    ROS_INFO("policy_node: %s, %zu policies from %s (families %s), %s", info.name.c_str(), set_->size(), run.c_str(),
             set_->familiesFromFile() ? "from families.csv" : "computed when first interpolating",
             active_.message.c_str());

    // preference changes on their own queue and thread
    pref_nh_ = ros::NodeHandle(pnh);
    pref_nh_.setCallbackQueue(&pref_queue_);
    service_ = pref_nh_.advertiseService("set_preference", &PolicyNode::onSetPreference, this);
    pgmorl_evolution::PolicyNodeConfig init;
    setConfigWeight(init, first);
    init.interpolate = first.interpolate;
    init.blend_across = first.blend_across;
    reconf_ = std::make_unique<dynamic_reconfigure::Server<pgmorl_evolution::PolicyNodeConfig>>(reconf_mu_, pref_nh_);
    reconf_->updateConfig(init);
    reconf_->setCallback([this](pgmorl_evolution::PolicyNodeConfig& c, uint32_t level) { onReconfigure(c, level); });
    pref_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &pref_queue_);
    pref_spinner_->start();

    rnh_ = rnh;
  }

  // The state topics are subscribed once the robot listens for commands, so that the first command
  // (the answer to a latched first state) is not lost.
  void start() {
    ros::WallRate poll(100.0);
    bool told = false;
    while (ros::ok() && command_pub_.getNumSubscribers() == 0) {
      if (!told) ROS_INFO("policy_node: waiting for a subscriber of %s", command_pub_.getTopic().c_str());
      told = true;
      poll.sleep();
    }
    const auto hints = ros::TransportHints().tcpNoDelay();
    joints_sub_ = rnh_.subscribe("joint_states", 1, &PolicyNode::onJoints, this, hints);
    if (builder_->layout().has_root) odom_sub_ = rnh_.subscribe("odom", 1, &PolicyNode::onOdom, this, hints);
    if (!builder_->layout().extra_fields.empty())
      extra_sub_ = rnh_.subscribe("extra_observation", 1, &PolicyNode::onExtra, this, hints);
  }

 private:
  void setConfigWeight(pgmorl_evolution::PolicyNodeConfig& c, const PickRequest& r) {
    if (r.weight.empty()) return;
    double* w[] = {&c.weight_0, &c.weight_1, &c.weight_2};
    for (std::size_t i = 0; i < 3; ++i) *w[i] = i < r.weight.size() ? r.weight[i] : 0.0;
  }

  // Chooses and activates; false (and the previous policy still active) when refused.
  bool apply(const PickRequest& r, std::string* why) {
    std::lock_guard<std::mutex> lock(apply_mu_);
    const PickResult res = set_->choose(r);
    if (!res.success) {
      *why = res.message;
      return false;
    }
    try {
      controller_->setPolicy(std::make_shared<const pgmorl::ActorPolicy>(res.policy));
    } catch (const std::exception& e) {
      *why = e.what();
      return false;
    }
    pgmorl_msgs::ActivePolicy a;
    a.header.stamp = ros::Time::now();
    a.problem = set_->info().name;
    a.run = set_->run();
    a.chosen_by = r.objectives.empty() ? "weight" : "objectives";
    a.request = r.objectives.empty() ? r.weight : r.objectives;
    a.interpolated = res.interpolated;
    a.between_families = res.between_families;
    a.policy_id = static_cast<uint64_t>(res.policy_id);
    for (int64_t id : res.corner_ids) a.corner_ids.push_back(static_cast<uint64_t>(id));
    a.coefficients = res.coefficients;
    a.corner_families = res.corner_families;
    a.family = -1;
    if (res.interpolated && !res.between_families && !res.corner_families.empty()) a.family = res.corner_families[0];
    a.objectives = res.objectives;
    a.objectives_kind = res.interpolated ? "predicted" : "archived";
    a.step = steps_.load();
    a.message = res.message;
    active_ = a;
    active_pub_.publish(a);
    publishFront();
    return true;
  }

  // RViz: the archive's front beside the robot, min-max normalised to 2 m per objective (objective 0
  // along x, 1 up, 2 along y), the active point (archived or predicted) large and red.
  void publishFront() {
    const auto& entries = set_->manifest().entries;
    const int m = set_->info().obj_dim;
    std::vector<double> lo(m, 1e300), hi(m, -1e300);
    for (const auto& e : entries)
      for (int i = 0; i < m; ++i) {
        lo[i] = std::min(lo[i], e.objectives[i]);
        hi[i] = std::max(hi[i], e.objectives[i]);
      }
    auto place = [&](const std::vector<double>& f) {
      geometry_msgs::Point p;
      double g[3] = {0, 0, 0};
      for (int i = 0; i < m && i < 3; ++i) g[i] = 2.0 * (f[i] - lo[i]) / (hi[i] > lo[i] ? hi[i] - lo[i] : 1.0);
      p.x = front_origin_[0] + g[0];
      p.z = front_origin_[2] + g[1];
      p.y = front_origin_[1] + g[2];
      return p;
    };
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker pts;
    pts.header.frame_id = frame_id_;
    pts.header.stamp = ros::Time::now();
    pts.ns = "front";
    pts.type = visualization_msgs::Marker::SPHERE_LIST;
    pts.pose.orientation.w = 1.0;
    pts.scale.x = pts.scale.y = pts.scale.z = 0.06;
    pts.color.r = 0.4f;
    pts.color.g = 0.6f;
    pts.color.b = 1.0f;
    pts.color.a = 1.0f;
    for (const auto& e : entries) pts.points.push_back(place(e.objectives));
    arr.markers.push_back(pts);
    visualization_msgs::Marker act = pts;
    act.ns = "active";
    act.type = visualization_msgs::Marker::SPHERE;
    act.points.clear();
    act.pose.position = place(active_.objectives);
    act.scale.x = act.scale.y = act.scale.z = 0.15;
    act.color.r = 1.0f;
    act.color.g = 0.2f;
    act.color.b = 0.2f;
    arr.markers.push_back(act);
    visualization_msgs::Marker label = act;
    label.ns = "labels";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position.z += 0.25;
    label.scale.x = label.scale.y = label.scale.z = 0.12;
    label.color.r = label.color.g = label.color.b = 1.0f;
    std::ostringstream t;
    t << (active_.interpolated ? "interpolated" : "policy " + std::to_string(active_.policy_id)) << " (";
    for (int i = 0; i < m; ++i) t << (i ? ", " : "") << static_cast<long long>(std::llround(active_.objectives[i]));
    t << (active_.interpolated ? ") predicted" : ")");
    label.text = t.str();
    arr.markers.push_back(label);
    for (int i = 0; i < m && i < 3; ++i) {  // axis names at the ends of the axes
      visualization_msgs::Marker ax = label;
      ax.id = 1 + i;
      std::vector<double> f = lo;
      f[i] = hi[i];
      ax.pose.position = place(f);
      ax.text = set_->info().objective_names[i];
      ax.color.g = ax.color.b = 0.7f;
      arr.markers.push_back(ax);
    }
    front_pub_.publish(arr);
  }

  bool onSetPreference(pgmorl_msgs::SetPreference::Request& req, pgmorl_msgs::SetPreference::Response& res) {
    PickRequest r;
    r.weight = req.weight;
    r.objectives = req.objectives;
    r.interpolate = req.interpolate;
    r.blend_across = req.blend_across;
    r.normalized = req.normalized;
    r.tolerance = req.tolerance > 0.0 ? req.tolerance : 0.05;
    std::string why;
    res.success = apply(r, &why);
    res.message = res.success ? active_.message : why;
    res.active = active_;
    if (!res.success) {
      ROS_ERROR("policy_node: ~set_preference refused: %s; policy %lu keeps driving", why.c_str(),
                static_cast<unsigned long>(active_.policy_id));
    } else {
      ROS_INFO("policy_node: ~set_preference: %s", res.message.c_str());
      if (!r.weight.empty()) {  // keep dynparam's view in step (updateConfig does not call back)
        pgmorl_evolution::PolicyNodeConfig c = last_config_;
        setConfigWeight(c, r);
        c.interpolate = r.interpolate;
        c.blend_across = r.blend_across;
        reconf_->updateConfig(c);
        last_config_ = c;
      }
    }
    return true;
  }

  void onReconfigure(pgmorl_evolution::PolicyNodeConfig& c, uint32_t) {
    if (!configured_) {  // the server's first call repeats the configuration the node started with
      configured_ = true;
      last_config_ = c;
      return;
    }
    PickRequest r;
    const double w[] = {c.weight_0, c.weight_1, c.weight_2};
    r.weight.assign(w, w + set_->info().obj_dim);
    r.interpolate = c.interpolate;
    r.blend_across = c.blend_across;
    std::string why;
    if (apply(r, &why)) {
      ROS_INFO("policy_node: dynamic_reconfigure: %s", active_.message.c_str());
      last_config_ = c;
    } else {
      ROS_ERROR("policy_node: dynamic_reconfigure weight refused: %s; policy %lu keeps driving", why.c_str(),
                static_cast<unsigned long>(active_.policy_id));
    }
  }

  void onJoints(const sensor_msgs::JointState::ConstPtr& m) {
    joints_ = m;
    tryStep();
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    odom_ = m;
    tryStep();
  }
  void onExtra(const pgmorl_msgs::ExtraObservation::ConstPtr& m) {
    extra_ = m;
    tryStep();
  }

  // Acts on the pending joint state once the other parts of its observation are there.
  void tryStep() {
    if (!joints_) return;
    const ros::Time stamp = joints_->header.stamp;
    const auto& layout = builder_->layout();
    if (layout.has_root && (!odom_ || (match_stamps_ && odom_->header.stamp != stamp))) return;
    if (!layout.extra_fields.empty() && (!extra_ || (match_stamps_ && extra_->header.stamp != stamp))) return;
    const sensor_msgs::JointState::ConstPtr js = joints_;
    joints_.reset();
    try {
      pgmorl_sim::setFrom(*builder_, *js, layout.has_root ? odom_.get() : nullptr,
                          layout.extra_fields.empty() ? nullptr : extra_.get());
      builder_->observe(obs_.data());
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(1.0, "policy_node: observation refused: %s; no command for it, the policy stays", e.what());
      return;
    }
    std_msgs::Float64MultiArray cmd;
    cmd.layout.dim.resize(1);
    cmd.layout.dim[0].label = "effort";
    cmd.layout.dim[0].size = static_cast<uint32_t>(set_->info().act_dim);
    cmd.layout.dim[0].stride = cmd.layout.dim[0].size;
    cmd.data.resize(set_->info().act_dim);
    controller_->act(obs_.data(), cmd.data.data());
    command_pub_.publish(cmd);
    ++steps_;
    if (!last_stamp_.isZero() && stamp > last_stamp_) {
      const double gap = (stamp - last_stamp_).toSec() / period_;
      if (gap > 1.5) {
        const uint64_t missed = static_cast<uint64_t>(std::llround(gap)) - 1;
        missed_ += missed;
        ROS_WARN_THROTTLE(1.0, "policy_node: missed %lu control step(s) before the observation of %.3f s (%lu in all)",
                          static_cast<unsigned long>(missed), stamp.toSec(), static_cast<unsigned long>(missed_));
        publishMissed();
      }
    }
    last_stamp_ = stamp;
  }

  void publishMissed() {
    std_msgs::UInt64 m;
    m.data = missed_;
    missed_pub_.publish(m);
  }

  ros::NodeHandle pnh_, rnh_, pref_nh_;
  ros::CallbackQueue pref_queue_;
  std::unique_ptr<ros::AsyncSpinner> pref_spinner_;
  std::unique_ptr<pgmorl_evolution::PolicySet> set_;
  std::unique_ptr<pgmorl_sim::PolicyController> controller_;
  std::unique_ptr<pgmorl_sim::ObservationBuilder> builder_;
  std::mutex apply_mu_;
  pgmorl_msgs::ActivePolicy active_;
  boost::recursive_mutex reconf_mu_;
  std::unique_ptr<dynamic_reconfigure::Server<pgmorl_evolution::PolicyNodeConfig>> reconf_;
  pgmorl_evolution::PolicyNodeConfig last_config_;
  bool configured_ = false, match_stamps_ = false;
  double period_ = 0.0;
  ros::Publisher command_pub_, active_pub_, missed_pub_, front_pub_;
  double front_origin_[3] = {0.0, 2.0, 0.0};
  std::string frame_id_ = "world";
  ros::Subscriber joints_sub_, odom_sub_, extra_sub_;
  ros::ServiceServer service_;
  sensor_msgs::JointState::ConstPtr joints_;
  nav_msgs::Odometry::ConstPtr odom_;
  pgmorl_msgs::ExtraObservation::ConstPtr extra_;
  std::vector<double> obs_;
  std::atomic<uint64_t> steps_{0};
  uint64_t missed_ = 0;
  ros::Time last_stamp_;
};

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "policy_node");
  ros::NodeHandle pnh("~");
  try {
    pgmorl_sim::installMujocoHandlers();
    PolicyNode node(pnh);
    node.start();
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 2;
  }
  return 0;
}
