// SimServer without a ROS master: parameter validation, the single-env session limit, the
// rollout/evaluate answers against the library, that no bad request throws, and the session
// lifecycle (close, idle expiry, reclaiming at the limit) on the real clock with timeouts of seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_sim/conversions.h>

#include <pgmorl_sim/sim_server.h>

namespace
{
pgmorl_sim::SimServerParams hopperParams()
{
  pgmorl_sim::SimServerParams p;
  p.problem = "MO-Hopper-v2";
  p.num_threads = 1;
  p.max_sessions = 2;
  p.max_envs = 4;
  p.max_steps = 1000;
  p.max_episodes = 3;
  return p;
}

pgmorl::NetShape hopperShape()
{
  pgmorl::NetShape s;
  s.obs_dim = 11;
  s.act_dim = 3;
  s.obj_dim = 2;
  return s;
}

bool has(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(SimServer, RejectsBadParameters)
{
  auto p = hopperParams();
  p.problem = "MO-Nothing-v0";
  try
  {
    pgmorl_sim::SimServer s(p);
    ADD_FAILURE() << "accepted an unknown problem";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_TRUE(has(e.what(), "MO-Nothing-v0")) << e.what();
  }
  p = hopperParams();
  p.num_threads = 0;
  EXPECT_TRUE(has(p.validate(), "num_threads"));
  EXPECT_THROW(pgmorl_sim::SimServer{p}, std::invalid_argument);
  p = hopperParams();
  p.max_steps = 0;
  EXPECT_TRUE(has(p.validate(), "max_steps"));
  p = hopperParams();
  p.max_sessions = -1;
  EXPECT_TRUE(has(p.validate(), "max_sessions"));
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
  {
    p = hopperParams();
    p.session_idle_timeout = bad;
    EXPECT_TRUE(has(p.validate(), "session_idle_timeout")) << bad;
    EXPECT_THROW(pgmorl_sim::SimServer{p}, std::invalid_argument);
  }
  for (double bad : {-0.5, std::numeric_limits<double>::quiet_NaN()})
  {
    p = hopperParams();
    p.session_reclaim_idle = bad;
    EXPECT_TRUE(has(p.validate(), "session_reclaim_idle")) << bad;
    EXPECT_THROW(pgmorl_sim::SimServer{p}, std::invalid_argument);
  }
  p = hopperParams();
  p.session_reclaim_idle = 0.0;  // plain least-recently-used reclaiming
  EXPECT_EQ(p.validate(), "");
  EXPECT_EQ(hopperParams().validate(), "");
  EXPECT_EQ(pgmorl_sim::SimServerParams().session_idle_timeout, 600.0);
  EXPECT_EQ(pgmorl_sim::SimServerParams().session_reclaim_idle, 60.0);
}

TEST(SimServer, SingleSessionsAndTheirLimit)
{
  pgmorl_sim::SimServer server(hopperParams());
  pgmorl_msgs::SimReset::Request rq;
  pgmorl_msgs::SimReset::Response a, b, c;
  ASSERT_TRUE(server.reset(rq, a));
  ASSERT_TRUE(server.reset(rq, b));
  ASSERT_TRUE(a.success && b.success);
  EXPECT_NE(a.session_id, b.session_id);
  EXPECT_EQ(server.numSessions(), 2u);
  ASSERT_TRUE(server.reset(rq, c));
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(has(c.message, "too many sessions: 2 open, the limit is 2")) << c.message;
  // a vector session cannot be opened either, and the refusal costs nothing
  pgmorl_msgs::Rollout::Request rr;
  pgmorl_msgs::Rollout::Response rs;
  rr.problem = "MO-Hopper-v2";
  rr.num_envs = 1;
  rr.steps_per_env = 5;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(hopperShape(), 1), rr.policy);
  ASSERT_TRUE(server.rollout(rr, rs));
  EXPECT_FALSE(rs.success);
  EXPECT_TRUE(has(rs.message, "too many sessions")) << rs.message;
  EXPECT_EQ(server.numSessions(), 2u);
  // a step on a fresh session matches a local env bit for bit
  pgmorl_msgs::SimStep::Request sq;
  pgmorl_msgs::SimStep::Response sr;
  sq.session_id = a.session_id;
  sq.action = {0.5, -0.5, 1.0};
  ASSERT_TRUE(server.step(sq, sr));
  ASSERT_TRUE(sr.success) << sr.message;
  auto env = pgmorl_sim::makeEnv("MO-Hopper-v2");
  std::vector<double> obs(11), rew(2);
  env->reset(0, obs.data());
  env->step(sq.action.data(), obs.data(), rew.data());
  EXPECT_EQ(std::memcmp(obs.data(), sr.observation.data(), sizeof(double) * 11), 0);
  EXPECT_EQ(std::memcmp(rew.data(), sr.reward.data(), sizeof(double) * 2), 0);
  EXPECT_EQ(sr.episode_step, 1u);
}

TEST(SimServer, RolloutAndEvaluateAnswers)
{
  pgmorl_sim::SimServer server(hopperParams());
  const pgmorl::PolicyState p = pgmorl::PolicyState::fresh(hopperShape(), 8);
  pgmorl_msgs::Rollout::Request rq;
  pgmorl_msgs::Rollout::Response rs;
  rq.problem = "MO-Hopper-v2";
  rq.num_envs = 2;
  rq.steps_per_env = 100;
  rq.seed = 4;
  rq.env_seed = 2;
  pgmorl::toMsg(p, rq.policy);
  ASSERT_TRUE(server.rollout(rq, rs));
  ASSERT_TRUE(rs.success) << rs.message;
  pgmorl_sim::Trajectory got, expected;
  pgmorl_sim::fromMsg(rs.batch, got);
  pgmorl::PolicyState local = p;
  pgmorl_sim::RolloutSession session("MO-Hopper-v2", 2, 2, 1);
  session.collect(local, 100, 4, expected);
  EXPECT_EQ(got.observations, expected.observations);
  EXPECT_EQ(got.rewards, expected.rewards);
  EXPECT_TRUE(got.obs_stats == expected.obs_stats);
  // max_steps 1000 allows 4 x 250 but not 4 x 251
  rq.session_id = 0;
  rq.num_envs = 4;
  rq.steps_per_env = 251;
  ASSERT_TRUE(server.rollout(rq, rs));
  EXPECT_FALSE(rs.success);
  EXPECT_TRUE(has(rs.message, "1004")) << rs.message;

  pgmorl_msgs::Evaluate::Request eq;
  pgmorl_msgs::Evaluate::Response es;
  eq.problem = "MO-Hopper-v2";
  pgmorl::toMsg(p, eq.policy);
  eq.num_episodes = 3;
  eq.seed = 0;
  ASSERT_TRUE(server.evaluate(eq, es));
  ASSERT_TRUE(es.success) << es.message;
  const pgmorl_sim::EvalResult r = pgmorl_sim::evaluate(p, "MO-Hopper-v2", 3, 0);
  EXPECT_EQ(es.mean_objectives, r.mean_objectives);
  EXPECT_EQ(es.episode_lengths, r.episode_lengths);
  eq.num_episodes = 4;
  ASSERT_TRUE(server.evaluate(eq, es));
  EXPECT_FALSE(es.success);
  EXPECT_TRUE(has(es.message, "num_episodes is 4, expected 1..3")) << es.message;
  eq.num_episodes = 1;
  eq.policy.obs_stats.count = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(server.evaluate(eq, es));
  EXPECT_FALSE(es.success);
  EXPECT_TRUE(has(es.message, "count")) << es.message;
}

namespace
{
pgmorl_msgs::Rollout::Request hopperRollout(uint32_t session, uint32_t envs, uint32_t steps)
{
  pgmorl_msgs::Rollout::Request rq;
  rq.problem = "MO-Hopper-v2";
  rq.session_id = session;
  rq.num_envs = envs;
  rq.steps_per_env = steps;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(hopperShape(), 3), rq.policy);
  return rq;
}

uint32_t openSingle(pgmorl_sim::SimServer& server, std::string* message = nullptr)
{
  pgmorl_msgs::SimReset::Request rq;
  pgmorl_msgs::SimReset::Response rs;
  EXPECT_TRUE(server.reset(rq, rs));
  if (message)
    *message = rs.message;
  return rs.success ? rs.session_id : 0;
}

pgmorl_msgs::SimStep::Response stepOnce(pgmorl_sim::SimServer& server, uint32_t id)
{
  pgmorl_msgs::SimStep::Request sq;
  pgmorl_msgs::SimStep::Response sr;
  sq.session_id = id;
  sq.action = {0.1, 0.0, -0.1};
  EXPECT_TRUE(server.step(sq, sr));
  return sr;
}

pgmorl_msgs::SimClose::Response closeSession(pgmorl_sim::SimServer& server, uint32_t id)
{
  pgmorl_msgs::SimClose::Request rq;
  pgmorl_msgs::SimClose::Response rs;
  rq.session_id = id;
  EXPECT_TRUE(server.close(rq, rs));
  return rs;
}

pgmorl_msgs::SimInfo::Response infoOf(pgmorl_sim::SimServer& server)
{
  pgmorl_msgs::SimInfo::Request rq;
  pgmorl_msgs::SimInfo::Response rs;
  EXPECT_TRUE(server.info(rq, rs));
  return rs;
}

}  // namespace

