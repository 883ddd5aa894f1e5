// Trajectory <-> TrajectoryBatch and EvalResult <-> Evaluate answer: bit-exact round trips (copy
// and move, through the wire format) on a real rollout and a real evaluation, and the size checks
// of fromMsg.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <pgmorl/policy_state.h>
#include <pgmorl_sim/conversions.h>

namespace
{
template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSame(const pgmorl_sim::Trajectory& a, const pgmorl_sim::Trajectory& b)
{
  EXPECT_EQ(a.num_envs, b.num_envs);
  EXPECT_EQ(a.steps_per_env, b.steps_per_env);
  EXPECT_EQ(a.obs_dim, b.obs_dim);
  EXPECT_EQ(a.act_dim, b.act_dim);
  EXPECT_EQ(a.obj_dim, b.obj_dim);
  EXPECT_TRUE(sameBits(a.observations, b.observations));
  EXPECT_TRUE(sameBits(a.actions, b.actions));
  EXPECT_TRUE(sameBits(a.log_probs, b.log_probs));
  EXPECT_TRUE(sameBits(a.rewards, b.rewards));
  EXPECT_TRUE(sameBits(a.terminated, b.terminated));
  EXPECT_TRUE(sameBits(a.truncated, b.truncated));
  EXPECT_TRUE(sameBits(a.unstable, b.unstable));
  EXPECT_TRUE(sameBits(a.final_observations, b.final_observations));
  EXPECT_TRUE(sameBits(a.episode_objectives, b.episode_objectives));
  EXPECT_TRUE(sameBits(a.episode_lengths, b.episode_lengths));
  EXPECT_TRUE(a.obs_stats == b.obs_stats);
}

// A real rollout on MO-Hopper-v2 long enough to contain finished episodes.
pgmorl_sim::Trajectory realRollout()
{
  pgmorl::NetShape shape;
  shape.obs_dim = 11;
  shape.act_dim = 3;
  shape.obj_dim = 2;
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(shape, 4);
  pgmorl_sim::RolloutSession s("MO-Hopper-v2", 2, 10, 1);
  pgmorl_sim::Trajectory t;
  s.collect(p, 200, 77, t);
  return t;
}
}  // namespace

TEST(SimConversions, RoundTripCopyAndMove)
{
  const pgmorl_sim::Trajectory t = realRollout();
  ASSERT_GT(t.episode_lengths.size(), 0u) << "the test wants finished episodes in the rollout";
  pgmorl_msgs::TrajectoryBatch msg;
  pgmorl_sim::toMsg(t, msg);
  EXPECT_EQ(msg.observations.size(), 400u * 11u);
  EXPECT_EQ(msg.episode_objectives.size(), 2 * msg.episode_lengths.size());
  pgmorl_sim::Trajectory back;
  pgmorl_sim::fromMsg(msg, back);
  expectSame(t, back);

  // move both ways
  pgmorl_sim::Trajectory tmp = t;
  pgmorl_msgs::TrajectoryBatch moved;
  pgmorl_sim::toMsg(std::move(tmp), moved);
  pgmorl_sim::Trajectory back2;
  pgmorl_sim::fromMsg(std::move(moved), back2);
  expectSame(t, back2);
}

TEST(SimConversions, RoundTripThroughWireFormat)
{
  const pgmorl_sim::Trajectory t = realRollout();
  pgmorl_msgs::TrajectoryBatch msg;
  pgmorl_sim::toMsg(t, msg);
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, msg);
  pgmorl_msgs::TrajectoryBatch wire;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, wire);
  pgmorl_sim::Trajectory back;
  pgmorl_sim::fromMsg(wire, back);
  expectSame(t, back);
}

