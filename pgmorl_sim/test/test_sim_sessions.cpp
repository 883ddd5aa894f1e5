// rostest client of a sim_node with max_sessions 3, session_idle_timeout 8 s and
// session_reclaim_idle 3 s (sim_sessions.test): the close service on both session kinds, and a
// client process killed with SIGKILL while its sessions fill the table: its sessions block new
// ones only until they are 3 s idle, the least recently used is then reclaimed, and the rest are
// freed 8 s after their last use.
//
// The same binary is that client: `test_sim_sessions --leak` opens two single-env sessions and one
// rollout session, prints their ids and kills itself.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits.h>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl/test_support/run_command.h>
#include <pgmorl/test_support/wait_for.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/SimClose.h>
#include <pgmorl_msgs/SimInfo.h>
#include <pgmorl_msgs/SimReset.h>
#include <pgmorl_msgs/SimStep.h>

namespace
{
const std::string kNode = "/sim_sessions/";

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

template <typename Srv>
Srv call(const std::string& name, Srv srv)
{
  ros::ServiceClient c = ros::NodeHandle().serviceClient<Srv>(kNode + name);
  EXPECT_TRUE(c.call(srv)) << name << ": the ROS call itself failed";
  return srv;
}

pgmorl_msgs::SimInfo::Response info()
{
  return call("info", pgmorl_msgs::SimInfo()).response;
}

pgmorl_msgs::SimReset::Response reset(uint32_t id)
{
  pgmorl_msgs::SimReset srv;
  srv.request.session_id = id;
  return call("reset", srv).response;
}

pgmorl_msgs::SimStep::Response step(uint32_t id)
{
  pgmorl_msgs::SimStep srv;
  srv.request.session_id = id;
  srv.request.action = {0.0, 0.0, 0.0};
  return call("step", srv).response;
}

pgmorl_msgs::SimClose::Response closeSession(uint32_t id)
{
  pgmorl_msgs::SimClose srv;
  srv.request.session_id = id;
  return call("close", srv).response;
}

pgmorl_msgs::Rollout::Response rollout(uint32_t id)
{
  pgmorl_msgs::Rollout srv;
  srv.request.problem = "MO-Hopper-v2";
  srv.request.session_id = id;
  srv.request.num_envs = 2;
  srv.request.steps_per_env = 5;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(pgmorl::NetShape{11, 3, 2, 64}, 1), srv.request.policy);
  return call("rollout", srv).response;
}

double secondsSince(std::chrono::steady_clock::time_point t)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The client that vanishes: opens sessions until the table is full, prints "leaked <id>" for
// each and dies by SIGKILL, so nothing of it can close them.
int leakAndDie()
{
  if (!ros::service::waitForService(kNode + "rollout", ros::Duration(30.0)))
    return 2;
  for (int i = 0; i < 2; ++i)
  {
    const pgmorl_msgs::SimReset::Response r = reset(0);
    if (!r.success)
      return 3;
    std::printf("leaked %u\n", r.session_id);
  }
  const pgmorl_msgs::Rollout::Response r = rollout(0);
  if (!r.success)
    return 4;
  std::printf("leaked %u\n", r.session_id);
  std::fflush(stdout);
  std::raise(SIGKILL);
  return 5;
}

std::string selfPath()
{
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
}
}  // namespace

TEST(SimSessions, CloseFreesSessionsOfBothKinds)
{
  const pgmorl_msgs::SimInfo::Response before = info();
  ASSERT_TRUE(before.success) << before.message;
  EXPECT_EQ(before.max_sessions, 3u);
  EXPECT_EQ(before.session_idle_timeout, 8.0);  // given as the integer 8
  EXPECT_EQ(before.session_reclaim_idle, 3.0);
  EXPECT_EQ(before.open_sessions, 0u);

  const pgmorl_msgs::SimReset::Response single = reset(0);
  ASSERT_TRUE(single.success) << single.message;
  const pgmorl_msgs::Rollout::Response vec = rollout(0);
  ASSERT_TRUE(vec.success) << vec.message;
  EXPECT_EQ(info().open_sessions, 2u);

  pgmorl_msgs::SimClose::Response c = closeSession(single.session_id);
  EXPECT_TRUE(c.success) << c.message;
  EXPECT_EQ(c.open_sessions, 1u);
  const pgmorl_msgs::SimStep::Response s = step(single.session_id);
  EXPECT_FALSE(s.success);
  EXPECT_TRUE(contains(s.message, "unknown session " + std::to_string(single.session_id) + " (closed")) << s.message;
  c = closeSession(single.session_id);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(contains(c.message, "nothing to close")) << c.message;
  c = closeSession(0);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(contains(c.message, "session_id is 0")) << c.message;
  c = closeSession(123456);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(contains(c.message, "unknown session 123456")) << c.message;

  c = closeSession(vec.session_id);
  EXPECT_TRUE(c.success) << c.message;
  EXPECT_EQ(c.open_sessions, 0u);
  const pgmorl_msgs::Rollout::Response again = rollout(vec.session_id);
  EXPECT_FALSE(again.success);
  EXPECT_TRUE(contains(again.message, "unknown session")) << again.message;
  EXPECT_EQ(info().open_sessions, 0u);
}

