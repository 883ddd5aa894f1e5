// Hypervolume and sparsity against independent truth: inclusion-exclusion over all subsets,
// hand-computed volumes, a second algorithm, and the consecutive-distance form of sparsity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "pgmorl/hypervolume.h"

using pgmorl::Front;
using pgmorl::Objectives;

namespace {

// Inclusion-exclusion: HV = sum over non-empty subsets S of (-1)^(|S|+1) * prod_k
// max(0, min_{p in S} p_k - r_k). Points not strictly above r have a zero factor automatically.
double inclusionExclusion(const Front& pts, const Objectives& ref) {
  const std::size_t n = pts.size();
  const std::size_t m = ref.size();
  double total = 0.0;
  for (unsigned long mask = 1; mask < (1ul << n); ++mask) {
    double vol = 1.0;
    for (std::size_t k = 0; k < m; ++k) {
      double lo = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i) {
        if (mask & (1ul << i)) lo = std::min(lo, pts[i][k]);
      }
      vol *= std::max(0.0, lo - ref[k]);
    }
    total += (__builtin_popcountl(mask) % 2 == 1) ? vol : -vol;
  }
  return total;
}

// Random front: a mix of integer-grid points (ties, duplicates, dominated points) and continuous
// ones, some below the reference point.
Front randomFront(std::mt19937_64& gen, int n, int m, const Objectives& ref) {
  std::uniform_int_distribution<int> grid(-1, 5);
  std::uniform_real_distribution<double> cont(-0.5, 5.0);
  std::bernoulli_distribution coin(0.5);
  Front f;
  const bool integer = coin(gen);
  for (int i = 0; i < n; ++i) {
    Objectives p(m);
    for (int k = 0; k < m; ++k) p[k] = ref[k] + (integer ? grid(gen) : cont(gen));
    f.push_back(p);
    if (coin(gen) && coin(gen)) f.push_back(p);  // an exact duplicate
  }
  return f;
}

double relErr(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }

}  // namespace

TEST(Hypervolume, HandComputedCases) {
  // one box
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{2.0, 3.0}}), 6.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{2.0, 3.0, 4.0}}), 24.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{2.0, 3.0, 4.0, 0.5}}), 12.0);
  // staircase (1,3),(2,2),(3,1): 3 + 2 + 1 = 6 unit squares
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{1, 3}, {2, 2}, {3, 1}}), 6.0);
  // adding dominated points and duplicates changes nothing
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{1, 3}, {2, 2}, {3, 1}, {1, 1}, {2, 2}, {0.5, 2.5}}), 6.0);
  // 3-D: two boxes 2x2x1 and 1x1x3 overlapping in 1x1x1: 4 + 3 - 1 = 6
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{2, 2, 1}, {1, 1, 3}}), 6.0);
  // reference point shift: [1,3]x[1,4] = 6
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{3, 4}}, {1, 1}), 6.0);
  // points on or below the reference in one objective add nothing
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{0.0, 5.0}, {5.0, -1.0}, {1.0, 1.0}}), 1.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{3, 0, 3}, {1, 1, 1}}), 1.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{1, 1, 1}}, {1, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume(Front{}), 0.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume(Front{}, {1.0, 2.0}), 0.0);
  // m = 1: the largest value above the reference
  EXPECT_DOUBLE_EQ(pgmorl::hypervolume({{2.0}, {5.0}, {-1.0}}, {1.0}), 4.0);
}

TEST(Hypervolume, MatchesInclusionExclusionOnRandomFronts) {
  std::mt19937_64 gen(12345);
  std::uniform_int_distribution<int> nd(0, 10);
  std::uniform_real_distribution<double> rd(-2.0, 2.0);
  for (int m = 2; m <= 5; ++m) {
    const int fronts = m <= 4 ? 300 : 60;
    for (int t = 0; t < fronts; ++t) {
      Objectives ref(m, 0.0);
      if (t % 2 == 1) {
        for (auto& r : ref) r = rd(gen);
      }
      Front f = randomFront(gen, nd(gen), m, ref);
      if (f.size() > 13) f.resize(13);
      const double truth = inclusionExclusion(f, ref);
      const std::string tag = "m=" + std::to_string(m) + " front " + std::to_string(t);
      EXPECT_LT(relErr(pgmorl::hypervolume(f, ref), truth), 1e-9) << tag;
      EXPECT_LT(relErr(pgmorl::hypervolumeWfg(f, ref), truth), 1e-9) << tag;
      EXPECT_LT(relErr(pgmorl::hypervolumeBruteForce(f, ref), truth), 1e-9) << tag;
      if (m == 2) {
        EXPECT_LT(relErr(pgmorl::hypervolume2d(f, ref), truth), 1e-9) << tag;
      }
      if (m == 3) {
        EXPECT_LT(relErr(pgmorl::hypervolume3d(f, ref), truth), 1e-9) << tag;
      }
    }
  }
}

