// The Pareto analysis on a small real archive: Swimmer policies (fresh networks of different
// seeds, and blends of them, so that the archive has two genuinely different groups), evaluated in
// real MuJoCo and written as a run folder; then measureAccuracy, pgmorl_analyze and pgmorl_pick
// --interpolate as a user runs them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/analysis/families.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace fs = std::filesystem;
using namespace pgmorl::analysis;
using pgmorl::test_support::runCommand;

namespace {

const char* kProblem = "MO-Swimmer-v2";

std::vector<double> evalObjectives(const pgmorl::PolicyState& p) {
  return pgmorl_sim::evaluate(p, kProblem, 1, 0).mean_objectives;
}

// A fresh network with every actor weight moved by N(0, 0.3^2) (a fresh mean head alone barely
// moves the swimmer).
pgmorl::PolicyState randomActor(const pgmorl::NetShape& shape, uint64_t seed) {
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(shape, seed);
  pgmorl::Rng rng(seed + 100);
  for (float& w : p.actor) w += static_cast<float>(0.3 * rng.normal());
  return p;
}

// Two groups of 6: blends of a pair of random actors (seeds 1, 2) and of another pair (seeds 3, 4),
// so the parameter vectors lie on two separate lines in parameter space.
fs::path makeRun() {
  const fs::path dir = fs::temp_directory_path() / ("pgmorl_analyze_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "policies");
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  pgmorl::NetShape shape{info.obs_dim, info.act_dim, info.obj_dim, 16};
  std::ofstream man(dir / "policies" / "manifest.csv");
  man.precision(17);
  man << "policy_id,obj_Forward_Speed,obj_Energy_Efficiency,w1,w2,generation,file\n";
  int id = 10;
  for (int group = 0; group < 2; ++group) {
    const pgmorl::PolicyState a = randomActor(shape, 1 + 2 * group);
    const pgmorl::PolicyState b = randomActor(shape, 2 + 2 * group);
    for (int k = 0; k < 6; ++k) {
      const double t = k / 5.0;
      const pgmorl::PolicyState p = blendPolicies({&a, &b}, {1 - t, t});
      const auto f = evalObjectives(p);
      p.save((dir / "policies" / (std::to_string(id) + ".policy")).string());
      man << id << ',' << f[0] << ',' << f[1] << ",0.5,0.5,0," << id << ".policy\n";
      ++id;
    }
  }
  std::ofstream(dir / "run_summary.txt") << "problem " << kProblem << "\nalgorithm pgmorl\n";
  return dir;
}

class AnalyzeRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = makeRun(); }
  static void TearDownTestSuite() { if (!std::getenv("KEEP")) fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path AnalyzeRun::dir_;

TEST_F(AnalyzeRun, FamiliesAreTheTwoGroups) {
  const Archive a = loadArchive(dir_.string());
  ASSERT_EQ(a.policies.size(), 12u);
  FamilyOptions o;
  o.tsne.perplexity = 3;
  o.tsne.iterations = 1000;
  const FamilyResult r = findFamilies(actorParameters(a.policies), a.objectives(), o);
  EXPECT_EQ(r.k, 2);
  const std::vector<int> truth = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  EXPECT_DOUBLE_EQ(adjustedRandIndex(truth, r.family), 1.0);
}

TEST_F(AnalyzeRun, AccuracyAtCornersIsTheArchiveAndBlendsAreEvaluated) {
  const Archive a = loadArchive(dir_.string());
  const auto f = a.objectives();
  // a corner blended with itself is the archived policy: its evaluation is the manifest's
  for (size_t i = 0; i < a.policies.size(); ++i) {
    const auto e = evalObjectives(blendPolicies({&a.policies[i], &a.policies[i]}, {0.3, 0.7}));
    EXPECT_LT(relativeError(e, f[i]), 1e-3) << i;
  }
  const std::vector<int> fam = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  const ContinuousFront front(f, fam);
  const AccuracyReport rep = measureAccuracy(front, a.policies, 12, 4, 5, evalObjectives, 2);
  EXPECT_EQ(rep.count_intra, 12);
  EXPECT_EQ(rep.count_inter, std::min<int>(4, front.interElements().empty() ? 0 : 4));
  double sum = 0;
  for (const auto& s : rep.samples) {
    if (s.inter) continue;
    // the sample's own corners, blended and evaluated again, give the same objectives (deterministic)
    const pgmorl::PolicyState p = blendPolicies({&a.policies[s.vertices[0]], &a.policies[s.vertices[1]]}, s.coefficients);
    const auto e = evalObjectives(p);
    for (size_t k = 0; k < e.size(); ++k) EXPECT_DOUBLE_EQ(e[k], s.evaluated[k]);
    EXPECT_NEAR(s.error, relativeError(e, s.target), 1e-12);
    // the target is the coefficient-weighted corner objectives
    for (size_t k = 0; k < 2; ++k)
      EXPECT_NEAR(s.target[k], s.coefficients[0] * f[s.vertices[0]][k] + s.coefficients[1] * f[s.vertices[1]][k],
                  1e-9 * (1 + std::fabs(s.target[k])));
    sum += s.error;
  }
  EXPECT_NEAR(rep.mean_intra, sum / 12, 1e-12);
}

TEST_F(AnalyzeRun, CommandLineWritesEverythingAndPickInterpolates) {
  const fs::path out = dir_ / "analysis";
  const auto r = runCommand(std::string(PGMORL_ANALYZE_BIN) + " " + dir_.string() +
                            " --perplexity 3 --iterations 500 --k 2 --intra 10 --inter 3 --study --compare-methods"
                            " --neighbours 4 --plot");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("intra-family"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.47%"), std::string::npos) << r.output;  // the paper's Swimmer figure beside ours
  for (const char* f : {"front.csv", "table4.csv", "summary.txt", "study.csv", "methods.csv", "embedding.png", "front.png",
                        "continuous_front.png", "table4.png", "methods.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const Archive a = loadArchive(dir_.string());
  const std::vector<int> fam = readFamilies((dir_ / "policies" / "families.csv").string(), a.manifest);
  ASSERT_EQ(fam.size(), 12u);
  int rows = 0;
  std::ifstream t4(out / "table4.csv");
  for (std::string line; std::getline(t4, line);) ++rows;
  EXPECT_GE(rows, 1 + 10);

  // a target half-way between two consecutive members of one family
  const ContinuousFront front(a.objectives(), fam);
  ASSERT_FALSE(front.intraElements().empty());
  const FrontElement& e = front.intraElements()[0];
  const auto& f0 = a.manifest.entries[e.vertices[0]].objectives;
  const auto& f1 = a.manifest.entries[e.vertices[1]].objectives;
  char target[128];
  std::snprintf(target, sizeof target, "%.17g,%.17g", 0.5 * (f0[0] + f1[0]), 0.5 * (f0[1] + f1[1]));
  const fs::path pol = dir_ / "mid.policy";
  const auto p = runCommand(std::string(PGMORL_PICK_BIN) + " " + dir_.string() + " --objectives " + target +
                            " --interpolate --out " + pol.string());
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_NE(p.output.find("family " + std::to_string(e.family)), std::string::npos) << p.output;
  const pgmorl::PolicyState mid = pgmorl::PolicyState::load(pol.string());
  const pgmorl::PolicyState expect =
      blendPolicies({&a.policies[e.vertices[0]], &a.policies[e.vertices[1]]}, {0.5, 0.5});
  ASSERT_EQ(mid.actor.size(), expect.actor.size());
  for (size_t i = 0; i < mid.actor.size(); ++i) EXPECT_NEAR(mid.actor[i], expect.actor[i], 1e-5);
  EXPECT_EQ(pgmorl_sim::evaluate(mid, kProblem, 1, 0).mean_objectives.size(), 2u);

  // far off the front: refused with exit status 2
  const auto off = runCommand(std::string(PGMORL_PICK_BIN) + " " + dir_.string() + " --objectives 1e6,1e6" +
                              " --interpolate --out " + (dir_ / "x.policy").string());
  EXPECT_EQ(off.status, 2) << off.output;
  EXPECT_NE(off.output.find("off the"), std::string::npos) << off.output;
  // a preference direction lands on the front
  const auto pref = runCommand(std::string(PGMORL_PICK_BIN) + " " + dir_.string() + " --weight 0.5,0.5" +
                               " --interpolate --out " + (dir_ / "w.policy").string());
  EXPECT_EQ(pref.status, 0) << pref.output;
}

TEST_F(AnalyzeRun, PickReportsATargetBetweenFamilies) {
  // the same policy files under a hand-made front: f = (k, 11 - k), family 0 for k < 6, 1 after
  const fs::path d = dir_ / "handmade";
  fs::create_directories(d / "policies");
  {
    std::ofstream man(d / "policies" / "manifest.csv");
    std::ofstream fam(d / "policies" / "families.csv");
    man << "policy_id,obj_a,obj_b,w1,w2,generation,file\n";
    fam << "policy_id,family,embed_x,embed_y\n";
    for (int k = 0; k < 12; ++k) {
      man << 10 + k << ',' << k << ',' << 11 - k << ",0.5,0.5,0," << (dir_ / "policies").string() << '/' << 10 + k
          << ".policy\n";
      fam << 10 + k << ',' << (k < 6 ? 0 : 1) << ",0,0\n";
    }
  }
  const pgmorl::PolicyState p5 = pgmorl::PolicyState::load((dir_ / "policies" / "15.policy").string());
  const pgmorl::PolicyState p6 = pgmorl::PolicyState::load((dir_ / "policies" / "16.policy").string());
  const std::string pick = std::string(PGMORL_PICK_BIN) + " " + d.string() + " --objectives 5.4,5.6 --interpolate --out ";
  // 40 % of the way from policy 15 (family 0) to 16 (family 1): the hard switch keeps policy 15
  const auto r = runCommand(pick + (d / "switch.policy").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("between families (0, 1)"), std::string::npos) << r.output;
  EXPECT_TRUE(pgmorl::PolicyState::load((d / "switch.policy").string()) == p5);
  const auto b = runCommand(pick + (d / "across.policy").string() + " --blend-across");
  ASSERT_EQ(b.status, 0) << b.output;
  const pgmorl::PolicyState across = pgmorl::PolicyState::load((d / "across.policy").string());
  const pgmorl::PolicyState expect = blendPolicies({&p5, &p6}, {0.6, 0.4});
  for (size_t i = 0; i < across.actor.size(); ++i) EXPECT_NEAR(across.actor[i], expect.actor[i], 1e-5);
  // inside family 0: its own segment
  const auto in = runCommand(std::string(PGMORL_PICK_BIN) + " " + d.string() +
                             " --objectives 2.5,8.5 --interpolate --out " + (d / "in.policy").string());
  EXPECT_NE(in.output.find("family 0"), std::string::npos) << in.output;
  // 0.1 normalised above the front: more than the default tolerance 0.05
  const auto above = runCommand(std::string(PGMORL_PICK_BIN) + " " + d.string() +
                                " --objectives 3.8,8.8 --interpolate --out " + (d / "above.policy").string());
  EXPECT_EQ(above.status, 2) << above.output;
  EXPECT_NE(above.output.find("off the continuous front"), std::string::npos) << above.output;
}

TEST_F(AnalyzeRun, BadInputExitsWithStatus2) {
  const std::string bin = PGMORL_ANALYZE_BIN;
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"/nonexistent/run", "no manifest"},
      {dir_.string() + " --no-accuracy", "perplexity 50"},                   // 12 policies, default perplexity
      {dir_.string() + " --perplexity 3 --k 20 --no-accuracy", "larger than the archive"},
      {dir_.string() + " --method umap --no-accuracy", "unknown embedding method"},
      {dir_.string() + " --perplexity 3 --problem MO-Hopper-v3", "do not fit"},
      {dir_.string() + " --iterations 0", "iterations"},
  };
  for (const auto& c : cases) {
    const auto r = runCommand(bin + " " + c.args + " --out " + (dir_ / "bad").string());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
  // pick --interpolate without a families file
  const fs::path lone = dir_ / "lone";
  fs::create_directories(lone / "policies");
  fs::copy_file(dir_ / "policies" / "manifest.csv", lone / "policies" / "manifest.csv");
  const auto r = runCommand(std::string(PGMORL_PICK_BIN) + " " + lone.string() +
                            " --weight 1,1 --interpolate --out " + (lone / "x.policy").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("run pgmorl_analyze"), std::string::npos) << r.output;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
