// rostest client of sim_node (MO-Hopper-v2, max_sessions 4, max_envs 8, max_steps 4096,
// max_episodes 5, see sim_node.test): calls every service on success and failure paths and
// compares the served results with the same computation done in this process by the library.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/SimInfo.h>
#include <pgmorl_msgs/SimReset.h>
#include <pgmorl_msgs/SimStep.h>
#include <pgmorl_sim/conversions.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>

namespace
{
const std::string kNode = "/sim_node/";
const std::string kProblem = "MO-Hopper-v2";

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

pgmorl::NetShape hopperShape()
{
  pgmorl::NetShape s;
  s.obs_dim = 11;
  s.act_dim = 3;
  s.obj_dim = 2;
  return s;
}

template <typename Srv>
Srv callOk(const std::string& name, Srv srv)
{
  // These tests are about the server's answers; a call that fails in roscpp's transport (seen once
  // in ~15 runs on a loaded machine: one fresh connection refused between two that worked) is tried
  // once more, when the service answers a probe connection again, before it counts.
  ros::ServiceClient c = ros::NodeHandle().serviceClient<Srv>(kNode + name);
  if (!c.call(srv))
  {
    EXPECT_TRUE(c.waitForExistence(ros::Duration(30.0))) << name << ": the service no longer accepts connections";
    EXPECT_TRUE(c.call(srv)) << name << ": the ROS call itself failed twice";
  }
  return srv;
}

pgmorl_msgs::Rollout rolloutRequest(const pgmorl::PolicyState& p, uint32_t session, uint32_t envs, uint32_t steps,
                                    uint64_t seed)
{
  pgmorl_msgs::Rollout srv;
  srv.request.problem = kProblem;
  srv.request.session_id = session;
  srv.request.num_envs = envs;
  srv.request.steps_per_env = steps;
  srv.request.seed = seed;
  srv.request.env_seed = 5;
  pgmorl::toMsg(p, srv.request.policy);
  return srv;
}
}  // namespace

TEST(SimNode, Info)
{
  pgmorl_msgs::SimInfo srv = callOk("info", pgmorl_msgs::SimInfo());
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(kProblem);
  EXPECT_EQ(srv.response.problem, kProblem);
  EXPECT_EQ(srv.response.obs_dim, 11u);
  EXPECT_EQ(srv.response.act_dim, 3u);
  EXPECT_EQ(srv.response.obj_dim, 2u);
  EXPECT_EQ(srv.response.objective_names, info.objective_names);
  EXPECT_EQ(srv.response.action_low, (std::vector<double>{-2.0, -2.0, -4.0}));
  EXPECT_EQ(srv.response.action_high, (std::vector<double>{2.0, 2.0, 4.0}));
  EXPECT_EQ(srv.response.horizon, 500u);
  EXPECT_EQ(srv.response.frame_skip, 5u);
  EXPECT_NEAR(srv.response.dt, 0.01, 1e-12);
  EXPECT_EQ(srv.response.num_threads, 2u);
  EXPECT_EQ(srv.response.max_envs, 8u);
  EXPECT_EQ(srv.response.max_steps, 4096u);
}

