// The problem's observation made from a robot's standard messages (robot_io.h) against the env's
// own observation, for every registered problem along real trajectories: bit for bit where the
// robot has no free root, to rounding where the root's linear velocity is rotated into the body
// frame and back. Bad input is refused with a message and changes nothing. PolicyController's
// steps against evaluate() of the same policy, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/policy_controller.h"
#include "pgmorl_sim/robot_io.h"
#include "pgmorl_sim/rollout.h"

namespace {

using namespace pgmorl_sim;

// What a driver would publish of env's state, given to a builder.
void transmit(const RobotLayout& l, Env& env, ObservationBuilder& b) {
  std::vector<double> pos, vel;
  readJoints(l, env.data(), pos, vel);
  b.setJoints(l.joint_names, pos, vel);
  if (l.has_root) b.setRoot(readRoot(l, env.data()));
  if (!l.extra_fields.empty()) {
    const auto ex = readExtras(l, env.model(), const_cast<mjData*>(env.data()));
    std::vector<unsigned> sizes;
    std::vector<double> data;
    for (const auto& f : ex) {
      sizes.push_back(static_cast<unsigned>(f.size()));
      data.insert(data.end(), f.begin(), f.end());
    }
    b.setExtras(l.extra_fields, sizes, data);
  }
}

TEST(RobotIo, ObservationFromMessagesIsTheProblemsOwn) {
  for (const ProblemInfo& info : registry()) {
    SCOPED_TRACE(info.name);
    auto env = makeEnv(info.name);
    ObservationBuilder b(info.name);
    const RobotLayout& l = b.layout();
    EXPECT_EQ(l.has_root, info.name == "MO-Ant-v2" || info.name == "MO-Humanoid-v2");
    EXPECT_EQ(l.extra_fields, info.extra_obs_fields);
    EXPECT_EQ(static_cast<int>(l.joint_names.size()) + (l.has_root ? 6 : 0), info.nv);
    std::vector<double> obs(info.obs_dim), got(info.obs_dim), rew(info.obj_dim), act(info.act_dim);
    std::mt19937_64 gen(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    env->reset(2, obs.data());
    int steps = 0;
    double worst = 0.0;
    for (int t = 0; t < 200; ++t) {
      transmit(l, *env, b);
      b.observe(got.data());
      for (int i = 0; i < info.obs_dim; ++i) {
        if (l.has_root) {
          worst = std::max(worst, std::abs(got[i] - obs[i]) / std::max(1.0, std::abs(obs[i])));
        } else {
          ASSERT_EQ(got[i], obs[i]) << "obs[" << i << "] at step " << t;
        }
      }
      for (int i = 0; i < info.act_dim; ++i) act[i] = u(gen) * info.action_high[i];
      const StepResult r = env->step(act.data(), obs.data(), rew.data());
      ++steps;
      if (r.terminated || r.truncated) env->reset(static_cast<uint64_t>(t), obs.data());
    }
    EXPECT_LT(worst, 1e-13);
    EXPECT_EQ(steps, 200);
  }
}

TEST(RobotIo, BadMessagesAreRefusedAndChangeNothing) {
  for (const std::string problem : {"MO-HalfCheetah-v2", "MO-Humanoid-v2"}) {
    SCOPED_TRACE(problem);
    auto env = makeEnv(problem);
    ObservationBuilder b(problem);
    const RobotLayout& l = b.layout();
    std::vector<double> obs(b.info().obs_dim), before(obs.size()), after(obs.size());
    EXPECT_THROW(b.observe(before.data()), std::logic_error);  // nothing given yet
    env->reset(0, obs.data());
    transmit(l, *env, b);
    b.observe(before.data());
    std::vector<double> pos, vel;
    readJoints(l, env->data(), pos, vel);
    auto refused = [&](const std::function<void()>& f, const std::string& says) {
      try {
        f();
        ADD_FAILURE() << "accepted; expected: " << says;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      }
      b.observe(after.data());
      EXPECT_EQ(after, before);
    };
    std::vector<std::string> names = l.joint_names;
    std::vector<double> big(pos.size(), 9.0);
    refused([&] { b.setJoints({names[0]}, {1.0}, {1.0}); }, "joint state has 1 names");
    refused([&] { b.setJoints(names, big, std::vector<double>(vel.size() + 1, 0.0)); }, "velocities");
    auto wrong = names;
    wrong[1] = "elbow";
    refused([&] { b.setJoints(wrong, big, big); }, "names a joint 'elbow' that " + problem + " does not have");
    auto twice = names;
    twice[1] = twice[0];
    refused([&] { b.setJoints(twice, big, big); }, "twice");
    auto nan = big;
    nan[2] = std::nan("");
    refused([&] { b.setJoints(names, nan, big); }, "not finite");
    RootState r;
    if (!l.has_root) {
      refused([&] { b.setRoot(r); }, "has no free root");
    } else {
      r.quat[0] = 2.0;
      refused([&] { b.setRoot(r); }, "not a unit quaternion");
      const int n = l.extra_sizes[0];
      refused([&] { b.setExtras({"cinert"}, {static_cast<unsigned>(n)}, std::vector<double>(n, 0.0)); },
              "observes 4 extra fields");
      auto fields = l.extra_fields;
      std::vector<unsigned> sizes(l.extra_sizes.begin(), l.extra_sizes.end());
      size_t total = 0;
      for (unsigned s : sizes) total += s;
      auto f2 = fields;
      f2[0] = "xpos";
      refused([&] { b.setExtras(f2, sizes, std::vector<double>(total, 0.0)); }, "'xpos' is not one that");
      auto s2 = sizes;
      s2[0] += 1;
      refused([&] { b.setExtras(fields, s2, std::vector<double>(total + 1, 0.0)); }, "needs " + std::to_string(n));
      refused([&] { b.setExtras(fields, sizes, std::vector<double>(total - 1, 0.0)); }, "sizes add up to");
    }
  }
  int n = 0;
  auto env = makeEnv("MO-Hopper-v2");
  EXPECT_THROW(dataField(env->model(), const_cast<mjData*>(env->data()), "no_such_field", &n), std::invalid_argument);
  EXPECT_EQ(dataField(env->model(), const_cast<mjData*>(env->data()), "cinert", &n), env->data()->cinert);
  EXPECT_EQ(n, 10 * env->model()->nbody);
}

// The controller's steps on the env are evaluate()'s episode, bit for bit.
TEST(PolicyController, StepsAreEvaluationsSteps) {
  for (const std::string problem : {"MO-Hopper-v3", "MO-Humanoid-v2"}) {
    SCOPED_TRACE(problem);
    const ProblemInfo& info = problemInfo(problem);
    const pgmorl::PolicyState p =
        pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 12);
    const EvalResult truth = evaluate(p, problem, 1, 4);
    PolicyController c(info);
    EXPECT_THROW(c.act(nullptr, nullptr), std::logic_error);
    c.setPolicy(std::make_shared<const pgmorl::ActorPolicy>(p));
    auto env = makeEnv(problem);
    std::vector<double> obs(info.obs_dim), act(info.act_dim), rew(info.obj_dim), sum(info.obj_dim, 0.0);
    env->reset(4, obs.data());
    uint32_t len = 0;
    for (;;) {
      c.act(obs.data(), act.data());
      for (int d = 0; d < info.act_dim; ++d) {
        EXPECT_GE(act[d], info.action_low[d]);
        EXPECT_LE(act[d], info.action_high[d]);
      }
      const StepResult r = env->step(act.data(), obs.data(), rew.data());
      ++len;
      for (int j = 0; j < info.obj_dim; ++j) sum[j] += rew[j];
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(len, truth.episode_lengths[0]);
    for (int j = 0; j < info.obj_dim; ++j) EXPECT_EQ(sum[j], truth.episode_objectives[j]);
    // a policy of another problem is refused and the active one stays
    const auto& other = problemInfo("MO-Swimmer-v2");
    auto wrong = std::make_shared<const pgmorl::ActorPolicy>(
        pgmorl::PolicyState::fresh(pgmorl::NetShape{other.obs_dim, other.act_dim, other.obj_dim, 64}, 1));
    const auto active = c.policy();
    try {
      c.setPolicy(wrong);
      ADD_FAILURE() << "accepted a Swimmer policy";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("do not fit " + problem), std::string::npos) << e.what();
    }
    EXPECT_EQ(c.policy(), active);
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
