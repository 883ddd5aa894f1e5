// Candidate weights, greedy HV - alpha S selection and the baselines'
// task rules on constructed cases with hand-computed answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "pgmorl/hypervolume.h"
#include "pgmorl/weights.h"
#include "pgmorl_evolution/selection.h"

using namespace pgmorl_evolution;
using pgmorl::Front;

namespace {
double angleBetween(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, na = 0, nb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d += a[k] * b[k], na += a[k] * a[k], nb += b[k] * b[k];
  return std::acos(std::clamp(d / std::sqrt(na * nb), -1.0, 1.0));
}
}  // namespace

TEST(Candidates2d, AnglesQuadrantAndTriedWeights) {
  // w_c along objective 1: angles -45..45 deg in 15 deg steps; the 3 negative ones leave
  auto c = candidateWeights2d({2, 0}, {});
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0][0], 1.0, 1e-15);
  EXPECT_NEAR(c[0][1], 0.0, 1e-15);
  const double t15 = std::tan(M_PI / 12);  // (cos, sin) / (cos + sin) = (1, tan) / (1 + tan)
  EXPECT_NEAR(c[1][0], 1 / (1 + t15), 1e-12);
  EXPECT_NEAR(c[3][0], 0.5, 1e-12);
  // diagonal: all 7, from (1,0) to (0,1)
  c = candidateWeights2d({1, 1}, {});
  ASSERT_EQ(c.size(), 7u);
  EXPECT_NEAR(c.front()[0], 1.0, 1e-12);
  EXPECT_NEAR(c.back()[1], 1.0, 1e-12);
  EXPECT_NEAR(c[3][0], 0.5, 1e-12);
  for (const auto& w : c) EXPECT_NEAR(w[0] + w[1], 1.0, 1e-12);
  // a child already trained at 60 deg (any scale) removes that candidate only
  c = candidateWeights2d({1, 1}, {{3 * std::cos(M_PI / 3), 3 * std::sin(M_PI / 3)}});
  ASSERT_EQ(c.size(), 6u);
  for (const auto& w : c) EXPECT_GT(std::fabs(angleBetween(w, {std::cos(M_PI / 3), std::sin(M_PI / 3)})), 1e-3);
  EXPECT_THROW(candidateWeights2d({1, 1, 1}, {}), std::invalid_argument);
  EXPECT_THROW(candidateWeights2d({1, 1}, {}, 1), std::invalid_argument);
}

TEST(Candidates2d, QuadrantEdgesGiveExactPreferenceWeights) {
  // Producing weights that occur in a run: the warm-up grid, then candidates of candidates
  // (each task's weight becomes its offspring's w_c), three generations deep, plus random angles.
  std::vector<std::vector<double>> wcs = pgmorl::simplexWeightGrid(2, 0.2);
  std::vector<std::vector<double>> level = wcs;
  for (int depth = 0; depth < 3; ++depth) {
    std::vector<std::vector<double>> next;
    for (const auto& w : level)
      for (const auto& c : candidateWeights2d(w, {})) next.push_back(c);
    wcs.insert(wcs.end(), next.begin(), next.end());
    level = next;
  }
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> angle(0.0, M_PI / 2);
  for (int i = 0; i < 20000; ++i) {
    const double a = angle(gen);
    wcs.push_back({std::cos(a), std::sin(a)});
  }
  int round_off_below_axis = 0;  // raw rotated directions within the tolerance but below 0
  for (const auto& wc : wcs) {
    const double theta_c = std::atan2(wc[1], wc[0]);
    int expected = 0;
    for (int i = 0; i < 7; ++i) {
      const double th = theta_c - M_PI / 4 + i * (M_PI / 2) / 6;
      const double c = std::cos(th), s = std::sin(th);
      if (c >= -1e-7 && s >= -1e-7) {
        ++expected;
        if (c < 0 || s < 0) ++round_off_below_axis;
      }
    }
    // independent count in whole degrees: candidate i lies at theta_c + (15 i - 45) degrees
    const double deg = theta_c * 180.0 / M_PI;
    int by_degrees = 0;
    for (int i = 0; i < 7; ++i) {
      const double d = deg - 45.0 + 15.0 * i;
      if (d >= -1e-5 && d <= 90.0 + 1e-5) ++by_degrees;
    }
    const auto cands = candidateWeights2d(wc, {});
    ASSERT_EQ(static_cast<int>(cands.size()), expected) << wc[0] << " " << wc[1];
    ASSERT_EQ(expected, by_degrees) << wc[0] << " " << wc[1];
    for (const auto& w : cands) {
      ASSERT_EQ(pgmorl::preferenceWeightError(w, 2), "") << wc[0] << " " << wc[1];
    }
  }
  // the sweep reaches the case that used to hand the learner a weight of about -1e-16
  EXPECT_GT(round_off_below_axis, 0);
}

