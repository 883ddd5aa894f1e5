// rostest client of learner_timeout.test: the sim_node of a learner_node (started here as a child
// process, so its pid is known) is stopped with SIGSTOP in the middle of a goal. The goal must end
// ABORTED with a message naming ~sim_call_timeout about that long after the stop; after SIGCONT,
// and again with a fresh sim_node after the stopped one is killed, the next goal succeeds. The
// sim_node allows one session only, so the goal after SIGCONT also shows that the session the
// timed-out goal left open was closed.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_msgs/TaskAction.h>

#include "pgmorl/test_support/wait_for.h"

namespace
{
using Client = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;
using State = actionlib::SimpleClientGoalState;
using pgmorl::test_support::waitFor;

constexpr double kCallTimeout = 4.0;  // ~sim_call_timeout of learner_stalled (learner_timeout.test)
const char* const kService = "/stoppable_sim/rollout";

// The sim_node child: one Hopper session at most, killed with this test if it dies.
class SimNode
{
public:
  ~SimNode() { kill(); }
  void start()
  {
    pid_ = fork();
    if (pid_ == 0)
    {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      execl(SIM_NODE_BIN, SIM_NODE_BIN, "__name:=stoppable_sim", "_problem:=MO-Hopper-v2", "_num_threads:=1",
            "_max_sessions:=1", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  bool running() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  void kill()
  {
    if (pid_ <= 0)
      return;
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

private:
  pid_t pid_ = -1;
};

pgmorl_msgs::TaskGoal goal(uint32_t iterations)
{
  pgmorl::NetShape s;
  s.obs_dim = 11;
  s.act_dim = 3;
  s.obj_dim = 2;
  pgmorl_msgs::TaskGoal g;
  g.task_id = iterations;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(s, 3), g.policy);
  g.weight = { 0.5, 0.5 };
  g.iterations = iterations;
  g.total_iterations = iterations;
  g.seed = 1;
  g.config = pgmorl_learner::toMsg(pgmorl_learner::MopgConfig());
  g.config.steps_per_env = 64;
  g.config.num_envs = 2;
  g.problem = "MO-Hopper-v2";
  return g;
}

// Feedback count of the goal in flight, owned jointly with the client's callback.
struct Progress
{
  std::mutex mu;
  size_t feedback = 0;
  size_t count()
  {
    std::lock_guard<std::mutex> lock(mu);
    return feedback;
  }
};

std::shared_ptr<Progress> send(Client& client, const pgmorl_msgs::TaskGoal& g)
{
  auto progress = std::make_shared<Progress>();
  client.sendGoal(g, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [progress](const pgmorl_msgs::TaskFeedbackConstPtr&) {
                    std::lock_guard<std::mutex> lock(progress->mu);
                    ++progress->feedback;
                  });
  return progress;
}

Client& learner()
{
  static Client c("/learner_stalled/task", true);
  return c;
}

// Sends a 50-iteration goal, stops the sim_node after the first feedback and expects the goal to
// end ABORTED, naming the timeout, about kCallTimeout later.
void expectAbortedAfterStop(SimNode& sim)
{
  Client& c = learner();
  const auto progress = send(c, goal(50));
  ASSERT_TRUE(waitFor([&] { return progress->count() >= 1; }, 60.0)) << "no feedback";
  sim.signal(SIGSTOP);
  const auto stopped = std::chrono::steady_clock::now();
  ASSERT_TRUE(c.waitForResult(ros::Duration(kCallTimeout + 30.0)));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  EXPECT_EQ(c.getState(), State::ABORTED) << c.getState().toString();
  ASSERT_TRUE(c.getResult());
  const std::string& m = c.getResult()->message;
  EXPECT_FALSE(c.getResult()->success);
  EXPECT_NE(m.find("did not answer within ~sim_call_timeout = 4 s"), std::string::npos) << m;
  EXPECT_NE(m.find("/stoppable_sim/"), std::string::npos) << m;
  EXPECT_EQ(c.getState().getText(), m);
  // the call that hangs starts at most one call's length before the stop; it is given up at once
  // when the timeout expires (not after a further wait for the dropped call)
  EXPECT_GT(waited, kCallTimeout - 1.0);
  EXPECT_LT(waited, kCallTimeout + 3.0);
  EXPECT_LT(progress->count(), 50u);
}

void expectSucceeds()
{
  Client& c = learner();
  send(c, goal(2));
  ASSERT_TRUE(c.waitForResult(ros::Duration(120.0)));
  EXPECT_EQ(c.getState(), State::SUCCEEDED) << c.getResult()->message;
  EXPECT_EQ(c.getResult()->env_steps, 2u * 64u * 2u);
  EXPECT_EQ(c.getResult()->snapshots.size(), 1u);
}

SimNode g_sim;
}  // namespace

TEST(LearnerTimeout, StoppedSimNodeAbortsTheGoalAndTheLearnerRecoversAfterSigcont)
{
  ASSERT_TRUE(g_sim.running());
  expectAbortedAfterStop(g_sim);
  g_sim.signal(SIGCONT);
  expectSucceeds();
}

TEST(LearnerTimeout, LearnerWorksWithAFreshSimNodeAfterTheStoppedOneIsKilled)
{
  ASSERT_TRUE(g_sim.running());
  expectAbortedAfterStop(g_sim);
  g_sim.kill();
  g_sim.start();
  ASSERT_TRUE(ros::service::waitForService(kService, ros::Duration(60.0)));
  expectSucceeds();
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_timeout");
  ros::NodeHandle keep;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  g_sim.start();
  if (!ros::service::waitForService(kService, ros::Duration(60.0)) || !learner().waitForServer(ros::Duration(60.0)))
  {
    ADD_FAILURE() << "sim_node or learner did not come up";
    return 1;
  }
  const int rc = RUN_ALL_TESTS();
  g_sim.kill();
  return rc;
}
