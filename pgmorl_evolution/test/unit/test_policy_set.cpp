// PolicySet on the quick MO-HalfCheetah-v2 fixture: the run folder checked against the problem
// (run_summary.txt, objective count, policy sizes, missing files), families from the analysis's
// families.csv when it is there (a stale one refused), and the choices policy_node makes: archived by
// weight as pgmorl_pick picks, interpolated by weight and by objective target on the front, bad
// requests refused with a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pgmorl/policy_pick.h"
#include "pgmorl_evolution/policy_set.h"

#ifndef FIXTURE_DIR
#error "FIXTURE_DIR must be defined"
#endif

namespace fs = std::filesystem;
using pgmorl_evolution::PickRequest;
using pgmorl_evolution::PolicySet;

namespace {

const std::string kCheetah = "MO-HalfCheetah-v2";

class PolicySetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "pgmorl_test_policy_set";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(FIXTURE_DIR "/half_cheetah_quick", dir_ / "run", fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string run() const { return (dir_ / "run").string(); }
  void expectRefused(const std::string& problem, const std::string& says) {
    try {
      PolicySet s(run(), problem);
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(PolicySetTest, ChoosesAsPickDoes) {
  PolicySet s(run(), "half_cheetah_v2");
  EXPECT_EQ(s.info().name, kCheetah);
  EXPECT_EQ(s.size(), 5u);
  EXPECT_FALSE(s.familiesFromFile());
  for (const std::vector<double>& w : {std::vector<double>{1, 0}, {0, 1}, {0.5, 0.5}, {0.2, 0.8}}) {
    PickRequest r;
    r.weight = w;
    const auto res = s.choose(r);
    ASSERT_TRUE(res.success) << res.message;
    EXPECT_EQ(res.policy_id, s.manifest().entries[pgmorl::pickForPreference(s.manifest(), w)].policy_id);
    EXPECT_FALSE(res.interpolated);
  }
  // by objective target on the front: the predicted point is the target's place on a segment
  PickRequest t;
  t.objectives = {1000.0, 1750.0};
  t.interpolate = true;
  t.tolerance = 0.2;
  const auto res = s.choose(t);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_TRUE(res.interpolated);
  ASSERT_EQ(res.coefficients.size(), 2u);
  EXPECT_NEAR(res.coefficients[0] + res.coefficients[1], 1.0, 1e-12);
  EXPECT_GT(res.objectives[0], 764.0);  // between the fixture's 2nd and 3rd policies
  EXPECT_LT(res.objectives[0], 1219.0);
  // bad requests: refused with a message
  for (const auto& [w, says] : std::vector<std::pair<std::vector<double>, std::string>>{
           {{1, 0, 0}, "has 3 entries but MO-HalfCheetah-v2 has 2 objectives"}, {{-1, 2}, ">= 0"}, {{0, 0}, "positive"}}) {
    PickRequest r;
    r.weight = w;
    const auto bad = s.choose(r);
    EXPECT_FALSE(bad.success);
    EXPECT_NE(bad.message.find(says), std::string::npos) << bad.message;
  }
}

TEST_F(PolicySetTest, FamiliesFromTheAnalysis) {
  std::ofstream f(dir_ / "run" / "policies" / "families.csv");
  f << "policy_id,family,embed_x,embed_y\n";
  const int fam[] = {0, 0, 0, 1, 1};
  int k = 0;
  for (const auto& e : pgmorl::readManifest(run()).entries) f << e.policy_id << ',' << fam[k++] << ",0,0\n";
  f.close();
  PolicySet s(run(), kCheetah);
  EXPECT_TRUE(s.familiesFromFile());
  PickRequest r;
  r.weight = {0.3, 0.7};
  r.interpolate = true;
  const auto res = s.choose(r);
  ASSERT_TRUE(res.success) << res.message;
  EXPECT_EQ(res.num_families, 2);
  for (size_t c = 0; c < res.corner_ids.size(); ++c) {
    for (size_t e = 0; e < s.size(); ++e) {
      if (s.manifest().entries[e].policy_id == res.corner_ids[c]) {
        EXPECT_EQ(res.corner_families[c], fam[e]);
      }
    }
  }
  // a stale file (ids of another archive)
  std::ofstream(dir_ / "run" / "policies" / "families.csv") << "policy_id,family,embed_x,embed_y\n1,0,0,0\n2,0,0,0\n";
  expectRefused(kCheetah, "families.csv");
}

TEST_F(PolicySetTest, RunsThatDoNotFitAreRefused) {
  expectRefused("MO-Swimmer-v2", "is a run of MO-HalfCheetah-v2, not of MO-Swimmer-v2");
  expectRefused("MO-Teapot-v1", "MO-Teapot-v1");
  fs::remove(dir_ / "run" / "run_summary.txt");  // then the sizes tell
  expectRefused("MO-Hopper-v3", "has 2 objectives but MO-Hopper-v3 has 3");
  expectRefused("MO-Swimmer-v2", "do not fit MO-Swimmer-v2");
  fs::remove(dir_ / "run" / "policies" / "249.policy");
  expectRefused(kCheetah, "249.policy");
  fs::remove_all(dir_ / "run" / "policies");
  expectRefused(kCheetah, run());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