// With adaptive_threads the rollout may step on more threads (cores free now); the trajectory is the
// one-thread one to the bit, and the reply states the threads and the simulator's own time.
TEST(SimServer, AdaptiveThreadsKeepTrajectoriesAndReportTiming)
{
  pgmorl_sim::SimServerParams params = hopperParams();
  params.adaptive_threads = true;
  params.max_threads = 0;
  pgmorl_sim::SimServer server(params);
  const pgmorl::PolicyState p = pgmorl::PolicyState::fresh(hopperShape(), 8);
  pgmorl_msgs::Rollout::Request rq;
  pgmorl_msgs::Rollout::Response rs;
  rq.problem = "MO-Hopper-v2";
  rq.num_envs = 4;
  rq.steps_per_env = 200;
  rq.seed = 4;
  rq.env_seed = 2;
  pgmorl::toMsg(p, rq.policy);
  pgmorl_sim::RolloutSession session("MO-Hopper-v2", 4, 2, 1);
  for (int call = 0; call < 3; ++call)
  {
    pgmorl::PolicyState local = p;  // every request sends p's statistics
    rq.seed = 4 + call;
    ASSERT_TRUE(server.rollout(rq, rs));
    ASSERT_TRUE(rs.success) << rs.message;
    rq.session_id = rs.session_id;
    pgmorl_sim::Trajectory got, expected;
    pgmorl_sim::fromMsg(rs.batch, got);
    session.collect(local, 200, 4 + call, expected);
    EXPECT_EQ(got.observations, expected.observations) << "call " << call;
    EXPECT_EQ(got.actions, expected.actions) << "call " << call;
    EXPECT_EQ(got.rewards, expected.rewards) << "call " << call;
    EXPECT_TRUE(got.obs_stats == expected.obs_stats) << "call " << call;
    ::testing::Test::RecordProperty("threads_call_" + std::to_string(call), static_cast<int>(rs.num_threads));
    std::printf("adaptive rollout %d: %u thread(s), physics %.4f s\n", call, rs.num_threads, rs.physics_seconds);
    EXPECT_GE(rs.num_threads, 1u);
    EXPECT_LE(rs.num_threads, std::min(4u, std::thread::hardware_concurrency()));
    EXPECT_GT(rs.physics_seconds, 0.0);
    EXPECT_GE(rs.policy_seconds, 0.0);
    EXPECT_GE(rs.server_seconds, rs.physics_seconds + rs.policy_seconds);
    EXPECT_LT(rs.server_seconds, 60.0);
  }
  // a fixed count is kept without adaptive_threads
  params.adaptive_threads = false;
  params.num_threads = 1;
  pgmorl_sim::SimServer fixed(params);
  rq.session_id = 0;
  ASSERT_TRUE(fixed.rollout(rq, rs));
  ASSERT_TRUE(rs.success) << rs.message;
  EXPECT_EQ(rs.num_threads, 1u);
  params.max_threads = -1;
  EXPECT_NE(params.validate().find("max_threads"), std::string::npos);
}

