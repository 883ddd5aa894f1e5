// front_markers: turns the latched /pgmorl/pareto_front (pgmorl_msgs/ParetoFront) into a latched
// visualization_msgs/MarkerArray on /pgmorl/pareto_front_markers for RViz, live or from a replayed bag.
// Layout of each published array (ids fixed, so RViz replaces the previous front):
//   [0] DELETEALL, [1] ns "points" SPHERE_LIST (point k at scale * objectives, z = 0 for m = 2,
//   colour from the point's generation), [2] ns "axes" LINE_LIST (one axis per objective from the
//   origin), [3..3+m) ns "labels" TEXT_VIEW_FACING objective names at the axis ends, [3+m] ns "title".
// Parameters: ~scale (0.001) [m per objective unit], ~point_size (0 = 2% of the largest axis) [m],
// ~frame_id ("pgmorl_front"), ~input (/pgmorl/pareto_front), ~output (/pgmorl/pareto_front_markers).
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pgmorl/ros/params.h"
#include "pgmorl_msgs/ParetoFront.h"

namespace {

// Colour of generation g out of n (0 = warm-up): blue (early) through green to red (late).
std_msgs::ColorRGBA generationColour(uint32_t g, uint32_t n) {
  const double t = n > 0 ? std::min(1.0, static_cast<double>(g) / n) : 0.0;
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(std::clamp(2.0 * t - 1.0, 0.0, 1.0));
  c.g = static_cast<float>(1.0 - std::fabs(2.0 * t - 1.0));
  c.b = static_cast<float>(std::clamp(1.0 - 2.0 * t, 0.0, 1.0));
  c.a = 1.0f;
  return c;
}

class FrontMarkers {
 public:
  explicit FrontMarkers(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    // a value of the wrong type is refused, not replaced by the default
    const std::string who = "front_markers";
    pgmorl::readParam(pnh, "scale", scale_, false, who);
    pgmorl::readParam(pnh, "point_size", point_size_, false, who);
    pgmorl::readParam(pnh, "frame_id", frame_id_, false, who);
    std::string input = "/pgmorl/pareto_front", output = "/pgmorl/pareto_front_markers";
    pgmorl::readParam(pnh, "input", input, false, who);
    pgmorl::readParam(pnh, "output", output, false, who);
    if (!(scale_ > 0.0) || !std::isfinite(scale_))
      throw std::invalid_argument("FrontMarkers: ~scale must be a positive number, got " + std::to_string(scale_));
    if (!(point_size_ >= 0.0) || !std::isfinite(point_size_))
      throw std::invalid_argument("FrontMarkers: ~point_size must be >= 0, got " + std::to_string(point_size_));
    pub_ = nh.advertise<visualization_msgs::MarkerArray>(output, 1, true);
    sub_ = nh.subscribe(input, 10, &FrontMarkers::onFront, this, ros::TransportHints().tcpNoDelay());
  }

 private:
  visualization_msgs::Marker base(const std::string& ns, int id, int type, const ros::Time& stamp) const {
    visualization_msgs::Marker mk;
    mk.header.frame_id = frame_id_;
    mk.header.stamp = stamp;
    mk.ns = ns;
    mk.id = id;
    mk.type = type;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.orientation.w = 1.0;
    mk.color.a = 1.0f;
    return mk;
  }

  void onFront(const pgmorl_msgs::ParetoFront::ConstPtr& front) {
    const size_t m = front->objective_names.size();
    if (m < 2 || m > 3) {
      ROS_WARN("front_markers: front of %s has %zu objectives; only 2 or 3 can be drawn", front->problem.c_str(), m);
      return;
    }
    for (const auto& p : front->points) {
      if (p.objectives.size() != m) {
        ROS_WARN("front_markers: point %lu has %zu objectives but the front names %zu; front skipped",
                 static_cast<unsigned long>(p.policy_id), p.objectives.size(), m);
        return;
      }
    }
    const ros::Time stamp = front->header.stamp.isZero() ? ros::Time::now() : front->header.stamp;
    // axis lengths: the largest scaled objective per axis (at least 1 point size away from 0)
    double axis[3] = {0.0, 0.0, 0.0};
    for (const auto& p : front->points)
      for (size_t i = 0; i < m; ++i) axis[i] = std::max(axis[i], scale_ * p.objectives[i]);
    double longest = std::max({axis[0], axis[1], axis[2], 1e-3});
    const double size = point_size_ > 0.0 ? point_size_ : 0.02 * longest;
    for (size_t i = 0; i < m; ++i) axis[i] = std::max(axis[i] * 1.1, 5.0 * size);

    visualization_msgs::MarkerArray out;
    visualization_msgs::Marker clear;
    clear.header.frame_id = frame_id_;
    clear.header.stamp = stamp;
    clear.action = visualization_msgs::Marker::DELETEALL;
    out.markers.push_back(clear);

    auto pts = base("points", 0, visualization_msgs::Marker::SPHERE_LIST, stamp);
    pts.scale.x = pts.scale.y = pts.scale.z = size;
    pts.color = generationColour(front->generation, front->num_generations);
    for (const auto& p : front->points) {
      geometry_msgs::Point q;
      q.x = scale_ * p.objectives[0];
      q.y = scale_ * p.objectives[1];
      q.z = m == 3 ? scale_ * p.objectives[2] : 0.0;
      pts.points.push_back(q);
      pts.colors.push_back(generationColour(p.generation, front->num_generations));
    }
    out.markers.push_back(pts);

    auto axes = base("axes", 0, visualization_msgs::Marker::LINE_LIST, stamp);
    axes.scale.x = 0.2 * size;
    axes.color.r = axes.color.g = axes.color.b = 0.6f;
    for (size_t i = 0; i < m; ++i) {
      geometry_msgs::Point a, b;
      (i == 0 ? b.x : i == 1 ? b.y : b.z) = axis[i];
      axes.points.push_back(a);
      axes.points.push_back(b);
    }
    out.markers.push_back(axes);

    for (size_t i = 0; i < m; ++i) {
      auto t = base("labels", static_cast<int>(i), visualization_msgs::Marker::TEXT_VIEW_FACING, stamp);
      (i == 0 ? t.pose.position.x : i == 1 ? t.pose.position.y : t.pose.position.z) = axis[i] + 2.0 * size;
      t.scale.z = 2.0 * size;
      t.color.r = t.color.g = t.color.b = 1.0f;
      t.text = front->objective_names[i];
      out.markers.push_back(t);
    }

    auto title = base("title", 0, visualization_msgs::Marker::TEXT_VIEW_FACING, stamp);
    title.pose.position.z = (m == 3 ? axis[2] : 0.0) + 6.0 * size;
    title.pose.position.x = 0.5 * axis[0];
    title.pose.position.y = 0.5 * axis[1];
    title.scale.z = 2.5 * size;
    title.color.r = title.color.g = title.color.b = 1.0f;
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%s %s  generation %u/%u  %zu points  HV %.4g", front->problem.c_str(),
                  front->algorithm.c_str(), front->generation, front->num_generations, front->points.size(),
                  front->hypervolume);
    title.text = buf;
    out.markers.push_back(title);

    pub_.publish(out);
    ROS_DEBUG("front_markers: generation %u, %zu points", front->generation, front->points.size());
  }

  double scale_ = 0.001, point_size_ = 0.0;
  std::string frame_id_ = "pgmorl_front";
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "front_markers");
  ros::NodeHandle nh, pnh("~");
  try {
    FrontMarkers node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 2;
  }
  return 0;
}
