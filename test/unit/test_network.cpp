// Networks: forward against a naive loop implementation; backward against finite differences
// (in double, of the float network evaluated in double via the naive loop).
#include <gtest/gtest.h>

#include "pgmorl/test_support/naive_mlp.h"

#include <cmath>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"

using namespace pgmorl;

TEST(Network, ParamCountsMatchLayout) {
  NetShape s{11, 3, 2, 64};
  EXPECT_EQ(GaussianActor::numParams(s), size_t(64 * 11 + 64 + 64 * 64 + 64 + 3 * 64 + 3 + 3));
  EXPECT_EQ(VectorCritic::numParams(s), size_t(64 * 11 + 64 + 64 * 64 + 64 + 2 * 64 + 2));
  EXPECT_THROW(GaussianActor(NetShape{0, 3, 2, 64}), std::invalid_argument);
}

TEST(Network, ForwardMatchesNaive) {
  NetShape s{5, 3, 2, 8};
  PolicyState ps = PolicyState::fresh(s, 3);
  Rng rng(1);
  for (auto& v : ps.actor) v += 0.1f * static_cast<float>(rng.normal());  // non-zero biases too
  for (auto& v : ps.critic) v += 0.1f * static_cast<float>(rng.normal());
  GaussianActor actor(s);
  std::copy(ps.actor.begin(), ps.actor.end(), actor.params());
  VectorCritic critic(s);
  std::copy(ps.critic.begin(), ps.critic.end(), critic.params());
  const int n = 7;
  std::vector<float> x(n * s.obs_dim);
  for (auto& v : x) v = static_cast<float>(rng.normal());
  std::vector<float> mean(n * s.act_dim), val(n * s.obj_dim);
  actor.forwardMean(x.data(), n, mean.data());
  critic.forward(x.data(), n, val.data());
  std::vector<double> xd(x.begin(), x.end());
  std::vector<double> pa(ps.actor.begin(), ps.actor.end()), pc(ps.critic.begin(), ps.critic.end());
  auto m_ref = pgmorl::test_support::naiveMlp(pa, s.obs_dim, s.hidden, s.act_dim, xd, n);
  auto v_ref = pgmorl::test_support::naiveMlp(pc, s.obs_dim, s.hidden, s.obj_dim, xd, n);
  for (int i = 0; i < n * s.act_dim; ++i) EXPECT_NEAR(mean[i], m_ref[i], 2e-5);
  for (int i = 0; i < n * s.obj_dim; ++i) EXPECT_NEAR(val[i], v_ref[i], 2e-5);
  EXPECT_EQ(actor.logStd()[0], ps.actor[ps.actor.size() - 3]);
  // single-sample forward gives the same as the batched one
  std::vector<float> m1(s.act_dim);
  actor.forwardMean(x.data() + 2 * s.obs_dim, 1, m1.data());
  for (int i = 0; i < s.act_dim; ++i) EXPECT_NEAR(m1[i], mean[2 * s.act_dim + i], 1e-6);
}

TEST(Network, BackwardMatchesFiniteDifferences) {
  const int in = 4, h = 6, out = 3, n = 5;
  Rng rng(11);
  std::vector<float> p(mlpNumParams(in, h, out));
  for (auto& v : p) v = 0.5f * static_cast<float>(rng.normal());
  std::vector<float> x(n * in), dy(n * out);
  for (auto& v : x) v = static_cast<float>(rng.normal());
  for (auto& v : dy) v = static_cast<float>(rng.normal());
  MlpCache c;
  std::vector<float> y(n * out), g(p.size(), 0.0f);
  mlpForward(p.data(), in, h, out, x.data(), n, c, y.data());
  mlpBackward(p.data(), in, h, out, x.data(), n, c, dy.data(), g.data());
  // L(p) = sum dy . y(p), differentiated centrally in double
  std::vector<double> pd(p.begin(), p.end()), xd(x.begin(), x.end());
  const double eps = 1e-6;
  for (size_t k = 0; k < p.size(); ++k) {
    auto pp = pd, pm = pd;
    pp[k] += eps;
    pm[k] -= eps;
    auto yp = pgmorl::test_support::naiveMlp(pp, in, h, out, xd, n), ym = pgmorl::test_support::naiveMlp(pm, in, h, out, xd, n);
    double fd = 0;
    for (int i = 0; i < n * out; ++i) fd += dy[i] * (yp[i] - ym[i]) / (2 * eps);
    EXPECT_NEAR(g[k], fd, 1e-4 * (1 + std::abs(fd))) << "param " << k;
  }
  // backward accumulates: a second call doubles the gradient
  std::vector<float> g2 = g;
  mlpBackward(p.data(), in, h, out, x.data(), n, c, dy.data(), g2.data());
  for (size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(g2[k], 2 * g[k], 1e-5 * (1 + std::abs(g[k])));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