TEST(SimServer, CloseFreesSessionsOfBothKinds)
{
  pgmorl_sim::SimServer server(hopperParams());
  const uint32_t single = openSingle(server);
  ASSERT_NE(single, 0u);
  pgmorl_msgs::Rollout::Request rq = hopperRollout(0, 2, 5);
  pgmorl_msgs::Rollout::Response rs;
  ASSERT_TRUE(server.rollout(rq, rs));
  ASSERT_TRUE(rs.success) << rs.message;
  const uint32_t vec = rs.session_id;
  EXPECT_EQ(server.numSessions(), 2u);

  pgmorl_msgs::SimClose::Response c = closeSession(server, single);
  EXPECT_TRUE(c.success) << c.message;
  EXPECT_EQ(c.open_sessions, 1u);
  EXPECT_EQ(server.numSessions(), 1u);
  // the closed id is refused everywhere, with the reason
  pgmorl_msgs::SimStep::Response sr = stepOnce(server, single);
  EXPECT_FALSE(sr.success);
  EXPECT_TRUE(has(sr.message, "unknown session " + std::to_string(single) + " (closed")) << sr.message;
  c = closeSession(server, single);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(has(c.message, "nothing to close")) << c.message;
  EXPECT_EQ(c.open_sessions, 1u);
  c = closeSession(server, 0);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(has(c.message, "session_id is 0")) << c.message;
  c = closeSession(server, 9999);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(has(c.message, "unknown session 9999; nothing to close")) << c.message;

  // the rollout session closes the same way, and is then unknown to rollout
  c = closeSession(server, vec);
  EXPECT_TRUE(c.success) << c.message;
  EXPECT_EQ(c.open_sessions, 0u);
  rq.session_id = vec;
  ASSERT_TRUE(server.rollout(rq, rs));
  EXPECT_FALSE(rs.success);
  EXPECT_TRUE(has(rs.message, "unknown session " + std::to_string(vec) + " (closed")) << rs.message;
  // rollout's own close refuses a single-env session instead of closing it
  const uint32_t other = openSingle(server);
  rq = hopperRollout(other, 1, 0);
  rq.close_session = true;
  ASSERT_TRUE(server.rollout(rq, rs));
  EXPECT_FALSE(rs.success);
  EXPECT_TRUE(has(rs.message, "single-env")) << rs.message;
  EXPECT_EQ(server.numSessions(), 1u);
  const pgmorl_sim::SessionCounts counts = server.sessionCounts();
  EXPECT_EQ(counts.opened, 3u);
  EXPECT_EQ(counts.closed, 2u);
}

