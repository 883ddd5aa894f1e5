// META end to end on the real MO-Swimmer-v2 at a tiny budget: the budget plan, the output layout
// (manifest readable by the policy picker, PolicyState files that re-evaluate to the manifest's
// objectives), the front against a brute-force non-dominated filter, determinism across thread
// counts, a resumed run equal to an uninterrupted one, the tasks dispatched through serialised
// pgmorl_msgs/Task goals and results (out of order) equal to the in-process run, and the
// pgmorl_meta command line.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/build_info.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/provenance.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl_learner/meta.h"
#include "pgmorl_learner/meta_msg.h"
#include "pgmorl_sim/rollout.h"

namespace fs = std::filesystem;
using pgmorl_learner::MetaConfig;

namespace {

const char* kProblem = "MO-Swimmer-v2";

MetaConfig tinyConfig() {
  MetaConfig c;
  c.problem = kProblem;
  c.seed = 4;
  c.meta_batch = 2;
  c.fast_batch = 2;
  c.rollout_steps = 100;
  c.adapt_weights = 5;
  c.adapt_steps = 2;
  // one iteration: 2 tasks x 2 batches x 2 x 100 = 800 steps; adaptation 5 x 2 x 200 = 2000
  c.env_steps = 3 * 800 + 2000 + 799;
  return c;
}

std::string readFile(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("pgmorl_meta_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string str() const { return path.string(); }
};

bool dominatesVec(const std::vector<double>& a, const std::vector<double>& b) {
  bool strict = false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] < b[i]) return false;
    if (a[i] > b[i]) strict = true;
  }
  return strict;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

pgmorl::test_support::CommandResult run(const std::string& args) {
  return pgmorl::test_support::runCommand(std::string(PGMORL_META_BIN) + " " + args);
}

}  // namespace

