// rostest client of evolution_sim_restart.test: a sim_node killed (SIGKILL) while its learner
// trains and started again is survived by the learner's reconnect; the run completes with the
// full budget and the learner's task result reports the reconnect.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/TaskActionFeedback.h>
#include <pgmorl_msgs/TaskActionResult.h>

#include "pgmorl/test_support/wait_for.h"

namespace
{
pid_t startSim()
{
  const pid_t pid = fork();
  if (pid == 0)
  {
    execlp("rosrun", "rosrun", "pgmorl_sim", "sim_node", "__name:=sim_0", "_problem:=MO-Swimmer-v2",
           "_num_threads:=1", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

using pgmorl::test_support::waitFor;
}  // namespace

TEST(EvolutionSimRestart, LearnerReconnectsAndRunCompletes)
{
  ros::NodeHandle nh;
  std::mutex mtx;
  std::vector<pgmorl_msgs::ParetoFront> fronts;
  std::vector<std::string> results;
  std::atomic<int> feedbacks{ 0 };
  std::atomic<pid_t> sim{ startSim() };
  ASSERT_GT(sim.load(), 0);
  std::atomic<bool> killed{ false };
  std::atomic<bool> noticed{ false };  // the learner reported a failed call to the killed sim_node

  auto fb_sub = nh.subscribe<pgmorl_msgs::TaskActionFeedback>(
      "/learner_0/task/feedback", 10, [&](const pgmorl_msgs::TaskActionFeedbackConstPtr&) {
        if (feedbacks++ == 0)
        {
          kill(sim.load(), SIGKILL);
          killed = true;
        }
      });
  auto res_sub = nh.subscribe<pgmorl_msgs::TaskActionResult>(
      "/learner_0/task/result", 20, [&](const pgmorl_msgs::TaskActionResultConstPtr& m) {
        std::lock_guard<std::mutex> l(mtx);
        results.push_back(m->result.message);
      });
  auto log_sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::LogConstPtr& m) {
    // a warning of the learner naming the killed node's services, after the kill
    if (killed && m->name == "/learner_0" && m->level >= rosgraph_msgs::Log::WARN &&
        m->msg.find("/sim_0/") != std::string::npos)
      noticed = true;
  });
  ASSERT_TRUE(waitFor([&] { return fb_sub.getNumPublishers() > 0 && res_sub.getNumPublishers() > 0; }, 60.0));
  auto front_sub = nh.subscribe<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 10,
                                                          [&](const pgmorl_msgs::ParetoFrontConstPtr& m) {
                                                            std::lock_guard<std::mutex> l(mtx);
                                                            fronts.push_back(*m);
                                                          });
  ASSERT_TRUE(waitFor([&] { return killed.load(); }, 120.0)) << "no learner feedback";
  int st = 0;
  waitpid(sim.load(), &st, 0);
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
  // started again once the learner has found it gone (its next call failed and it now waits for the
  // service to reappear), so the run goes through a real outage and not a restart it never sees
  ASSERT_TRUE(waitFor([&] { return noticed.load(); }, 120.0)) << "the learner did not report the failed call";
  sim = startSim();  // the restarted sim_node
  const bool done = waitFor(
      [&] {
        std::lock_guard<std::mutex> l(mtx);
        return !fronts.empty() && fronts.back().generation == fronts.back().num_generations;
      },
      240.0);
  kill(sim.load(), SIGTERM);
  waitpid(sim.load(), &st, 0);
  ASSERT_TRUE(done) << "the run did not complete";
  std::lock_guard<std::mutex> l(mtx);
  EXPECT_EQ(fronts.back().total_env_steps, fronts.back().budget_env_steps);
  EXPECT_EQ(fronts.back().budget_env_steps, 6u * 6u * 128u * 2u);
  bool reconnected = false;
  for (const auto& r : results)
    reconnected = reconnected || r.find("sim_node reconnect") != std::string::npos;
  EXPECT_TRUE(reconnected) << "no task result reports a reconnect (" << results.size() << " results)";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_evolution_sim_restart");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
