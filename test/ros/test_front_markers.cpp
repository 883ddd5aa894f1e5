// rostest (front_markers.test): publishes ParetoFronts and checks the markers of front_markers
// against the fronts themselves: count and layout, positions = scale * objectives, one colour
// per generation, labels = objective names, a 2-objective front replacing a 3-objective one; the
// binary with parameters of the wrong type or out of range ends with a message naming the key.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pgmorl/test_support/run_command.h"
#include "pgmorl_msgs/ParetoFront.h"

namespace {

constexpr double kScale = 0.01;  // front_markers.test sets ~scale to this

std::mutex mu;
visualization_msgs::MarkerArray last;
int received = 0;

void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mu);
  last = *msg;
  ++received;
}

// Waits until `count` arrays have arrived (10 s).
bool waitFor(int count) {
  for (int i = 0; i < 1000 && ros::ok(); ++i) {
    {
      std::lock_guard<std::mutex> lk(mu);
      if (received >= count) return true;
    }
    ros::Duration(0.01).sleep();
  }
  return false;
}

pgmorl_msgs::ParetoFront makeFront(const std::vector<std::vector<double>>& obj, const std::vector<uint32_t>& gen,
                                   uint32_t generation, const std::vector<std::string>& names) {
  pgmorl_msgs::ParetoFront f;
  f.header.stamp = ros::Time::now();
  f.generation = generation;
  f.num_generations = 4;
  f.problem = names.size() == 3 ? "MO-Hopper-v3" : "MO-Hopper-v2";
  f.algorithm = "pgmorl";
  f.objective_names = names;
  for (size_t k = 0; k < obj.size(); ++k) {
    pgmorl_msgs::ObjectiveVector p;
    p.policy_id = 100 + k;
    p.objectives = obj[k];
    p.weight.assign(names.size(), 1.0 / names.size());
    p.generation = gen[k];
    f.points.push_back(p);
  }
  f.hypervolume = 1.0;
  f.reference_point.assign(names.size(), 0.0);
  return f;
}

const visualization_msgs::Marker* find(const visualization_msgs::MarkerArray& a, const std::string& ns, int id) {
  for (const auto& mk : a.markers)
    if (mk.ns == ns && mk.id == id && mk.action == visualization_msgs::Marker::ADD) return &mk;
  return nullptr;
}

