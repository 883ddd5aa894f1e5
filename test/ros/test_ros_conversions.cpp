// Round trip PolicyState / RunningMeanStd <-> pgmorl_msgs, bit-exact, and the boundary checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include <pgmorl/ros/conversions.h>

namespace
{
using pgmorl::NetShape;
using pgmorl::PolicyState;

// Bitwise equality of two arrays (distinguishes -0.0/0.0 and NaN payloads, unlike ==).
template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

NetShape hopperShape()
{
  NetShape s;
  s.obs_dim = 11;
  s.act_dim = 3;
  s.obj_dim = 2;
  s.hidden = 64;
  return s;
}

// A state whose every array holds arbitrary bit patterns (not just the fresh initialisation).
PolicyState scrambledState(const NetShape& shape, unsigned seed)
{
  PolicyState p = PolicyState::fresh(shape, seed);
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 3.0);
  for (auto& v : p.actor)
    v += static_cast<float>(nd(gen));
  for (auto& v : p.critic)
    v = static_cast<float>(nd(gen));
  p.adam_m.assign(p.actor.size() + p.critic.size(), 0.0f);
  p.adam_v.assign(p.adam_m.size(), 0.0f);
  for (auto& v : p.adam_m)
    v = static_cast<float>(nd(gen) * 1e-3);
  for (auto& v : p.adam_v)
    v = static_cast<float>(std::fabs(nd(gen)) * 1e-7);
  p.adam_step = 123456789012ULL;
  p.learning_rate = 3e-4 * (1.0 - 17.0 / 61.0);
  for (auto& v : p.obs_rms.mean)
    v = nd(gen);
  for (auto& v : p.obs_rms.var)
    v = std::fabs(nd(gen)) + 1e-12;
  p.obs_rms.count = 8192.0001;
  for (auto& v : p.obj_rms.var)
    v = std::fabs(nd(gen)) * 100.0;
  p.obj_rms.count = 4096.0001;
  return p;
}

void expectSameState(const PolicyState& a, const PolicyState& b)
{
  EXPECT_EQ(a.shape.obs_dim, b.shape.obs_dim);
  EXPECT_EQ(a.shape.act_dim, b.shape.act_dim);
  EXPECT_EQ(a.shape.obj_dim, b.shape.obj_dim);
  EXPECT_EQ(a.shape.hidden, b.shape.hidden);
  EXPECT_TRUE(sameBits(a.actor, b.actor));
  EXPECT_TRUE(sameBits(a.critic, b.critic));
  EXPECT_TRUE(sameBits(a.adam_m, b.adam_m));
  EXPECT_TRUE(sameBits(a.adam_v, b.adam_v));
  EXPECT_EQ(a.adam_step, b.adam_step);
  EXPECT_EQ(std::memcmp(&a.learning_rate, &b.learning_rate, sizeof(double)), 0);
  EXPECT_TRUE(sameBits(a.obs_rms.mean, b.obs_rms.mean));
  EXPECT_TRUE(sameBits(a.obs_rms.var, b.obs_rms.var));
  EXPECT_EQ(std::memcmp(&a.obs_rms.count, &b.obs_rms.count, sizeof(double)), 0);
  EXPECT_TRUE(sameBits(a.obj_rms.mean, b.obj_rms.mean));
  EXPECT_TRUE(sameBits(a.obj_rms.var, b.obj_rms.var));
  EXPECT_EQ(std::memcmp(&a.obj_rms.count, &b.obj_rms.count, sizeof(double)), 0);
}

// Expects f() to throw std::invalid_argument whose message contains every fragment.
template <typename F>
void expectThrowMentioning(F f, std::initializer_list<const char*> fragments)
{
  try
  {
    f();
    ADD_FAILURE() << "no exception";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string what = e.what();
    for (const char* frag : fragments)
      EXPECT_NE(what.find(frag), std::string::npos) << "'" << frag << "' missing in: " << what;
  }
}
}  // namespace

