// RolloutSession / evaluate / ThreadPool against an independent replay of the same rollout with
// plain Env objects (same seeds and actions): raw observations fed to a second RunningMeanStd,
// auto-reset seeds, rewards, flags, log-probabilities and the evaluation loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

using namespace pgmorl_sim;

namespace {
const char* kProblem = "MO-Hopper-v2";

pgmorl::PolicyState policyFor(const std::string& problem, uint64_t seed) {
  const ProblemInfo& info = problemInfo(problem);
  return pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, seed);
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameTrajectory(const Trajectory& a, const Trajectory& b) {
  return sameBits(a.observations, b.observations) && sameBits(a.actions, b.actions) &&
         sameBits(a.log_probs, b.log_probs) && sameBits(a.rewards, b.rewards) && a.terminated == b.terminated &&
         a.truncated == b.truncated && a.unstable == b.unstable && sameBits(a.final_observations, b.final_observations) &&
         sameBits(a.episode_objectives, b.episode_objectives) && a.episode_lengths == b.episode_lengths &&
         a.obs_stats == b.obs_stats;
}
}  // namespace

TEST(ThreadPool, CoversEveryIndexOnceAndPropagatesErrors) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int n : {0, 1, 2, 5, 17}) {
      std::vector<std::atomic<int>> hits(n);
      for (auto& h : hits) h = 0;
      pool.parallelFor(n, [&](int i) { hits[i]++; });
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " " << n << " " << i;
    }
    EXPECT_THROW(pool.parallelFor(4, [](int i) { if (i == 3) throw std::runtime_error("x"); }), std::runtime_error);
    int ok = 0;
    pool.parallelFor(1, [&](int) { ++ok; });  // still usable after an exception
    EXPECT_EQ(ok, 1);
  }
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

TEST(RolloutSession, MatchesIndependentReplay) {
  const ProblemInfo& info = problemInfo(kProblem);
  const int E = 3, T1 = 150, T2 = 130;
  const uint64_t env_seed = 17;
  pgmorl::PolicyState p = policyFor(kProblem, 3);
  RolloutSession sess(kProblem, E, env_seed, 2);
  pgmorl::RunningMeanStd rms = p.obs_rms;
  Trajectory a, b;
  sess.collect(p.shape, p.actor.data(), rms, T1, 5, a);
  sess.collect(p.shape, p.actor.data(), rms, T2, 6, b);
  a.validate();
  b.validate();
  EXPECT_DOUBLE_EQ(a.obs_stats.count, 1e-4 + E + T1 * E);  // reset batch + T1 batches
  EXPECT_TRUE(b.obs_stats == rms);
  // episodes continue across calls: call 2 starts from call 1's final observations, without a reset batch
  for (size_t i = 0; i < a.final_observations.size(); ++i) EXPECT_EQ(b.observations[i], a.final_observations[i]);
  EXPECT_DOUBLE_EQ(rms.count, 1e-4 + E + (T1 + T2) * E);

  // independent replay with plain envs, the recorded actions and the documented reset seeds
  const int od = info.obs_dim, ad = info.act_dim, md = info.obj_dim;
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<double> obs(E * od);
  std::vector<uint64_t> episodes(E, 0);
  pgmorl::RunningMeanStd ref(od);
  for (int e = 0; e < E; ++e) {
    envs.push_back(makeEnv(kProblem));
    envs[e]->reset(env_seed + e, &obs[e * od]);
  }
  ref.update(obs.data(), E);
  std::vector<float> norm(E * od);
  for (int e = 0; e < E; ++e) ref.normalize(&obs[e * od], &norm[e * od]);
  std::vector<double> ep_sum(E * md, 0.0), rew(md), act(ad);
  std::vector<double> ep_objs;
  std::vector<uint32_t> ep_lens;
  std::vector<uint32_t> len(E, 0);
  pgmorl::MlpCache cache;
  int terminations = 0;
  for (const Trajectory* tr : {&a, &b}) {
    ep_objs.clear();
    ep_lens.clear();
    for (int t = 0; t < tr->steps_per_env; ++t) {
      for (int i = 0; i < E * od; ++i) ASSERT_EQ(tr->observations[t * E * od + i], norm[i]) << "t " << t;
      // log-probabilities of the recorded actions under the policy
      std::vector<float> mean(E * ad);
      pgmorl::GaussianActor::forwardMean(p.shape, p.actor.data(), norm.data(), E, mean.data(), cache);
      const float* ls = p.actor.data() + pgmorl::mlpNumParams(od, 64, ad);
      for (int e = 0; e < E; ++e) {
        double lp = 0;
        for (int d = 0; d < ad; ++d) {
          const double z = (tr->actions[(t * E + e) * ad + d] - mean[e * ad + d]) / std::exp(ls[d]);
          lp += -0.5 * z * z - ls[d] - 0.5 * std::log(2 * M_PI);
        }
        EXPECT_NEAR(tr->log_probs[t * E + e], lp, 1e-4);
      }
      for (int e = 0; e < E; ++e) {
        for (int d = 0; d < ad; ++d) act[d] = tr->actions[(t * E + e) * ad + d];
        const StepResult r = envs[e]->step(act.data(), &obs[e * od], rew.data());
        ++len[e];
        for (int k = 0; k < md; ++k) {
          ASSERT_EQ(tr->rewards[(t * E + e) * md + k], rew[k]);
          ep_sum[e * md + k] += rew[k];
        }
        const bool limit = envs[e]->episodeStep() >= info.horizon;
        ASSERT_EQ(tr->terminated[t * E + e], r.terminated ? 1 : 0);
        ASSERT_EQ(tr->truncated[t * E + e], limit ? 1 : 0);
        if (r.terminated || limit) {
          terminations += r.terminated;
          ep_objs.insert(ep_objs.end(), ep_sum.begin() + e * md, ep_sum.begin() + (e + 1) * md);
          ep_lens.push_back(len[e]);
          std::fill(ep_sum.begin() + e * md, ep_sum.begin() + (e + 1) * md, 0.0);
          len[e] = 0;
          ++episodes[e];
          envs[e]->reset(env_seed + e + E * episodes[e], &obs[e * od]);
        }
      }
      ref.update(obs.data(), E);
      for (int e = 0; e < E; ++e) ref.normalize(&obs[e * od], &norm[e * od]);
    }
    EXPECT_TRUE(sameBits(tr->episode_objectives, ep_objs));
    EXPECT_EQ(tr->episode_lengths, ep_lens);
    EXPECT_TRUE(sameBits(tr->final_observations, norm));
  }
  EXPECT_GT(terminations, 0);  // the random policy falls: auto-reset was exercised
  EXPECT_TRUE(ref == rms);
}