TEST(MetaRun, PlanSplitsTheBudgetExactly) {
  MetaConfig c;
  c.problem = kProblem;
  c.env_steps = 12000000;  // the paper's Swimmer budget (6 tasks x 2e6)
  const pgmorl_learner::MetaPlan p = pgmorl_learner::planMeta(c);
  EXPECT_EQ(p.rollout_steps, 500);
  EXPECT_EQ(p.batch_steps, 10000u);          // 20 x 500
  EXPECT_EQ(p.iteration_steps, 800000u);     // 40 tasks x 2 batches
  EXPECT_EQ(p.adapt_weights, 150);           // 0.25 x 12e6 / (2 x 10000)
  EXPECT_EQ(p.adapt_steps, 3000000u);
  EXPECT_EQ(p.meta_iterations, 11);          // (12e6 - 3e6) / 8e5 = 11.25
  EXPECT_EQ(p.meta_steps, 8800000u);
  EXPECT_EQ(p.eval_episodes, 1);
  c.adapt_weights = 400;
  EXPECT_EQ(pgmorl_learner::planMeta(c).meta_iterations, 5);  // (12e6 - 8e6) / 8e5
  c.adapt_weights = 1200;                                      // adaptation alone uses the budget
  try {
    pgmorl_learner::planMeta(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 24800000 needed"), std::string::npos) << e.what();
  }
  c.adapt_weights = 0;
  c.env_steps = 50000;
  EXPECT_THROW(pgmorl_learner::planMeta(c), std::invalid_argument);  // no preference fits
  c.problem = "MO-Nothing-v0";
  EXPECT_THROW(pgmorl_learner::planMeta(c), std::invalid_argument);
  c = tinyConfig();
  c.fast_lr = -1;
  EXPECT_THROW(pgmorl_learner::planMeta(c), std::invalid_argument);
}

TEST(MetaRun, FitKeepsABudgetThatHoldsTheSettingsAndHalvesTheBatchesOtherwise) {
  using pgmorl_learner::fitMetaToBudget;
  using pgmorl_learner::MetaFixed;
  MetaConfig c;
  c.problem = kProblem;
  std::string note = "stale";
  // the paper's Swimmer budget (6 tasks x 2048 x 4 steps x 244 iterations) holds 11 meta-iterations: kept
  c.env_steps = 11993088;
  MetaConfig f = fitMetaToBudget(c, MetaFixed{}, &note);
  EXPECT_EQ(f.identity(), c.identity());
  EXPECT_EQ(note, "");
  // the quick Swimmer budget (6 x 512 x 4 x 60 = 737280) holds none at 40 x 20; halving meta_batch and
  // fast_batch in turn: 20/20 holds (737280 - 9 x 20000) / 400000 = 1, 20/10 (737280 - 18 x 10000) / 200000 = 2,
  // 10/10 (737280 - 180000) / 100000 = 5, 10/5 (737280 - 36 x 5000) / 50000 = 11 >= 10
  c.env_steps = 737280;
  f = fitMetaToBudget(c, MetaFixed{}, &note);
  EXPECT_EQ(f.meta_batch, 10);
  EXPECT_EQ(f.fast_batch, 5);
  EXPECT_NE(note.find("fitted to meta_batch 10, fast_batch 5 (11 meta-iterations)"), std::string::npos) << note;
  MetaConfig expect = c;
  expect.meta_batch = 10;
  expect.fast_batch = 5;
  EXPECT_EQ(f.identity(), expect.identity());  // nothing else changes
  const pgmorl_learner::MetaPlan p = pgmorl_learner::planMeta(f);
  EXPECT_EQ(p.iteration_steps, 50000u);  // 10 tasks x 2 batches x 5 x 500
  EXPECT_EQ(p.adapt_weights, 36);        // floor(0.25 x 737280 / (2 x 2500))
  EXPECT_EQ(p.meta_iterations, 11);
  // a fixed meta_batch stays: fast_batch alone goes 20 -> 10 -> 5 and stops at the floor,
  // (737280 - 36 x 5000) / (40 x 2 x 5 x 500) = 2 meta-iterations
  MetaFixed fm;
  fm.meta_batch = true;
  f = fitMetaToBudget(c, fm, &note);
  EXPECT_EQ(f.meta_batch, 40);
  EXPECT_EQ(f.fast_batch, 5);
  EXPECT_EQ(pgmorl_learner::planMeta(f).meta_iterations, 2);
  // both fixed: unchanged, and planMeta refuses the budget as before
  MetaFixed both;
  both.meta_batch = both.fast_batch = true;
  f = fitMetaToBudget(c, both, &note);
  EXPECT_EQ(f.identity(), c.identity());
  EXPECT_EQ(note, "");
  EXPECT_THROW(pgmorl_learner::planMeta(f), std::invalid_argument);
  // below what the floors hold (5 x 2 x 5 x 500 = 25000 per meta-iteration, 5000 per preference): the
  // floors, and planMeta names what does not fit
  c.env_steps = 20000;
  f = fitMetaToBudget(c, MetaFixed{}, &note);
  EXPECT_EQ(f.meta_batch, 5);
  EXPECT_EQ(f.fast_batch, 5);
  EXPECT_THROW(pgmorl_learner::planMeta(f), std::invalid_argument);
  // bad settings are errors, not fitted
  c.fast_lr = -1;
  EXPECT_THROW(fitMetaToBudget(c, MetaFixed{}, &note), std::invalid_argument);
}

TEST(MetaRun, TinyRunWritesAValidFrontDeterministically) {
  const MetaConfig cfg = tinyConfig();
  TempDir d1("a"), d2("b");
  const pgmorl_learner::MetaResult r = pgmorl_learner::runMeta(cfg, d1.str(), false);
  ASSERT_EQ(r.plan.meta_iterations, 3);
  EXPECT_EQ(r.env_steps, 3u * 800u + 2000u);
  ASSERT_EQ(r.log.size(), 3u);
  int accepted = 0;
  for (const auto& l : r.log) {
    if (l.accepted) {
      ++accepted;
      EXPECT_LT(l.loss_after, l.loss_before);
      EXPECT_LT(l.kl_after, cfg.max_kl);
    }
  }
  EXPECT_GE(accepted, 1) << "no TRPO step was taken";
  EXPECT_EQ(r.meta_policy.shape.hidden, 64);
  ASSERT_EQ(r.adapted.size(), 5u);

  // the front is exactly the non-dominated, non-negative subset (brute force)
  size_t on_front = 0;
  for (const auto& a : r.adapted) {
    ASSERT_EQ(a.objectives.size(), 2u);
    bool nd = a.objectives[0] >= 0 && a.objectives[1] >= 0;
    for (const auto& b : r.adapted)
      if (dominatesVec(b.objectives, a.objectives)) nd = false;
    EXPECT_EQ(a.on_front, nd) << "policy " << a.id;
    on_front += a.on_front;
    EXPECT_FALSE(a.state.actor == r.meta_policy.actor) << "adaptation changed nothing";
    double s = 0;
    for (double w : a.weight) s += w;
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  ASSERT_GE(on_front, 1u);

  // the manifest: readable by the picker, its files re-evaluate to its objectives
  const pgmorl::Manifest m = pgmorl::readManifest(d1.str());
  ASSERT_EQ(m.entries.size(), on_front);
  EXPECT_EQ(m.objective_names.size(), 2u);
  for (size_t i = 0; i < m.entries.size(); ++i) {
    const auto& e = m.entries[i];
    const auto& a = r.adapted[static_cast<size_t>(e.policy_id)];
    EXPECT_TRUE(a.on_front);
    EXPECT_EQ(e.objectives, a.objectives);
    EXPECT_EQ(e.weight, a.weight);
    const pgmorl::PolicyState p = pgmorl::PolicyState::load(e.file);
    EXPECT_TRUE(p == a.state);
    EXPECT_EQ(pgmorl_sim::evaluate(p, kProblem, 1, cfg.seed).mean_objectives, e.objectives);
    if (i > 0) {
      EXPECT_LE(m.entries[i - 1].objectives[0], e.objectives[0]);  // archive order
    }
  }
  for (const char* f : {"adapted.csv", "front.txt", "meta_log.csv", "meta.policy", "meta_checkpoint/state.txt"})
    EXPECT_TRUE(fs::exists(d1.path / f)) << f;
  std::istringstream ad(readFile(d1.str() + "/adapted.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(ad, line)) ++rows;
  EXPECT_EQ(rows, 5);

  // a second fresh run into the same folder is refused, leaving it untouched
  const std::string manifest = readFile(d1.str() + "/policies/manifest.csv");
  EXPECT_THROW(pgmorl_learner::runMeta(cfg, d1.str(), false), std::invalid_argument);
  EXPECT_EQ(readFile(d1.str() + "/policies/manifest.csv"), manifest);

  // the same run on 2 threads gives byte-identical outputs
  MetaConfig c2 = cfg;
  c2.num_threads = 2;
  pgmorl_learner::runMeta(c2, d2.str(), false);
  for (const char* f : {"policies/manifest.csv", "adapted.csv", "front.txt", "meta.policy"})
    EXPECT_EQ(readFile(d1.str() + "/" + f), readFile(d2.str() + "/" + f)) << f;
}

TEST(MetaRun, ResumedRunEqualsAnUninterruptedOne) {
  const MetaConfig cfg = tinyConfig();
  TempDir full("full"), cut("cut");
  pgmorl_learner::runMeta(cfg, full.str(), false);
  // stop right after iteration 1's checkpoint, as a crash would
  struct Stop {};
  try {
    pgmorl_learner::runMeta(cfg, cut.str(), false, [](const std::string& s) {
      if (s.rfind("meta-iteration 1/", 0) == 0) throw Stop();
    });
    FAIL() << "not interrupted";
  } catch (const Stop&) {
  }
  EXPECT_FALSE(fs::exists(cut.path / "policies/manifest.csv"));
  EXPECT_NE(readFile(cut.str() + "/meta_checkpoint/state.txt").find("iterations 1\n"), std::string::npos);
  std::vector<std::string> said;
  const pgmorl_learner::MetaResult r =
      pgmorl_learner::runMeta(cfg, cut.str(), true, [&](const std::string& s) { said.push_back(s); });
  EXPECT_EQ(r.resumed_iterations, 1);
  EXPECT_EQ(r.log.size(), 2u);
  ASSERT_FALSE(said.empty());
  EXPECT_EQ(said[0].rfind("resumed after meta-iteration 1", 0), 0u) << said[0];
  for (const char* f : {"policies/manifest.csv", "adapted.csv", "front.txt", "meta.policy"})
    EXPECT_EQ(readFile(full.str() + "/" + f), readFile(cut.str() + "/" + f)) << f;
  // the log differs only in the two wall-time columns: compare all but the last two fields
  std::istringstream a(readFile(full.str() + "/meta_log.csv")), b(readFile(cut.str() + "/meta_log.csv"));
  std::string la, lb;
  int n = 0;
  const auto head = [](const std::string& l) { return l.substr(0, l.rfind(',', l.rfind(',') - 1)); };
  while (std::getline(a, la) && std::getline(b, lb)) {
    EXPECT_EQ(head(la), head(lb));
    ++n;
  }
  EXPECT_EQ(n, 4);
  // another run's checkpoint is refused
  MetaConfig other = cfg;
  other.seed = 5;
  EXPECT_THROW(pgmorl_learner::runMeta(other, cut.str(), true), std::invalid_argument);
}

// A message through roscpp's own serialisation, as it crosses the wire.
template <typename M>
M overTheWire(const M& m) {
  const uint32_t n = ros::serialization::serializationLength(m);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, m);
  M back;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, back);
  return back;
}

TEST(MetaRun, TasksDispatchedThroughTaskMessagesGiveTheInProcessRun) {
  const MetaConfig cfg = tinyConfig();
  TempDir local("local"), remote("remote");
  pgmorl_learner::runMeta(cfg, local.str(), false);
  // a learner's path: goal -> spec -> runMetaTask on its own simulator -> result, last task first
  const pgmorl_learner::MetaBatchFn batch = pgmorl_learner::inProcessMetaBatch(kProblem, 2);
  const pgmorl_sim::EvalFn eval = pgmorl_learner::inProcessMetaEval(kProblem);
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(kProblem);
  int dispatched = 0;
  const pgmorl_learner::MetaDispatchFn dispatch = [&](const std::vector<pgmorl_learner::MetaTaskSpec>& specs) {
    std::vector<pgmorl_learner::MetaTaskOutcome> out(specs.size());
    for (size_t i = specs.size(); i-- > 0;) {
      pgmorl_msgs::TaskGoal g;
      pgmorl_learner::toGoal(specs[i], g);
      const pgmorl_learner::MetaTaskSpec got = pgmorl_learner::specFromGoal(overTheWire(g));
      EXPECT_EQ(got.check(info), "");
      pgmorl_msgs::TaskResult r;
      pgmorl_learner::toResult(pgmorl_learner::runMetaTask(got, batch, eval), r);
      out[i] = pgmorl_learner::outcomeFromResult(overTheWire(r), info.obs_dim);
      ++dispatched;
    }
    return out;
  };
  const pgmorl_learner::MetaResult rr = pgmorl_learner::runMeta(cfg, remote.str(), false, nullptr, dispatch);
  EXPECT_EQ(dispatched, 3 * cfg.meta_batch + cfg.adapt_weights);
  EXPECT_EQ(rr.env_steps, 3u * 800u + 2000u);
  for (const char* f : {"policies/manifest.csv", "adapted.csv", "front.txt", "meta.policy"})
    EXPECT_EQ(readFile(local.str() + "/" + f), readFile(remote.str() + "/" + f)) << f;
}

TEST(MetaRun, BadTasksAndOutcomesAreNamed) {
  const MetaConfig cfg = tinyConfig();
  std::vector<pgmorl_learner::MetaTaskSpec> seen;
  const pgmorl_learner::MetaDispatchFn keep = [&](const std::vector<pgmorl_learner::MetaTaskSpec>& specs) {
    seen = specs;
    throw std::runtime_error("stop");
    return std::vector<pgmorl_learner::MetaTaskOutcome>();
  };
  EXPECT_THROW(pgmorl_learner::runMeta(cfg, "", false, nullptr, keep), std::runtime_error);
  ASSERT_EQ(seen.size(), 2u);
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(kProblem);
  pgmorl_learner::MetaTaskSpec s = seen[0];
  EXPECT_EQ(s.check(info), "");
  EXPECT_EQ(s.envSteps(), 400u);  // 2 batches of 2 envs x 100 steps
  s.weight = {1.0};
  EXPECT_NE(s.check(info).find("weight has 1 entries"), std::string::npos) << s.check(info);
  s = seen[0];
  s.noise_seeds.pop_back();
  EXPECT_NE(s.check(info).find("one per batch (2)"), std::string::npos) << s.check(info);
  s = seen[0];
  s.problem = "MO-Hopper-v2";
  EXPECT_NE(s.check(info).find("this simulator runs MO-Swimmer-v2"), std::string::npos) << s.check(info);
  EXPECT_THROW(pgmorl_learner::runMetaTask(s, pgmorl_learner::inProcessMetaBatch(kProblem),
                                           pgmorl_learner::inProcessMetaEval(kProblem)),
               std::invalid_argument);
  // an outcome with a batch missing, a short batch, or the wrong step count
  pgmorl_learner::MetaTaskOutcome o = pgmorl_learner::runMetaTask(
      seen[0], pgmorl_learner::inProcessMetaBatch(kProblem), pgmorl_learner::inProcessMetaEval(kProblem));
  EXPECT_EQ(o.check(seen[0]), "");
  pgmorl_learner::MetaTaskOutcome bad = o;
  bad.batches.pop_back();
  EXPECT_NE(bad.check(seen[0]).find("1 batches, expected 2"), std::string::npos) << bad.check(seen[0]);
  bad = o;
  bad.batches[1].advantages.pop_back();
  EXPECT_NE(bad.check(seen[0]).find("batch 1 has"), std::string::npos) << bad.check(seen[0]);
  bad = o;
  bad.env_steps = 1;
  EXPECT_NE(bad.check(seen[0]).find("env_steps is 1, expected 400"), std::string::npos) << bad.check(seen[0]);
  // a dispatcher returning a bad outcome stops the run with the reason
  const pgmorl_learner::MetaDispatchFn broken = [&](const std::vector<pgmorl_learner::MetaTaskSpec>& specs) {
    std::vector<pgmorl_learner::MetaTaskOutcome> out(specs.size(), bad);
    return out;
  };
  try {
    pgmorl_learner::runMeta(cfg, "", false, nullptr, broken);
    FAIL() << "accepted a bad outcome";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("outcome of task 0: env_steps is 1"), std::string::npos) << e.what();
  }
}

TEST(MetaRun, CommandLine) {
  auto c = run("--problem MO-Swimmer-v2 --env-steps 1000");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("--out is required"), std::string::npos) << c.output;
  c = run("--problem MO-Nope --env-steps 1000 --out /tmp/x");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("MO-Nope"), std::string::npos) << c.output;
  c = run("--problem MO-Swimmer-v2 --env-steps 12abc --out /tmp/x");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("--env-steps: '12abc'"), std::string::npos) << c.output;
  c = run("--problem MO-Swimmer-v2 --env-steps 1000 --out /tmp/x --fast-lr nan");
  EXPECT_EQ(c.status, 2) << c.output;
  c = run("--problem MO-Swimmer-v2 --env-steps 1000 --out /tmp/x --bogus 1");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("unknown argument '--bogus'"), std::string::npos) << c.output;
  c = run("--problem MO-Swimmer-v2 --env-steps 1000 --out /tmp/x");  // below one iteration
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("leaves no adapted preference"), std::string::npos) << c.output;
  c = run("--problem MO-Swimmer-v2 --env-steps 12000000 --plan");
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("plan: 11 meta-iterations of 800000 env steps (8800000), 150 preferences x 2"),
            std::string::npos)
      << c.output;
  TempDir d("cli");
  c = run("--problem MO-Swimmer-v2 --env-steps 3000 --seed 1 --meta-batch 2 --fast-batch 2 --rollout-steps 50 "
          "--adapt-weights 3 --adapt-steps 1 --out " + d.str());
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("finished: 3 adapted policies"), std::string::npos) << c.output;
  const pgmorl::Manifest m = pgmorl::readManifest(d.str());
  EXPECT_GE(m.entries.size(), 1u);
  // the folder says what made it: this build's code and the machine, and every setting after the
  // budget fit (the command line's values among them)
  const auto prov = pgmorl::readProvenance(d.str());
  ASSERT_FALSE(prov.empty()) << "no provenance.txt in " << d.str();
  EXPECT_EQ(prov.at("code_version"), pgmorl::buildInfo().codeVersion());
  EXPECT_EQ(prov.at("cpu"), pgmorl::cpuModel());
  EXPECT_EQ(prov.count("resumed_by"), 0u);
  const std::string yaml = slurp(d.path / "config.yaml");
  for (const char* want : {"meta:\n", "  problem: MO-Swimmer-v2\n", "  env_steps: 3000\n", "  seed: 1\n",
                           "  meta_batch: 2\n", "  fast_batch: 2\n", "  rollout_steps: 50\n", "  adapt_steps: 1\n"})
    EXPECT_NE(yaml.find(want), std::string::npos) << want << " not in\n" << yaml;
  const std::string prov_text = slurp(d.path / "provenance.txt");
  c = run("--problem MO-Swimmer-v2 --env-steps 3000 --seed 1 --meta-batch 2 --fast-batch 2 --rollout-steps 50 "
          "--adapt-weights 3 --adapt-steps 1 --out " + d.str());
  EXPECT_EQ(c.status, 2) << c.output;  // the folder holds a run
  EXPECT_NE(c.output.find("already holds a META run"), std::string::npos) << c.output;
  EXPECT_EQ(slurp(d.path / "provenance.txt"), prov_text);  // the refused run wrote nothing
  EXPECT_EQ(slurp(d.path / "config.yaml"), yaml);
  for (const auto& a : m.entries)
    for (const auto& b : m.entries) EXPECT_FALSE(dominatesVec(a.objectives, b.objectives));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