TEST(PreferenceWeight, TheOneRuleOfLearnerAndSelection) {
  EXPECT_EQ(pgmorl::preferenceWeightError({0.25, 0.75}, 2), "");
  EXPECT_EQ(pgmorl::preferenceWeightError({1.0, 0.0, 0.0}, 3), "");
  EXPECT_NE(pgmorl::preferenceWeightError({-1e-16, 1.0}, 2).find("weight[0]"), std::string::npos);
  EXPECT_NE(pgmorl::preferenceWeightError({0.5, 0.5}, 3).find("2 entries, expected 3"), std::string::npos);
  EXPECT_NE(pgmorl::preferenceWeightError({0.5, 0.6}, 2).find("sums to"), std::string::npos);
  EXPECT_EQ(pgmorl::preferenceWeightError({0.5, 0.5 + 5e-7}, 2), "");
  EXPECT_NE(pgmorl::preferenceWeightError({NAN, 1.0}, 2), "");
  EXPECT_NE(pgmorl::preferenceWeightError({INFINITY, 1.0}, 2), "");
}

TEST(Candidates3d, CentreFirstThenShuffledGridWithinQuarterPi) {
  const auto grid = pgmorl::simplexWeightGrid(3, 0.125);
  ASSERT_EQ(grid.size(), 45u);
  const std::vector<double> wc = {0.5, 0.3, 0.2};
  // brute-force count of grid weights eligible around wc
  int eligible = 0;
  for (const auto& g : grid) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (g[k] - wc[k]) * (g[k] - wc[k]);
    if (std::sqrt(d) >= 1e-3 && angleBetween(g, wc) < M_PI / 4) ++eligible;
  }
  ASSERT_GE(eligible, 6);
  std::mt19937_64 rng(5);
  const auto c = candidateWeights3d({5, 3, 2}, {}, 7, grid, rng);
  ASSERT_EQ(c.size(), 7u);
  EXPECT_NEAR(c[0][0], 0.5, 1e-15);
  EXPECT_NEAR(c[0][1], 0.3, 1e-15);
  for (std::size_t i = 1; i < c.size(); ++i) {
    EXPECT_LT(angleBetween(c[i], wc), M_PI / 4);
    EXPECT_NEAR(c[i][0] + c[i][1] + c[i][2], 1.0, 1e-12);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT(angleBetween(c[i], c[j]), 1e-6);  // distinct
  }
  // same seed -> same candidates; a tried centre is dropped but the shuffle still happens, so
  // the generator advances identically
  std::mt19937_64 r1(9), r2(9);
  const auto a = candidateWeights3d(wc, {}, 7, grid, r1);
  const auto b = candidateWeights3d(wc, {{1.0, 0.6, 0.4}}, 7, grid, r2);
  EXPECT_EQ(r1(), r2());
  EXPECT_EQ(b.front(), a[1]);  // the centre (tried at twice the scale) is gone
  for (const auto& w : b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (w[k] - wc[k]) * (w[k] - wc[k]);
    EXPECT_GE(std::sqrt(d), 1e-3);
  }
  // a corner weight: few grid weights within pi/4, so fewer than K
  std::mt19937_64 r3(1);
  const auto corner = candidateWeights3d({1, 0, 0}, {}, 7, grid, r3);
  int corner_eligible = 0;
  for (const auto& g : grid) {
    if (angleBetween(g, {1, 0, 0}) < M_PI / 4 && std::fabs(g[0] - 1.0) > 1e-9) ++corner_eligible;
  }
  EXPECT_EQ(static_cast<int>(corner.size()), std::min(7, 1 + corner_eligible));
}