TEST(RolloutSession, DeterministicAndThreadCountIndependent) {
  pgmorl::PolicyState p = policyFor(kProblem, 1);
  Trajectory t1, t2;
  pgmorl::PolicyState p1 = p, p2 = p;
  RolloutSession s1(kProblem, 4, 0, 1), s2(kProblem, 4, 0, 2);
  s1.collect(p1, 200, 9, t1);
  s2.collect(p2, 200, 9, t2);
  EXPECT_TRUE(sameTrajectory(t1, t2));
  EXPECT_TRUE(p1.obs_rms == p2.obs_rms);
  // a different noise seed changes the actions
  RolloutSession s3(kProblem, 4, 0, 1);
  Trajectory t3;
  pgmorl::PolicyState p3 = p;
  s3.collect(p3, 200, 10, t3);
  EXPECT_FALSE(sameBits(t1.actions, t3.actions));
}

TEST(RolloutSession, ActionNoiseIsGaussianWithPolicyStd) {
  pgmorl::PolicyState p = policyFor(kProblem, 2);
  const int ad = p.shape.act_dim;
  float* ls = p.actor.data() + pgmorl::mlpNumParams(p.shape.obs_dim, 64, ad);
  ls[0] = -1.0f;  // std 0.368
  ls[1] = 0.5f;   // std 1.65
  RolloutSession s(kProblem, 2, 0, 1);
  Trajectory t;
  s.collect(p, 2000, 4, t);
  pgmorl::MlpCache cache;
  const int n = 2 * 2000;
  std::vector<float> mean(n * ad);
  pgmorl::GaussianActor::forwardMean(p.shape, p.actor.data(), t.observations.data(), n, mean.data(), cache);
  for (int d = 0; d < ad; ++d) {
    double s1 = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double z = (t.actions[i * ad + d] - mean[i * ad + d]) / std::exp(ls[d]);
      s1 += z;
      s2 += z * z;
    }
    EXPECT_NEAR(s1 / n, 0.0, 0.05) << d;
    EXPECT_NEAR(s2 / n, 1.0, 0.07) << d;
  }
}

