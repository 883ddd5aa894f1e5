// policy_pick: manifest reading (the format evolution_node writes) and the two picks, against
// hand-computed answers and an independent brute force over random archives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "pgmorl/policy_pick.h"

namespace fs = std::filesystem;

namespace {

class PolicyPick : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pgmorl_pick_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    fs::create_directories(dir_ / "policies");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& text) { std::ofstream(dir_ / "policies" / "manifest.csv") << text; }
  fs::path dir_;
};

// objectives: speed in [0, 1000], height in [0, 100]
const char* kManifest =
    "policy_id,obj_running speed,obj_jumping height,w1,w2,generation,file\n"
    "4,1000,0,1,0,3,4.policy\n"
    "9,500,50,0.5,0.5,2,9.policy\n"
    "12,0,100,0,1,3,12.policy\n"
    "15,900,40,0.80000000000000004,0.19999999999999996,4,15.policy\n";

TEST_F(PolicyPick, ReadsTheEvolutionNodeFormat) {
  write(kManifest);
  for (const fs::path& loc : {dir_, dir_ / "policies", dir_ / "policies" / "manifest.csv"}) {
    const auto m = pgmorl::readManifest(loc.string());
    ASSERT_EQ(m.objective_names, (std::vector<std::string>{"running speed", "jumping height"}));
    ASSERT_EQ(m.entries.size(), 4u);
    EXPECT_EQ(m.entries[1].policy_id, 9);
    EXPECT_EQ(m.entries[1].generation, 2);
    EXPECT_EQ(m.entries[3].objectives, (std::vector<double>{900.0, 40.0}));
    EXPECT_EQ(m.entries[3].weight[0], 0.8);
    EXPECT_EQ(m.entries[2].file, (fs::absolute(dir_) / "policies" / "12.policy").lexically_normal().string());
  }
}

TEST_F(PolicyPick, FormatManifestWritesWhatReadManifestReadsBackExactly) {
  // awkward doubles (thirds, a denormal-free tiny value, a large value, negatives) must read back bit for bit
  std::vector<pgmorl::ManifestEntry> rows(3);
  rows[0] = {7, {1.0 / 3.0, -2.5e-9}, {0.1, 0.9}, 0, "7.policy"};
  rows[1] = {12, {123456789.123456789, 2.0}, {0.5, 0.5}, 3, "12.policy"};
  rows[2] = {40, {-0.0, 1e300}, {1.0, 0.0}, 11, "40.policy"};
  const std::string text = pgmorl::formatManifest({"Running Speed", "a,b"}, rows);
  // the header by hand: spaces and commas of a name become '_'
  EXPECT_EQ(text.substr(0, text.find('\n')), "policy_id,obj_Running_Speed,obj_a_b,w1,w2,generation,file");
  EXPECT_EQ(pgmorl::manifestLeadingColumns({"x y", "z"}), "policy_id,obj_x_y,obj_z,w1,w2");
  write(text);
  const auto m = pgmorl::readManifest(dir_.string());
  EXPECT_EQ(m.objective_names, (std::vector<std::string>{"Running_Speed", "a_b"}));
  ASSERT_EQ(m.entries.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(m.entries[i].policy_id, rows[i].policy_id);
    EXPECT_EQ(m.entries[i].objectives, rows[i].objectives);
    EXPECT_EQ(m.entries[i].weight, rows[i].weight);
    EXPECT_EQ(m.entries[i].generation, rows[i].generation);
    EXPECT_EQ(m.entries[i].file, (fs::absolute(dir_) / "policies" / rows[i].file).lexically_normal().string());
  }
  // one value too few is refused, naming the policy
  rows[1].weight = {1.0};
  try {
    pgmorl::formatManifest({"a", "b"}, rows);
    FAIL() << "a short weight was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("policy 12"), std::string::npos) << e.what();
  }
}