TEST(Hypervolume, LargerFrontsAgreeAcrossAlgorithms) {
  std::mt19937_64 gen(777);
  std::normal_distribution<double> nrm(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int m = 2; m <= 4; ++m) {
    for (int t = 0; t < 5; ++t) {
      // points on a sphere octant (mutually non-dominated) plus as many uniform ones in the cube;
      // 80 in all for m = 2, 3, 30 for m = 4 (the grid count is O(N^(m+1)))
      Front f;
      for (int i = 0; i < (m == 4 ? 15 : 40); ++i) {
        Objectives p(m);
        double norm = 0.0;
        for (auto& v : p) {
          v = std::fabs(nrm(gen));
          norm += v * v;
        }
        for (auto& v : p) v /= std::sqrt(norm);
        f.push_back(p);
        Objectives q(m);
        for (auto& v : q) v = uni(gen);
        f.push_back(q);
      }
      const double brute = pgmorl::hypervolumeBruteForce(f);
      EXPECT_LT(relErr(pgmorl::hypervolume(f), brute), 1e-9) << "m=" << m;
      EXPECT_LT(relErr(pgmorl::hypervolumeWfg(f), brute), 1e-9) << "m=" << m;
    }
  }
  // N = 2000 in 3-D: the sweep against WFG (which slices down to the 2-D sweep)
  Front big;
  for (int i = 0; i < 2000; ++i) {
    Objectives p(3);
    double norm = 0.0;
    for (auto& v : p) {
      v = std::fabs(nrm(gen));
      norm += v * v;
    }
    for (auto& v : p) v = 10.0 * v / std::sqrt(norm);
    big.push_back(p);
  }
  EXPECT_LT(relErr(pgmorl::hypervolume3d(big), pgmorl::hypervolumeWfg(big)), 1e-10);
  // every box [0,p] with |p| = 10 lies in the ball octant, whose volume (pi/6 * 10^3) bounds the
  // union from above; 2000 directions fill most of it
  const double hv = pgmorl::hypervolume3d(big);
  EXPECT_LT(hv, M_PI / 6.0 * 1000.0);
  EXPECT_GT(hv, 0.8 * M_PI / 6.0 * 1000.0);
}

