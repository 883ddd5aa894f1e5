// The META math against independent truth: central finite differences for every gradient and
// Hessian-vector product (inner loss, surrogate, KL, the second-order meta-gradient through one
// and two inner steps), a brute-force per-sample KL and Fisher matrix, an SVD least-squares solve
// for the linear baseline, hand-computed returns/GAE, a direct solve for conjugate gradient and
// a scripted loss for the line search.
// GCC 12 reports false -Wmaybe-uninitialized positives inside Eigen's vectorised kernels.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "pgmorl/rng.h"
#include "pgmorl_learner/meta_math.h"

using namespace pgmorl_learner::meta;

namespace {

pgmorl::NetShape smallShape() {
  pgmorl::NetShape s;
  s.obs_dim = 3;
  s.act_dim = 2;
  s.obj_dim = 2;
  s.hidden = 5;
  return s;
}

Vec randomVec(pgmorl::Rng& rng, Eigen::Index n, double scale) {
  Vec v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = scale * rng.normal();
  return v;
}

Mat randomMat(pgmorl::Rng& rng, Eigen::Index r, Eigen::Index c, double scale) {
  Mat m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = scale * rng.normal();
  return m;
}

Vec randomTheta(const pgmorl::NetShape& s, pgmorl::Rng& rng) {
  Vec t = randomVec(rng, static_cast<Eigen::Index>(numParams(s)), 0.6);
  t.tail(s.act_dim) = randomVec(rng, s.act_dim, 0.3);  // log_std
  return t;
}

Samples randomSamples(const pgmorl::NetShape& s, pgmorl::Rng& rng, int n) {
  Samples b;
  b.obs = randomMat(rng, s.obs_dim, n, 1.0);
  b.act = randomMat(rng, s.act_dim, n, 1.0);
  b.adv = randomVec(rng, n, 1.0);
  return b;
}

// Central finite-difference gradient of a scalar function.
Vec fdGrad(const std::function<double(const Vec&)>& f, const Vec& x, double eps = 1e-6) {
  Vec g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Vec a = x, b = x;
    a[i] += eps;
    b[i] -= eps;
    g[i] = (f(a) - f(b)) / (2 * eps);
  }
  return g;
}

// Central finite difference of a vector function along v.
Vec fdDir(const std::function<Vec(const Vec&)>& g, const Vec& x, const Vec& v, double eps = 1e-6) {
  return (g(x + eps * v) - g(x - eps * v)) / (2 * eps);
}

void expectClose(const Vec& a, const Vec& b, double rel, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  const double scale = std::max(1.0, b.lpNorm<Eigen::Infinity>());
  EXPECT_LT((a - b).lpNorm<Eigen::Infinity>(), rel * scale) << what << "\n a = " << a.transpose().head(8)
                                                            << "\n b = " << b.transpose().head(8);
}

// Per-sample log N(a | mean, diag(exp(ls))^2) written out term by term.
double logNormal(const Vec& a, const Vec& mean, const Vec& ls) {
  double lp = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double sd = std::exp(ls[j]);
    lp += -0.5 * std::pow((a[j] - mean[j]) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * M_PI);
  }
  return lp;
}

}  // namespace

TEST(MetaMath, LogProbsMatchTheGaussianDensity) {
  const auto s = smallShape();
  pgmorl::Rng rng(1);
  const Vec th = randomTheta(s, rng);
  const Samples b = randomSamples(s, rng, 6);
  const Mat mean = policyMean(s, th, b.obs);
  const Vec lp = logProbs(s, th, b.obs, b.act);
  const Vec ls = th.tail(s.act_dim);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(lp[i], logNormal(b.act.col(i), mean.col(i), ls), 1e-12);
  // mean of the double path equals the float GaussianActor's (same layout) to float precision
  pgmorl::GaussianActor actor(s);
  const std::vector<float> pf = toFloat(th);
  std::copy(pf.begin(), pf.end(), actor.params());
  std::vector<float> obs_f(b.obs.size()), mean_f(static_cast<size_t>(6 * s.act_dim));
  for (int i = 0; i < 6; ++i)
    for (int d = 0; d < s.obs_dim; ++d) obs_f[static_cast<size_t>(i * s.obs_dim + d)] = static_cast<float>(b.obs(d, i));
  actor.forwardMean(obs_f.data(), 6, mean_f.data());
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < s.act_dim; ++j) EXPECT_NEAR(mean_f[static_cast<size_t>(i * s.act_dim + j)], mean(j, i), 1e-5);
}