// Grid steps that are not powers of two leave the last entry a round-off below zero; every
// candidate must still be a weight the learner accepts (the rule it applies is preferenceWeightError).
TEST(Candidates3d, RoundOffBelowZeroInTheGridGivesTrueWeights) {
  for (const double delta : {1.0 / 20.0, 1.0 / 42.0, 1.0 / 10.0}) {
    const auto grid = pgmorl::simplexWeightGrid(3, delta);
    int negative = 0;
    for (const auto& g : grid) negative += (g[2] < 0.0);
    if (delta == 1.0 / 20.0) {
      ASSERT_GT(negative, 0) << "the case this test is about must occur";
    }
    for (std::vector<double> wc : grid) {
      for (double& v : wc) v = std::max(0.0, v);  // a centre is a task's weight: already true
      std::mt19937_64 rng(3);
      const auto c = candidateWeights3d(wc, {}, 7, grid, rng);
      for (const auto& w : c) {
        EXPECT_EQ(pgmorl::preferenceWeightError(w, 3), "") << "delta " << delta;
        for (int k = 0; k < 3; ++k) EXPECT_GE(w[k], 0.0);
      }
    }
  }
}

TEST(FrontQuality, HandComputed) {
  // staircase HV 6, sparsity (1+1+1+1)/2 = 2
  EXPECT_DOUBLE_EQ(frontQuality({{1, 3}, {2, 2}, {3, 1}}, 0.0), 6.0);
  EXPECT_DOUBLE_EQ(frontQuality({{1, 3}, {2, 2}, {3, 1}}, 1.5), 3.0);
  // 3 objectives: HV rounded to 4 decimals first
  EXPECT_DOUBLE_EQ(frontQuality({{1.00004, 1, 1}}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(frontQuality({{1.00006, 1, 1}}, 0.0), 1.0001);
}

TEST(Greedy, PicksTheObviouslyBestCandidate) {
  const Front ep = {{1, 3}, {3, 1}};
  std::vector<Candidate> cands = {
      {0, {0.5, 0.5}, {0.5, 0.5}},  // dominated: leaves EP' unchanged
      {1, {0.5, 0.5}, {2.0, 2.0}},
      {2, {0.5, 0.5}, {2.2, 2.2}},  // dominates candidate 1
  };
  std::vector<double> scores;
  const auto picks = greedySelect(ep, cands, 2, 1.0, &scores);
  ASSERT_EQ(picks.size(), 2u);
  EXPECT_EQ(picks[0], 2);
  // by hand: EP' = {(1,3),(2.2,2.2),(3,1)}: HV 3 + 1.2 * 2.2 + 0.8 * 1 = 6.44;
  // S = (1.2^2 + 0.8^2) * 2 / 2 = 2.08 -> 4.36
  EXPECT_NEAR(scores[0], 6.44 - 2.08, 1e-12);
  // second round: both remaining leave EP' unchanged -> tie -> the first (candidate 0)
  EXPECT_EQ(picks[1], 0);
  EXPECT_NEAR(scores[1], scores[0], 1e-12);
  // asking for more than there are returns all of them
  EXPECT_EQ(greedySelect(ep, cands, 5, 1.0).size(), 3u);
}

TEST(Greedy, SparsityWeightChangesTheChoice) {
  const Front ep = {{0.1, 10}, {10, 0.1}};
  const std::vector<Candidate> cands = {{0, {1, 1}, {5, 5}}, {1, {1, 1}, {8, 6}}};
  // by hand: with (5,5) HV 26, S 49.01; with (8,6) HV 48.6, S 58.61
  EXPECT_EQ(greedySelect(ep, cands, 1, 0.0), (std::vector<int>{1}));
  EXPECT_EQ(greedySelect(ep, cands, 1, 1.0), (std::vector<int>{1}));   // 48.6-58.61 > 26-49.01
  EXPECT_EQ(greedySelect(ep, cands, 1, 10.0), (std::vector<int>{0}));  // -464.1 > -537.5
}

TEST(Greedy, ThreeObjectivesAndBadPredictions) {
  const Front ep = {{1, 1, 1}};
  const std::vector<Candidate> cands = {
      {0, {1, 0, 0}, {NAN, 1, 1}},     // never picked
      {1, {0, 1, 0}, {1.5, 1.5, 1.5}},  // replaces (1,1,1)
      {2, {0, 0, 1}, {3, 0.1, 0.1}},
  };
  std::vector<double> scores;
  const auto picks = greedySelect(ep, cands, 3, 0.0, &scores);
  ASSERT_EQ(picks.size(), 2u);
  EXPECT_EQ(picks[0], 1);
  EXPECT_NEAR(scores[0], 3.375, 1e-12);  // EP' = {(1.5,1.5,1.5)}
  EXPECT_EQ(picks[1], 2);
  // HV of {(1.5,1.5,1.5),(3,0.1,0.1)} = 3.375 + 1.5 * 0.1 * 0.1 = 3.39
  EXPECT_NEAR(scores[1], 3.39, 1e-12);
  EXPECT_THROW(greedySelect(ep, {{0, {1, 1}, {1, 1}}}, 1, 0.0), std::invalid_argument);
}

TEST(Greedy, ThreadCountDoesNotChangeTheResult) {
  std::mt19937_64 gen(8);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int m = 2; m <= 3; ++m) {
    Front ep;
    for (int i = 0; i < 60; ++i) {
      pgmorl::Objectives p(m);
      for (auto& v : p) v = u(gen);
      pgmorl::archiveInsert(ep, p);
    }
    std::vector<Candidate> cands;
    for (int i = 0; i < 200; ++i) {
      pgmorl::Objectives p(m);
      for (auto& v : p) v = u(gen);
      cands.push_back({i, std::vector<double>(m, 1.0 / m), p});
    }
    std::vector<double> s1, s4;
    const auto a = greedySelect(ep, cands, 10, 0.5, &s1, 1);
    const auto b = greedySelect(ep, cands, 10, 0.5, &s4, 4);
    EXPECT_EQ(a, b) << "m=" << m;
    EXPECT_EQ(s1, s4) << "m=" << m;
    EXPECT_EQ(a, greedySelect(ep, cands, 10, 0.5, nullptr, 0));  // all hardware threads
  }
}

namespace {

// A random selection problem for the fast-vs-reference comparison: an archive built from noisy
// sphere-octant points (or integer-grid points: exact ties and duplicates), optionally left
// unfiltered, and candidates that are new front points, dominated points, copies of archive
// points, points within the 3-D tolerance of archive points, duplicates of each other, negative
// or NaN predictions.
struct Problem {
  Front archive;
  std::vector<Candidate> cands;
};

Problem randomProblem(std::mt19937_64& gen, int m) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> nrm(0.0, 1.0);
  std::uniform_int_distribution<int> small(0, 4);
  const bool integer = u01(gen) < 0.3;
  const double radius = u01(gen) < 0.5 ? 10.0 : 1000.0;
  auto octant = [&](double r) {
    pgmorl::Objectives p(m);
    if (integer) {
      for (auto& v : p) v = small(gen);
      return p;
    }
    double norm = 0.0;
    for (auto& v : p) {
      v = std::fabs(nrm(gen)) + 1e-3;
      norm += v * v;
    }
    for (auto& v : p) v = r * v / std::sqrt(norm);
    return p;
  };
  // symmetric problems (archive and candidates closed under cyclic shifts of the objectives) have
  // candidates with equal exact scores whose floating-point scores differ in the last bits
  const bool symmetric = u01(gen) < 0.3;
  auto shifted = [m](const pgmorl::Objectives& p, int s) {
    pgmorl::Objectives q(m);
    for (int k = 0; k < m; ++k) q[k] = p[(k + s) % m];
    return q;
  };
  Problem pr;
  const int na = std::uniform_int_distribution<int>(0, 80)(gen);
  const bool filtered = u01(gen) < 0.8;
  for (int i = 0; i < na; ++i) {
    const auto p0 = octant(radius * (0.8 + 0.2 * u01(gen)));
    for (int s = 0; s < (symmetric ? m : 1); ++s) {
      const auto p = shifted(p0, s);
      if (!filtered) {
        pr.archive.push_back(p);
      } else if (m == 2) {
        pgmorl::archiveInsert(pr.archive, p);
      } else {
        pgmorl::virtualArchiveInsert(pr.archive, p, 1e-5);
      }
    }
  }
  const int nc = std::uniform_int_distribution<int>(0, 60)(gen);
  for (int i = 0; i < nc; ++i) {
    pgmorl::Objectives p;
    const double kind = u01(gen);
    if (kind < 0.45 || pr.archive.empty()) {
      p = octant(radius * (0.85 + 0.3 * u01(gen)));  // around the front
    } else if (kind < 0.55) {
      p = pr.archive[gen() % pr.archive.size()];  // an archive point itself
    } else if (kind < 0.65) {  // within the tolerance in one objective, far better in another
      p = pr.archive[gen() % pr.archive.size()];
      p[gen() % m] += (u01(gen) - 0.5) * 2e-5;
      if (u01(gen) < 0.5) p[gen() % m] -= 1.0;
    } else if (kind < 0.75 && !pr.cands.empty()) {
      p = pr.cands[gen() % pr.cands.size()].prediction;  // a duplicate candidate
    } else if (kind < 0.85) {
      p = octant(radius * 0.3);  // deep inside: dominated
    } else if (kind < 0.95) {
      p = octant(radius);
      p[gen() % m] = -1.0;  // ignored
    } else {
      p = octant(radius);
      p[0] = NAN;  // never picked
    }
    pr.cands.push_back({i, std::vector<double>(m, 1.0 / m), p});
    for (int s = 1; symmetric && s < m; ++s) pr.cands.push_back({i, std::vector<double>(m, 1.0 / m), shifted(p, s)});
  }
  return pr;
}

}  // namespace

