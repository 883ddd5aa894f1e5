// Dominance, non-dominated filtering, the external archive and the virtual-archive insertion
// against brute force and hand-made cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include "pgmorl/pareto.h"

using pgmorl::Front;
using pgmorl::Objectives;

namespace {

// Brute force straight from the definition.
std::vector<std::size_t> bruteNonDominated(const Front& f) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < f.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < f.size(); ++j) {
      bool ge = true, gt = false;
      for (std::size_t k = 0; k < f[i].size(); ++k) {
        ge = ge && f[j][k] >= f[i][k];
        gt = gt || f[j][k] > f[i][k];
      }
      dominated = dominated || (ge && gt);
    }
    if (!dominated) keep.push_back(i);
  }
  return keep;
}

}  // namespace

TEST(Dominance, Definition) {
  EXPECT_TRUE(pgmorl::dominates(Objectives{2, 2}, Objectives{1, 2}));
  EXPECT_TRUE(pgmorl::dominates(Objectives{2, 3}, Objectives{1, 2}));
  EXPECT_FALSE(pgmorl::dominates(Objectives{2, 2}, Objectives{2, 2}));  // equal: no
  EXPECT_FALSE(pgmorl::dominates(Objectives{3, 1}, Objectives{1, 3}));  // incomparable
  EXPECT_FALSE(pgmorl::dominates(Objectives{1, 2}, Objectives{2, 2}));
  const double a[3] = {1, 1, 1}, b[3] = {1, 1, 1};
  EXPECT_TRUE(pgmorl::weaklyDominates(a, b, 3));
  EXPECT_THROW(pgmorl::dominates(Objectives{1, 2}, Objectives{1, 2, 3}), std::invalid_argument);
}

TEST(NonDominated, MatchesBruteForce) {
  std::mt19937_64 gen(99);
  std::uniform_int_distribution<int> val(0, 6), nd(0, 40);
  for (int m = 2; m <= 4; ++m) {
    for (int t = 0; t < 300; ++t) {
      Front f(nd(gen), Objectives(m));
      for (auto& p : f) {
        for (auto& v : p) v = val(gen);
      }
      EXPECT_EQ(pgmorl::nonDominatedIndices(f), bruteNonDominated(f)) << "m=" << m << " t=" << t;
    }
  }
}

TEST(NonDominated, DuplicatesAreAllKept) {
  const Front f = {{1, 2}, {2, 1}, {1, 2}, {0, 0}, {2, 1}, {1, 1}};
  EXPECT_EQ(pgmorl::nonDominatedIndices(f), (std::vector<std::size_t>{0, 1, 2, 4}));
  const Front g = {{1, 2, 3}, {1, 2, 3}, {1, 2, 2}};
  EXPECT_EQ(pgmorl::nonDominated(g), (Front{{1, 2, 3}, {1, 2, 3}}));
  EXPECT_THROW(pgmorl::nonDominatedIndices({{1, 2}, {1}}), std::invalid_argument);
}

TEST(ParetoArchive, RulesOfTheReference) {
  pgmorl::ParetoArchive ep(2);
  // negatives excluded, duplicates kept, dominated dropped, sorted by objective 1
  const std::size_t kept =
      ep.update({{3, 1}, {1, 3}, {2, 2}, {2, 2}, {1, 1}, {-0.1, 9}, {5, -1}, {0, 3}}, {0, 1, 2, 3, 4, 5, 6, 7});
  EXPECT_EQ(kept, 4u);
  EXPECT_EQ(ep.objectives(), (Front{{1, 3}, {2, 2}, {2, 2}, {3, 1}}));
  EXPECT_EQ(ep.ids(), (std::vector<int64_t>{1, 2, 3, 0}));
  // a zero objective is not negative: (4, 0) is kept
  EXPECT_TRUE(ep.insert({4, 0}, 8));
  EXPECT_EQ(ep.size(), 5u);
  // a point dominating two members replaces them; a dominated one is not added
  EXPECT_EQ(ep.update({{2.5, 2}, {0.5, 0.5}}, {9, 10}), 1u);
  EXPECT_EQ(ep.objectives(), (Front{{1, 3}, {2.5, 2}, {3, 1}, {4, 0}}));
  EXPECT_EQ(ep.ids(), (std::vector<int64_t>{1, 9, 0, 8}));
  // equal objective 1: older entries first, then offer order
  EXPECT_EQ(ep.update({{1, 3}}, {11}), 1u);
  EXPECT_EQ(ep.ids(), (std::vector<int64_t>{1, 11, 9, 0, 8}));
}

