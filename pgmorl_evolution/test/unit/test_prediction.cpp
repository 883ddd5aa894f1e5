// Optimisation graph and prediction model: the fit recovers known
// parameters from noisy data, its cost equals an independent soft-l1 evaluation, its gradient
// matches finite differences, and the relaxation terminates on degenerate data.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <cmath>
#include <random>
#include <stdexcept>

#include "pgmorl_evolution/opt_graph.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl_evolution/prediction.h"

using namespace pgmorl_evolution;

namespace {

// Independent soft-l1 cost, written from scipy's definition: 0.5 * sum C^2 rho((r/C)^2) with
// rho(z) = 2 (sqrt(1 + z) - 1), r_i = s_i (model(x_i) - y_i), model written with exponentials.
double referenceCost(double A, double a, double b, double c, const std::vector<double>& xs,
                     const std::vector<double>& ys, const std::vector<double>& ss, double C) {
  double total = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double e = std::exp(a * (xs[i] - b));
    const double f = A * (e - 1.0) / (e + 1.0) + c;
    const double r = ss[i] * (f - ys[i]);
    const double z = (r / C) * (r / C);
    total += 0.5 * C * C * 2.0 * (std::sqrt(1.0 + z) - 1.0);
  }
  return total;
}

}  // namespace

TEST(OptGraph, NodesParentsDeltasAndNormalisation) {
  OptGraph g(2);
  const int root = g.addNode({3, 4}, {1, 2}, -1);
  const int a = g.addNode({1, 0}, {2, 5}, root);
  const int b = g.addNode({0.5, 0.5}, {0.5, 1}, a);
  EXPECT_EQ(g.size(), 3);
  EXPECT_DOUBLE_EQ(g.node(root).weight[0], 0.6);
  EXPECT_DOUBLE_EQ(g.node(root).weight[1], 0.8);
  EXPECT_EQ(g.node(root).delta, (std::vector<double>{0, 0}));
  EXPECT_EQ(g.node(a).delta, (std::vector<double>{1, 3}));
  EXPECT_EQ(g.node(b).delta, (std::vector<double>{-1.5, -4}));
  EXPECT_EQ(g.node(root).children, (std::vector<int>{a}));
  EXPECT_EQ(g.node(a).children, (std::vector<int>{b}));
  EXPECT_NEAR(g.node(b).weight[0], std::sqrt(0.5), 1e-15);
  EXPECT_THROW(g.addNode({1, 1}, {1, 1}, 7), std::invalid_argument);
  EXPECT_THROW(g.addNode({1, 1, 1}, {1, 1}, -1), std::invalid_argument);
  EXPECT_THROW(g.addNode({0, 0}, {1, 1}, -1), std::invalid_argument);
  EXPECT_THROW(g.addNode({1, 0}, {NAN, 1}, -1), std::invalid_argument);
  EXPECT_THROW(g.node(3), std::out_of_range);
}

TEST(Fit, CostEqualsIndependentSoftL1AndGradientMatchesFiniteDifferences) {
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xs(25), ys(25), ss(25);
  for (int i = 0; i < 25; ++i) {
    xs[i] = u(gen);
    ys[i] = 40.0 * (u(gen) - 0.5);  // residuals around and beyond C = 20: both regimes
    ss[i] = 0.2 + u(gen);
  }
  const HyperbolicParams p{2.5, 3.0, 0.3, -1.0};
  double grad[4];
  const double cost = softL1Cost(p, xs, ys, ss, 20.0, grad);
  EXPECT_NEAR(cost, referenceCost(2.5, 3.0, 0.3, -1.0, xs, ys, ss, 20.0), 1e-9 * cost);
  double q[4] = {p.A, p.a, p.b, p.c};
  for (int k = 0; k < 4; ++k) {
    const double h = 1e-6;
    double qp[4], qm[4];
    std::copy(q, q + 4, qp);
    std::copy(q, q + 4, qm);
    qp[k] += h;
    qm[k] -= h;
    const double fd = (softL1Cost({qp[0], qp[1], qp[2], qp[3]}, xs, ys, ss, 20.0) -
                       softL1Cost({qm[0], qm[1], qm[2], qm[3]}, xs, ys, ss, 20.0)) /
                      (2 * h);
    EXPECT_NEAR(grad[k], fd, 1e-5 * std::max(1.0, std::fabs(fd))) << "parameter " << k;
  }
}