TEST(Greedy, FastPathEqualsTheReferenceOnRandomProblems) {
  std::mt19937_64 gen(20261213);
  const double alphas[] = {0.0, 1.0, 1e6, 0.37, -0.5};
  long exact = 0, scored = 0;
  for (int m = 2; m <= 3; ++m) {
    for (int t = 0; t < 400; ++t) {
      const Problem pr = randomProblem(gen, m);
      const double alpha = alphas[t % 5];
      const int n = 1 + t % 15;
      std::vector<double> s_ref, s_fast;
      const auto ref = greedySelectReference(pr.archive, pr.cands, n, alpha, &s_ref);
      GreedyStats st;
      const auto fast = greedySelect(pr.archive, pr.cands, n, alpha, &s_fast, 1 + t % 3, &st);
      const std::string tag = "m=" + std::to_string(m) + " case " + std::to_string(t);
      ASSERT_EQ(fast, ref) << tag;
      ASSERT_EQ(s_fast, s_ref) << tag;  // bit-identical scores
      EXPECT_FALSE(st.reference) << tag;
      EXPECT_EQ(st.rounds, static_cast<int>(ref.size())) << tag;
      // without scores the picks are the same too
      EXPECT_EQ(greedySelect(pr.archive, pr.cands, n, alpha), ref) << tag;
      exact += st.exact;
      scored += st.scored;
    }
  }
  // the bounds decide almost every comparison; exact rescoring is for near ties and rare cases
  EXPECT_LT(exact, scored / 4);
}

