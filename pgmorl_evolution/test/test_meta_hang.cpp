// rostest client of meta_hang.test: learner_1, a real learner_node process started here, is
// stopped (SIGSTOP) at its first feedback, so it hangs while connected. meta_node must report it
// lost for "no feedback" within seconds (the hang deadline from the measured gaps, hang_floor 1 s,
// far below heartbeat_timeout = 600 s) and finish on learner_0 with the same adapted policies,
// front and meta-policy as the in-process run of the settings. The lost learner's new client
// cannot finish its handshake with a stopped process, so learner_1 is not connected again and gets
// no second task (set-aside after repeated losses is the pool's unit test's).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <pgmorl_learner/meta.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/TaskActionFeedback.h>

#include "meta_test_support.h"
#include "pgmorl/test_support/wait_for.h"

namespace
{
namespace fs = std::filesystem;
using pgmorl::test_support::waitFor;

using pgmorl::test_support::readFile;

std::mutex mtx;
std::vector<std::string> messages;  // meta_node's WARN and ERROR lines
std::atomic<int> feedbacks{ 0 };
double lost_at = 0.0;  // wall time the loss was logged (under mtx)
}  // namespace

TEST(MetaHang, StoppedLearnerLosesItsTaskWithinTheHangDeadlineAndTheRunCompletes)
{
  ros::NodeHandle nh, pnh("~");
  std::string out_dir, compare_dir;
  ASSERT_TRUE(pnh.getParam("output_dir", out_dir));
  ASSERT_TRUE(pnh.getParam("compare_dir", compare_dir));

  const pid_t learner = fork();
  if (learner == 0)
  {
    execlp("rosrun", "rosrun", "pgmorl_learner", "learner_node", "__name:=learner_1", "_problem:=MO-Swimmer-v2",
           "_in_process:=true", "_num_threads:=1", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(learner, 0);
  auto log_sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::LogConstPtr& m) {
    if (m->name == "/meta_node" && m->level >= rosgraph_msgs::Log::WARN)
    {
      std::lock_guard<std::mutex> l(mtx);
      messages.push_back(m->msg);
      if (m->msg.find("learner /learner_1/task lost") != std::string::npos && lost_at == 0.0)
        lost_at = ros::WallTime::now().toSec();
    }
  });
  std::atomic<double> stopped_at{ 0.0 };
  auto fb_sub = nh.subscribe<pgmorl_msgs::TaskActionFeedback>(
      "/learner_1/task/feedback", 10, [learner, &stopped_at](const pgmorl_msgs::TaskActionFeedbackConstPtr&) {
        if (feedbacks++ == 0)
        {
          kill(learner, SIGSTOP);  // in the middle of its first task: connected, silent
          stopped_at = ros::WallTime::now().toSec();
        }
      });
  // learner_1 is up before meta_node starts (it waits for this test's front subscription)
  ASSERT_TRUE(waitFor([&fb_sub] { return fb_sub.getNumPublishers() > 0; }, 60.0));
  std::atomic<bool> published{ false };
  auto front_sub = nh.subscribe<pgmorl_msgs::ParetoFront>(
      "/pgmorl/pareto_front", 1, [&published](const pgmorl_msgs::ParetoFrontConstPtr&) { published = true; });
  const bool done = waitFor([&published] { return published.load(); }, 90.0);
  const double finished_at = ros::WallTime::now().toSec();
  kill(learner, SIGKILL);
  int st = 0;
  waitpid(learner, &st, 0);
  ASSERT_TRUE(done) << "the run did not finish";
  ASSERT_EQ(feedbacks.load(), 1) << "learner_1 ran no task, or went on after SIGSTOP";
  std::lock_guard<std::mutex> l(mtx);
  int lost = 0;
  for (const std::string& m : messages)
  {
    if (m.find("learner /learner_1/task lost (no feedback for 1 s (4 x the slowest gap between feedback") !=
        std::string::npos)
      ++lost;
    EXPECT_EQ(m.find("/learner_0/task"), std::string::npos) << m;
  }
  EXPECT_EQ(lost, 1);
  // seen within seconds of the stop: heartbeat_timeout (600 s) would outlast the test's limit
  EXPECT_GT(lost_at, 0.0);
  EXPECT_LT(lost_at - stopped_at.load(), 30.0);
  EXPECT_LT(finished_at - stopped_at.load(), 60.0);
  // the run's outputs are the in-process run's
  ASSERT_TRUE(waitFor([&] { return fs::exists(out_dir + "/run_summary.txt"); }, 10.0));
  fs::remove_all(compare_dir);
  pgmorl_learner::runMeta(pgmorl::test_support::tinyMetaConfig(), compare_dir, false);
  pgmorl::test_support::expectSameMetaResults(out_dir, compare_dir);
  EXPECT_NE(readFile(out_dir + "/run_summary.txt").find("lost_learners 1\n"), std::string::npos);
  fs::remove_all(compare_dir);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_meta_hang");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