TEST(RolloutSession, RejectsMismatchedPolicy) {
  RolloutSession s(kProblem, 2, 0, 1);
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(pgmorl::NetShape{12, 3, 2, 64}, 0);
  Trajectory t;
  try {
    s.collect(p, 10, 0, t);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("12"), std::string::npos) << m;
    EXPECT_NE(m.find("11"), std::string::npos) << m;
  }
  pgmorl::PolicyState q = policyFor(kProblem, 0);
  EXPECT_THROW(s.collect(q, 0, 0, t), std::invalid_argument);
  EXPECT_THROW(RolloutSession(kProblem, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(RolloutSession("MO-Nothing-v0", 1, 0, 1), std::invalid_argument);
}

TEST(Evaluate, DeterministicMeanActionWithFrozenStats) {
  const ProblemInfo& info = problemInfo(kProblem);
  pgmorl::PolicyState p = policyFor(kProblem, 6);
  // non-trivial frozen statistics
  for (int j = 0; j < info.obs_dim; ++j) {
    p.obs_rms.mean[j] = 0.1 * j;
    p.obs_rms.var[j] = 1.0 + 0.5 * j;
  }
  const pgmorl::RunningMeanStd before = p.obs_rms;
  EvalResult r = evaluate(p, kProblem, 2, 3);
  EXPECT_TRUE(p.obs_rms == before);
  ASSERT_EQ(r.episode_lengths.size(), 2u);
  // manual loop: fresh env, Gaussian mean, frozen normalisation, raw undiscounted sums
  std::vector<double> mean_obj(info.obj_dim, 0.0);
  for (int k = 0; k < 2; ++k) {
    auto env = makeEnv(kProblem);
    std::vector<double> obs(info.obs_dim), rew(info.obj_dim), act(info.act_dim), sum(info.obj_dim, 0.0);
    std::vector<float> no(info.obs_dim), mu(info.act_dim);
    env->reset(3 + k, obs.data());
    uint32_t len = 0;
    pgmorl::GaussianActor actor(p.shape);
    std::copy(p.actor.begin(), p.actor.end(), actor.params());
    for (;;) {
      p.obs_rms.normalize(obs.data(), no.data());
      actor.forwardMean(no.data(), 1, mu.data());
      for (int d = 0; d < info.act_dim; ++d) act[d] = mu[d];
      const StepResult s = env->step(act.data(), obs.data(), rew.data());
      ++len;
      for (int j = 0; j < info.obj_dim; ++j) sum[j] += rew[j];
      if (s.terminated || s.truncated) break;
    }
    EXPECT_EQ(r.episode_lengths[k], len);
    for (int j = 0; j < info.obj_dim; ++j) {
      EXPECT_DOUBLE_EQ(r.episode_objectives[k * info.obj_dim + j], sum[j]);
      mean_obj[j] += sum[j] / 2;
    }
  }
  for (int j = 0; j < info.obj_dim; ++j) EXPECT_NEAR(r.mean_objectives[j], mean_obj[j], 1e-9 * (1 + std::abs(mean_obj[j])));
  EvalResult r2 = evaluate(p, kProblem, 2, 3);
  EXPECT_TRUE(sameBits(r.episode_objectives, r2.episode_objectives));
  EXPECT_THROW(evaluate(p, kProblem, 0, 0), std::invalid_argument);
  EXPECT_THROW(evaluate(p, "MO-Hopper-v3", 1, 0), std::invalid_argument);  // 3 objectives vs 2
}

TEST(RolloutSession, TimeLimitTruncationIsFlagged) {
  // MO-Swimmer-v2 never terminates: every episode ends by the 500-step limit, flagged truncated
  // (not terminated) on exactly its 500th step, followed by an auto-reset.
  const char* problem = "MO-Swimmer-v2";
  const ProblemInfo& info = problemInfo(problem);
  pgmorl::PolicyState p = policyFor(problem, 0);
  RolloutSession s(problem, 2, 0, 1);
  Trajectory t;
  const int T = info.horizon + 30;
  s.collect(p, T, 0, t);
  ASSERT_EQ(t.episode_lengths.size(), 2u);
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(t.episode_lengths[e], static_cast<uint32_t>(info.horizon));
    for (int step = 0; step < T; ++step) {
      const size_t i = static_cast<size_t>(step) * 2 + e;
      EXPECT_EQ(t.terminated[i], 0);
      EXPECT_EQ(t.truncated[i], step == info.horizon - 1 ? 1 : 0) << step;
    }
  }
  // episode objective sums are the raw reward sums over the 500 steps
  for (int k = 0; k < info.obj_dim; ++k) {
    double sum = 0;
    for (int step = 0; step < info.horizon; ++step) sum += t.rewards[(static_cast<size_t>(step) * 2 + 1) * info.obj_dim + k];
    EXPECT_NEAR(t.episode_objectives[info.obj_dim + k], sum, 1e-9 * (1 + std::abs(sum)));
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