TEST(RosConversions, PolicyStateRoundTripIsBitExact)
{
  for (unsigned seed : {1u, 7u})
  {
    const PolicyState p = scrambledState(hopperShape(), seed);
    pgmorl_msgs::PolicyState msg;
    pgmorl::toMsg(p, msg);
    // the message carries the documented sizes
    EXPECT_EQ(msg.actor_params.size(), pgmorl::GaussianActor::numParams(p.shape));
    EXPECT_EQ(msg.critic_params.size(), pgmorl::VectorCritic::numParams(p.shape));
    EXPECT_EQ(msg.adam_m.size(), msg.actor_params.size() + msg.critic_params.size());
    EXPECT_EQ(msg.obs_stats.mean.size(), 11u);
    EXPECT_EQ(msg.obj_stats.var.size(), 2u);
    expectSameState(p, pgmorl::fromMsg(msg));
  }
}

TEST(RosConversions, PolicyStateRoundTripThroughSerialisation)
{
  // Through the actual ROS wire format, as a service or action would send it.
  const PolicyState p = scrambledState(hopperShape(), 3);
  pgmorl_msgs::PolicyState msg;
  pgmorl::toMsg(p, msg);
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, msg);
  pgmorl_msgs::PolicyState back;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, back);
  expectSameState(p, pgmorl::fromMsg(back));
}

TEST(RosConversions, RunningStatsRoundTrip)
{
  pgmorl::RunningMeanStd r(3);
  const double batch[6] = {1.0, -2.0, 0.5, 4.0, 8.0, -0.25};
  r.update(batch, 2);
  pgmorl_msgs::RunningStats msg;
  pgmorl::toMsg(r, msg);
  const pgmorl::RunningMeanStd back = pgmorl::fromMsg(msg, 3);
  EXPECT_EQ(back.dim(), 3);
  EXPECT_TRUE(sameBits(back.mean, r.mean));
  EXPECT_TRUE(sameBits(back.var, r.var));
  EXPECT_EQ(back.count, r.count);
  // normalising with the copy gives bit-identical output
  float a[3], b[3];
  const double x[3] = {0.3, 7.0, -1.0};
  r.normalize(x, a);
  back.normalize(x, b);
  EXPECT_EQ(std::memcmp(a, b, sizeof(a)), 0);
}

TEST(RosConversions, RunningStatsRejectsBadMessages)
{
  pgmorl_msgs::RunningStats msg;
  msg.mean = {0.0, 1.0};
  msg.var = {1.0, 1.0};
  msg.count = 1e-4;
  EXPECT_NO_THROW(pgmorl::fromMsg(msg, 2));
  expectThrowMentioning([&] { pgmorl::fromMsg(msg, 3); }, {"2", "3", "mean"});
  auto bad = msg;
  bad.var = {1.0};
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"var", "1", "2"});
  bad = msg;
  bad.var[1] = -0.5;
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"negative"});
  bad = msg;
  bad.mean[0] = std::numeric_limits<double>::quiet_NaN();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"non-finite"});
  bad = msg;
  bad.count = 0.0;
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"count"});
}

TEST(RosConversions, PolicyStateRejectsBadMessages)
{
  const PolicyState p = scrambledState(hopperShape(), 5);
  pgmorl_msgs::PolicyState msg;
  pgmorl::toMsg(p, msg);
  const size_t na = msg.actor_params.size();
  const size_t nc = msg.critic_params.size();

  auto bad = msg;
  bad.actor_params.pop_back();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); },
                        {"actor_params", std::to_string(na - 1).c_str(), std::to_string(na).c_str()});
  bad = msg;
  bad.critic_params.push_back(0.0f);
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"critic_params", std::to_string(nc + 1).c_str()});
  bad = msg;
  bad.adam_v.clear();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"adam_v", "0", std::to_string(na + nc).c_str()});
  bad = msg;
  bad.actor_params[10] = std::numeric_limits<float>::infinity();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"actor_params", "non-finite"});
  bad = msg;
  bad.obj_dim = 3;  // critic, Adam and obj_stats no longer fit
  EXPECT_THROW(pgmorl::fromMsg(bad), std::invalid_argument);
  bad = msg;
  bad.hidden_dim = 0;
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"zero dimension"});
  bad = msg;
  bad.obs_stats.mean.pop_back();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"obs_stats", "10", "11"});
}