TEST(MetaMath, ReinforceGradientAndHessianMatchFiniteDifferences) {
  const auto s = smallShape();
  pgmorl::Rng rng(2);
  const Vec th = randomTheta(s, rng);
  const Samples b = randomSamples(s, rng, 9);
  Vec g;
  const double loss = reinforceLoss(s, th, b, &g);
  // the loss itself, sample by sample
  const Mat mean = policyMean(s, th, b.obs);
  double ref = 0.0;
  for (int i = 0; i < 9; ++i) ref -= b.adv[i] * logNormal(b.act.col(i), mean.col(i), th.tail(s.act_dim));
  EXPECT_NEAR(loss, ref / 9, 1e-12);
  expectClose(g, fdGrad([&](const Vec& x) { return reinforceLoss(s, x, b); }, th), 1e-7, "grad");
  for (int rep = 0; rep < 3; ++rep) {
    const Vec v = randomVec(rng, th.size(), 1.0);
    const Vec hv = reinforceHvp(s, th, b, v);
    const Vec fd = fdDir(
        [&](const Vec& x) {
          Vec gx;
          reinforceLoss(s, x, b, &gx);
          return gx;
        },
        th, v);
    expectClose(hv, fd, 1e-6, "hvp");
    const Vec u = randomVec(rng, th.size(), 1.0);
    EXPECT_NEAR(u.dot(hv), v.dot(reinforceHvp(s, th, b, u)), 1e-9 * std::max(1.0, std::abs(u.dot(hv))));
  }
}

TEST(MetaMath, SurrogateAndKlMatchBruteForceAndFiniteDifferences) {
  const auto s = smallShape();
  pgmorl::Rng rng(3);
  const Vec th_old = randomTheta(s, rng);
  const Samples b = randomSamples(s, rng, 8);
  const OldPolicy old = snapshot(s, th_old, b);
  // at the old policy: ratio 1, KL 0 with zero gradient
  EXPECT_NEAR(surrogateLoss(s, th_old, b, old), -b.adv.mean(), 1e-12);
  Vec gk;
  EXPECT_NEAR(meanKl(s, th_old, b, old, &gk), 0.0, 1e-12);
  EXPECT_LT(gk.lpNorm<Eigen::Infinity>(), 1e-12);

  const Vec th = th_old + randomVec(rng, th_old.size(), 0.2);
  // brute-force KL(new || old), sample by sample and dimension by dimension
  const Mat mn = policyMean(s, th, b.obs);
  double kl_ref = 0.0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < s.act_dim; ++j) {
      const double sn = std::exp(th[th.size() - s.act_dim + j]), so = std::exp(old.log_std[j]);
      kl_ref += std::log(so / sn) + (sn * sn + std::pow(mn(j, i) - old.mean(j, i), 2)) / (2 * so * so) - 0.5;
    }
  EXPECT_NEAR(meanKl(s, th, b, old), kl_ref / 8, 1e-12);
  double sur_ref = 0.0;
  for (int i = 0; i < 8; ++i)
    sur_ref -= std::exp(logNormal(b.act.col(i), mn.col(i), th.tail(s.act_dim)) - old.log_prob[i]) * b.adv[i];
  EXPECT_NEAR(surrogateLoss(s, th, b, old), sur_ref / 8, 1e-12);

  Vec gs;
  surrogateLoss(s, th, b, old, &gs);
  expectClose(gs, fdGrad([&](const Vec& x) { return surrogateLoss(s, x, b, old); }, th), 1e-7, "surrogate grad");
  meanKl(s, th, b, old, &gk);
  expectClose(gk, fdGrad([&](const Vec& x) { return meanKl(s, x, b, old); }, th), 1e-7, "kl grad");
  const auto kl_grad = [&](const Vec& x) {
    Vec g;
    meanKl(s, x, b, old, &g);
    return g;
  };
  for (const Vec* at : {&th_old, &th}) {
    const Vec v = randomVec(rng, th.size(), 1.0);
    expectClose(klHvp(s, *at, b, old, v), fdDir(kl_grad, *at, v), 1e-6, "kl hvp");
  }
}

