// SimServer without a ROS master: parameter validation, the single-env session limit, the
// rollout/evaluate answers against the library, and that no bad request throws.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_sim/conversions.h>

#include "sim_server.h"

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
  EXPECT_EQ(hopperParams().validate(), "");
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
  pgmorl::actorToMsg(pgmorl::PolicyState::fresh(hopperShape(), 1), rr.policy);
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
  pgmorl::actorToMsg(p, rq.policy);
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
  pgmorl::actorToMsg(p, eq.policy);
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

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
