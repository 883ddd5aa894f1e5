// The ~pick service's archive without a roscore: archived picks against brute force, and
// interpolated picks against hand computation on a 2-objective archive whose front is known: the
// coefficients that place the target on the segment between its two archive neighbours, the front
// point itself, the blended actor equal to the hand-computed convex combination of the corners'
// actors (same observation normaliser, so the fold is exact), the preference ray's crossing
// computed by hand, targets off the front refused, and, with two families, the hard switch at the
// boundary (the top corner returned unless blend_across).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pgmorl_evolution/pick.h"

using namespace pgmorl_evolution;

namespace {

const pgmorl::NetShape kShape{3, 2, 2, 8};

// Four mutually non-dominated members (0,10), (3,7), (6,4), (10,0), ids 10..13; with `clustered`
// the last two actors are shifted by +5 so that their parameters form a second family.
void fill(PickArchive& a, bool clustered, std::vector<pgmorl::PolicyState>* out = nullptr) {
  pgmorl::Manifest m;
  m.objective_names = {"f1", "f2"};
  const std::vector<std::vector<double>> f = {{0, 10}, {3, 7}, {6, 4}, {10, 0}};
  std::vector<pgmorl::PolicyState> states;
  for (std::size_t k = 0; k < f.size(); ++k) {
    pgmorl::ManifestEntry e;
    e.policy_id = 10 + static_cast<int64_t>(k);
    e.objectives = f[k];
    e.weight = {1.0 - 0.25 * k, 0.25 * k};
    e.generation = static_cast<int64_t>(k);
    m.entries.push_back(e);
    pgmorl::PolicyState s = pgmorl::PolicyState::fresh(kShape, 100 + k);
    if (clustered && k >= 2)
      for (float& x : s.actor) x += 5.0f;
    states.push_back(std::move(s));
  }
  if (out) *out = states;
  a.update(m, states);
}

PickRequest byObjectives(std::vector<double> f, bool interpolate = true) {
  PickRequest r;
  r.objectives = std::move(f);
  r.interpolate = interpolate;
  return r;
}

}  // namespace

TEST(Pick, ArchivedPicksAndBadRequests) {
  PickArchive a("MO-Test", 2);
  EXPECT_NE(a.pick(byObjectives({1, 1}, false)).message.find("the archive is empty"), std::string::npos);
  fill(a, false);
  // nearest to (5, 4): (6, 4) at distance 1
  PickResult r = a.pick(byObjectives({5, 4}, false));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.policy_id, 12);
  EXPECT_EQ(r.score, 1.0);
  EXPECT_EQ(r.generation, 2u);
  EXPECT_FALSE(r.interpolated);
  // preference (1, 3): utilities 0.75, 0.75 * 0.7 + 0.25 * 0.3 = 0.6, ... -> (0, 10) is best
  PickRequest w;
  w.weight = {1, 3};
  r = a.pick(w);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.policy_id, 10);
  EXPECT_DOUBLE_EQ(r.score, 0.75);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    std::vector<double> obj, w;
    std::string must;
  };
  for (const Bad& b : std::vector<Bad>{{{1, 2, 3}, {}, "objectives has 3 entries but MO-Test has 2"},
                                       {{}, {1}, "weight has 1 entries"},
                                       {{nan, 1}, {}, "objectives[0] is not finite"},
                                       {{1, 1}, {0.5, 0.5}, "not both"},
                                       {{}, {}, "both are empty"},
                                       {{}, {-1, 2}, "pickForPreference"}}) {
    for (bool interpolate : {false, true}) {
      PickRequest q;
      q.objectives = b.obj;
      q.weight = b.w;
      q.interpolate = interpolate;
      const PickResult bad = a.pick(q);
      EXPECT_FALSE(bad.success);
      if (!(interpolate && b.must == "pickForPreference")) {
        EXPECT_NE(bad.message.find(b.must), std::string::npos) << bad.message;
      }
    }
  }
}