TEST(SimConversions, RejectsInconsistentBatches)
{
  pgmorl_msgs::TrajectoryBatch good;
  pgmorl_sim::toMsg(realRollout(), good);
  pgmorl_sim::Trajectory out;
  auto expectReject = [&](pgmorl_msgs::TrajectoryBatch bad, const char* field) {
    try
    {
      pgmorl_sim::fromMsg(bad, out);
      ADD_FAILURE() << "accepted a bad " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto bad = good;
  bad.observations.pop_back();
  expectReject(bad, "observations");
  bad = good;
  bad.num_envs = 3;  // every per-step array is now too short
  expectReject(bad, "observations");
  bad = good;
  bad.log_probs.push_back(0.0f);
  expectReject(bad, "log_probs");
  bad = good;
  bad.truncated.clear();
  expectReject(bad, "truncated");
  bad = good;
  bad.episode_lengths.push_back(3);
  expectReject(bad, "episode_objectives");
  bad = good;
  bad.final_observations.resize(5);
  expectReject(bad, "final_observations");
  bad = good;
  bad.obs_stats.var.pop_back();
  expectReject(bad, "var");
}

namespace
{
// A real deterministic evaluation of a fresh MO-Hopper-v2 policy over three episodes.
pgmorl_sim::EvalResult realEvaluation()
{
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(pgmorl::NetShape{ 11, 3, 2, 64 }, 9);
  return pgmorl_sim::evaluate(p, "MO-Hopper-v2", 3, 5);
}

void expectSame(const pgmorl_sim::EvalResult& a, const pgmorl_sim::EvalResult& b)
{
  EXPECT_TRUE(sameBits(a.mean_objectives, b.mean_objectives));
  EXPECT_TRUE(sameBits(a.episode_objectives, b.episode_objectives));
  EXPECT_TRUE(sameBits(a.episode_lengths, b.episode_lengths));
}
}  // namespace

TEST(SimConversions, EvaluationRoundTripCopyMoveAndWire)
{
  const pgmorl_sim::EvalResult r = realEvaluation();
  ASSERT_EQ(r.mean_objectives.size(), 2u);
  ASSERT_EQ(r.episode_lengths.size(), 3u);
  pgmorl_msgs::Evaluate::Response msg;
  msg.success = true;
  pgmorl_sim::toMsg(r, msg);
  EXPECT_TRUE(msg.success);  // left as the server set it
  pgmorl_sim::EvalResult back;
  pgmorl_sim::fromMsg(msg, back);
  expectSame(r, back);
  // the mean is the mean of the episodes (the message carries what evaluate computed)
  for (int j = 0; j < 2; ++j)
    EXPECT_NEAR(back.mean_objectives[j],
                (back.episode_objectives[j] + back.episode_objectives[2 + j] + back.episode_objectives[4 + j]) / 3.0,
                1e-9 * (1.0 + std::abs(back.mean_objectives[j])));

  pgmorl_sim::EvalResult tmp = r;
  pgmorl_msgs::Evaluate::Response moved;
  pgmorl_sim::toMsg(std::move(tmp), moved);
  pgmorl_sim::EvalResult back2;
  pgmorl_sim::fromMsg(std::move(moved), back2);
  expectSame(r, back2);

  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, msg);
  pgmorl_msgs::Evaluate::Response wire;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, wire);
  pgmorl_sim::EvalResult back3;
  pgmorl_sim::fromMsg(wire, back3);
  expectSame(r, back3);
}

TEST(SimConversions, RejectsInconsistentEvaluations)
{
  pgmorl_msgs::Evaluate::Response good;
  pgmorl_sim::toMsg(realEvaluation(), good);
  pgmorl_sim::EvalResult out;
  auto expectReject = [&](const pgmorl_msgs::Evaluate::Response& bad, const char* field) {
    try
    {
      pgmorl_sim::fromMsg(bad, out);
      ADD_FAILURE() << "accepted a bad " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto bad = good;
  bad.mean_objectives.clear();
  expectReject(bad, "mean_objectives");
  bad = good;
  bad.episode_lengths.clear();
  expectReject(bad, "episode_lengths");
  bad = good;
  bad.episode_objectives.pop_back();
  expectReject(bad, "episode_objectives has 5 values, expected 6");
  bad = good;
  bad.episode_lengths.push_back(10);
  expectReject(bad, "expected 8");
  bad = good;
  bad.mean_objectives.push_back(1.0);  // three objectives: 9 values expected
  expectReject(bad, "expected 9");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