TEST(Fit, RecoversKnownParametersFromNoisyData) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  const HyperbolicParams truth{3.0, 8.0, 0.5, 1.0};
  std::vector<double> xs, ys, ss;
  for (int i = 0; i < 60; ++i) {
    xs.push_back(u(gen));
    ys.push_back(truth(xs.back()) + noise(gen));
    ss.push_back(1.0);
  }
  const FitResult r = fitHyperbolic(xs, ys, ss);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.params.A, 3.0, 0.1);
  EXPECT_NEAR(r.params.a, 8.0, 0.5);
  EXPECT_NEAR(r.params.b, 0.5, 0.02);
  EXPECT_NEAR(r.params.c, 1.0, 0.05);
  // its reported cost is the independent soft-l1 cost at the solution, and no worse than truth
  const double indep = referenceCost(r.params.A, r.params.a, r.params.b, r.params.c, xs, ys, ss, 20.0);
  EXPECT_NEAR(r.cost, indep, 1e-12 + 1e-9 * indep);
  EXPECT_LE(r.cost, referenceCost(3.0, 8.0, 0.5, 1.0, xs, ys, ss, 20.0) * (1 + 1e-9));
  // a local optimum within the bounds: small feasible perturbations do not lower the cost
  const FitBounds bd = referenceBounds(ys);
  double best[4] = {r.params.A, r.params.a, r.params.b, r.params.c};
  for (int k = 0; k < 4; ++k) {
    EXPECT_GE(best[k], bd.lo[k]);
    EXPECT_LE(best[k], bd.hi[k]);
    for (double step : {-1e-3, 1e-3}) {
      double q[4];
      std::copy(best, best + 4, q);
      q[k] = std::clamp(q[k] + step, bd.lo[k], bd.hi[k]);
      EXPECT_GE(softL1Cost({q[0], q[1], q[2], q[3]}, xs, ys, ss, 20.0), r.cost * (1 - 1e-9));
    }
  }
}

TEST(Fit, ImportanceWeightsAndBounds) {
  // half the samples follow model P, half model Q; importance 1 on P, 1e-3 on Q: fit follows P
  const HyperbolicParams P{2.0, 6.0, 0.4, 0.5}, Q{1.0, 2.0, -1.0, 5.0};
  std::vector<double> xs, ys, ss;
  for (int i = 0; i <= 20; ++i) {
    const double x = i / 20.0;
    xs.push_back(x), ys.push_back(P(x)), ss.push_back(1.0);
    xs.push_back(x), ys.push_back(Q(x)), ss.push_back(1e-3);
  }
  const FitResult r = fitHyperbolic(xs, ys, ss);
  ASSERT_TRUE(r.ok) << r.message;
  for (double x : {0.1, 0.4, 0.8}) EXPECT_NEAR(r.params(x), P(x), 0.05) << x;
  // the A bound: clip(max y - min y, 1, 500); flat data -> A <= 1
  const FitBounds b = referenceBounds({2.0, 2.0, 2.1});
  EXPECT_EQ(b.hi[0], 1.0);
  EXPECT_EQ(referenceBounds({0.0, 1000.0}).hi[0], 500.0);
  EXPECT_EQ(referenceBounds({0.0, 7.0}).hi[0], 7.0);
  // data asking for an amplitude beyond the bound: A sits at its upper bound
  std::vector<double> xs2, ys2, ss2;
  for (int i = 0; i <= 20; ++i) {
    xs2.push_back(i / 20.0);
    ys2.push_back(i < 10 ? 0.0 : 1.0);  // step of 1 -> A up to 1, but tanh needs A ~ 0.5
    ss2.push_back(1.0);
  }
  const FitResult r2 = fitHyperbolic(xs2, ys2, ss2);
  ASSERT_TRUE(r2.ok);
  EXPECT_LE(r2.params.A, 1.0);
  EXPECT_GE(r2.params.a, 0.1);
  EXPECT_LE(r2.params.a, 20.0);
}

