// Learning with real physics: weight (1, 0) (running speed only) on MO-Hopper-v2, fixed seed and
// budget; the evaluated speed objective of the deterministic policy must improve clearly.
// Also: the in-process learner is deterministic (same seed -> identical policy state), and an
// injected rollout function gives the same result as the built-in session.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

using namespace pgmorl_learner;

namespace {
const char* kProblem = "MO-Hopper-v2";
// Budget: 20 PPO iterations of 2048 x 4 steps (17-28 s here at 4k-10k env steps/s, 1 thread).
// Measured on this machine (policy seed 0, env seed 0): the evaluated speed objective goes
// 98.4 (initial) -> 338 (iter 5) -> 394 (iter 12) -> 567 (iter 15) -> 1032 (iter 19); an earlier
// build with a different float summation order gave 98.4 -> 313 -> 429 (iter 15) -> 610 (iter 19).
// Threshold 400 (about 4x the initial value) sits well below both final values; it is applied to the
// median of three seeds.
constexpr int kIters = 20;
constexpr double kThreshold = 400.0;
pgmorl::PolicyState freshFor(const pgmorl_sim::ProblemInfo& info, uint64_t seed) {
  return pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, seed);
}
}  // namespace

namespace {
// A learner on the in-process MuJoCo simulator (what learner_node does with in_process:=true).
struct Local {
  pgmorl_sim::InProcessSim sim;
  MopgLearner learner;
  Local(const MopgConfig& cfg, const pgmorl::PolicyState& state, std::vector<double> w, uint64_t seed,
        const std::string& problem = kProblem)
      : sim(pgmorl_sim::inProcessSim(problem, cfg.num_envs, seed)),
        learner(cfg, state, std::move(w), seed, sim.rollout, sim.evaluate) {}
};
}  // namespace

TEST(MopgLearning, HopperSpeedImproves) {
  // Three policy/env seeds, so the verdict does not hang on one trajectory: floating-point results
  // differ between CPUs (vector width, FMA) and compilers, and one seed's curve moves with them. The
  // median of the last speeds must pass the threshold and every seed must at least double its start.
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  const int iters = std::getenv("PGMORL_LEARN_ITERS") ? std::atoi(std::getenv("PGMORL_LEARN_ITERS")) : kIters;
  std::vector<double> lasts;
  for (uint64_t seed : {0u, 1u, 2u}) {
    MopgConfig cfg;  // the reference's settings (config/hopper_v2.yaml's learner section)
    cfg.total_iterations = 976;
    Local local(cfg, freshFor(info, seed), {1.0, 0.0}, seed);
    MopgLearner& learner = local.learner;
    const double f0 = pgmorl_sim::evaluate(learner.state(), kProblem, 1, seed).mean_objectives[0];
    double best = -1e9, last = 0;
    for (int j = 0; j < iters; ++j) {
      IterationReport r = learner.iterate(j);
      std::printf("seed %lu iter %d: speed %.2f height %.2f len %u | pl %.4f vl %.4f kl %.4f clip %.3f | %.0f steps/s\n",
                  static_cast<unsigned long>(seed), j, r.objectives[0], r.objectives[1], r.eval_lengths[0],
                  r.policy_loss, r.value_loss, r.approx_kl, r.clip_fraction, r.env_steps_per_sec);
      ASSERT_TRUE(std::isfinite(r.policy_loss) && std::isfinite(r.value_loss));
      best = std::max(best, r.objectives[0]);
      last = r.objectives[0];
    }
    std::printf("seed %lu: initial speed objective %.2f, best %.2f, last %.2f\n", static_cast<unsigned long>(seed), f0,
                best, last);
    EXPECT_GT(best, 2.0 * f0) << "seed " << seed;
    lasts.push_back(last);
  }
  std::sort(lasts.begin(), lasts.end());
  EXPECT_GT(lasts[1], kThreshold) << "median of the last speeds; all: " << lasts[0] << " " << lasts[1] << " " << lasts[2];
}

namespace {
MopgConfig smallConfig(const pgmorl_sim::ProblemInfo&) {
  MopgConfig cfg;
  cfg.total_iterations = 100;
  cfg.steps_per_env = 128;  // 512 transitions, minibatches of 16
  return cfg;
}
}  // namespace