TEST(MetaMath, KlHessianAtTheOldPolicyIsTheFisherMatrix) {
  // F = (1/n) sum_i J_i^T diag(1/var) J_i on the means plus 2 I on the log-stds, with the mean
  // Jacobians J_i taken by finite differences.
  const auto s = smallShape();
  pgmorl::Rng rng(4);
  const Vec th = randomTheta(s, rng);
  const Samples b = randomSamples(s, rng, 5);
  const OldPolicy old = snapshot(s, th, b);
  const Eigen::Index P = th.size();
  const double eps = 1e-6;
  std::vector<Mat> J(5, Mat(s.act_dim, P));
  for (Eigen::Index k = 0; k < P; ++k) {
    Vec a = th, c = th;
    a[k] += eps;
    c[k] -= eps;
    const Mat d = (policyMean(s, a, b.obs) - policyMean(s, c, b.obs)) / (2 * eps);
    for (int i = 0; i < 5; ++i) J[static_cast<size_t>(i)].col(k) = d.col(i);
  }
  const Vec inv_var = (-2.0 * th.tail(s.act_dim).array()).exp().matrix();
  Mat F = Mat::Zero(P, P);
  for (int i = 0; i < 5; ++i) F += J[static_cast<size_t>(i)].transpose() * inv_var.asDiagonal() * J[static_cast<size_t>(i)];
  F /= 5.0;
  for (int j = 0; j < s.act_dim; ++j) F(P - s.act_dim + j, P - s.act_dim + j) += 2.0;
  const Vec v = randomVec(rng, P, 1.0);
  expectClose(klHvp(s, th, b, old, v), F * v, 1e-6, "fisher");
}

TEST(MetaMath, SecondOrderMetaGradientMatchesFiniteDifferences) {
  const auto s = smallShape();
  pgmorl::Rng rng(5);
  const double lr = 0.3;
  for (int K : {1, 2}) {
    const Vec th = randomTheta(s, rng);
    std::vector<Samples> inner;
    for (int k = 0; k < K; ++k) inner.push_back(randomSamples(s, rng, 7));
    const Samples outer = randomSamples(s, rng, 6);
    const std::vector<Vec> path = adaptPath(s, th, inner, lr);
    ASSERT_EQ(path.size(), static_cast<size_t>(K + 1));
    // the path is plain gradient descent
    Vec g0;
    reinforceLoss(s, th, inner[0], &g0);
    expectClose(path[1], th - lr * g0, 1e-14, "inner step");
    // fix the old policy a little away from the adapted point so the surrogate gradient is generic
    const OldPolicy old = snapshot(s, path.back() + randomVec(rng, th.size(), 0.05), outer);
    Vec g2, g1;
    const double loss = metaSurrogate(s, th, inner, outer, old, lr, false, &g2);
    metaSurrogate(s, th, inner, outer, old, lr, true, &g1);
    EXPECT_NEAR(loss, surrogateLoss(s, path.back(), outer, old), 1e-14);
    const Vec fd = fdGrad([&](const Vec& x) { return metaSurrogate(s, x, inner, outer, old, lr, false); }, th);
    expectClose(g2, fd, 1e-6, "second-order meta-gradient");
    // the first-order option is the plain gradient at the adapted point, and differs from the truth
    Vec gs;
    surrogateLoss(s, path.back(), outer, old, &gs);
    expectClose(g1, gs, 1e-14, "first order");
    EXPECT_GT((g1 - fd).norm(), 1e-3 * fd.norm()) << "K = " << K;
  }
}

TEST(MetaMath, MetaKlHessianMatchesFiniteDifferencesAtTheOldPolicy) {
  const auto s = smallShape();
  pgmorl::Rng rng(6);
  const double lr = 0.3;
  const Vec th = randomTheta(s, rng);
  const std::vector<Samples> inner = {randomSamples(s, rng, 7)};
  const Samples outer = randomSamples(s, rng, 6);
  const std::vector<Vec> path = adaptPath(s, th, inner, lr);
  const OldPolicy old = snapshot(s, path.back(), outer);
  for (bool fo : {false, true}) {
    const Vec v = randomVec(rng, th.size(), 1.0);
    const Vec hv = metaKlHvp(s, path, inner, outer, old, lr, fo, v);
    // second order: the finite difference of the exact meta-KL gradient; first order: J = I
    const Vec fd = fo ? klHvp(s, path.back(), outer, old, v)
                      : fdDir([&](const Vec& x) { return metaKlGrad(s, x, inner, outer, old, lr, false); }, th, v);
    expectClose(hv, fd, 1e-6, fo ? "first-order meta kl hvp" : "meta kl hvp");
    EXPECT_GT(v.dot(hv), 0.0);  // positive semi-definite in this direction
  }
}