TEST(ParetoArchive, MatchesBruteForceOverManyUpdates) {
  std::mt19937_64 gen(3);
  std::uniform_int_distribution<int> val(-1, 8);
  for (int m = 2; m <= 3; ++m) {
    pgmorl::ParetoArchive ep(m);
    Front everything;
    for (int gen_i = 0; gen_i < 30; ++gen_i) {
      Front batch(10, Objectives(m));
      for (auto& p : batch) {
        for (auto& v : p) v = val(gen);
      }
      ep.update(batch);
      everything.insert(everything.end(), batch.begin(), batch.end());
      Front nonneg;
      for (const auto& p : everything) {
        if (*std::min_element(p.begin(), p.end()) >= 0) nonneg.push_back(p);
      }
      Front truth;
      for (std::size_t i : bruteNonDominated(nonneg)) truth.push_back(nonneg[i]);
      Front got = ep.objectives();
      for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LE(got[i - 1][0], got[i][0]);
      std::sort(truth.begin(), truth.end());
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, truth) << "m=" << m << " generation " << gen_i;
    }
  }
}

TEST(ParetoArchive, BadInput) {
  EXPECT_THROW(pgmorl::ParetoArchive(0), std::invalid_argument);
  pgmorl::ParetoArchive ep(2);
  ep.insert({1, 1});
  try {
    ep.update({{1, 2, 3}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ParetoArchive::update: point 0 has 3 objectives, the archive has 2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ep.update({{1, NAN}}), std::invalid_argument);
  EXPECT_THROW(ep.update({{1, 2}}, {1, 2}), std::invalid_argument);
  EXPECT_EQ(ep.objectives(), (Front{{1, 1}}));  // unchanged
}

TEST(VirtualArchive, IncrementalRuleWithTolerance) {
  // negative point ignored
  Front f = {{1, 2, 3}};
  EXPECT_FALSE(pgmorl::virtualArchiveInsert(f, {5, 5, -1}));
  EXPECT_EQ(f, (Front{{1, 2, 3}}));
  // an identical existing point is replaced (weak dominance removes it, then p goes in)
  EXPECT_TRUE(pgmorl::virtualArchiveInsert(f, {1, 2, 3}));
  EXPECT_EQ(f, (Front{{1, 2, 3}}));
  // q better than p by more than the tolerance in one objective: rejected
  f = {{1.00002, 2, 3}};
  EXPECT_FALSE(pgmorl::virtualArchiveInsert(f, {1, 2, 3}));
  EXPECT_EQ(f, (Front{{1.00002, 2, 3}}));
  // q better than p only within the tolerance: p accepted, q kept (p does not weakly dominate q)
  f = {{1.000005, 2, 3}};
  EXPECT_TRUE(pgmorl::virtualArchiveInsert(f, {1, 2, 3}));
  EXPECT_EQ(f, (Front{{1, 2, 3}, {1.000005, 2, 3}}));
  // q slightly worse within tolerance in one objective, better in another: q ">= p - tol" holds
  f = {{0.999995, 2.5, 3}};
  EXPECT_FALSE(pgmorl::virtualArchiveInsert(f, {1, 2, 3}));
  // removal happens even when p is rejected
  f = {{1, 1, 1}, {2.5, 2, 2}};
  EXPECT_FALSE(pgmorl::virtualArchiveInsert(f, {2, 2, 2}));
  EXPECT_EQ(f, (Front{{2.5, 2, 2}}));
  // insertion before the first remaining point with a strictly larger objective 1
  f = {{1, 5, 5}, {2, 4, 1}, {2, 1, 4}, {3, 1, 1}};
  EXPECT_TRUE(pgmorl::virtualArchiveInsert(f, {2, 3, 3}));
  EXPECT_EQ(f, (Front{{1, 5, 5}, {2, 4, 1}, {2, 1, 4}, {2, 3, 3}, {3, 1, 1}}));
  EXPECT_TRUE(pgmorl::virtualArchiveInsert(f, {9, 0, 0}));
  EXPECT_EQ(f.back(), (Objectives{9, 0, 0}));
  EXPECT_THROW(pgmorl::virtualArchiveInsert(f, {1, 2}), std::invalid_argument);
}

TEST(VirtualArchive, TwoObjectiveInsertion) {
  Front f = {{1, 3}, {3, 1}};
  EXPECT_FALSE(pgmorl::archiveInsert(f, {1, 1}));  // dominated: unchanged
  EXPECT_EQ(f, (Front{{1, 3}, {3, 1}}));
  EXPECT_FALSE(pgmorl::archiveInsert(f, {2, -1}));  // negative: unchanged
  EXPECT_EQ(f, (Front{{1, 3}, {3, 1}}));
  EXPECT_TRUE(pgmorl::archiveInsert(f, {2, 2}));
  EXPECT_EQ(f, (Front{{1, 3}, {2, 2}, {3, 1}}));
  EXPECT_TRUE(pgmorl::archiveInsert(f, {3, 3}));  // dominates everything
  EXPECT_EQ(f, (Front{{3, 3}}));
  EXPECT_TRUE(pgmorl::archiveInsert(f, {3, 3}));  // duplicate kept
  EXPECT_EQ(f, (Front{{3, 3}, {3, 3}}));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