#ifdef PGMORL_SCIPY_FIT_SCRIPT
namespace {
struct FitSet {
  std::vector<double> xs, ys, ss;
};
struct ScipyFit {
  double cost = 0, p[4] = {0, 0, 0, 0};
};
// Each set fitted by scipy_fit.py (scipy's least_squares, method trf), one line per set.
void scipyFits(const std::vector<FitSet>& sets, std::vector<ScipyFit>& fits) {
  const std::string in = testing::TempDir() + "pgmorl_fit_sets.txt", out = testing::TempDir() + "pgmorl_fit_scipy.txt";
  {
    std::ofstream f(in);
    f.precision(17);
    for (const FitSet& d : sets) {
      f << d.xs.size();
      for (const auto* v : {&d.xs, &d.ys, &d.ss})
        for (double x : *v) f << ' ' << x;
      f << '\n';
    }
  }
  const auto run = pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_SCIPY_FIT_SCRIPT + " " +
                                                   in + " " + out);
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream f(out);
  fits.assign(sets.size(), ScipyFit{});
  for (std::size_t i = 0; i < sets.size(); ++i) {
    ScipyFit& sf = fits[i];
    ASSERT_TRUE(static_cast<bool>(f >> sf.cost >> sf.p[0] >> sf.p[1] >> sf.p[2] >> sf.p[3])) << "scipy output line " << i;
  }
}

// 600 data sets shaped like the ones the prediction model sees: 4-40 samples, weight
// components in [0, 1] (often repeated, as candidate weights are), improvements in the hundreds
// (half from a noisy hyperbolic model, half scattered), importance exp(-d^2 / 2 sigma^2), each
// fitted by scipy's least_squares (method trf, the reference's solver, same start and bounds).
void scipyFitSets(std::vector<FitSet>& sets, std::vector<ScipyFit>& fits) {
  std::mt19937_64 gen(2020);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> count(4, 40);
  std::normal_distribution<double> normal(0.0, 1.0);
  sets.assign(600, FitSet{});
  for (FitSet& d : sets) {
    const int n = count(gen);
    const bool modelled = u(gen) < 0.5;
    const HyperbolicParams truth{400 * u(gen), 0.1 + 19.9 * u(gen), -1 + 3 * u(gen), -200 + 400 * u(gen)};
    const double noise = 1 + 59 * u(gen);
    std::vector<double> levels(1 + static_cast<int>(6 * u(gen)));
    for (double& l : levels) l = u(gen);
    for (int i = 0; i < n; ++i) {
      const double x = u(gen) < 0.5 ? levels[static_cast<std::size_t>(u(gen) * levels.size()) % levels.size()] : u(gen);
      d.xs.push_back(x);
      d.ys.push_back(modelled ? truth(x) + noise * normal(gen) : -100 + 500 * u(gen));
      const double dist = 3 * u(gen);
      d.ss.push_back(std::exp(-0.5 * dist * dist));
    }
  }
  scipyFits(sets, fits);
}

// scipy's end point as model parameters
HyperbolicParams paramsOf(const ScipyFit& sf) { return {sf.p[0], sf.p[1], sf.p[2], sf.p[3]}; }
}  // namespace

TEST(Fit, AtLeastAsGoodAsScipyTrfOnReferenceShapedData) {
  // ours must reach scipy's cost within 1e-6 relative on >= 98 % of the sets
  std::vector<FitSet> sets;
  std::vector<ScipyFit> fits;
  scipyFitSets(sets, fits);
  if (HasFatalFailure()) return;
  int as_good = 0, better = 0;
  double worst_ratio = 1.0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const double scipy_cost = fits[i].cost;
    const double* p = fits[i].p;
    const FitSet& d = sets[i];
    // scipy's own point, costed by our function: both sides compute the same cost
    EXPECT_NEAR(softL1Cost({p[0], p[1], p[2], p[3]}, d.xs, d.ys, d.ss, 20.0), scipy_cost, 1e-9 * (1 + scipy_cost));
    const FitResult r = fitHyperbolic(d.xs, d.ys, d.ss);
    EXPECT_TRUE(r.ok) << i << ": " << r.message;
    const FitBounds bd = referenceBounds(d.ys);
    const double q[4] = {r.params.A, r.params.a, r.params.b, r.params.c};
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(q[k], bd.lo[k]);
      EXPECT_LE(q[k], bd.hi[k]);
    }
    if (r.cost <= scipy_cost * (1 + 1e-6) + 1e-12) {
      ++as_good;
    } else {
      std::printf("  set %zu (%zu samples): ours %.10g (%s) scipy %.10g at (%g, %g, %g, %g), ours at (%g, %g, %g, %g)\n", i,
                  d.xs.size(), r.cost, r.message.c_str(), scipy_cost, p[0], p[1], p[2], p[3], q[0], q[1], q[2], q[3]);
    }
    if (r.cost < scipy_cost * (1 - 1e-6)) ++better;
    worst_ratio = std::max(worst_ratio, r.cost / std::max(scipy_cost, 1e-300));
  }
  std::printf("fit vs scipy trf: as good on %d of %zu, better on %d, worst cost ratio %.6g\n", as_good, sets.size(),
              better, worst_ratio);
  EXPECT_GE(as_good, static_cast<int>(0.98 * sets.size()));
}

