// Candidate weights, greedy HV - alpha S selection (implementation_facts §6) and the baselines'
// task rules (§9) on constructed cases with hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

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
