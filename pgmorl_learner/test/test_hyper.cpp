// The hypernetwork learner against independent truth: central finite differences for the
// hypernetwork's gradient, sequential RunningMeanStd updates for the merge of parallel rollouts'
// statistics, the strata of the preference draws, and a short real MO-Swimmer-v2 run whose step
// count is worked out by hand and whose saved front is evaluated again from its policy files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl/rng.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl_learner/hyper.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace fs = std::filesystem;
using pgmorl_learner::HyperNet;

namespace {

double dotOut(const HyperNet& net, const std::vector<double>& pref, const std::vector<double>& g) {
  std::vector<float> theta(net.outDim());
  HyperNet::Cache c;
  net.forward(pref.data(), theta.data(), c);
  double s = 0;
  for (size_t i = 0; i < theta.size(); ++i) s += g[i] * theta[i];
  return s;
}

pgmorl::test_support::CommandResult runTool(const std::string& args) {
  return pgmorl::test_support::runCommand(std::string(PGMORL_HYPER_BIN) + " " + args);
}

}  // namespace

TEST(HyperNet, GradientMatchesCentralFiniteDifferences) {
  pgmorl::Rng rng(7);
  std::vector<float> bias(9);
  for (float& b : bias) b = static_cast<float>(rng.normal());
  // a large output init so that every layer carries gradient
  HyperNet net(2, 6, 3, bias, 0.5, 11);
  const std::vector<double> pref = {0.3, 0.7};
  std::vector<double> g(net.outDim());
  std::vector<float> gf(net.outDim());
  for (size_t i = 0; i < g.size(); ++i) gf[i] = static_cast<float>(g[i] = rng.normal());
  std::vector<float> theta(net.outDim());
  HyperNet::Cache c;
  net.forward(pref.data(), theta.data(), c);
  std::vector<float> grad(net.numParams(), 0.0f);
  net.backward(c, gf.data(), grad.data());
  int checked = 0;
  for (size_t p = 0; p < net.numParams(); ++p) {
    const float keep = net.params()[p];
    const float h = 1e-2f;
    net.params()[p] = keep + h;
    const double up = dotOut(net, pref, g);
    net.params()[p] = keep - h;
    const double down = dotOut(net, pref, g);
    net.params()[p] = keep;
    const double fd = (up - down) / (2.0 * h);
    EXPECT_NEAR(grad[p], fd, 2e-3 * (1.0 + std::abs(fd))) << "parameter " << p;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(6 * 2 + 6 + 6 * 6 + 6 + 3 * 6 + 3 + 9 * 3 + 9));
}

TEST(HyperNet, StartsAtItsBiasForEveryPreference) {
  std::vector<float> bias = {1.f, -2.f, 3.f, 0.5f};
  HyperNet net(2, 8, 4, bias, 1e-4, 3);
  for (double w : {0.0, 0.25, 1.0}) {
    const std::vector<double> pref = {w, 1 - w};
    std::vector<float> theta(4);
    HyperNet::Cache c;
    net.forward(pref.data(), theta.data(), c);
    double emax = 0;
    for (double e : c.e) emax += std::abs(e);
    for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(theta[i], bias[i], 1e-4 * emax + 1e-6);
  }
}