TEST(MopgLearner, DeterministicAndSameWithInjectedRollout) {
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  const MopgConfig cfg = smallConfig(info);
  Local la(cfg, freshFor(info, 1), {0.3, 0.7}, 5), lb(cfg, freshFor(info, 1), {0.3, 0.7}, 5);
  MopgLearner& a = la.learner;
  MopgLearner& b = lb.learner;
  // injected rollout / evaluation functions (what learner_node does through sim_node's services)
  auto sess = std::make_shared<pgmorl_sim::RolloutSession>(kProblem, cfg.num_envs, 5, 2);
  int rollout_calls = 0, eval_calls = 0;
  RolloutFn roll = [sess, &rollout_calls](const pgmorl::ActorPolicy& p, int T, uint64_t seed,
                                          pgmorl_sim::Trajectory& out) {
    ++rollout_calls;
    pgmorl::RunningMeanStd rms = p.obs_rms;
    sess->collect(p.shape, p.actor.data(), rms, T, seed, out);
  };
  EvalFn ev = [&eval_calls](const pgmorl::ActorPolicy& p, int episodes, uint64_t seed) {
    ++eval_calls;
    return pgmorl_sim::evaluate(p, kProblem, episodes, seed);
  };
  MopgLearner c(cfg, freshFor(info, 1), {0.3, 0.7}, 5, roll, ev);
  for (uint32_t j = 10; j < 12; ++j) {
    const IterationReport ra = a.iterate(j), rb = b.iterate(j), rc = c.iterate(j);
    EXPECT_EQ(ra.objectives, rb.objectives);
    EXPECT_EQ(ra.objectives, rc.objectives);
    EXPECT_EQ(ra.policy_loss, rc.policy_loss);
    EXPECT_DOUBLE_EQ(ra.learning_rate, 3e-4 * (1.0 - j / 100.0));  // linear decay over the global index
  }
  EXPECT_TRUE(a.state() == b.state());
  EXPECT_TRUE(a.state() == c.state());
  EXPECT_EQ(rollout_calls, 2);
  EXPECT_EQ(eval_calls, 2);
  // the whole state moved: 2 iterations x 10 epochs x 32 minibatches of Adam steps, both normalisers
  EXPECT_EQ(a.state().adam_step, 2u * 10 * 32);
  EXPECT_DOUBLE_EQ(a.state().obs_rms.count, 1e-4 + cfg.num_envs + 2.0 * 128 * cfg.num_envs);
  EXPECT_DOUBLE_EQ(a.state().obj_rms.count, 1e-4 + 2.0 * 128 * cfg.num_envs);
  // the inherited state continues: a new task from a's state (new weight) starts from its Adam moments
  Local ld(cfg, a.state(), {1.0, 0.0}, 5);
  MopgLearner& d = ld.learner;
  d.iterate(12);
  EXPECT_EQ(d.state().adam_step, 3u * 10 * 32);
}

TEST(MopgLearner, RejectsMismatchedTasks) {
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  const MopgConfig cfg = smallConfig(info);
  try {
    Local bad(cfg, freshFor(info, 0), {0.2, 0.3, 0.5}, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("weight has 3"), std::string::npos) << m;
    EXPECT_NE(m.find("2 objectives"), std::string::npos) << m;
  }
  // a 3-objective policy on the 2-objective simulator: the simulator refuses the first rollout,
  // naming both sizes
  const auto& v3 = pgmorl_sim::problemInfo("MO-Hopper-v3");
  Local wrong(cfg, freshFor(v3, 0), {0.2, 0.3, 0.5}, 0);
  try {
    wrong.learner.iterate(0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3"), std::string::npos) << e.what();
  }
  MopgConfig badcfg = cfg;
  badcfg.minibatches = 0;
  EXPECT_THROW(Local(badcfg, freshFor(info, 0), {0.5, 0.5}, 0), std::invalid_argument);
  // the simulator is the caller's: a learner without one is refused
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(kProblem, cfg.num_envs, 0);
  EXPECT_THROW(MopgLearner(cfg, freshFor(info, 0), {0.5, 0.5}, 0, nullptr, sim.evaluate), std::invalid_argument);
  EXPECT_THROW(MopgLearner(cfg, freshFor(info, 0), {0.5, 0.5}, 0, sim.rollout, nullptr), std::invalid_argument);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