TEST(MetaMath, LinearBaselineIsTheRidgeLeastSquaresSolution) {
  pgmorl::Rng rng(7);
  const int n = 40;
  const Mat obs = randomMat(rng, 3, n, 1.0);
  std::vector<int> ts(n);
  for (int i = 0; i < n; ++i) ts[static_cast<size_t>(i)] = i % 17;
  const Mat X = baselineFeatures(obs, ts);
  ASSERT_EQ(X.rows(), 10);
  EXPECT_DOUBLE_EQ(X(3, 5), obs(0, 5) * obs(0, 5));
  EXPECT_DOUBLE_EQ(X(6, 5), 0.05);
  EXPECT_DOUBLE_EQ(X(8, 5), 0.05 * 0.05 * 0.05);
  EXPECT_DOUBLE_EQ(X(9, 5), 1.0);
  const Vec y = randomVec(rng, n, 2.0);
  LinearBaseline bl;
  bl.fit(X, y, 1e-3);
  EXPECT_EQ(bl.reg, 1e-3);
  // independent solve: min |X^T c - y|^2 + reg |c|^2 as an augmented least-squares problem by SVD
  Mat A(n + 10, 10);
  A.topRows(n) = X.transpose();
  A.bottomRows(10) = std::sqrt(1e-3) * Mat::Identity(10, 10);
  Vec rhs = Vec::Zero(n + 10);
  rhs.head(n) = y;
  const Vec c = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(rhs);
  expectClose(bl.coef, c, 1e-8, "ridge solution");
  expectClose(bl.predict(X), X.transpose() * c, 1e-8, "prediction");
  // a target inside the feature span is fitted exactly (tiny ridge; the cubic time features are
  // nearly collinear on t < 0.17, so the fitted values, not the coefficients, are compared)
  const Vec c_true = randomVec(rng, 10, 1.0);
  bl.fit(X, X.transpose() * c_true, 1e-10);
  expectClose(bl.predict(X), X.transpose() * c_true, 1e-6, "exact fit");
  EXPECT_THROW(bl.fit(X, Vec::Zero(n - 1)), std::invalid_argument);
}

TEST(MetaMath, ReturnsAndGaeByHand) {
  // 2 streams x 3 steps, time-major index t*2+e. Stream 0 ends an episode after t=0; stream 1 runs
  // through (its last step ends the batch).
  const int E = 2, T = 3;
  Vec r(6);
  r << 1, 10, 2, 20, 3, 30;  // r[t*2+e]
  std::vector<uint8_t> done = {1, 0, 0, 0, 0, 0};
  const double g = 0.5, lam = 0.8;
  const std::vector<int> ts = episodeTimeSteps(done, E, T);
  EXPECT_EQ(ts, (std::vector<int>{0, 0, 0, 1, 1, 2}));
  const Vec R = discountedReturns(r, done, E, T, g);
  // stream 0: t0 = 1; t1 = 2 + 0.5*3 = 3.5; t2 = 3. stream 1: 10 + 0.5*20 + 0.25*30 = 27.5, 20 + 15 = 35, 30.
  Vec R_ref(6);
  R_ref << 1, 27.5, 3.5, 35, 3, 30;
  expectClose(R, R_ref, 1e-14, "returns");
  Vec V(6);
  V << 0.5, 4, 1, 5, 2, 6;
  const Vec A = gae(r, V, done, E, T, g, lam);
  // deltas: s0: t0 1-0.5=0.5 (episode end); t1 2+0.5*2-1=2; t2 3-2=1 (batch end).
  //         s1: t0 10+0.5*5-4=8.5; t1 20+0.5*6-5=18; t2 30-6=24.
  // A: s0: t2 1, t1 2+0.4*1=2.4, t0 0.5; s1: t2 24, t1 18+0.4*24=27.6, t0 8.5+0.4*27.6=19.54
  Vec A_ref(6);
  A_ref << 0.5, 19.54, 2.4, 27.6, 1, 24;
  expectClose(A, A_ref, 1e-12, "gae");
  // lambda 1: GAE = return - value
  expectClose(gae(r, V, done, E, T, g, 1.0), R - V, 1e-12, "gae(1) = R - V");
  const Vec N = normalizeAdvantages(A_ref);
  EXPECT_NEAR(N.mean(), 0.0, 1e-12);
  EXPECT_NEAR(std::sqrt(N.array().square().mean()), 1.0, 1e-8);
  EXPECT_THROW(gae(r, V, done, E, 2, g, lam), std::invalid_argument);
}

