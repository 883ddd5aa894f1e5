// robot_markers: the robot drawn for RViz from its standard topics alone (so it works for a real
// robot as for robot_sim): /robot/joint_states (+ /robot/odom for a free root) placed on the
// problem's MuJoCo model by forward kinematics, each geom one marker (box, sphere, ellipsoid,
// cylinder; a capsule as a cylinder with two spheres; the floor plane as a thin box), published as a
// visualization_msgs/MarkerArray on /robot/markers in ~frame_id (world), at most ~rate (30) per s.
// Parameters: ~problem (required), ~robot_namespace (/robot), ~frame_id (world), ~rate (30 Hz).
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>
#include <memory>
#include <string>

#include "pgmorl/ros/params.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/robot_msgs.h"

namespace {

visualization_msgs::Marker shape(const pgmorl_sim::GeomPose& g, const std::string& frame, int id) {
  visualization_msgs::Marker k;
  k.header.frame_id = frame;
  k.ns = "geoms";
  k.id = id;
  k.action = visualization_msgs::Marker::ADD;
  k.pose.position.x = g.pos[0];
  k.pose.position.y = g.pos[1];
  k.pose.position.z = g.pos[2];
  k.pose.orientation.w = g.quat[0];
  k.pose.orientation.x = g.quat[1];
  k.pose.orientation.y = g.quat[2];
  k.pose.orientation.z = g.quat[3];
  k.color.r = g.rgba[0];
  k.color.g = g.rgba[1];
  k.color.b = g.rgba[2];
  k.color.a = g.rgba[3] > 0.0f ? g.rgba[3] : 1.0f;
  switch (g.type) {
    case mjGEOM_PLANE:  // MuJoCo's size is half extents; 0 means infinite, drawn 20 m wide
      k.type = visualization_msgs::Marker::CUBE;
      k.scale.x = g.size[0] > 0 ? 2 * g.size[0] : 20.0;
      k.scale.y = g.size[1] > 0 ? 2 * g.size[1] : 20.0;
      k.scale.z = 0.002;
      k.color.a = 0.3f;
      break;
    case mjGEOM_SPHERE:
      k.type = visualization_msgs::Marker::SPHERE;
      k.scale.x = k.scale.y = k.scale.z = 2 * g.size[0];
      break;
    case mjGEOM_ELLIPSOID:
      k.type = visualization_msgs::Marker::SPHERE;
      k.scale.x = 2 * g.size[0];
      k.scale.y = 2 * g.size[1];
      k.scale.z = 2 * g.size[2];
      break;
    case mjGEOM_CAPSULE:
    case mjGEOM_CYLINDER:  // both along the geom's z axis, as RViz's cylinder
      k.type = visualization_msgs::Marker::CYLINDER;
      k.scale.x = k.scale.y = 2 * g.size[0];
      k.scale.z = 2 * g.size[1];
      break;
    case mjGEOM_BOX:
      k.type = visualization_msgs::Marker::CUBE;
      k.scale.x = 2 * g.size[0];
      k.scale.y = 2 * g.size[1];
      k.scale.z = 2 * g.size[2];
      break;
    default:
      k.action = visualization_msgs::Marker::DELETE;  // meshes and height fields are not drawn
  }
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "robot_markers");
  ros::NodeHandle pnh("~");
  try {
    const std::string who = "robot_markers";
    std::string problem, ns = "/robot", frame = "world";
    double rate = 30.0;
    pgmorl::readParam(pnh, "problem", problem, true, who);
    pgmorl::readParam(pnh, "robot_namespace", ns, false, who);
    pgmorl::readParam(pnh, "frame_id", frame, false, who);
    pgmorl::readParam(pnh, "rate", rate, false, who);
    if (!(rate > 0.0)) throw std::invalid_argument(who + ": ~rate must be > 0");
    pgmorl_sim::installMujocoHandlers();
    const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
    const auto model = pgmorl_sim::loadModel(info);
    std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(model.get()), mj_deleteData);
    pgmorl_sim::ObservationBuilder state(info.name, model);
    ros::NodeHandle rnh(ns);
    ros::Publisher pub = rnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
    ros::WallTime last;
    auto draw = [&]() {
      const ros::WallTime now = ros::WallTime::now();
      if ((now - last).toSec() < 1.0 / rate) return;
      last = now;
      visualization_msgs::MarkerArray a;
      const auto poses = pgmorl_sim::geomPoses(model.get(), data.get(), state.qpos());
      for (size_t g = 0; g < poses.size(); ++g) {
        a.markers.push_back(shape(poses[g], frame, static_cast<int>(g)));
        if (poses[g].type == mjGEOM_CAPSULE) {  // the caps
          for (int end = 0; end < 2; ++end) {
            visualization_msgs::Marker cap = a.markers.back();
            cap.ns = "caps";
            cap.id = static_cast<int>(2 * g) + end;
            cap.type = visualization_msgs::Marker::SPHERE;
            cap.scale.x = cap.scale.y = cap.scale.z = 2 * poses[g].size[0];
            double R[9], z[3];
            mju_quat2Mat(R, poses[g].quat);
            for (int i = 0; i < 3; ++i) z[i] = R[3 * i + 2] * poses[g].size[1] * (end ? 1.0 : -1.0);
            cap.pose.position.x += z[0];
            cap.pose.position.y += z[1];
            cap.pose.position.z += z[2];
            a.markers.push_back(cap);
          }
        }
      }
      pub.publish(a);
    };
    ros::Subscriber js = rnh.subscribe<sensor_msgs::JointState>("joint_states", 1,
        [&](const sensor_msgs::JointState::ConstPtr& m) {
          try {
            state.setJoints(m->name, m->position, m->velocity);
            draw();
          } catch (const std::exception& e) {
            ROS_ERROR_THROTTLE(1.0, "robot_markers: %s", e.what());
          }
        });
    ros::Subscriber od;
    if (state.layout().has_root)
      od = rnh.subscribe<nav_msgs::Odometry>("odom", 1, [&](const nav_msgs::Odometry::ConstPtr& m) {
        pgmorl_sim::RootState r = pgmorl_sim::fromMsg(*m);
        std::fill(r.linear, r.linear + 3, 0.0);  // drawing needs the pose only
        std::fill(r.angular, r.angular + 3, 0.0);
        try {
          state.setRoot(r);
        } catch (const std::exception& e) {
          ROS_ERROR_THROTTLE(1.0, "robot_markers: %s", e.what());
        }
      });
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