TEST(FrontMarkers, ThreeObjectivesThenTwo) {
  ros::NodeHandle nh;
  ros::Subscriber sub = nh.subscribe("/pgmorl/pareto_front_markers", 10, onMarkers);
  ros::Publisher pub = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);

  const std::vector<std::vector<double>> obj3 = {
      {100.0, 900.0, 50.0}, {400.0, 700.0, 20.0}, {800.0, 300.0, 70.0}, {1200.0, 100.0, 10.0}, {600.0, 600.0, 60.0}};
  const std::vector<uint32_t> gen3 = {0, 1, 1, 3, 4};
  const std::vector<std::string> names3 = {"running speed", "jumping height", "energy efficiency"};
  pub.publish(makeFront(obj3, gen3, 4, names3));
  ASSERT_TRUE(waitFor(1)) << "no MarkerArray on /pgmorl/pareto_front_markers within 10 s";
  visualization_msgs::MarkerArray a;
  {
    std::lock_guard<std::mutex> lk(mu);
    a = last;
  }
  // DELETEALL, points, axes, 3 labels, title
  ASSERT_EQ(a.markers.size(), 7u);
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const auto* pts = find(a, "points", 0);
  ASSERT_NE(pts, nullptr);
  EXPECT_EQ(pts->type, visualization_msgs::Marker::SPHERE_LIST);
  ASSERT_EQ(pts->points.size(), obj3.size());
  ASSERT_EQ(pts->colors.size(), obj3.size());
  for (size_t k = 0; k < obj3.size(); ++k) {
    EXPECT_NEAR(pts->points[k].x, kScale * obj3[k][0], 1e-12) << "point " << k;
    EXPECT_NEAR(pts->points[k].y, kScale * obj3[k][1], 1e-12) << "point " << k;
    EXPECT_NEAR(pts->points[k].z, kScale * obj3[k][2], 1e-12) << "point " << k;
  }
  // same generation -> same colour; different generation -> different colour
  auto rgb = [&](size_t k) { return std::make_tuple(pts->colors[k].r, pts->colors[k].g, pts->colors[k].b); };
  EXPECT_EQ(rgb(1), rgb(2));
  for (size_t i = 0; i < obj3.size(); ++i)
    for (size_t j = 0; j < obj3.size(); ++j)
      if (gen3[i] != gen3[j]) {
        EXPECT_NE(rgb(i), rgb(j)) << "points " << i << " and " << j;
      }
  for (int i = 0; i < 3; ++i) {
    const auto* t = find(a, "labels", i);
    ASSERT_NE(t, nullptr) << "label " << i;
    EXPECT_EQ(t->text, names3[i]);
    EXPECT_EQ(t->type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  }
  const auto* axes = find(a, "axes", 0);
  ASSERT_NE(axes, nullptr);
  ASSERT_EQ(axes->points.size(), 6u);  // 3 axes, 2 end points each
  EXPECT_GE(axes->points[1].x, kScale * 1200.0);  // x axis covers the largest speed
  EXPECT_GE(axes->points[3].y, kScale * 900.0);
  EXPECT_GE(axes->points[5].z, kScale * 70.0);
  const auto* title = find(a, "title", 0);
  ASSERT_NE(title, nullptr);
  EXPECT_NE(title->text.find("generation 4/4"), std::string::npos) << title->text;

  // a 2-objective front: z = 0, two labels; the DELETEALL clears the third label of before
  const std::vector<std::vector<double>> obj2 = {{10.0, 30.0}, {20.0, 10.0}};
  pub.publish(makeFront(obj2, {2, 2}, 2, {"speed", "height"}));
  ASSERT_TRUE(waitFor(2));
  {
    std::lock_guard<std::mutex> lk(mu);
    a = last;
  }
  ASSERT_EQ(a.markers.size(), 6u);
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETEALL);
  pts = find(a, "points", 0);
  ASSERT_NE(pts, nullptr);
  ASSERT_EQ(pts->points.size(), 2u);
  EXPECT_NEAR(pts->points[1].x, kScale * 20.0, 1e-12);
  EXPECT_NEAR(pts->points[1].y, kScale * 10.0, 1e-12);
  EXPECT_EQ(pts->points[1].z, 0.0);
  EXPECT_EQ(find(a, "labels", 2), nullptr);
  EXPECT_EQ(find(a, "labels", 1)->text, "height");
}

}  // namespace

TEST(FrontMarkers, BadParametersEndTheNodeWithAMessage) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"_scale:=big", {"/fm_bad_0/scale", "not a number", "big"}},
      {"_scale:=0", {"~scale must be a positive number"}},
      {"_point_size:=true", {"/fm_bad_2/point_size", "not a number"}},
      {"_frame_id:=5", {"/fm_bad_3/frame_id", "not a string"}},
      {"_input:=3.5", {"/fm_bad_4/input", "not a string"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto r = pgmorl::test_support::runCommand("timeout 30 " + std::string(PGMORL_FRONT_MARKERS) +
                                                    " __name:=fm_bad_" + std::to_string(i) + " " + cases[i].first);
    SCOPED_TRACE(cases[i].first + "\n" + r.output);
    EXPECT_EQ(r.status, 2);
    for (const auto& part : cases[i].second) EXPECT_NE(r.output.find(part), std::string::npos) << part;
    EXPECT_EQ(r.output.find("terminate called"), std::string::npos);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_front_markers");
  ros::NodeHandle keep;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