TEST(MetaMath, ConjugateGradientSolvesSpdSystems) {
  pgmorl::Rng rng(8);
  const Mat M = randomMat(rng, 6, 6, 1.0);
  const Mat A = M * M.transpose() + 0.5 * Mat::Identity(6, 6);
  const Vec b = randomVec(rng, 6, 1.0);
  const Vec direct = A.ldlt().solve(b);
  int calls = 0;
  const auto Av = [&](const Vec& x) {
    ++calls;
    return Vec(A * x);
  };
  const Vec x = conjugateGradient(Av, b, 10, 1e-20);
  expectClose(x, direct, 1e-8, "cg");
  EXPECT_LE(calls, 10);
  // one iteration is the steepest-descent step along b
  const Vec x1 = conjugateGradient(Av, b, 1);
  expectClose(x1, (b.dot(b) / b.dot(A * b)) * b, 1e-12, "cg 1 iteration");
  // converged systems stop early
  calls = 0;
  conjugateGradient([&](const Vec& v) { ++calls; return Vec(2.0 * v); }, b, 10);
  EXPECT_EQ(calls, 1);
}

TEST(MetaMath, LineSearchAcceptsTheFirstImprovingStepInsideTheKlLimit) {
  // loss(x) = (x - 1)^2 on a scalar from x0 = 0 with full step -3 (x = 3 at f = 1); kl(x) = x^2 / 10.
  // f = 1: loss 4 (worse). f = 0.8: x = 2.4, loss 1.96 (worse). f = 0.64: x = 1.92, loss 0.8464 < 1,
  // kl 0.36864 >= 0.3 refused. f = 0.512: x = 1.536, loss 0.287, kl 0.2359 < 0.3 -> accepted (4th try).
  const auto eval = [](const Vec& x) { return std::make_pair(std::pow(x[0] - 1, 2), x[0] * x[0] / 10); };
  const Vec x0 = Vec::Zero(1), step = Vec::Constant(1, -3.0);
  Vec out;
  LineSearchResult r = backtrackingLineSearch(eval, x0, step, 1.0, 0.3, 15, 0.8, &out);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.tries, 4);
  EXPECT_NEAR(r.fraction, 0.512, 1e-12);
  EXPECT_NEAR(out[0], 1.536, 1e-12);
  EXPECT_NEAR(r.kl, 1.536 * 1.536 / 10, 1e-12);
  // only 3 tries allowed: nothing accepted, theta unchanged
  r = backtrackingLineSearch(eval, x0, step, 1.0, 0.3, 3, 0.8, &out);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.tries, 3);
  EXPECT_EQ(out[0], 0.0);
  // an ascent direction never improves
  r = backtrackingLineSearch(eval, x0, Vec::Constant(1, 1.0), 1.0, 10.0, 15, 0.8, &out);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.tries, 15);
}

TEST(MetaMath, UniformSimplexSamples) {
  pgmorl::Rng rng(9);
  const auto u = [&] { return rng.uniform(); };
  for (int m : {1, 2, 3}) {
    Vec mean = Vec::Zero(m);
    int below = 0;
    const int N = 20000;
    for (int k = 0; k < N; ++k) {
      const std::vector<double> w = uniformSimplex(m, u);
      double sum = 0.0;
      for (int j = 0; j < m; ++j) {
        EXPECT_GE(w[static_cast<size_t>(j)], 0.0);
        sum += w[static_cast<size_t>(j)];
        mean[j] += w[static_cast<size_t>(j)] / N;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      if (w[0] < 0.25) ++below;
    }
    for (int j = 0; j < m; ++j) EXPECT_NEAR(mean[j], 1.0 / m, 0.01);
    // first component's distribution: uniform on [0,1] for m = 2, Beta(1,2) for m = 3
    if (m == 2) {
      EXPECT_NEAR(below / double(N), 0.25, 0.01);
    } else if (m == 3) {
      EXPECT_NEAR(below / double(N), 1 - 0.75 * 0.75, 0.01);
    }
  }
  EXPECT_THROW(uniformSimplex(0, u), std::invalid_argument);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