TEST(SimNode, ResetAndStepMatchTheLibrary)
{
  ros::NodeHandle nh;
  ros::ServiceClient reset = nh.serviceClient<pgmorl_msgs::SimReset>(kNode + "reset", true);
  ros::ServiceClient step = nh.serviceClient<pgmorl_msgs::SimStep>(kNode + "step", true);
  pgmorl_msgs::SimReset r;
  r.request.session_id = 0;
  r.request.seed = 3;
  ASSERT_TRUE(reset.call(r));
  ASSERT_TRUE(r.response.success) << r.response.message;
  const uint32_t id = r.response.session_id;
  EXPECT_GT(id, 0u);

  auto env = pgmorl_sim::makeEnv(kProblem);
  std::vector<double> obs(11), rew(2);
  env->reset(3, obs.data());
  EXPECT_TRUE(sameBits(r.response.observation, obs));

  // a fixed action pattern until the episode ends (at the latest by the 500-step time limit);
  // every response bit-identical to the local env
  bool ended = false;
  for (int t = 0; t < 500 && !ended; ++t)
  {
    pgmorl_msgs::SimStep s;
    s.request.session_id = id;
    s.request.action = {std::sin(0.3 * t) * 2.5, std::cos(0.2 * t), -3.0 + 0.1 * t};  // first one gets clipped
    ASSERT_TRUE(step.call(s));
    ASSERT_TRUE(s.response.success) << s.response.message;
    const pgmorl_sim::StepResult lr = env->step(s.request.action.data(), obs.data(), rew.data());
    EXPECT_TRUE(sameBits(s.response.observation, obs)) << "step " << t;
    EXPECT_TRUE(sameBits(s.response.reward, rew)) << "step " << t;
    EXPECT_EQ(s.response.terminated, lr.terminated);
    EXPECT_EQ(s.response.truncated, lr.truncated);
    EXPECT_EQ(s.response.unstable, lr.unstable);
    EXPECT_EQ(s.response.episode_step, static_cast<uint32_t>(t + 1));
    if (lr.terminated || lr.truncated)
    {
      ended = true;
      // stepping an ended episode is refused until the next reset
      pgmorl_msgs::SimStep again = s;
      ASSERT_TRUE(step.call(again));
      EXPECT_FALSE(again.response.success);
      EXPECT_TRUE(contains(again.response.message, "reset")) << again.response.message;
    }
  }
  EXPECT_TRUE(ended);

  // failure paths
  pgmorl_msgs::SimStep bad;
  bad.request.session_id = id;
  bad.request.action = {0.0, 0.0};
  ASSERT_TRUE(step.call(bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "2") && contains(bad.response.message, "3")) << bad.response.message;
  bad.request.action = {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  ASSERT_TRUE(step.call(bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "finite")) << bad.response.message;
  bad.request.session_id = 9999;
  bad.request.action = {0.0, 0.0, 0.0};
  ASSERT_TRUE(step.call(bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "unknown session 9999")) << bad.response.message;
  pgmorl_msgs::SimReset badReset;
  badReset.request.session_id = 9999;
  ASSERT_TRUE(reset.call(badReset));
  EXPECT_FALSE(badReset.response.success);
  EXPECT_TRUE(contains(badReset.response.message, "unknown session")) << badReset.response.message;

  // a reset of the existing session restarts it deterministically
  r.request.session_id = id;
  ASSERT_TRUE(reset.call(r));
  ASSERT_TRUE(r.response.success) << r.response.message;
  EXPECT_EQ(r.response.session_id, id);
  env->reset(3, obs.data());
  EXPECT_TRUE(sameBits(r.response.observation, obs));
}

TEST(SimNode, RolloutMatchesTheLibraryAcrossCalls)
{
  ros::ServiceClient client = ros::NodeHandle().serviceClient<pgmorl_msgs::Rollout>(kNode + "rollout", true);
  const pgmorl::PolicyState fresh = pgmorl::PolicyState::fresh(hopperShape(), 11);

  // in process: the same session sequence (3 calls of 300 steps x 3 envs, stats carried over)
  pgmorl::PolicyState local = fresh;
  pgmorl_sim::RolloutSession session(kProblem, 3, 5, 1);
  pgmorl::PolicyState remote = fresh;
  uint32_t id = 0;
  int episodes = 0;
  for (int call = 0; call < 3; ++call)
  {
    pgmorl_sim::Trajectory expected;
    session.collect(local, 300, 100 + call, expected);
    pgmorl_msgs::Rollout srv = rolloutRequest(remote, id, 3, 300, 100 + call);
    ASSERT_TRUE(client.call(srv));
    ASSERT_TRUE(srv.response.success) << srv.response.message;
    if (call == 0)
      id = srv.response.session_id;
    EXPECT_EQ(srv.response.session_id, id);
    pgmorl_sim::Trajectory got;
    pgmorl_sim::fromMsg(srv.response.batch, got);
    EXPECT_EQ(got.num_envs, 3);
    EXPECT_EQ(got.steps_per_env, 300);
    EXPECT_TRUE(sameBits(got.observations, expected.observations)) << "call " << call;
    EXPECT_TRUE(sameBits(got.actions, expected.actions));
    EXPECT_TRUE(sameBits(got.log_probs, expected.log_probs));
    EXPECT_TRUE(sameBits(got.rewards, expected.rewards));
    EXPECT_TRUE(sameBits(got.terminated, expected.terminated));
    EXPECT_TRUE(sameBits(got.truncated, expected.truncated));
    EXPECT_TRUE(sameBits(got.final_observations, expected.final_observations));
    EXPECT_TRUE(sameBits(got.episode_objectives, expected.episode_objectives));
    EXPECT_TRUE(sameBits(got.episode_lengths, expected.episode_lengths));
    EXPECT_TRUE(got.obs_stats == local.obs_rms);
    EXPECT_TRUE(got.obs_stats == expected.obs_stats);
    remote.obs_rms = got.obs_stats;  // the learner carries the returned statistics forward
    episodes += static_cast<int>(got.episode_lengths.size());
  }
  EXPECT_GT(episodes, 0) << "900 steps of a random hopper should finish episodes";

  // close the session without stepping it (steps_per_env 0); afterwards its id is unknown
  pgmorl_msgs::Rollout closing = rolloutRequest(remote, id, 3, 0, 7);
  closing.request.close_session = true;
  ASSERT_TRUE(client.call(closing));
  EXPECT_TRUE(closing.response.success) << closing.response.message;
  EXPECT_TRUE(closing.response.batch.observations.empty());
  ASSERT_TRUE(client.call(closing));
  EXPECT_FALSE(closing.response.success);
  EXPECT_TRUE(contains(closing.response.message, "nothing to close")) << closing.response.message;
  pgmorl_msgs::Rollout after = rolloutRequest(remote, id, 3, 10, 7);
  ASSERT_TRUE(client.call(after));
  EXPECT_FALSE(after.response.success);
  EXPECT_TRUE(contains(after.response.message, "unknown session")) << after.response.message;
}

TEST(SimNode, RolloutRejectsBadRequests)
{
  ros::ServiceClient client = ros::NodeHandle().serviceClient<pgmorl_msgs::Rollout>(kNode + "rollout", true);
  const pgmorl::PolicyState p = pgmorl::PolicyState::fresh(hopperShape(), 2);
  auto expectRejected = [&](pgmorl_msgs::Rollout srv, std::initializer_list<const char*> parts) {
    ASSERT_TRUE(client.call(srv));
    EXPECT_FALSE(srv.response.success);
    EXPECT_TRUE(srv.response.batch.observations.empty());
    for (const char* part : parts)
      EXPECT_TRUE(contains(srv.response.message, part)) << "'" << part << "' not in: " << srv.response.message;
  };
  auto req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.problem = "MO-Ant-v2";
  expectRejected(req, {"MO-Ant-v2", "MO-Hopper-v2"});
  expectRejected(rolloutRequest(p, 0, 0, 10, 1), {"num_envs", "0"});
  expectRejected(rolloutRequest(p, 0, 9, 10, 1), {"num_envs", "9", "8"});
  expectRejected(rolloutRequest(p, 0, 2, 0, 1), {"steps_per_env"});
  expectRejected(rolloutRequest(p, 0, 8, 1000, 1), {"8000", "4096"});
  expectRejected(rolloutRequest(p, 0, 2, 4000000000u, 1), {"8000000000", "4096"});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.actor_params.pop_back();
  expectRejected(req, {"actor_params", std::to_string(p.actor.size() - 1).c_str(), std::to_string(p.actor.size()).c_str()});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.actor_params[7] = std::numeric_limits<float>::infinity();
  expectRejected(req, {"non-finite"});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.obs_dim = 17;
  expectRejected(req, {"obs_dim", "17", "11"});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.obs_stats.mean.resize(4);
  expectRejected(req, {"obs_stats", "4", "11"});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.obs_stats.var[0] = std::numeric_limits<double>::quiet_NaN();
  expectRejected(req, {"obs_stats", "non-finite"});
  req = rolloutRequest(p, 0, 2, 10, 1);
  req.request.policy.hidden_dim = 100000;
  expectRejected(req, {"hidden_dim", "100000"});
  expectRejected(rolloutRequest(p, 4242, 2, 10, 1), {"unknown session 4242"});

  // a session keeps its number of envs
  pgmorl_msgs::Rollout ok = rolloutRequest(p, 0, 2, 10, 1);
  ASSERT_TRUE(client.call(ok));
  ASSERT_TRUE(ok.response.success) << ok.response.message;
  expectRejected(rolloutRequest(p, ok.response.session_id, 3, 10, 1), {"2 envs", "3"});

  // the session limit (4): open until refused, then close them all again
  std::vector<uint32_t> opened = {ok.response.session_id};
  bool refused = false;
  for (int i = 0; i < 6 && !refused; ++i)
  {
    pgmorl_msgs::Rollout more = rolloutRequest(p, 0, 1, 5, 1);
    ASSERT_TRUE(client.call(more));
    if (more.response.success)
      opened.push_back(more.response.session_id);
    else
    {
      refused = true;
      EXPECT_TRUE(contains(more.response.message, "too many sessions")) << more.response.message;
    }
  }
  EXPECT_TRUE(refused);
  EXPECT_LE(opened.size(), 4u);
  for (uint32_t id : opened)
  {
    pgmorl_msgs::Rollout c = rolloutRequest(p, id, id == ok.response.session_id ? 2 : 1, 1, 1);
    c.request.close_session = true;
    ASSERT_TRUE(client.call(c));
    EXPECT_TRUE(c.response.success) << c.response.message;
  }
  // a single-env session id is not a rollout session
  pgmorl_msgs::SimReset r = callOk("reset", pgmorl_msgs::SimReset());
  ASSERT_TRUE(r.response.success) << r.response.message;
  expectRejected(rolloutRequest(p, r.response.session_id, 1, 5, 1), {"single-env"});

  // the node is still alive and serving
  EXPECT_TRUE(callOk("info", pgmorl_msgs::SimInfo()).response.success);
}

TEST(SimNode, EvaluateMatchesTheLibrary)
{
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(hopperShape(), 21);
  for (size_t i = 0; i < p.obs_rms.mean.size(); ++i)  // non-trivial frozen statistics
  {
    p.obs_rms.mean[i] = 0.1 * static_cast<double>(i);
    p.obs_rms.var[i] = 0.5 + 0.2 * static_cast<double>(i);
  }
  pgmorl_msgs::Evaluate srv;
  srv.request.problem = kProblem;
  pgmorl::toMsg(p, srv.request.policy);
  srv.request.num_episodes = 2;
  srv.request.seed = 40;
  srv = callOk("evaluate", srv);
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  const pgmorl_sim::EvalResult expected = pgmorl_sim::evaluate(p, kProblem, 2, 40);
  EXPECT_TRUE(sameBits(srv.response.mean_objectives, expected.mean_objectives));
  EXPECT_TRUE(sameBits(srv.response.episode_objectives, expected.episode_objectives));
  EXPECT_TRUE(sameBits(srv.response.episode_lengths, expected.episode_lengths));
  ASSERT_EQ(srv.response.mean_objectives.size(), 2u);
  ASSERT_EQ(srv.response.episode_lengths.size(), 2u);
  // hand check: the mean is the mean of the two episode sums
  EXPECT_DOUBLE_EQ(srv.response.mean_objectives[0],
                   0.5 * (srv.response.episode_objectives[0] + srv.response.episode_objectives[2]));

  auto bad = srv;
  bad.request.num_episodes = 0;
  bad = callOk("evaluate", bad);
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "num_episodes")) << bad.response.message;
  bad.request.num_episodes = 6;
  bad = callOk("evaluate", bad);
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "6") && contains(bad.response.message, "5")) << bad.response.message;
  bad = srv;
  bad.request.problem = "MO-Swimmer-v2";
  bad = callOk("evaluate", bad);
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "MO-Swimmer-v2")) << bad.response.message;
  bad = srv;
  bad.request.policy.act_dim = 6;
  bad = callOk("evaluate", bad);
  EXPECT_FALSE(bad.response.success);
  EXPECT_TRUE(contains(bad.response.message, "act_dim")) << bad.response.message;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node");
  ros::NodeHandle keep;  // keeps this node registered between the tests (roscpp shuts a node down when its last NodeHandle goes)
  if (!ros::service::waitForService(kNode + "evaluate", ros::Duration(30.0)))
  {
    ADD_FAILURE() << "sim_node services did not come up";
    return 1;
  }
  return RUN_ALL_TESTS();
}