TEST(SimSessions, AKilledClientsSessionsAreReclaimedThenExpire)
{
  const pgmorl_msgs::SimInfo::Response before = info();
  ASSERT_EQ(before.open_sessions, 0u);

  // the client process: "status 137" is the shell's report of a SIGKILLed child
  const std::string self = selfPath();
  ASSERT_FALSE(self.empty());
  const pgmorl::test_support::CommandResult client =
      pgmorl::test_support::runCommand(self + " --leak __name:=leaky_client; echo \"status $?\"");
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(contains(client.output, "status 137")) << client.output;
  std::vector<uint32_t> leaked;
  std::istringstream lines(client.output);
  for (std::string w; lines >> w;)
    if (w == "leaked")
    {
      uint32_t id = 0;
      lines >> id;
      leaked.push_back(id);
    }
  ASSERT_EQ(leaked.size(), 3u) << client.output;

  // the table is full of the dead client's sessions, all in recent use: a new one is refused
  EXPECT_EQ(info().open_sessions, 3u);
  const pgmorl_msgs::SimReset::Response refused = reset(0);
  EXPECT_FALSE(refused.success);
  EXPECT_TRUE(contains(refused.message, "too many sessions: 3 open, the limit is 3")) << refused.message;
  EXPECT_TRUE(contains(refused.message, "session " + std::to_string(leaked[0]) + ", was used")) << refused.message;

  // once the oldest has been unused for session_reclaim_idle (3 s) it is reclaimed for a new session
  // (waitFor evaluates the condition once more after it held: open one session only)
  pgmorl_msgs::SimReset::Response mine;
  ASSERT_TRUE(pgmorl::test_support::waitFor(
      [&] {
        if (!mine.success)
          mine = reset(0);
        return bool(mine.success);
      },
      10.0, false, 100));
  const double reclaimed_after = secondsSince(killed);
  EXPECT_GT(reclaimed_after, 2.0);  // 3 s after the client's first request, which came before its death
  EXPECT_LT(reclaimed_after, 6.0);
  EXPECT_TRUE(contains(mine.message, "reclaimed the least recently used session " + std::to_string(leaked[0])))
      << mine.message;
  const pgmorl_msgs::SimStep::Response gone = step(leaked[0]);
  EXPECT_FALSE(gone.success);
  EXPECT_TRUE(contains(gone.message, "(reclaimed for a new session")) << gone.message;

  // the other two are freed session_idle_timeout (8 s) after their last use, while this client,
  // using its session now and then, keeps it
  ASSERT_TRUE(pgmorl::test_support::waitFor(
      [&] {
        EXPECT_TRUE(reset(mine.session_id).success);
        return info().open_sessions == 1u;
      },
      12.0, false, 100));
  const double expired_after = secondsSince(killed);
  EXPECT_GT(expired_after, 7.0);
  EXPECT_LT(expired_after, 11.0);
  for (size_t i = 1; i < 3; ++i)
  {
    const pgmorl_msgs::SimClose::Response c = closeSession(leaked[i]);
    EXPECT_FALSE(c.success);
    EXPECT_TRUE(contains(c.message, "unused: idle timeout 8.0 s")) << c.message;
  }
  const pgmorl_msgs::SimInfo::Response after = info();
  EXPECT_EQ(after.sessions_opened - before.sessions_opened, 4u);
  EXPECT_EQ(after.sessions_reclaimed - before.sessions_reclaimed, 1u);
  EXPECT_EQ(after.sessions_expired - before.sessions_expired, 2u);
  EXPECT_TRUE(closeSession(mine.session_id).success);
  EXPECT_EQ(info().open_sessions, 0u);
}

int main(int argc, char** argv)
{
  const bool leak = argc > 1 && std::strcmp(argv[1], "--leak") == 0;
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_sessions");
  ros::NodeHandle keep;  // keeps this node registered between the tests (roscpp shuts a node down when its last NodeHandle goes)
  if (leak)
    return leakAndDie();
  if (!ros::service::waitForService(kNode + "close", ros::Duration(30.0)))
  {
    ADD_FAILURE() << "sim_node services did not come up";
    return 1;
  }
  return RUN_ALL_TESTS();
}