namespace
{
using Clock = pgmorl_sim::SessionClock;

double secondsFrom(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

// The interval in which the server read its clock during a call: it lies between the readings
// taken just before and just after the call. The timeout tests decide each expected outcome from
// these bounds alone (a session freed must have been unused for the timeout by the latest reading,
// one kept must have been unused for less by the earliest), so a slow or preempted test thread
// makes them wait longer, never fail.
struct Span
{
  Clock::time_point from, to;
};

template <typename F>
Span timed(F f)
{
  Span s;
  s.from = Clock::now();
  f();
  s.to = Clock::now();
  return s;
}
}  // namespace

TEST(SimServer, IdleSessionsExpireAndUsedOnesStay)
{
  const double timeout = 2.0;
  auto p = hopperParams();
  p.session_idle_timeout = timeout;
  p.session_reclaim_idle = 1.0;
  pgmorl_sim::SimServer server(p);
  uint32_t idle = 0;
  const Span opened = timed([&] { idle = openSingle(server); });
  ASSERT_NE(idle, 0u);
  pgmorl_msgs::Rollout::Request rq = hopperRollout(0, 2, 5);
  pgmorl_msgs::Rollout::Response rs;
  bool answered = false;
  Span last = timed([&] { answered = server.rollout(rq, rs); });
  ASSERT_TRUE(answered);
  ASSERT_TRUE(rs.success) << rs.message;
  const uint32_t busy = rs.session_id;
  rq.session_id = busy;
  // rollouts of the busy session back to back (each request expires what is idle) until the idle
  // session is gone: longer than the timeout in total, far shorter between two calls
  bool freed = false;
  for (const Clock::time_point give_up = Clock::now() + std::chrono::seconds(60); !freed;)
  {
    ASSERT_LT(Clock::now(), give_up) << "the idle session was never freed";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const Span call = timed([&] { answered = server.rollout(rq, rs); });
    ASSERT_TRUE(answered);
    ASSERT_TRUE(rs.success) << "the busy session, last used " << secondsFrom(last.from, call.to)
                            << " s before at most: " << rs.message;
    last = call;
    freed = server.numSessions() == 1u;
    if (freed)  // not before it was unused for the timeout
      EXPECT_GE(secondsFrom(opened.from, call.to), timeout);
    else  // not later than that
      ASSERT_LT(secondsFrom(opened.to, call.from), timeout) << "the idle session outlived its timeout";
  }
  EXPECT_EQ(server.numSessions(), 1u);  // the idle one is gone, the used one stays
  pgmorl_msgs::SimStep::Response sr = stepOnce(server, idle);
  EXPECT_FALSE(sr.success);
  EXPECT_TRUE(has(sr.message, "unknown session " + std::to_string(idle) + " (freed")) << sr.message;
  EXPECT_TRUE(has(sr.message, "idle timeout 2.0 s")) << sr.message;
  // expireIdle frees without any request naming a session: polled until it frees the busy one
  for (const Clock::time_point give_up = Clock::now() + std::chrono::seconds(60);;)
  {
    ASSERT_LT(Clock::now(), give_up) << "expireIdle never freed the session";
    std::size_t n = 0;
    const Span call = timed([&] { n = server.expireIdle(); });
    if (n == 1u)
    {
      EXPECT_GE(secondsFrom(last.from, call.to), timeout) << "freed before its timeout";
      break;
    }
    ASSERT_EQ(n, 0u);
    ASSERT_LT(secondsFrom(last.to, call.from), timeout) << "expireIdle kept a session past its timeout";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(server.numSessions(), 0u);
  const pgmorl_msgs::SimInfo::Response info = infoOf(server);
  EXPECT_EQ(info.open_sessions, 0u);
  EXPECT_EQ(info.sessions_opened, 2u);
  EXPECT_EQ(info.sessions_expired, 2u);
  EXPECT_EQ(info.sessions_reclaimed, 0u);
  EXPECT_EQ(info.max_sessions, 2u);
  EXPECT_EQ(info.session_idle_timeout, timeout);
  EXPECT_EQ(info.session_reclaim_idle, 1.0);
}

TEST(SimServer, AFullTableRecoversByReclaimingIdleSessions)
{
  // the reported failure: 32 resets whose client never closes them; later requests were refused
  // until the node restarted. Now they are refused only while every session is in recent use.
  const double reclaim = 5.0;
  auto p = hopperParams();
  p.max_sessions = 32;
  p.session_idle_timeout = 600.0;  // none expires while the test runs, however slowly
  p.session_reclaim_idle = reclaim;
  pgmorl_sim::SimServer server(p);
  std::vector<uint32_t> leaked;
  const Span opening = timed([&] {
    for (int i = 0; i < 32; ++i)
      leaked.push_back(openSingle(server));
  });
  ASSERT_EQ(server.numSessions(), 32u);
  std::string message;
  pgmorl_msgs::Rollout::Request rq = hopperRollout(0, 1, 5);
  pgmorl_msgs::Rollout::Response rs;
  uint32_t refused = 1;
  bool answered = false;
  const Span full = timed([&] {
    refused = openSingle(server, &message);
    answered = server.rollout(rq, rs);
  });
  ASSERT_TRUE(answered);
  // refusals are owed only while the oldest session is younger than the reclaim age; the opening
  // of 32 sessions takes well under a second even on a loaded machine, the age is 5 s
  std::printf("32 resets and two refused requests in %.3f s\n", secondsFrom(opening.from, full.to));
  ASSERT_LT(secondsFrom(opening.from, full.to), reclaim) << "32 resets took longer than the reclaim age";
  EXPECT_EQ(refused, 0u);
  EXPECT_TRUE(has(message, "too many sessions: 32 open, the limit is 32")) << message;
  EXPECT_TRUE(has(message, "session " + std::to_string(leaked[0]))) << message;
  EXPECT_FALSE(rs.success);
  EXPECT_TRUE(has(rs.message, "too many sessions")) << rs.message;
  // the 32nd stays in use; the others have been idle for the reclaim age once it has passed since
  // the last of them was opened (sleep_until never returns early)
  std::this_thread::sleep_until(opening.to + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(reclaim + 0.05)));
  EXPECT_TRUE(stepOnce(server, leaked[31]).success);
  ASSERT_TRUE(server.rollout(rq, rs));
  ASSERT_TRUE(rs.success) << rs.message;
  EXPECT_TRUE(has(rs.message, "reclaimed the least recently used session " + std::to_string(leaked[0]))) << rs.message;
  const uint32_t fresh = openSingle(server, &message);
  EXPECT_NE(fresh, 0u) << message;
  EXPECT_TRUE(has(message, "session " + std::to_string(leaked[1]))) << message;
  EXPECT_EQ(server.numSessions(), 32u);
  pgmorl_msgs::SimStep::Response sr = stepOnce(server, leaked[0]);
  EXPECT_FALSE(sr.success);
  EXPECT_TRUE(has(sr.message, "(reclaimed for a new session")) << sr.message;
  EXPECT_TRUE(stepOnce(server, leaked[31]).success);  // the session in use was not taken
  // the new sessions work: the reclaimed rollout session's slot serves the next call of its owner
  rq.session_id = rs.session_id;
  ASSERT_TRUE(server.rollout(rq, rs));
  EXPECT_TRUE(rs.success) << rs.message;
  EXPECT_EQ(server.sessionCounts().reclaimed, 2u);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