TEST(Greedy, FastPathOnALargeFrontReusesContributions) {
  // Hopper-v3-like sizes: 1000 archive points, 400 candidates, 15 picks, alpha 1e6
  std::mt19937_64 gen(3);
  std::normal_distribution<double> nrm(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto octant = [&](double r) {
    pgmorl::Objectives p(3);
    double norm = 0.0;
    for (auto& v : p) {
      v = std::fabs(nrm(gen));
      norm += v * v;
    }
    for (auto& v : p) v = r * v / std::sqrt(norm);
    return p;
  };
  Front ep;
  for (int i = 0; i < 1000; ++i) pgmorl::virtualArchiveInsert(ep, octant(1000.0 * (0.95 + 0.05 * u01(gen))), 1e-5);
  std::vector<Candidate> cands;
  for (int i = 0; i < 400; ++i) cands.push_back({i, {1.0 / 3, 1.0 / 3, 1.0 / 3}, octant(1000.0 * (0.97 + 0.06 * u01(gen)))});
  std::vector<double> s_ref, s_fast;
  const auto ref = greedySelectReference(ep, cands, 15, 1e6, &s_ref);
  GreedyStats st;
  const auto fast = greedySelect(ep, cands, 15, 1e6, &s_fast, 2, &st);
  EXPECT_EQ(fast, ref);
  EXPECT_EQ(s_fast, s_ref);
  EXPECT_EQ(st.rounds, 15);
  // each contribution is computed once and recomputed only where a pick overlapped it
  EXPECT_LT(st.contributions, 3 * 400);
  EXPECT_LT(st.exact, 15 * 4);
}

TEST(Greedy, FastPathRareCasesAndOtherDimensions) {
  // 3-D: (1,1,1) is removed by an equal prediction that is itself rejected by a point within
  // the tolerance (0.999995 >= 1 - 1e-5) and better elsewhere: EP' loses a point, gains none
  const Front ep = {{1, 1, 1}, {3, 0.999995, 1}};
  std::vector<Candidate> cands = {{0, {1, 0, 0}, {1, 1, 1}}, {1, {0, 1, 0}, {0.5, 0.5, 4}}};
  std::vector<double> s_ref, s_fast;
  GreedyStats st;
  EXPECT_EQ(greedySelect(ep, cands, 2, 1.0, &s_fast, 1, &st), greedySelectReference(ep, cands, 2, 1.0, &s_ref));
  EXPECT_EQ(s_fast, s_ref);
  EXPECT_GE(st.exact, 1);
  // m = 4 and extreme magnitudes run the reference path, with the same answer
  const Front ep4 = {{1, 2, 3, 4}, {4, 3, 2, 1}};
  const std::vector<Candidate> c4 = {{0, {.25, .25, .25, .25}, {2, 2, 2, 2}}, {1, {.25, .25, .25, .25}, {3, 3, 1, 1}}};
  EXPECT_EQ(greedySelect(ep4, c4, 2, 1.0, nullptr, 1, &st), greedySelectReference(ep4, c4, 2, 1.0));
  EXPECT_TRUE(st.reference);
  const std::vector<Candidate> huge = {{0, {0.5, 0.5}, {1e200, 1}}, {1, {0.5, 0.5}, {2, 2}}};
  EXPECT_EQ(greedySelect({{1, 1}}, huge, 2, 1.0, nullptr, 1, &st), greedySelectReference({{1, 1}}, huge, 2, 1.0));
  EXPECT_TRUE(st.reference);
  EXPECT_THROW(greedySelect(ep, cands, -1, 1.0), std::invalid_argument);
  EXPECT_THROW(greedySelectReference(ep, cands, -1, 1.0), std::invalid_argument);
}

// The stall indicator against a second method: a prediction raises the archive's hypervolume when
// the hypervolume of the archive with it, computed over the whole union, exceeds the archive's own.
TEST(Greedy, CountsThePredictionsThatRaiseTheHypervolume) {
  std::mt19937_64 gen(20261218);
  long raising = 0, compared = 0, unresolved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = trial % 2 ? 3 : 2;
    const Problem pr = randomProblem(gen, m);
    const double base = pr.archive.empty() ? 0.0 : pgmorl::hypervolume(pr.archive);
    const double scale = std::max(base, 1.0);
    for (const Candidate& c : pr.cands) {
      const int got = countHypervolumeRaisingPredictions(pr.archive, {c});
      bool finite = true;
      for (double v : c.prediction) finite = finite && std::isfinite(v);
      if (!finite) {  // the hypervolume refuses it; it can raise nothing
        EXPECT_EQ(got, 0);
        continue;
      }
      Front with = pr.archive;
      with.push_back(c.prediction);
      const double gain = pgmorl::hypervolume(with) - base;
      // a prediction 1e-5 beyond an archive point, below its neighbours, adds a sliver of about
      // 2e-13 of the hypervolume; rounding of the two hypervolumes stays below 4e-16 of it here.
      // Gains between the two bands would be left uncompared.
      if (gain > 5e-14 * scale) {
        EXPECT_EQ(got, 1) << "trial " << trial << " gain " << gain;
      } else if (gain <= 5e-15 * scale) {
        EXPECT_EQ(got, 0) << "trial " << trial << " gain " << gain;
      } else {
        ++unresolved;
        continue;
      }
      ++compared;
      raising += got;
    }
    int sum = 0;
    for (const Candidate& c : pr.cands) sum += countHypervolumeRaisingPredictions(pr.archive, {c});
    EXPECT_EQ(countHypervolumeRaisingPredictions(pr.archive, pr.cands), sum);
  }
  EXPECT_EQ(unresolved, 0);
  // the generator mixes raising and non-raising predictions
  EXPECT_GT(raising, compared / 10);
  EXPECT_LT(raising, compared * 9 / 10);
  // by hand: inside, on a point, on the axis, outside
  const Front ep = {{1, 3}, {2, 2}, {3, 1}};
  EXPECT_EQ(countHypervolumeRaisingPredictions(ep, {{0, {0.5, 0.5}, {1.5, 1.5}}}), 0);
  EXPECT_EQ(countHypervolumeRaisingPredictions(ep, {{0, {0.5, 0.5}, {2, 2}}}), 0);
  EXPECT_EQ(countHypervolumeRaisingPredictions(ep, {{0, {0.5, 0.5}, {0, 9}}}), 0);
  EXPECT_EQ(countHypervolumeRaisingPredictions(ep, {{0, {0.5, 0.5}, {2.5, 2.5}}, {0, {1, 0}, {NAN, 9}}}), 1);
  EXPECT_EQ(countHypervolumeRaisingPredictions({}, {{0, {0.5, 0.5}, {1e-9, 1e-9}}}), 1);
  EXPECT_THROW(countHypervolumeRaisingPredictions(ep, {{0, {0.3, 0.3, 0.4}, {9, 9, 9}}}), std::invalid_argument);
}

