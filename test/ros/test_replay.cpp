// rostest (replay.test): writes a bag of two ParetoFronts with the C++ rosbag API, runs
// `roslaunch pgmorl replay.launch bag:=...` (rosbag play + front_markers) against this test's
// master and checks that the markers of both fronts arrive with the bag's objectives.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "pgmorl_msgs/ParetoFront.h"

namespace {

std::mutex mu;
std::vector<visualization_msgs::MarkerArray> got;

void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mu);
  got.push_back(*msg);
}

pgmorl_msgs::ParetoFront front(uint32_t generation, const std::vector<std::vector<double>>& obj) {
  pgmorl_msgs::ParetoFront f;
  f.generation = generation;
  f.num_generations = 1;
  f.problem = "MO-Hopper-v2";
  f.algorithm = "pgmorl";
  f.objective_names = {"running speed", "jumping height"};
  for (size_t k = 0; k < obj.size(); ++k) {
    pgmorl_msgs::ObjectiveVector p;
    p.policy_id = k;
    p.objectives = obj[k];
    p.weight = {0.5, 0.5};
    p.generation = generation;
    f.points.push_back(p);
  }
  f.reference_point = {0.0, 0.0};
  return f;
}

TEST(Replay, BagThroughReplayLaunch) {
  const std::vector<std::vector<double>> g0 = {{100.0, 2000.0}, {900.0, 300.0}};
  const std::vector<std::vector<double>> g1 = {{150.0, 2500.0}, {600.0, 1500.0}, {1000.0, 400.0}};
  char dir[] = "/tmp/pgmorl_replay_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/run.bag";
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Write);
    auto f0 = front(0, g0), f1 = front(1, g1);
    f0.header.stamp = ros::Time(1000.0);
    f1.header.stamp = ros::Time(1000.5);
    bag.write("/pgmorl/pareto_front", f0.header.stamp, f0);
    bag.write("/pgmorl/pareto_front", f1.header.stamp, f1);
    bag.close();
  }
  ros::NodeHandle nh;
  ros::Subscriber sub = nh.subscribe("/pgmorl/pareto_front_markers", 10, onMarkers);

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    const std::string arg = "bag:=" + path;
    execlp("roslaunch", "roslaunch", "pgmorl", "replay.launch", arg.c_str(), "scale:=1.0", "delay:=0.5",
           static_cast<char*>(nullptr));
    std::perror("execlp roslaunch");
    _exit(127);
  }
  bool done = false;
  for (int i = 0; i < 3000 && !done; ++i) {  // 30 s
    ros::Duration(0.01).sleep();
    std::lock_guard<std::mutex> lk(mu);
    for (const auto& a : got)
      for (const auto& mk : a.markers)
        if (mk.ns == "points" && mk.points.size() == g1.size()) done = true;
  }
  kill(-pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(done) << "markers of the second front did not arrive within 30 s";

  std::lock_guard<std::mutex> lk(mu);
  // front 0 then front 1, in bag order, each with the bag's objectives (scale 1)
  std::vector<const visualization_msgs::Marker*> pts;
  for (const auto& a : got)
    for (const auto& mk : a.markers)
      if (mk.ns == "points") pts.push_back(&mk);
  ASSERT_EQ(pts.size(), 2u);
  ASSERT_EQ(pts[0]->points.size(), g0.size());
  for (size_t k = 0; k < g0.size(); ++k) {
    EXPECT_DOUBLE_EQ(pts[0]->points[k].x, g0[k][0]);
    EXPECT_DOUBLE_EQ(pts[0]->points[k].y, g0[k][1]);
  }
  for (size_t k = 0; k < g1.size(); ++k) {
    EXPECT_DOUBLE_EQ(pts[1]->points[k].x, g1[k][0]);
    EXPECT_DOUBLE_EQ(pts[1]->points[k].y, g1[k][1]);
  }
  std::remove(path.c_str());
  rmdir(dir);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_replay");
  ros::NodeHandle keep;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