TEST_F(PolicyPick, HandComputedPicks) {
  write(kManifest);
  const auto m = pgmorl::readManifest(dir_.string());
  double d = 0.0;
  // raw distance to (600, 100): 9 -> sqrt(100^2 + 50^2) = 111.8; 15 -> sqrt(300^2+60^2); 12 -> 600
  EXPECT_EQ(m.entries[pgmorl::pickNearestObjectives(m, {600, 100}, false, &d)].policy_id, 9);
  EXPECT_NEAR(d, std::sqrt(100.0 * 100.0 + 50.0 * 50.0), 1e-9);
  // normalised (ranges 1000, 100) target (850, 0): 4 -> (0.15, 0) = 0.15; 15 -> (0.05, 0.4) = 0.403
  EXPECT_EQ(m.entries[pgmorl::pickNearestObjectives(m, {850, 0}, true, &d)].policy_id, 4);
  EXPECT_NEAR(d, 0.15, 1e-12);
  // raw: the height axis is negligible -> 15 (distance 40.3) beats 4 (distance 150)
  EXPECT_EQ(m.entries[pgmorl::pickNearestObjectives(m, {850, 0}, false)].policy_id, 15);
  // preference: utilities (normalised) 4: w0; 9: .5w0+.5w1; 12: w1; 15: .9w0+.4w1
  double u = 0.0;
  EXPECT_EQ(m.entries[pgmorl::pickForPreference(m, {1, 0}, &u)].policy_id, 4);
  EXPECT_DOUBLE_EQ(u, 1.0);
  EXPECT_EQ(m.entries[pgmorl::pickForPreference(m, {0, 1})].policy_id, 12);
  EXPECT_EQ(m.entries[pgmorl::pickForPreference(m, {0.5, 0.5}, &u)].policy_id, 15);  // .65 > .5
  EXPECT_DOUBLE_EQ(u, 0.65);
  EXPECT_EQ(m.entries[pgmorl::pickForPreference(m, {2, 2})].policy_id, 15);  // unnormalised weight
  EXPECT_EQ(m.entries[pgmorl::pickForPreference(m, {0.2, 0.8})].policy_id, 12);  // .8 > .26+.32=.58
}

TEST_F(PolicyPick, AgreesWithBruteForce) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    pgmorl::Manifest m;
    m.objective_names = {"a", "b", "c"};
    for (int k = 0; k < 30; ++k) {
      pgmorl::ManifestEntry e;
      e.policy_id = k;
      e.objectives = {3000 * U(gen), 5000 * U(gen), 100 * U(gen) - 50};
      e.weight = {1.0 / 3, 1.0 / 3, 1.0 / 3};
      m.entries.push_back(e);
    }
    const std::vector<double> t = {3000 * U(gen), 5000 * U(gen), 100 * U(gen) - 50};
    const std::vector<double> w = {U(gen), U(gen), U(gen)};
    // brute force: every candidate must be no nearer / no better than the pick
    const size_t kn = pgmorl::pickNearestObjectives(m, t, false);
    const size_t ku = pgmorl::pickForPreference(m, w);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const auto& e : m.entries)
      for (int i = 0; i < 3; ++i) { lo[i] = std::min(lo[i], e.objectives[i]); hi[i] = std::max(hi[i], e.objectives[i]); }
    auto dist = [&](const pgmorl::ManifestEntry& e) {
      double s = 0;
      for (int i = 0; i < 3; ++i) s += (e.objectives[i] - t[i]) * (e.objectives[i] - t[i]);
      return s;
    };
    auto util = [&](const pgmorl::ManifestEntry& e) {
      double s = 0;
      for (int i = 0; i < 3; ++i) s += w[i] * (e.objectives[i] - lo[i]) / (hi[i] - lo[i]);
      return s;
    };
    for (const auto& e : m.entries) {
      EXPECT_LE(dist(m.entries[kn]), dist(e));
      EXPECT_GE(util(m.entries[ku]) + 1e-12, util(e));
    }
  }
}

TEST_F(PolicyPick, BadInputNamesTheProblem) {
  EXPECT_THROW(pgmorl::readManifest((dir_ / "nowhere").string()), std::runtime_error);
  write("policy_id,obj_a,w1,file\n1,2,1,1.policy\n");
  try {
    pgmorl::readManifest(dir_.string());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generation"), std::string::npos) << e.what();
  }
  write("policy_id,obj_a,obj_b,w1,w2,generation,file\n1,2,nan,1,0,0,1.policy\n");
  try {
    pgmorl::readManifest(dir_.string());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 2 obj_b"), std::string::npos) << e.what();
  }
  write("policy_id,obj_a,obj_b,w1,w2,generation,file\n1,2,3,1,0,0\n");
  EXPECT_THROW(pgmorl::readManifest(dir_.string()), std::invalid_argument);
  write("policy_id,obj_a,obj_b,w1,w2,generation,file\n");
  EXPECT_THROW(pgmorl::readManifest(dir_.string()), std::invalid_argument);
  write(kManifest);
  const auto m = pgmorl::readManifest(dir_.string());
  EXPECT_THROW(pgmorl::pickNearestObjectives(m, {1, 2, 3}, true), std::invalid_argument);
  EXPECT_THROW(pgmorl::pickNearestObjectives(m, {1, NAN}, true), std::invalid_argument);
  EXPECT_THROW(pgmorl::pickForPreference(m, {1}), std::invalid_argument);
  EXPECT_THROW(pgmorl::pickForPreference(m, {-1, 2}), std::invalid_argument);
  EXPECT_THROW(pgmorl::pickForPreference(m, {0, 0}), std::invalid_argument);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