TEST(Baselines, RaAndPfa) {
  const auto grid = pgmorl::simplexWeightGrid(2, 0.2);
  const auto ra = selectRa(grid);
  ASSERT_EQ(ra.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(ra[k].member, k);
    EXPECT_EQ(ra[k].weight, grid[k]);
  }
  // HalfCheetah: warm-up 80, T_total 610, update 20; right after warm-up r = 20 / 530
  auto pfa = selectPfa(grid, 0.2, 80, 20, 80, 610);
  ASSERT_EQ(pfa.size(), 6u);
  EXPECT_DOUBLE_EQ(pfa[0].weight[0], 0.2 * 20.0 / 530.0);
  EXPECT_DOUBLE_EQ(pfa[0].weight[1], 1.0 - 0.2 * 20.0 / 530.0);
  EXPECT_DOUBLE_EQ(pfa[2].weight[0], 0.4 + 0.2 * 20.0 / 530.0);
  EXPECT_EQ(pfa[5].weight, (std::vector<double>{1.0, 0.0}));  // clipped at 1
  EXPECT_EQ(pfa[3].member, 3);
  // the last generation: r clipped to 1, each weight has moved a full delta
  pfa = selectPfa(grid, 0.2, 600, 20, 80, 610);
  EXPECT_DOUBLE_EQ(pfa[1].weight[0], 0.4);
  EXPECT_DOUBLE_EQ(pfa[4].weight[0], 1.0);
  EXPECT_THROW(selectPfa(pgmorl::simplexWeightGrid(3, 0.25), 0.25, 200, 40, 200, 976),
               std::invalid_argument);
}

