#pragma once
// The robot's standard messages <-> robot_io.h's plain types (header-only; robot_sim, policy_node,
// robot_markers and the latency bench share them, so every side reads a field as the other wrote it).
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>

#include <string>
#include <vector>

#include "pgmorl_msgs/ExtraObservation.h"
#include "pgmorl_sim/robot_io.h"

namespace pgmorl_sim {

// Pose in the odometry frame, twist in the child (root body) frame; orientation (w, x, y, z) <-> msg.
inline void toMsg(const RootState& r, nav_msgs::Odometry& o) {
  o.pose.pose.position.x = r.position[0];
  o.pose.pose.position.y = r.position[1];
  o.pose.pose.position.z = r.position[2];
  o.pose.pose.orientation.w = r.quat[0];
  o.pose.pose.orientation.x = r.quat[1];
  o.pose.pose.orientation.y = r.quat[2];
  o.pose.pose.orientation.z = r.quat[3];
  o.twist.twist.linear.x = r.linear[0];
  o.twist.twist.linear.y = r.linear[1];
  o.twist.twist.linear.z = r.linear[2];
  o.twist.twist.angular.x = r.angular[0];
  o.twist.twist.angular.y = r.angular[1];
  o.twist.twist.angular.z = r.angular[2];
}

inline RootState fromMsg(const nav_msgs::Odometry& o) {
  RootState r;
  const auto& p = o.pose.pose;
  const auto& t = o.twist.twist;
  const double v[] = {p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x, p.orientation.y,
                      p.orientation.z, t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  std::copy(v, v + 3, r.position);
  std::copy(v + 3, v + 7, r.quat);
  std::copy(v + 7, v + 10, r.linear);
  std::copy(v + 10, v + 13, r.angular);
  return r;
}

// The extra fields of the layout, each whole, in layout order.
inline void toMsg(const RobotLayout& l, const std::vector<std::vector<double>>& fields, pgmorl_msgs::ExtraObservation& e) {
  e.fields = l.extra_fields;
  e.sizes.clear();
  e.data.clear();
  for (const auto& f : fields) {
    e.sizes.push_back(static_cast<uint32_t>(f.size()));
    e.data.insert(e.data.end(), f.begin(), f.end());
  }
}

// Builds the observation parts of one instant from the messages (either of the last two may be null
// where the problem needs none). Throws std::invalid_argument from the builder's checks.
inline void setFrom(ObservationBuilder& b, const sensor_msgs::JointState& js, const nav_msgs::Odometry* odom,
                    const pgmorl_msgs::ExtraObservation* extra) {
  b.setJoints(js.name, js.position, js.velocity);
  if (odom) b.setRoot(fromMsg(*odom));
  if (extra) b.setExtras(extra->fields, std::vector<unsigned>(extra->sizes.begin(), extra->sizes.end()), extra->data);
}

}  // namespace pgmorl_sim
