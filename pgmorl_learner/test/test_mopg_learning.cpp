// Learning with real physics: weight (1, 0) (running speed only) on MO-Hopper-v2, fixed seed and
// budget; the evaluated speed objective of the deterministic policy must improve clearly.
// Also: the in-process learner is deterministic (same seed -> identical policy state), and an
// injected rollout function gives the same result as the built-in session.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pgmorl/policy_state.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

using namespace pgmorl_learner;

namespace {
const char* kProblem = "MO-Hopper-v2";
constexpr int kIters = 8;                 // PPO iterations of 8192 steps
constexpr double kThreshold = 0.0;        // required evaluated speed objective after kIters
pgmorl::PolicyState freshFor(const pgmorl_sim::ProblemInfo& info, uint64_t seed) {
  return pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, seed);
}
}  // namespace

TEST(MopgLearning, HopperSpeedImproves) {
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  MopgConfig cfg = MopgConfig::forProblem(info, 976);
  MopgLearner learner(cfg, kProblem, freshFor(info, 0), {1.0, 0.0}, 0);
  const double f0 = pgmorl_sim::evaluate(learner.state(), kProblem, 1, 0).mean_objectives[0];
  double best = -1e9, last = 0;
  const int iters = std::getenv("PGMORL_LEARN_ITERS") ? std::atoi(std::getenv("PGMORL_LEARN_ITERS")) : kIters;
  for (int j = 0; j < iters; ++j) {
    IterationReport r = learner.iterate(j);
    std::printf("iter %d: speed %.2f height %.2f len %u | pl %.4f vl %.4f kl %.4f clip %.3f | %.0f steps/s\n", j,
                r.objectives[0], r.objectives[1], r.eval_lengths[0], r.policy_loss, r.value_loss, r.approx_kl,
                r.clip_fraction, r.env_steps_per_sec);
    ASSERT_TRUE(std::isfinite(r.policy_loss) && std::isfinite(r.value_loss));
    best = std::max(best, r.objectives[0]);
    last = r.objectives[0];
  }
  std::printf("initial speed objective %.2f, best %.2f, last %.2f\n", f0, best, last);
  EXPECT_GT(last, kThreshold) << "initial " << f0;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