TEST(Fit, ReferenceTrfEndsWhereScipyTrfEnds) {
  // The single trf solve must stop in scipy's local minimum, not merely at a cost as low: same
  // cost within 1e-4 relative and every parameter within 1e-3 of its bound range, on >= 98 %.
  std::vector<FitSet> sets;
  std::vector<ScipyFit> fits;
  scipyFitSets(sets, fits);
  if (HasFatalFailure()) return;
  int same = 0, lower = 0, higher = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const FitSet& d = sets[i];
    const FitResult r = fitHyperbolicTrf(d.xs, d.ys, d.ss);
    EXPECT_TRUE(r.ok) << i << ": " << r.message;
    const FitBounds bd = referenceBounds(d.ys);
    const double q[4] = {r.params.A, r.params.a, r.params.b, r.params.c};
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(q[k], bd.lo[k]);
      EXPECT_LE(q[k], bd.hi[k]);
    }
    if (sameFitMinimum(r, fits[i].cost, paramsOf(fits[i]), d.ys)) {
      ++same;
    } else {
      (r.cost < fits[i].cost ? lower : higher)++;
      std::printf("  set %zu (%zu samples): trf %.10g at (%g, %g, %g, %g) [%s], scipy %.10g at (%g, %g, %g, %g)\n", i,
                  d.xs.size(), r.cost, q[0], q[1], q[2], q[3], r.message.c_str(), fits[i].cost, fits[i].p[0],
                  fits[i].p[1], fits[i].p[2], fits[i].p[3]);
    }
  }
  std::printf("reference trf vs scipy trf: same minimum on %d of %zu (elsewhere lower cost %d, higher %d)\n", same,
              sets.size(), lower, higher);
  EXPECT_GE(same, static_cast<int>(0.98 * sets.size()));
}

TEST(Fit, ReferenceTrfFollowsScipyWhereTheTanhSaturates) {
  // Two data sets of a MO-HalfCheetah-v2 paper run (seed 5, the speed objective of nodes 16 and
  // 27). On both the solve passes points where a (x - b) is far beyond tanh's range, so the a and
  // b derivatives are tiny and the Coleman-Li step in their direction hangs on how they are
  // computed: through tanh they were exactly 0 and the solve ended in another minimum (costs 2867
  // and 27490 against scipy's 1590 and 18378); on the second the step also hangs on the rounding
  // of the SVD's smallest singular vectors.
  std::vector<FitSet> sets(2);
  sets[0].xs = {0.40000000000000002, 0.060585668940602681, 0.59999999999999998, 0.59999999999999998, 0.80000000000000004};
  sets[0].ys = {499.39843144410588, -1851.7449075928862, 529.55487449814336, 91.909583781244692, 572.44567614659718};
  sets[0].ss = {1, 0.06885575763087394, 0.10019453082420193, 0.0019235277283142199, 0.0023984849685244514};
  sets[1].xs = {0, 0.19999999999999998, 0.40000000000000002, 0.59999999999999998, 0.46775348909555237,
                0.80000000000000004, 0.80000000000000004, 0.37499999999999994, 1, 1, 0.46775348909555237,
                0.93941433105939742, 0.60000000000000009};
  sets[1].ys = {131.79422512349191, 426.83560559032719, 157.31682667253563, 91.909583781244692, 92.595566133257762,
                572.44567614659718, 107.3483201612803, 80.494340964876301, 1936.2245719992793, 84.263686695348952,
                -29.455113462168811, 21.369871522945687, 14.691118203883434};
  sets[1].ss = {0.0080080528060655961, 0.82613125695188772, 0.012437980754611382, 7.9925130649498386e-05,
                7.9925130649498386e-05, 0.0016339513042619676, 0.00096607093793628276, 0.0012055893996222426, 1,
                0.0038496640310603071, 0.00010675842663024313, 0.00010675842663024313, 0.00010675842663024313};
  std::vector<ScipyFit> fits;
  scipyFits(sets, fits);
  if (HasFatalFailure()) return;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const FitResult r = fitHyperbolicTrf(sets[i].xs, sets[i].ys, sets[i].ss);
    EXPECT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(sameFitMinimum(r, fits[i].cost, paramsOf(fits[i]), sets[i].ys))
        << "set " << i << ": trf " << r.cost << " at (" << r.params.A << ", " << r.params.a << ", " << r.params.b
        << ", " << r.params.c << "), scipy " << fits[i].cost << " at (" << fits[i].p[0] << ", " << fits[i].p[1]
        << ", " << fits[i].p[2] << ", " << fits[i].p[3] << ")";
  }
}
#endif