TEST(Baselines, Moead) {
  const Front pop = {{1, 0}, {0, 1}, {0.7, 0.7}};
  const auto grid = pgmorl::simplexWeightGrid(2, 0.2);
  const auto t = selectMoead(pop, grid);
  ASSERT_EQ(t.size(), 6u);
  // w . F by hand: (0,1) -> member 1; (.2,.8): .2/.8/.7 -> 1; (.4,.6): .4/.6/.7 -> 2;
  // (.6,.4): .6/.4/.7 -> 2; (.8,.2): .8/.2/.7 -> 0; (1,0) -> 0
  const int expected[6] = {1, 1, 2, 2, 0, 0};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(t[k].member, expected[k]) << k;
    EXPECT_EQ(t[k].weight, grid[k]);
  }
  EXPECT_EQ(selectMoead({{1, 1}, {1, 1}}, grid)[0].member, 0);  // ties: first
  EXPECT_THROW(selectMoead({}, grid), std::invalid_argument);
  EXPECT_THROW(selectMoead({{1, 1, 1}}, grid), std::invalid_argument);
}

TEST(Baselines, Random) {
  std::mt19937_64 rng(0);
  const auto t = selectRandom(10, 2000, 3, 0.0, 1.0, rng);
  ASSERT_EQ(t.size(), 2000u);
  std::vector<int> hits(10, 0);
  double mean0 = 0;
  for (const auto& c : t) {
    ASSERT_GE(c.member, 0);
    ASSERT_LT(c.member, 10);
    ++hits[c.member];
    EXPECT_NEAR(c.weight[0] + c.weight[1] + c.weight[2], 1.0, 1e-12);
    for (double w : c.weight) EXPECT_GE(w, 0.0);
    mean0 += c.weight[0] / t.size();
  }
  for (int h : hits) EXPECT_GT(h, 120);  // ~200 each
  EXPECT_NEAR(mean0, 1.0 / 3.0, 0.02);    // symmetric components
  // with a range [0.5, 1] the ratio of two components before normalisation stays within 2
  const auto r = selectRandom(3, 200, 2, 0.5, 1.0, rng);
  for (const auto& c : r) EXPECT_LE(std::max(c.weight[0], c.weight[1]) / std::min(c.weight[0], c.weight[1]), 2.0 + 1e-12);
  // seeded: reproducible
  std::mt19937_64 a(42), b(42);
  const auto x = selectRandom(5, 4, 2, 0.0, 1.0, a), y = selectRandom(5, 4, 2, 0.0, 1.0, b);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(x[i].weight, y[i].weight);
  EXPECT_THROW(selectRandom(0, 1, 2, 0.0, 1.0, rng), std::invalid_argument);
  EXPECT_THROW(selectRandom(3, 1, 2, 1.0, 0.5, rng), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
