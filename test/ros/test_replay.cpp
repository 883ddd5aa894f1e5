// rostest (replay.test): writes a bag of two ParetoFronts with the C++ rosbag API, runs
// `roslaunch pgmorl replay.launch bag:=...` (rosbag play + front_markers) against this test's
// master and checks that the markers of both fronts arrive with the bag's objectives.
// Second case: a real `rosbag record` of published fronts is SIGKILLed mid-recording; the replay
// tool (scripts/pgmorl_plot_bag.py) must recover the unindexed bag it leaves, with a message, and
// every recovered front must be one of the published ones, in order.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <signal.h>
#include <std_msgs/Empty.h>
#include <sys/wait.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <rosbag/view.h>

#include "pgmorl_msgs/ParetoFront.h"

#ifndef PGMORL_PLOT_BAG
#error "PGMORL_PLOT_BAG (path of scripts/pgmorl_plot_bag.py) must be defined"
#endif

namespace {

std::mutex mu;
std::vector<visualization_msgs::MarkerArray> got;

void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mu);
  got.push_back(*msg);
}

void onGate(const std_msgs::Empty::ConstPtr&) {}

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
  // A topic of the bag that only this test subscribes to, and only once front_markers' markers
  // reach it: with wait_for_subscribers rosbag play starts no sooner, so neither front is published
  // before this test can receive its markers, however long the graph takes to connect.
  const std::string gate = "/test_replay/gate";
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Write);
    bag.write(gate, ros::Time(999.0), std_msgs::Empty());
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
    // the bag plays only once front_markers and this test's gate subscribe (no race with start-up)
    execlp("roslaunch", "roslaunch", "pgmorl", "replay.launch", arg.c_str(), "scale:=1.0", "delay:=1.0",
           "wait_for_subscribers:=true", static_cast<char*>(nullptr));
    std::perror("execlp roslaunch");
    _exit(127);
  }
  ros::Subscriber gate_sub;
  bool done = false;
  for (int i = 0; i < 6000 && !done; ++i) {  // 60 s, a bound on a hang only
    ros::WallDuration(0.01).sleep();
    if (!gate_sub && sub.getNumPublishers() > 0)
      gate_sub = nh.subscribe(gate, 1, onGate);
    std::lock_guard<std::mutex> lk(mu);
    for (const auto& a : got)
      for (const auto& mk : a.markers)
        if (mk.ns == "points" && mk.points.size() == g1.size()) done = true;
  }
  kill(-pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(done) << "markers of the second front did not arrive within 60 s";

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

TEST(Replay, KilledRecorderBagIsRecovered) {
  char dir[] = "/tmp/pgmorl_killed_bag_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string bag_path = std::string(dir) + "/run.bag";
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 20);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    // 1 KB chunks: every front closes a chunk, so data reaches the file while recording
    execl("/usr/lib/rosbag/record", "record", "-O", bag_path.c_str(), "--chunksize=1", "/pgmorl/pareto_front",
          "__name:=killed_recorder", static_cast<char*>(nullptr));
    std::perror("execl /usr/lib/rosbag/record");
    _exit(127);
  }
  for (int i = 0; i < 2000 && pub.getNumSubscribers() == 0; ++i) ros::Duration(0.01).sleep();
  ASSERT_GT(pub.getNumSubscribers(), 0u) << "rosbag record did not subscribe within 20 s";
  // 6 fronts of 300 points each (~20 KB per message, larger than stdio's buffer)
  std::vector<pgmorl_msgs::ParetoFront> sent;
  for (uint32_t g = 0; g < 6; ++g) {
    std::vector<std::vector<double>> pts;
    for (int k = 0; k < 300; ++k) pts.push_back({10.0 * k + g + 0.25, 3000.0 - 10.0 * k + g * 0.5});
    pgmorl_msgs::ParetoFront f = front(g, pts);
    f.header.stamp = ros::Time::now();
    pub.publish(f);
    sent.push_back(f);
    ros::Duration(0.2).sleep();
  }
  // the recorder has written at least the first front's chunk once the file holds its 4 KiB header
  // and more than two fronts (chunks are written in order, and each is one front and ~100 bytes of
  // records); waiting for that, not for a guessed delay
  const uint64_t front_bytes = ros::serialization::serializationLength(sent[0]);
  const std::string active = bag_path + ".active";
  bool written = false;
  for (int i = 0; i < 6000 && !written; ++i) {  // 60 s, a bound on a hang only
    struct stat grown;
    written = stat(active.c_str(), &grown) == 0 && static_cast<uint64_t>(grown.st_size) >= 4096 + 2 * front_bytes;
    if (!written) ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(written) << active << " did not grow past two fronts";
  ASSERT_EQ(kill(-pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the recorder should have died by SIGKILL";
  struct stat st;
  ASSERT_EQ(stat((bag_path + ".active").c_str(), &st), 0) << "a killed recording leaves run.bag.active";
  ASSERT_NE(stat(bag_path.c_str(), &st), 0) << "run.bag must not exist: the recording never closed";
  {  // independent check: the C++ reader refuses the unindexed file
    rosbag::Bag b;
    EXPECT_THROW(b.open(bag_path + ".active", rosbag::bagmode::Read), rosbag::BagException);
  }
  const std::string out = std::string(dir) + "/out", log = std::string(dir) + "/plot.log";
  const std::string cmd = std::string("/usr/bin/python3 ") + PGMORL_PLOT_BAG + " " + bag_path + " -o " + out + " > " +
                          log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << ss.str();
  EXPECT_NE(ss.str().find("unindexed"), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("reindex"), std::string::npos) << ss.str();
  // what was recovered: a non-empty prefix of what was published, each front intact
  rosbag::Bag fixed;
  ASSERT_NO_THROW(fixed.open(out + "/run.reindexed.bag", rosbag::bagmode::Read)) << ss.str();
  rosbag::View view(fixed);
  size_t n = 0;
  for (const rosbag::MessageInstance& m : view) {
    auto f = m.instantiate<pgmorl_msgs::ParetoFront>();
    ASSERT_TRUE(f);
    ASSERT_LT(n, sent.size());
    EXPECT_EQ(f->generation, sent[n].generation);
    ASSERT_EQ(f->points.size(), sent[n].points.size());
    for (size_t k = 0; k < f->points.size(); ++k) EXPECT_EQ(f->points[k].objectives, sent[n].points[k].objectives);
    ++n;
  }
  EXPECT_GE(n, 1u) << "nothing of the killed recording was recovered";
  std::printf("killed recorder: %zu of %zu fronts recovered\n", n, sent.size());
  // the CSV of every point has one row per recovered point (+ header)
  std::ifstream csv(out + "/points.csv");
  size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1 + 300 * n);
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