TEST(Fit, BadAndEmptyData) {
  const FitResult r = fitHyperbolic({}, {}, {});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message, "no samples");
  EXPECT_THROW(fitHyperbolic({0.1}, {1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitHyperbolic({0.1}, {NAN}, {1.0}), std::invalid_argument);
  const FitResult t = fitHyperbolicTrf({}, {}, {});
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(t.message, "no samples");
  EXPECT_THROW(fitHyperbolicTrf({0.1}, {1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitHyperbolicTrf({0.1}, {NAN}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitHyperbolicTrf({0.1}, {1.0}, {1.0}, 0.0), std::invalid_argument);
}

TEST(Samples, NeighbourhoodIsStrictAndRelative) {
  OptGraph g(2);
  const int c = g.addNode({1, 1}, {10, 10}, -1);
  const int near = g.addNode({1, 0}, {10.5, 9.5}, -1);   // within 10 %
  const int edge = g.addNode({1, 0}, {11.0, 10.0}, -1);  // exactly 10 %: excluded (strict)
  g.addNode({1, 0}, {12, 12}, c);
  g.addNode({0, 1}, {11, 13}, near);
  g.addNode({1, 1}, {11, 11}, edge);
  const auto s = collectSamples(g, c, 0.1);
  ASSERT_EQ(s.weights.size(), 2u);
  EXPECT_EQ(s.weights[0], (std::vector<double>{1, 0}));
  EXPECT_EQ(s.deltas[0], (std::vector<double>{2, 2}));
  EXPECT_EQ(s.neighbours[0], (std::vector<double>{10, 10}));
  EXPECT_EQ(s.weights[1], (std::vector<double>{0, 1}));
  EXPECT_EQ(s.deltas[1], (std::vector<double>{0.5, 3.5}));
  EXPECT_EQ(collectSamples(g, c, 0.2).weights.size(), 3u);
  EXPECT_EQ(countDistinctWeights({{1, 0}, {1 + 5e-6, 0}, {0, 1}, {1, 0}}, 1e-5), 2);
  EXPECT_EQ(countDistinctWeights({{1, 0}, {1 + 2e-5, 0}}, 1e-5), 2);
}

TEST(Predictor, LearnsAKnownImprovementModel) {
  // root F_c = (10, 10); its children, trained with weights (x, 1 - x), improved by
  // dF = (f1(x), f2(1 - x)) for known f1, f2
  const HyperbolicParams f1{2.0, 6.0, 0.5, 1.0}, f2{1.5, 5.0, 0.4, 0.5};
  OptGraph g(2);
  const int c = g.addNode({1, 1}, {10, 10}, -1);
  for (int i = 0; i <= 10; ++i) {
    const double x = i / 10.0;
    g.addNode({x, 1 - x}, {10 + f1(x), 10 + f2(1 - x)}, c);
  }
  const Predictor p = Predictor::build(g, c);
  EXPECT_EQ(p.status(), Predictor::Status::kOk) << p.message();
  EXPECT_EQ(p.numDistinct(), 11);
  EXPECT_DOUBLE_EQ(p.tau(), 0.1);
  EXPECT_DOUBLE_EQ(p.sigma(), 0.03);
  for (double x : {0.15, 0.35, 0.65}) {
    const auto f = p.predict({x, 1 - x});
    EXPECT_NEAR(f[0], 10 + f1(x), 1e-3) << x;
    EXPECT_NEAR(f[1], 10 + f2(1 - x), 1e-3) << x;
    // any positive scale of the weight gives the same prediction (sum-normalised)
    const auto f_scaled = p.predict({3 * x, 3 * (1 - x)});
    EXPECT_NEAR(f_scaled[0], f[0], 1e-12);
  }
}

TEST(Predictor, RelaxationTerminatesOnDegenerateData) {
  // F_c has a zero objective: no node is ever within tau |0| = 0 -> no samples at any tau. The
  // reference loops forever for m = 2; ours stops at the safety bound, 64 doublings.
  OptGraph g(2);
  const int c = g.addNode({1, 1}, {5, 0}, -1);
  g.addNode({1, 0}, {6, 1}, c);
  const Predictor p = Predictor::build(g, c);
  EXPECT_EQ(p.status(), Predictor::Status::kFailed);
  EXPECT_DOUBLE_EQ(p.tau(), std::ldexp(0.1, 64));
  EXPECT_DOUBLE_EQ(p.sigma(), std::ldexp(0.03, 64));
  EXPECT_EQ(p.predict({0.5, 0.5}), (std::vector<double>{5, 0}));  // no-change prediction
  EXPECT_FALSE(p.message().empty());
  // m = 3 with the same zero objective: the reference's own cap, tau = 1.6 after 4 doublings
  OptGraph g3(3);
  const int c3 = g3.addNode({1, 1, 1}, {5, 0, 5}, -1);
  g3.addNode({1, 0, 0}, {6, 1, 5}, c3);
  const Predictor p3 = Predictor::build(g3, c3);
  EXPECT_EQ(p3.status(), Predictor::Status::kFailed);
  EXPECT_DOUBLE_EQ(p3.tau(), 1.6);
  EXPECT_DOUBLE_EQ(p3.sigma(), 0.48);
  // samples exist but all with one weight, and all of the graph's samples are already in the
  // neighbourhood: m = 2 stops doubling at once (no tau can add a weight), fitted and flagged
  OptGraph h(2);
  const int d = h.addNode({1, 1}, {5, 5}, -1);
  for (int i = 0; i < 5; ++i) h.addNode({1, 1}, {5.0 + i, 6.0}, d);
  const Predictor q = Predictor::build(h, d);
  EXPECT_EQ(q.status(), Predictor::Status::kRelaxed);
  EXPECT_EQ(q.numDistinct(), 1);
  EXPECT_EQ(q.numSamples(), 5);
  EXPECT_DOUBLE_EQ(q.tau(), 0.1);
  const auto f = q.predict({1, 1});
  EXPECT_TRUE(std::isfinite(f[0]) && std::isfinite(f[1]));
  // a leaf with no history at all
  OptGraph lone(3);
  const int e = lone.addNode({1, 1, 1}, {1, 2, 3}, -1);
  EXPECT_EQ(Predictor::build(lone, e).status(), Predictor::Status::kFailed);
  EXPECT_THROW(Predictor::build(lone, e).predict({1, 1}), std::invalid_argument);
}

TEST(Predictor, TwoObjectivesRelaxBeyondTheThreeObjectiveCap) {
  // F_c = (10, 10, [10]) has one child (one weight). A node 25 away in objective 1 carries three
  // more weights: it is a neighbour from tau = 3.2 on (25 < 3.2 * 10, not < 1.6 * 10). Hand trace:
  // m = 2 doubles 5 times (tau 0.1 -> 3.2, sigma 0.03 -> 0.96) and finds 4 distinct weights;
  // m = 3 stops after tau = 1.6 with 1 distinct weight, as the reference's 3-objective code.
  for (int m : {2, 3}) {
    OptGraph g(m);
    auto vec = [m](double a, double b, double c) {
      std::vector<double> v = {a, b};
      if (m == 3) v.push_back(c);
      return v;
    };
    const int c = g.addNode(vec(1, 1, 1), vec(10, 10, 10), -1);
    g.addNode(vec(1, 0, 0), vec(11, 10, 10), c);
    const int far = g.addNode(vec(0, 1, 0), vec(35, 10, 10), -1);
    g.addNode(vec(0.2, 0.8, 0), vec(36, 11, 10), far);
    g.addNode(vec(0.5, 0.5, 0), vec(37, 11, 10), far);
    g.addNode(vec(0.8, 0.2, 1), vec(38, 12, 10), far);
    const Predictor p = Predictor::build(g, c);
    if (m == 2) {
      EXPECT_DOUBLE_EQ(p.tau(), 3.2);
      EXPECT_DOUBLE_EQ(p.sigma(), 0.96);
      EXPECT_EQ(p.numDistinct(), 4);
      EXPECT_EQ(p.numSamples(), 4);
      EXPECT_EQ(p.status(), Predictor::Status::kOk) << p.message();
    } else {
      EXPECT_DOUBLE_EQ(p.tau(), 1.6);
      EXPECT_DOUBLE_EQ(p.sigma(), 0.48);
      EXPECT_EQ(p.numDistinct(), 1);
      EXPECT_EQ(p.status(), Predictor::Status::kRelaxed) << p.message();
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