TEST(Hypervolume, BadInputIsRejectedWithAMessage) {
  try {
    pgmorl::hypervolume({{1, 2}, {1, 2, 3}});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 1 has 3 objectives"), std::string::npos) << e.what();
  }
  try {
    pgmorl::hypervolume({{1, 2}}, {0, 0, 0});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reference point has 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pgmorl::hypervolume({{1, std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolume({{1, INFINITY}}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolume({{1, 1}}, {0, NAN}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolume2d({{1, 1, 1}}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolume3d({{1, 1}}), std::invalid_argument);
  Front huge;
  for (int i = 0; i < 200; ++i) huge.push_back({1.0 + i, 2.0 + i, 3.0 + i, 4.0 + i});
  EXPECT_THROW(pgmorl::hypervolumeBruteForce(huge), std::invalid_argument);
}

TEST(HypervolumeContribution, HandComputedCases) {
  // (2,2) next to the box (1,3): adds 4 - 2 = 2; inside it adds nothing; alone it is its box
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({2, 2}, {{1, 3}}), 2.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({1, 2}, {{1, 3}}), 0.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({2, 3, 4}, {}), 24.0);
  // 3-D: (2,2,2) against (1,1,3) and (3,1,1): limit boxes (1,1,2), (2,1,1) overlap in (1,1,1)
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({2, 2, 2}, {{1, 1, 3}, {3, 1, 1}}), 8.0 - 3.0);
  // not strictly above the reference: nothing; the reference shifts everything
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({2, 0, 2}, {}), 0.0);
  EXPECT_DOUBLE_EQ(pgmorl::hypervolumeContribution({3, 3}, {{2, 4}}, {1, 1}), 4.0 - 2.0);
  EXPECT_THROW(pgmorl::hypervolumeContribution({1, 1, 1}, {{1, 1}}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolumeContribution({1, NAN}, {{1, 1}}), std::invalid_argument);
  EXPECT_THROW(pgmorl::hypervolumeContribution({1, 1}, {}, {0, 0, 0}), std::invalid_argument);
}

TEST(HypervolumeContribution, EqualsTheDifferenceOfInclusionExclusionVolumes) {
  std::mt19937_64 gen(4242);
  std::uniform_int_distribution<int> nd(0, 10);
  std::uniform_real_distribution<double> rd(-2.0, 2.0);
  pgmorl::ContributionWorkspace ws;  // reused across sizes and dimensions
  for (int m = 1; m <= 4; ++m) {
    for (int t = 0; t < 300; ++t) {
      Objectives ref(m, 0.0);
      if (t % 2 == 1) {
        for (auto& r : ref) r = rd(gen);
      }
      Front f = randomFront(gen, nd(gen), m, ref);
      if (f.size() > 12) f.resize(12);
      // p: a fresh random point, or (often) one of the front's points or a mix of two
      Objectives p = randomFront(gen, 1, m, ref).front();
      if (!f.empty() && t % 3 == 0) p = f[t % f.size()];
      if (f.size() > 1 && t % 3 == 1) {
        for (int k = 0; k < m; ++k) p[k] = (k % 2 ? f[0] : f[1])[k];
      }
      Front fp = f;
      fp.push_back(p);
      const double truth = inclusionExclusion(fp, ref) - inclusionExclusion(f, ref);
      const std::string tag = "m=" + std::to_string(m) + " case " + std::to_string(t);
      const double c = pgmorl::hypervolumeContribution(p, f, ref);
      EXPECT_NEAR(c, truth, 1e-9 * std::max(1.0, inclusionExclusion(fp, ref))) << tag;
      EXPECT_GE(c, 0.0) << tag;
      // the workspace on shifted flat points gives the same value
      std::vector<double> flat;
      for (const auto& q : f) {
        for (int k = 0; k < m; ++k) flat.push_back(q[k] - ref[k]);
      }
      Objectives ps(m);
      for (int k = 0; k < m; ++k) ps[k] = p[k] - ref[k];
      EXPECT_EQ(ws.contribution(ps.data(), flat.data(), f.size(), m), c) << tag;
    }
  }
}

TEST(HypervolumeContribution, LargeFrontsMatchTheHypervolumeDifference) {
  std::mt19937_64 gen(99);
  std::normal_distribution<double> nrm(0.0, 1.0);
  pgmorl::ContributionWorkspace ws;
  for (int m = 2; m <= 3; ++m) {
    Front f;
    auto octant = [&](double radius) {
      Objectives p(m);
      double norm = 0.0;
      for (auto& v : p) {
        v = std::fabs(nrm(gen));
        norm += v * v;
      }
      for (auto& v : p) v = radius * v / std::sqrt(norm);
      return p;
    };
    for (int i = 0; i < 1500; ++i) f.push_back(octant(1000.0));
    const double base = pgmorl::hypervolume(f);
    std::vector<double> flat;
    for (const auto& q : f) flat.insert(flat.end(), q.begin(), q.end());
    for (int t = 0; t < 40; ++t) {
      const Objectives p = octant(t % 2 ? 1010.0 : 995.0);  // outside or mostly inside
      Front fp = f;
      fp.push_back(p);
      const double diff = pgmorl::hypervolume(fp) - base;
      const double c = ws.contribution(p.data(), flat.data(), f.size(), m);
      // both sides carry rounding errors of order N * eps * HV
      EXPECT_NEAR(c, diff, 1e-11 * base) << "m=" << m << " case " << t;
      if (t % 2) {
        EXPECT_GT(c, 0.0);
      }
    }
  }
}

TEST(Sparsity, HandComputedCases) {
  // objective 1 sorted 1,2,4 -> 1 + 4; objective 2 sorted 1,3,5 -> 4 + 4; (5 + 8) / 2
  EXPECT_DOUBLE_EQ(pgmorl::sparsity({{2, 3}, {4, 1}, {1, 5}}), 6.5);
  // 3-D: objective-wise sorted gaps: (1,1) (2,2) (3,0) squares: 1+1 + 4+4 + 9+0 = 19, / 2
  EXPECT_DOUBLE_EQ(pgmorl::sparsity({{0, 0, 3}, {1, 2, 0}, {2, 4, 3}}), 9.5);
  // each objective sorted independently, not the points: {(0,1),(1,0)} -> 1 + 1 = 2, / 1
  EXPECT_DOUBLE_EQ(pgmorl::sparsity({{0, 1}, {1, 0}}), 2.0);
  EXPECT_DOUBLE_EQ(pgmorl::sparsity({{1, 1}, {1, 1}}), 0.0);  // duplicates
  EXPECT_DOUBLE_EQ(pgmorl::sparsity({{7, 9}}), 0.0);          // N < 2
  EXPECT_DOUBLE_EQ(pgmorl::sparsity(Front{}), 0.0);
  EXPECT_THROW(pgmorl::sparsity({{1, 2}, {3}}), std::invalid_argument);
}

TEST(Sparsity, EqualsConsecutiveSquaredDistancesOnA2dFront) {
  // On a 2-D non-dominated front sorted by objective 1, objective 2 is sorted descending, so
  // the per-objective form equals the sum of squared Euclidean distances between consecutive
  // points (the 2-objective selection code's form), divided by N-1.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    const int n = 2 + t;
    Front f;
    for (int i = 0; i < n; ++i) {
      const double a = u(gen) * M_PI / 2;
      f.push_back({3.0 * std::cos(a), 2.0 * std::sin(a)});
    }
    Front s = f;
    std::sort(s.begin(), s.end());
    double d = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
      d += std::pow(s[i + 1][0] - s[i][0], 2) + std::pow(s[i + 1][1] - s[i][1], 2);
    }
    EXPECT_NEAR(pgmorl::sparsity(f), d / (n - 1), 1e-12);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