TEST(RosConversions, ActorPolicyRoundTripsBitExactly)
{
  const PolicyState p = scrambledState(hopperShape(), 9);
  const pgmorl::ActorPolicy view(p);
  pgmorl_msgs::ActorPolicy msg;
  pgmorl::toMsg(view, msg);
  EXPECT_EQ(msg.obs_dim, 11u);
  EXPECT_EQ(msg.act_dim, 3u);
  EXPECT_EQ(msg.obj_dim, 2u);
  EXPECT_EQ(msg.hidden_dim, 64u);
  EXPECT_TRUE(sameBits(msg.actor_params, p.actor));
  EXPECT_TRUE(sameBits(msg.obs_stats.mean, p.obs_rms.mean));
  const pgmorl::ActorPolicy back = pgmorl::fromMsg(msg);
  EXPECT_TRUE(back == view);
  EXPECT_TRUE(sameBits(back.actor, p.actor));
  EXPECT_TRUE(sameBits(back.obs_rms.var, p.obs_rms.var));
  EXPECT_EQ(std::memcmp(&back.obs_rms.count, &p.obs_rms.count, sizeof(double)), 0);
  EXPECT_TRUE(pgmorl::fromMsg(msg, p.shape) == view);
  // the rebuilt actor computes exactly what the original computes
  pgmorl::GaussianActor original(p.shape), rebuilt(back.shape);
  std::copy(p.actor.begin(), p.actor.end(), original.params());
  std::copy(back.actor.begin(), back.actor.end(), rebuilt.params());
  std::vector<float> obs(4 * 11);
  for (size_t i = 0; i < obs.size(); ++i)
    obs[i] = std::sin(0.37f * static_cast<float>(i));
  std::vector<float> m1(4 * 3), m2(4 * 3);
  original.forwardMean(obs.data(), 4, m1.data());
  rebuilt.forwardMean(obs.data(), 4, m2.data());
  EXPECT_TRUE(sameBits(m1, m2));
}

TEST(RosConversions, ActorPolicyRejectsBadMessages)
{
  const PolicyState p = scrambledState(hopperShape(), 11);
  pgmorl_msgs::ActorPolicy msg;
  pgmorl::toMsg(pgmorl::ActorPolicy(p), msg);
  const size_t na = msg.actor_params.size();
  ASSERT_EQ(na, pgmorl::GaussianActor::numParams(p.shape));

  auto bad = msg;
  bad.actor_params.pop_back();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); },
                        {"actor_params", std::to_string(na - 1).c_str(), std::to_string(na).c_str()});
  bad = msg;
  bad.actor_params[7] = std::numeric_limits<float>::quiet_NaN();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"actor_params", "non-finite"});
  bad = msg;
  bad.obs_stats.var.pop_back();
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"obs_stats", "var"});
  bad = msg;
  bad.obs_stats.count = 0.0;
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"obs_stats", "count"});
  bad = msg;
  bad.act_dim = 0;
  expectThrowMentioning([&] { pgmorl::fromMsg(bad); }, {"zero dimension"});

  // against a simulator's problem: the first differing dimension is named with both numbers
  NetShape other = p.shape;
  other.obs_dim = 17;
  expectThrowMentioning([&] { pgmorl::fromMsg(msg, other); }, {"obs_dim", "11", "17"});
  other = p.shape;
  other.act_dim = 6;
  expectThrowMentioning([&] { pgmorl::fromMsg(msg, other); }, {"act_dim", "3", "6"});
  other = p.shape;
  other.hidden = 32;
  expectThrowMentioning([&] { pgmorl::fromMsg(msg, other); }, {"hidden_dim", "64", "32"});
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