TEST(HyperNet, RefusesEmptySizes) {
  EXPECT_THROW(HyperNet(0, 8, 4, {1.f}, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(HyperNet(2, 8, 4, {}, 0.0, 1), std::invalid_argument);
}

TEST(HyperMerge, ParallelIncrementsEqualSequentialUpdates) {
  pgmorl::Rng rng(5);
  const auto batch = [&](int rows, double shift) {
    std::vector<double> b(static_cast<size_t>(rows) * 3);
    for (double& x : b) x = shift + 2.0 * rng.normal();
    return b;
  };
  pgmorl::RunningMeanStd base(3);
  const std::vector<double> b0 = batch(50, 1.0), b1 = batch(30, -4.0), b2 = batch(70, 3.0), b3 = batch(20, 0.0);
  base.update(b0.data(), 50);
  pgmorl::RunningMeanStd a1 = base, a2 = base, seq = base;
  a1.update(b1.data(), 30);
  a2.update(b2.data(), 70);  // a second rollout merges two batches
  a2.update(b3.data(), 20);
  seq.update(b1.data(), 30);
  seq.update(b2.data(), 70);
  seq.update(b3.data(), 20);
  const pgmorl::RunningMeanStd merged = pgmorl_learner::mergeIncrements(base, {a1, a2});
  EXPECT_NEAR(merged.count, seq.count, 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(merged.mean[i], seq.mean[i], 1e-9);
    EXPECT_NEAR(merged.var[i], seq.var[i], 1e-9);
  }
  // an unchanged rollout adds nothing
  const pgmorl::RunningMeanStd same = pgmorl_learner::mergeIncrements(base, {base});
  EXPECT_EQ(same, base);
}

TEST(HyperPreferences, TwoObjectivesAreStratifiedAndAllSumToOne) {
  pgmorl::Rng rng(9);
  const auto two = pgmorl_learner::drawPreferences(2, 5, rng);
  ASSERT_EQ(two.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(two[k][0], k / 5.0);
    EXPECT_LT(two[k][0], (k + 1) / 5.0);
    EXPECT_NEAR(two[k][0] + two[k][1], 1.0, 1e-15);
  }
  for (const auto& w : pgmorl_learner::drawPreferences(3, 20, rng)) {
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
    for (double x : w) EXPECT_GE(x, 0.0);
  }
}

// A short real run; the warm-up takes `warmup_steps` of the steps worked out below.
void shortSwimmerRun(const std::string& warmup, const std::string& fit, uint64_t warmup_steps) {
  pgmorl_learner::HyperConfig cfg;
  cfg.problem = "MO-Swimmer-v2";
  cfg.seed = 3;
  cfg.num_threads = 2;
  cfg.tasks = 2;
  cfg.learner.steps_per_env = 64;
  cfg.learner.num_envs = 2;
  cfg.learner.minibatches = 4;
  cfg.learner.epochs = 2;
  cfg.final_prefs = 3;
  cfg.fit_steps = 5;
  cfg.init_fit_steps = 20;
  cfg.warmup = warmup;
  cfg.fit = fit;
  // Swimmer episodes never end early, so every evaluation takes the 500-step time limit:
  // warm-up iterations W and hypernetwork iterations I cost (128 + 500) steps per policy
  const uint64_t per = 128 + 500;
  cfg.env_steps = 40 * per;
  cfg.warmup_fraction = 0.31;  // W = floor(0.31 * 40) = 12
  // I = floor((40 - 12) * per - 3 * 500) / (2 * per)) = floor((17584 - 1500) / 1256) = 12
  const fs::path dir =
      fs::temp_directory_path() / ("pgmorl_test_hyper_" + warmup + "_" + fit + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const pgmorl_learner::HyperResult r = pgmorl_learner::runHyper(cfg, dir.string());
  EXPECT_EQ(r.warmup_iterations, 12);
  EXPECT_EQ(r.iterations, 12);
  EXPECT_EQ(r.env_steps, warmup_steps + 12 * 2 * per + 3 * 500);
  EXPECT_LE(r.env_steps, cfg.env_steps);
  EXPECT_EQ(r.eval_steps, warmup_steps / per * 500 + (24 + 3) * 500u);
  ASSERT_FALSE(r.front.empty());
  // the front is non-dominated and each saved policy evaluates again to its objectives
  pgmorl::Front f;
  for (const auto& p : r.front) f.push_back(p.objectives);
  EXPECT_EQ(pgmorl::nonDominated(f).size(), f.size());
  std::ifstream mf(dir / "policies" / "manifest.csv");
  std::string line;
  std::getline(mf, line);
  EXPECT_EQ(line, "policy_id,obj_Forward_Speed,obj_Energy_Efficiency,w1,w2,generation,file");
  size_t rows = 0;
  while (std::getline(mf, line)) {
    std::stringstream ss(line);
    std::string id, o1, o2, w1, w2, gen, file;
    std::getline(ss, id, ',');
    std::getline(ss, o1, ',');
    std::getline(ss, o2, ',');
    std::getline(ss, w1, ',');
    std::getline(ss, w2, ',');
    std::getline(ss, gen, ',');
    std::getline(ss, file, ',');
    const pgmorl::PolicyState s = pgmorl::PolicyState::load((dir / "policies" / file).string());
    const pgmorl_sim::EvalResult ev = pgmorl_sim::evaluate(s, cfg.problem, 1, cfg.seed);
    EXPECT_DOUBLE_EQ(ev.mean_objectives[0], std::stod(o1)) << file;
    EXPECT_DOUBLE_EQ(ev.mean_objectives[1], std::stod(o2)) << file;
    EXPECT_NEAR(std::stod(w1) + std::stod(w2), 1.0, 1e-12);
    ++rows;
  }
  EXPECT_EQ(rows, r.front.size());
  // a finished run's folder is not overwritten
  EXPECT_THROW(pgmorl_learner::runHyper(cfg, dir.string()), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(HyperRun, ShortSwimmerRunCountsEveryStepAndSavesWhatItEvaluated) {
  const uint64_t per = 128 + 500;
  // one policy of all 12 warm-up iterations
  shortSwimmerRun("single", "gradient", 12 * per);
  shortSwimmerRun("single", "distill", 12 * per);
}

TEST(HyperRun, GridWarmupSplitsItsIterationsOverTheGrid) {
  // K = 2 policies (weights 0 and 1) of 12 / 2 = 6 iterations each
  shortSwimmerRun("grid", "gradient", 2 * 6 * (128 + 500));
}

TEST(HyperRun, RefusesABudgetWithoutAnIteration) {
  pgmorl_learner::HyperConfig cfg;
  cfg.problem = "MO-Swimmer-v2";
  cfg.env_steps = 1000;
  try {
    pgmorl_learner::runHyper(cfg, "");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds no hypernetwork iteration"), std::string::npos) << e.what();
  }
}

TEST(HyperTool, BadArgumentsAreNamedAndExitTwo) {
  const fs::path dir = fs::temp_directory_path() / ("pgmorl_test_hyper_cli_" + std::to_string(::getpid()));
  const std::string out = " --out " + dir.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--problem MO-Swimmer-v2 --env-steps 1000", "--out is required"},
      {"--problem MO-Nope --env-steps 100000000" + out, "MO-Nope"},
      {"--problem MO-Swimmer-v2 --env-steps 12abc" + out, "--env-steps: '12abc'"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out + " --hyper-lr nan", "--hyper-lr: 'nan'"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out + " --fit sideways", "fit must be gradient or distill"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out + " --warmup none", "warmup must be single or grid"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out + " --bogus 1", "unknown argument '--bogus'"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out + " --seed", "--seed needs a value"},
      {"--problem MO-Swimmer-v2 --env-steps 1000" + out, "holds no hypernetwork iteration"},
  };
  for (const auto& [args, message] : cases) {
    const auto c = runTool(args);
    EXPECT_EQ(c.status, 2) << args << "\n" << c.output;
    EXPECT_NE(c.output.find(message), std::string::npos) << args << "\n" << c.output;
  }
  EXPECT_FALSE(fs::exists(dir)) << "a refused run wrote its folder";
  const auto help = runTool("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("usage: pgmorl_hyper"), std::string::npos);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