TEST(Pick, InterpolatedPolicyIsTheConvexCombinationOfItsNeighbours) {
  PickArchive a("MO-Test", 2);
  std::vector<pgmorl::PolicyState> st;
  fill(a, false, &st);
  // (4, 6) = 2/3 (3, 7) + 1/3 (6, 4): on the segment between archive members 11 and 12
  const PickResult r = a.pick(byObjectives({4, 6}));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_TRUE(r.interpolated);
  EXPECT_FALSE(r.between_families);
  EXPECT_EQ(r.num_families, 1);  // 4 policies: too few for the t-SNE perplexity, one family
  ASSERT_EQ(r.corner_ids.size(), 2u);
  const int i11 = r.corner_ids[0] == 11 ? 0 : 1;
  EXPECT_EQ(r.corner_ids[i11], 11);
  EXPECT_EQ(r.corner_ids[1 - i11], 12);
  EXPECT_NEAR(r.coefficients[i11], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.coefficients[1 - i11], 1.0 / 3.0, 1e-12);
  EXPECT_EQ(r.policy_id, 11);  // the corner of largest coefficient
  ASSERT_EQ(r.objectives.size(), 2u);
  EXPECT_NEAR(r.objectives[0], 4.0, 1e-12);
  EXPECT_NEAR(r.objectives[1], 6.0, 1e-12);
  EXPECT_NEAR(r.score, 0.0, 1e-12);
  // weights blend with the same coefficients: 2/3 (0.75, 0.25) + 1/3 (0.5, 0.5)
  EXPECT_NEAR(r.weight[0], 2.0 / 3.0 * 0.75 + 1.0 / 3.0 * 0.5, 1e-12);
  EXPECT_NEAR(r.weight[1], 2.0 / 3.0 * 0.25 + 1.0 / 3.0 * 0.5, 1e-12);
  // the actor: the hand-computed convex combination (both corners normalise alike)
  ASSERT_EQ(r.policy.actor.size(), st[1].actor.size());
  for (std::size_t i = 0; i < r.policy.actor.size(); ++i) {
    const double want = 2.0 / 3.0 * st[1].actor[i] + 1.0 / 3.0 * st[2].actor[i];
    EXPECT_NEAR(r.policy.actor[i], want, 1e-5 * (1.0 + std::fabs(want))) << i;
  }
  EXPECT_NO_THROW(r.policy.validate());

  // a target below the front is projected onto it when within the tolerance, refused beyond it
  PickResult near = a.pick(byObjectives({4.0 - 0.1, 6.0 - 0.1}));
  ASSERT_TRUE(near.success) << near.message;
  EXPECT_NEAR(near.objectives[0], 4.0, 1e-9);  // the projection along (1, 1) in normalised units
  EXPECT_NEAR(near.objectives[1], 6.0, 1e-9);
  EXPECT_NEAR(near.score, std::sqrt(2.0) * 0.01, 1e-9);  // offset in normalised units (range 10)
  PickRequest far = byObjectives({2, 3});
  const PickResult refused = a.pick(far);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("off the continuous front"), std::string::npos) << refused.message;
  far.tolerance = 1.0;
  EXPECT_TRUE(a.pick(far).success);
  // outside every segment's projection
  const PickResult outside = a.pick(byObjectives({30, -25}));
  EXPECT_FALSE(outside.success);
  EXPECT_NE(outside.message.find("off the continuous front"), std::string::npos) << outside.message;

  // preference (1, 1): the ray g1 = g2 of normalised objectives (F / 10) meets the segment
  // (0.3, 0.7)-(0.6, 0.4) at (0.5, 0.5), i.e. F = (5, 5) = 1/3 (3, 7) + 2/3 (6, 4)
  PickRequest w;
  w.weight = {1, 1};
  w.interpolate = true;
  const PickResult p = a.pick(w);
  ASSERT_TRUE(p.success) << p.message;
  EXPECT_NEAR(p.objectives[0], 5.0, 1e-9);
  EXPECT_NEAR(p.objectives[1], 5.0, 1e-9);
  const int j11 = p.corner_ids[0] == 11 ? 0 : 1;
  EXPECT_NEAR(p.coefficients[j11], 1.0 / 3.0, 1e-9);
  EXPECT_EQ(p.policy_id, 12);
}

TEST(Pick, BetweenFamiliesTheHardSwitchUnlessBlendAcross) {
  pgmorl::analysis::FamilyOptions fo;
  fo.method = "pca";
  fo.k = 2;
  PickArchive a("MO-Test", 2, fo);
  std::vector<pgmorl::PolicyState> st;
  fill(a, true, &st);
  PickRequest q = byObjectives({4, 6});  // between (3, 7) of family 0 and (6, 4) of family 1
  const PickResult r = a.pick(q);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.num_families, 2);
  EXPECT_TRUE(r.between_families);
  ASSERT_EQ(r.corner_families.size(), 2u);
  EXPECT_NE(r.corner_families[0], r.corner_families[1]);
  EXPECT_EQ(r.policy_id, 11);
  EXPECT_TRUE(r.policy == st[1]);  // the corner itself, not a blend
  EXPECT_NE(r.message.find("between families"), std::string::npos) << r.message;
  q.blend_across = true;
  const PickResult b = a.pick(q);
  ASSERT_TRUE(b.success) << b.message;
  EXPECT_TRUE(b.between_families);
  for (std::size_t i = 0; i < b.policy.actor.size(); ++i) {
    const double want = 2.0 / 3.0 * st[1].actor[i] + 1.0 / 3.0 * st[2].actor[i];
    EXPECT_NEAR(b.policy.actor[i], want, 1e-5 * (1.0 + std::fabs(want))) << i;
  }
  // within a family: a blend, not a switch
  const PickResult in = a.pick(byObjectives({1.5, 8.5}));
  ASSERT_TRUE(in.success) << in.message;
  EXPECT_FALSE(in.between_families);
  for (std::size_t i = 0; i < in.policy.actor.size(); ++i) {
    const double want = 0.5 * st[0].actor[i] + 0.5 * st[1].actor[i];
    EXPECT_NEAR(in.policy.actor[i], want, 1e-5 * (1.0 + std::fabs(want))) << i;
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
