// Whole runs through RunLoop with in-process learners (LocalLearner: real MOPG on real MuJoCo
// MO-Swimmer-v2 envs), no roscore: the written archive against a brute-force non-dominated set of
// every evaluated snapshot, the env steps against the schedule's count, the hypervolume recomputed;
// a run stopped after a stage and resumed from its checkpoint by a fresh loop writes the same bytes
// as the uninterrupted run; a learner that dies mid-task (and one whose task throws) loses its task
// to another and the run ends with the same files; a learner that joins mid-run takes tasks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/front_io.h"
#include "pgmorl_evolution/checkpoint.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/local_learner.h"
#include "pgmorl_evolution/node_params.h"
#include "pgmorl_evolution/output.h"
#include "pgmorl_evolution/provenance.h"
#include "pgmorl/build_info.h"
#include "pgmorl_evolution/run_loop.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace fs = std::filesystem;
using namespace pgmorl_evolution;

namespace {

constexpr int kSteps = 256, kEnvs = 2, kWarmup = 4, kUpdate = 2, kTotal = 10;  // 3 generations of 2

// The shipped MO-Swimmer-v2 config with a profile small enough for a unit test: 10 iterations of
// 256 x 2 env steps per task (warm-up 4, then 3 generations of 2).
ProblemConfig tinyConfig() {
  ProblemConfig c = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml");
  BudgetProfile b;
  b.env_steps_per_task = static_cast<double>(kTotal) * kSteps * kEnvs;
  b.warmup_iterations = kWarmup;
  b.update_iterations = kUpdate;
  b.steps_per_env = kSteps;
  b.num_envs = kEnvs;
  c.profiles["tiny"] = b;
  // the shipped section's gap filling would take 4 of these 10 iterations; the tests that are about it set it
  c.plus_gap_fill_iterations = 0;
  return c;
}

// The node settings of the tiny profile, seed 5, on two in-process learners (output folder and algorithm
// are the test's).
NodeSettings tinySettings() {
  NodeSettings s;
  s.profile = "tiny";
  s.seed = 5;
  s.server_timeout = 60.0;
  s.lost_timeout = 0.3;  // a dead in-process learner is noticed at once
  for (int k = 0; k < 2; ++k) s.learners.push_back("local_" + std::to_string(k));
  return s;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pgmorl_run_loop_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

NodeParams params(const fs::path& dir, int learners, bool resume = false, const std::string& profile = "tiny") {
  NodeSettings s;
  s.profile = profile;
  s.seed = 5;
  s.output_dir = dir.string();
  s.resume = resume;
  s.lost_timeout = 0.3;  // a dead in-process learner is noticed at once
  s.server_timeout = 60.0;
  for (int k = 0; k < learners; ++k) s.learners.push_back("local_" + std::to_string(k));
  return makeNodeParams(tinyConfig(), s);
}

// A LocalLearner whose successful results are recorded as the pool takes them (every snapshot's
// objectives, the env steps), the pool's thread only.
struct Evaluated {
  pgmorl::Front training;  // snapshots of the training tasks (iterations > 0)
  pgmorl::Front evaluations;  // results of the evaluation tasks (iterations 0: roots, gap filling), in order
  uint64_t env_steps = 0;
  int results = 0;
};
class Recorded : public LearnerClient {
 public:
  Recorded(std::unique_ptr<LocalLearner> inner, Evaluated& out) : inner_(std::move(inner)), out_(out) {}
  std::string name() const override { return inner_->name(); }
  bool connected() override { return inner_->connected(); }
  void send(const Task& t) override {
    training_ = t.iterations > 0;
    inner_->send(t);
  }
  TaskPoll poll() override {
    TaskPoll p = inner_->poll();
    if (p.state == TaskPoll::State::kSucceeded) {
      ++out_.results;
      out_.env_steps += p.result->env_steps;
      pgmorl::Front& into = training_ ? out_.training : out_.evaluations;
      into.insert(into.end(), p.result->objectives.begin(), p.result->objectives.end());
    }
    return p;
  }
  uint64_t heard() override { return inner_->heard(); }
  void reset() override { inner_->reset(); }
  LocalLearner& inner() { return *inner_; }

 private:
  std::unique_ptr<LocalLearner> inner_;
  Evaluated& out_;
  bool training_ = false;
};

struct Logged {
  std::vector<std::string> lines;
  std::vector<StageReport> stages;
  bool has(const std::string& s) const {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(s) != std::string::npos; });
  }
  int count(const std::string& s) const {
    return static_cast<int>(
        std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(s) != std::string::npos; }));
  }
};

RunLoopObserver observer(Logged& log) {
  RunLoopObserver o;
  o.log = [&log](RunLoopObserver::Level, const std::string& l) { log.lines.push_back(l); };
  o.stage = [&log](const Run&, const StageReport& r) { log.stages.push_back(r); };
  return o;
}

// A pool of `n` recorded LocalLearners whose goals come from `loop`.
std::unique_ptr<LearnerPool> pool(RunLoop& loop, int n, Evaluated& ev, std::vector<Recorded*>* out = nullptr) {
  std::vector<std::unique_ptr<LearnerClient>> clients;
  for (const auto& name : loop.params().learners) {
    if (static_cast<int>(clients.size()) == n) break;
    auto l = std::make_unique<LocalLearner>(name, loop.params().problem, [&loop](const Task& t) { return loop.goal(t); });
    auto r = std::make_unique<Recorded>(std::move(l), ev);
    if (out) out->push_back(r.get());
    clients.push_back(std::move(r));
  }
  return std::make_unique<LearnerPool>(std::move(clients), poolSettings(loop.params()));
}

// A loop on `learners` recorded LocalLearners, opened, its folder locked and started.
struct StartedRun {
  Logged log;
  Evaluated ev;
  RunLoop loop;
  std::unique_ptr<LearnerPool> learners;
  explicit StartedRun(const NodeParams& p, int n = 2) : loop(p, observer(log), "test"), learners(pool(loop, n, ev)) {
    loop.open();
    loop.lockOutput();
    loop.start(*learners);
  }
};

struct Finished {
  fs::path dir;
  Logged log;
  Evaluated ev;
  pgmorl::Front archive;
  uint64_t env_steps = 0;
  int lost = 0;
};

// The uninterrupted run on two learners, once for every test that compares with it.
const Finished& reference() {
  static const Finished f = [] {
    Finished r;
    r.dir = scratch("reference");
    RunLoop loop(params(r.dir, 2), observer(r.log), "test");
    auto p = pool(loop, 2, r.ev);
    loop.runAll(*p);
    r.archive = loop.run().evolution().archive().objectives();
    r.env_steps = loop.run().envSteps();
    return r;
  }();
  return f;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every file under `dir`, relative.
std::set<std::string> files(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

// run_summary.txt without the lines that record how the run went rather than what it found.
std::string summaryWithout(const fs::path& p, const std::set<std::string>& keys) {
  std::istringstream in(slurp(p));
  std::string line, out;
  while (std::getline(in, line))
    if (!keys.count(line.substr(0, line.find(' ')))) out += line + "\n";
  return out;
}

// The two run folders hold the same results: every file byte for byte, but the records of time
// (timing.csv, the lock file), the checkpoint compared with its wall clock zeroed, and run_summary
// without its wall time and learner losses. Runs of two algorithms (`same_algorithm` false) also
// leave out run_summary's algorithm line and the checkpoint, which names the algorithm.
void expectSameRun(const fs::path& a, const fs::path& b, bool same_algorithm = true) {
  const std::set<std::string> fa = files(a), fb = files(b);
  EXPECT_EQ(fa, fb);
  std::set<std::string> summary_skip = {"wall_seconds", "lost_learners"};
  if (!same_algorithm) summary_skip.insert("algorithm");
  int compared = 0;
  for (const std::string& f : fa) {
    if (!fb.count(f) || f == "timing.csv" || f == ".lock") continue;
    if (f == "checkpoint.bin") {
      if (!same_algorithm) continue;
      Checkpoint ca = loadCheckpoint((a / f).string()), cb = loadCheckpoint((b / f).string());
      ca.elapsed_seconds = cb.elapsed_seconds = 0.0;
      const fs::path ta = a.parent_path() / "ck_a.bin", tb = b.parent_path() / "ck_b.bin";
      saveCheckpoint(ca, ta.string());
      saveCheckpoint(cb, tb.string());
      EXPECT_EQ(slurp(ta), slurp(tb)) << "checkpoint.bin differs beyond its wall clock";
    } else if (f == "run_summary.txt") {
      EXPECT_EQ(summaryWithout(a / f, summary_skip), summaryWithout(b / f, summary_skip));
    } else {
      EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f << " differs";
    }
    ++compared;
  }
  EXPECT_GT(compared, 10);
}

bool dominates(const pgmorl::Objectives& q, const pgmorl::Objectives& p) {
  bool strict = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (q[i] < p[i]) return false;
    strict = strict || q[i] > p[i];
  }
  return strict;
}

// The archive's rule by brute force: the points with no negative objective that no other such
// point dominates, as a sorted set.
std::set<pgmorl::Objectives> nondominated(const pgmorl::Front& all) {
  pgmorl::Front ok;
  for (const auto& p : all)
    if (std::none_of(p.begin(), p.end(), [](double v) { return v < 0.0; })) ok.push_back(p);
  std::set<pgmorl::Objectives> out;
  for (const auto& p : ok)
    if (std::none_of(ok.begin(), ok.end(), [&](const pgmorl::Objectives& q) { return dominates(q, p); }))
      out.insert(p);
  return out;
}

// Hypervolume of two objectives above the origin: the area under the staircase of the points.
double hypervolume2(std::vector<pgmorl::Objectives> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a[0] > b[0]; });
  double area = 0.0, y = 0.0;
  for (const auto& p : pts) {
    if (p[1] > y) {
      area += p[0] * (p[1] - y);
      y = p[1];
    }
  }
  return area;
}

// manifest.csv: the objectives of every row (the columns obj_*), and the files it names.
pgmorl::Front manifestObjectives(const fs::path& dir, std::vector<std::string>* policy_files) {
  std::istringstream in(slurp(dir / "policies" / "manifest.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) header.push_back(c);
  }
  pgmorl::Front out;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string c;
    pgmorl::Objectives o;
    for (std::size_t k = 0; std::getline(r, c, ','); ++k) {
      if (k < header.size() && header[k].rfind("obj_", 0) == 0) o.push_back(std::stod(c));
      if (k < header.size() && header[k] == "file" && policy_files) policy_files->push_back(c);
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace

TEST(RunLoopLocal, WholeRunAgainstBruteForce) {
  const Finished& r = reference();
  // the archive is the non-dominated set of every snapshot the learners evaluated
  const std::set<pgmorl::Objectives> truth = nondominated(r.ev.training);
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(std::set<pgmorl::Objectives>(r.archive.begin(), r.archive.end()), truth);
  std::vector<std::string> policy_files;
  const pgmorl::Front manifest = manifestObjectives(r.dir, &policy_files);
  ASSERT_EQ(manifest.size(), r.archive.size());
  // the text round trip of the manifest loses nothing a brute-force comparison needs at 1e-9
  for (const auto& m : manifest) {
    const bool found = std::any_of(truth.begin(), truth.end(), [&](const pgmorl::Objectives& t) {
      return std::abs(t[0] - m[0]) <= 1e-9 * std::max(1.0, std::abs(t[0])) &&
             std::abs(t[1] - m[1]) <= 1e-9 * std::max(1.0, std::abs(t[1]));
    });
    EXPECT_TRUE(found) << "manifest row " << m[0] << ", " << m[1] << " is not a non-dominated snapshot";
  }
  for (const auto& f : policy_files) EXPECT_TRUE(fs::is_regular_file(r.dir / "policies" / f)) << f;
  // env steps: 6 tasks (the warm-up grid of two objectives at step 0.2) x 10 iterations x 256 x 2,
  // as the schedule's stages add up and as the learners counted them
  const uint64_t hand = 6ull * kTotal * kSteps * kEnvs;
  EXPECT_EQ(r.env_steps, hand);
  EXPECT_EQ(r.ev.env_steps, hand);
  EXPECT_EQ(6ull * (kWarmup + 3 * kUpdate) * kSteps * kEnvs, hand);
  // results: 6 root evaluations, then 6 tasks in each of the 4 stages, each taken once
  EXPECT_EQ(r.ev.results, 6 + 4 * 6);
  // the hypervolume the loop reported for the last stage, recomputed by the staircase
  ASSERT_EQ(r.log.stages.size(), 4u);
  const double hv = hypervolume2(std::vector<pgmorl::Objectives>(truth.begin(), truth.end()));
  EXPECT_NEAR(r.log.stages.back().archive.hypervolume, hv, 1e-9 * hv);
  for (std::size_t s = 0; s < r.log.stages.size(); ++s) EXPECT_EQ(r.log.stages[s].stage, s);
  // the stage folders of the reference's layout: one per stage end, by iterations done
  for (int it : {kWarmup, kWarmup + kUpdate, kWarmup + 2 * kUpdate, kTotal})
    EXPECT_TRUE(fs::is_regular_file(r.dir / std::to_string(it) / "ep" / "objs.txt")) << it;
  EXPECT_TRUE(fs::is_regular_file(r.dir / "run_summary.txt"));
  // progress inside the stages: one line per result, and the last line says where the results are
  EXPECT_EQ(r.log.count(" done ("), 6 + 4 * 6);
  EXPECT_EQ(r.log.count("test: stage 0: root evaluation "), 6);
  EXPECT_EQ(r.log.count(" done (6 of 6), env steps "), 5);  // the roots and each of the 4 stages
  EXPECT_TRUE(r.log.has("done (6 of 6), env steps " + std::to_string(6ull * kTotal * kSteps * kEnvs) + "/" +
                        std::to_string(6ull * kTotal * kSteps * kEnvs) + ", stage "));
  EXPECT_NE(r.log.lines.back().find("test: finished in"), std::string::npos) << r.log.lines.back();
  EXPECT_NE(r.log.lines.back().find("output in " + r.dir.string()), std::string::npos) << r.log.lines.back();
}

// The shipped quick profile of MO-Swimmer-v2, whole, as the README's quick runs use it: 6 tasks of
// 60 iterations of 512 x 4 env steps (warm-up 30, then 3 generations of 10).
TEST(RunLoopLocal, ShippedQuickProfileAgainstBruteForce) {
  const fs::path dir = scratch("quick");
  Logged log;
  Evaluated ev;
  RunLoop loop(params(dir, 2, false, "quick"), observer(log), "test");
  auto p = pool(loop, 2, ev);
  loop.runAll(*p);
  const pgmorl::Front archive = loop.run().evolution().archive().objectives();
  const std::set<pgmorl::Objectives> truth = nondominated(ev.training);
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(std::set<pgmorl::Objectives>(archive.begin(), archive.end()), truth);
  EXPECT_EQ(manifestObjectives(dir, nullptr).size(), archive.size());
  const uint64_t hand = 6ull * 60 * 512 * 4;
  EXPECT_EQ(loop.run().envSteps(), hand);
  EXPECT_EQ(ev.env_steps, hand);
  EXPECT_EQ(ev.results, 6 + 4 * 6);
  ASSERT_EQ(log.stages.size(), 4u);
  const double hv = hypervolume2(std::vector<pgmorl::Objectives>(truth.begin(), truth.end()));
  EXPECT_NEAR(log.stages.back().archive.hypervolume, hv, 1e-9 * hv);
  for (int it : {30, 40, 50, 60}) EXPECT_TRUE(fs::is_regular_file(dir / std::to_string(it) / "ep" / "objs.txt")) << it;
  EXPECT_TRUE(fs::is_regular_file(dir / "run_summary.txt"));
}

// pgmorl_plus selects by PGMORL's rules: without learner settings of its own its run is the
// PGMORL run, file for file (run_summary and the checkpoint name the algorithm), and with them its
// tasks carry them and its results differ.
TEST(RunLoopLocal, PgmorlPlusIsPgmorlWithItsOwnLearnerSettings) {
  const Finished& ref = reference();
  const auto plusParams = [](const fs::path& dir, bool own) {
    ProblemConfig c = tinyConfig();
    c.plus_learner = c.learner;
    if (own) c.plus_learner.gamma = 0.9999;
    NodeSettings s;
    s.profile = "tiny";
    s.seed = 5;
    s.algorithm = "pgmorl_plus";
    s.output_dir = dir.string();
    s.server_timeout = 60.0;
    for (int k = 0; k < 2; ++k) s.learners.push_back("local_" + std::to_string(k));
    return makeNodeParams(c, s);
  };
  const fs::path same = scratch("plus_same");
  {
    Logged log;
    Evaluated ev;
    RunLoop loop(plusParams(same, false), observer(log), "test");
    auto p = pool(loop, 2, ev);
    loop.runAll(*p);
    EXPECT_EQ(loop.run().evolution().config().algorithm, Algorithm::kPgmorlPlus);
  }
  expectSameRun(ref.dir, same, false);
  EXPECT_NE(slurp(same / "run_summary.txt").find("algorithm pgmorl_plus\n"), std::string::npos);
  EXPECT_TRUE(fs::exists(same / std::to_string(kWarmup) / "elites" / "predictions.txt"));

  // its own settings: every goal carries them, and the run finds other policies
  const fs::path own = scratch("plus_own");
  Logged log;
  Evaluated ev;
  RunLoop loop(plusParams(own, true), observer(log), "test");
  auto p = pool(loop, 2, ev);
  loop.open();
  loop.lockOutput();
  loop.start(*p);
  ASSERT_TRUE(loop.step());  // the warm-up stage: the first generation's tasks are chosen
  ASSERT_FALSE(loop.run().evolution().tasks().empty());
  const auto goal = loop.goal(loop.run().evolution().tasks().front());
  EXPECT_DOUBLE_EQ(goal.config.gamma, 0.9999);
  EXPECT_DOUBLE_EQ(goal.config.lr, tinyConfig().learner.lr);
  while (loop.step()) {
  }
  loop.finish();
  EXPECT_NE(loop.run().evolution().archive().objectives(), ref.archive);
}

// pgmorl_plus/warmup_learner: the warm-up stage's goals carry those settings, every later goal the
// algorithm's learner settings, and the run differs from PGMORL's from its warm-up on.
TEST(RunLoopLocal, PgmorlPlusWarmupSettingsGoWithTheWarmupGoalsOnly) {
  const Finished& ref = reference();
  ProblemConfig c = tinyConfig();
  c.plus_learner = c.learner;
  c.plus_warmup_learner = c.learner;
  c.plus_warmup_learner->gamma = 0.9999;
  NodeSettings s;
  s.profile = "tiny";
  s.seed = 5;
  s.algorithm = "pgmorl_plus";
  s.output_dir = scratch("plus_warmup").string();
  s.server_timeout = 60.0;
  for (int k = 0; k < 2; ++k) s.learners.push_back("local_" + std::to_string(k));
  const NodeParams params = makeNodeParams(c, s);
  ASSERT_TRUE(params.warmup_learner.has_value());
  {
    pgmorl_evolution::Run run(runSettings(params));
    for (const Task& root : run.rootTasks(5)) {
      const auto goal = learnerTask(run, params, root, 0, 0);
      EXPECT_DOUBLE_EQ(goal.config.gamma, 0.9999);
      EXPECT_DOUBLE_EQ(goal.config.lr, c.learner.lr);
      EXPECT_EQ(goal.config.total_iterations, kTotal);
    }
  }
  Logged log;
  Evaluated ev;
  RunLoop loop(params, observer(log), "test");
  auto p = pool(loop, 2, ev);
  loop.open();
  loop.lockOutput();
  loop.start(*p);
  ASSERT_TRUE(loop.step());  // the warm-up stage done: the first generation's tasks are chosen
  ASSERT_FALSE(loop.run().evolution().tasks().empty());
  for (const Task& t : loop.run().evolution().tasks()) {
    const auto goal = learnerTask(loop.run(), params, t, 1, kWarmup);
    EXPECT_DOUBLE_EQ(goal.config.gamma, c.learner.gamma);
#define PGMORL_TEST_SAME(name, ...) EXPECT_EQ(goal.config.name, params.learner.name) << #name;
    PGMORL_LEARNER_SETTINGS(PGMORL_TEST_SAME)
#undef PGMORL_TEST_SAME
  }
  // the warm-up policies already differ from PGMORL's (same seed, other discount)
  EXPECT_NE(slurp(fs::path(s.output_dir) / std::to_string(kWarmup) / "ep" / "objs.txt"),
            slurp(ref.dir / std::to_string(kWarmup) / "ep" / "objs.txt"));
  while (loop.step()) {
  }
  loop.finish();
  EXPECT_NE(loop.run().evolution().archive().objectives(), ref.archive);
  // pgmorl ignores the warm-up settings: the same config run as pgmorl is the reference run
  s.algorithm = "pgmorl";
  EXPECT_FALSE(makeNodeParams(c, s).warmup_learner.has_value());
}

// pgmorl_plus/warmup_starts on real MuJoCo envs: the warm-up trains two fresh policies per weight, the
// first start's being PGMORL's own warm-up (same roots; both runs with a constant learning rate, whose
// schedule would otherwise follow the shorter lineage), the generations give up the extra warm-up's
// iterations so that the env steps are exactly the budget, and a run stopped after its warm-up resumes to
// the same files.
TEST(RunLoopLocal, PgmorlPlusWarmupStartsTrainMoreRootsWithinTheBudget) {
  ProblemConfig c = tinyConfig();
  c.learner.lr_decay_ratio = 0.0;
  c.plus_learner = c.learner;
  c.plus_warmup_starts = 2;
  NodeSettings s = tinySettings();
  // PGMORL with this config: one start, whatever the section says
  s.algorithm = "pgmorl";
  s.output_dir = scratch("starts_pgmorl").string();
  const NodeParams pg = makeNodeParams(c, s);
  EXPECT_EQ(pg.evo.schedule.warmup_starts, 1);
  pgmorl::Front pg_warmup;
  {
    StartedRun r(pg);
    ASSERT_TRUE(r.loop.step());
    pg_warmup = r.loop.run().evolution().lastSnapshots();
  }
  ASSERT_EQ(pg_warmup.size(), 6u * kWarmup);
  // pgmorl_plus: 2 x 4 warm-up iterations of the 10, one generation of 2
  s.algorithm = "pgmorl_plus";
  const fs::path whole = scratch("starts_whole");
  s.output_dir = whole.string();
  const NodeParams params = makeNodeParams(c, s);
  EXPECT_EQ(params.evo.schedule.warmup_starts, 2);
  EXPECT_EQ(params.evo.schedule.generation_lengths, std::vector<int>{kUpdate});
  EXPECT_EQ(params.evo.schedule.lineageIters(), kTotal - kWarmup);
  StartedRun whole_run(params);
  RunLoop& loop = whole_run.loop;
  const auto roots = loop.run().evolution().tasks();
  ASSERT_EQ(roots.size(), 12u);
  for (std::size_t k = 0; k < roots.size(); ++k) {
    EXPECT_EQ(roots[k].weight, roots[k % 6].weight) << k;
    EXPECT_EQ(roots[k].iterations, kWarmup);
    EXPECT_EQ(learnerTask(loop.run(), params, roots[k], 0, 0).config.total_iterations, kTotal - kWarmup);
  }
  EXPECT_NE(loop.run().policy(roots[0].parent_policy).state.actor, loop.run().policy(roots[6].parent_policy).state.actor);
  ASSERT_TRUE(loop.step());
  EXPECT_TRUE(whole_run.log.has("(warm-up 4 x 2 starts, 1 generations of 2)"));
  const pgmorl::Front warmup = loop.run().evolution().lastSnapshots();
  ASSERT_EQ(warmup.size(), 12u * kWarmup);
  // the first start is PGMORL's warm-up, snapshot for snapshot; the second is another one
  EXPECT_EQ(pgmorl::Front(warmup.begin(), warmup.begin() + 6 * kWarmup), pg_warmup);
  EXPECT_NE(pgmorl::Front(warmup.begin() + 6 * kWarmup, warmup.end()), pg_warmup);
  ASSERT_EQ(loop.run().evolution().tasks().size(), 6u);  // the generation has num_tasks tasks
  for (const Task& t : loop.run().evolution().tasks()) EXPECT_EQ(t.iterations, kUpdate);
  while (loop.step()) {
  }
  loop.finish();
  // every env step of the run: 12 x 4 + 6 x 2 iterations of 256 x 2 steps = the budget of 6 x 10
  const uint64_t per_it = static_cast<uint64_t>(kSteps) * kEnvs;
  EXPECT_EQ(loop.run().envSteps(), (12u * kWarmup + 6u * kUpdate) * per_it);
  EXPECT_EQ(loop.run().envSteps(), loop.run().budgetEnvSteps());
  EXPECT_EQ(loop.run().selectedEnvSteps(), loop.run().budgetEnvSteps());
  EXPECT_TRUE(fs::exists(whole / std::to_string(kWarmup) / "ep" / "objs.txt"));
  EXPECT_TRUE(fs::exists(whole / std::to_string(kTotal - kWarmup) / "ep" / "objs.txt"));
  // stopped after the warm-up and resumed: the same run
  const fs::path parts = scratch("starts_resumed");
  s.output_dir = parts.string();
  {
    StartedRun first(makeNodeParams(c, s));
    ASSERT_TRUE(first.loop.step());
  }
  s.resume = true;
  StartedRun second(makeNodeParams(c, s));
  while (second.loop.step()) {
  }
  second.loop.finish();
  EXPECT_EQ(second.ev.results, 6);  // only the generation ran again
  expectSameRun(whole, parts);
}

// pgmorl_plus/gap_fill_iterations on real MuJoCo envs: the generations leave 2 of the 10 iterations
// per task, their stages being those of the run without gap filling byte for byte (but for the selection
// that follows the last of them), and after the last
// one the learners evaluate blends of neighbouring archive points with
// those env steps (never more than the budget); the archive is then the brute-force Pareto set of the
// last stage's archive and the blends' evaluations; each blend in the manifest, evaluated again here
// from its policy file, gives the manifest's objectives; and a resume of the finished run fills the
// gaps again to the same files.
TEST(RunLoopLocal, PgmorlPlusGapFillingEvaluatesBlendsWithTheBudgetLeft) {
  ProblemConfig c = tinyConfig();
  c.plus_gap_fill_iterations = 2;
  NodeSettings s = tinySettings();
  s.algorithm = "pgmorl_plus";
  const fs::path dir = scratch("gap_fill");
  s.output_dir = dir.string();
  const NodeParams params = makeNodeParams(c, s);
  EXPECT_EQ(params.evo.schedule.generation_lengths, (std::vector<int>{kUpdate, kUpdate}));
  EXPECT_EQ(params.evo.schedule.gap_fill_iters, 2);
  pgmorl::Front before;
  uint64_t trained = 0;
  int stages = 0;
  uint64_t budget = 0;
  Evaluated ev;
  {
    StartedRun r(params);
    while (r.loop.step()) {
    }
    before = r.loop.run().evolution().archive().objectives();
    trained = r.loop.run().envSteps();
    stages = r.loop.run().stagesDone();
    budget = r.loop.run().budgetEnvSteps();
    EXPECT_EQ(trained, (6u * kWarmup + 6u * 2 * kUpdate) * kSteps * kEnvs);  // 8 of the 10 iterations
    r.loop.finish();
    ev = r.ev;
    EXPECT_TRUE(r.log.has("gap filling done"));
    EXPECT_TRUE(r.log.has("(gap filling)"));
    ASSERT_FALSE(r.log.stages.empty());
    EXPECT_EQ(r.log.stages.back().stage, static_cast<uint32_t>(stages));  // the filled archive is published
  }
  // up to its last generation the run is the run without gap filling (the learning rate keeps that
  // run's schedule): its stage folders are byte for byte the same, but for the selection after the last
  {
    ProblemConfig plain_c = c;
    plain_c.plus_gap_fill_iterations = 0;
    NodeSettings plain_s = s;
    const fs::path plain_dir = scratch("gap_fill_plain");
    plain_s.output_dir = plain_dir.string();
    StartedRun plain(makeNodeParams(plain_c, plain_s));
    while (plain.loop.step()) {
    }
    plain.loop.finish();
    int compared = 0;
    for (int stage_end : {kWarmup, kWarmup + kUpdate, kWarmup + 2 * kUpdate}) {
      const fs::path a = dir / std::to_string(stage_end), b = plain_dir / std::to_string(stage_end);
      ASSERT_EQ(files(a), files(b)) << stage_end;
      for (const std::string& f : files(a)) {
        // the last stage's elites/ are the selection of a next generation, which only the plain run makes
        if (stage_end == kWarmup + 2 * kUpdate && f.rfind("elites/", 0) == 0) continue;
        EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << stage_end << "/" << f << " differs";
        ++compared;
      }
    }
    EXPECT_GT(compared, 10);
    EXPECT_TRUE(fs::exists(plain_dir / std::to_string(kTotal) / "elites"));  // its last generation
  }
  // the six roots' evaluations come first, then one per blend
  ASSERT_GT(ev.evaluations.size(), 6u);
  const pgmorl::Front blends(ev.evaluations.begin() + 6, ev.evaluations.end());
  const uint64_t horizon = static_cast<uint64_t>(pgmorl_sim::problemInfo("MO-Swimmer-v2").horizon);
  // every blend's episode runs to the time limit on Swimmer; at most the budget left, 2 x 6 x 512 steps
  EXPECT_LE(blends.size(), (budget - trained) / horizon);
  const std::string summary = slurp(dir / "run_summary.txt");
  EXPECT_NE(summary.find("gap_fill_candidates " + std::to_string(blends.size()) + "\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("gap_fill_env_steps " + std::to_string(blends.size() * horizon) + "\n"), std::string::npos);
  EXPECT_NE(summary.find("env_steps " + std::to_string(trained + blends.size() * horizon) + "\n"), std::string::npos);
  EXPECT_NE(summary.find("budget_env_steps " + std::to_string(budget) + "\n"), std::string::npos);
  // the archive: non-dominated of the last stage's archive and the blends
  std::vector<std::string> files;
  const pgmorl::Front manifest = manifestObjectives(dir, &files);
  pgmorl::Front all = before;
  all.insert(all.end(), blends.begin(), blends.end());
  EXPECT_EQ(std::set<pgmorl::Objectives>(manifest.begin(), manifest.end()), nondominated(all));
  // the blends that made it, evaluated again from their files (the learner evaluates with the run's seed)
  const std::set<pgmorl::Objectives> before_set(before.begin(), before.end());
  int admitted = 0;
  for (std::size_t i = 0; i < manifest.size(); ++i) {
    if (before_set.count(manifest[i])) continue;
    ++admitted;
    pgmorl::PolicyState st = pgmorl::PolicyState::load((dir / "policies" / files[i]).string());
    const pgmorl_sim::EvalResult again = pgmorl_sim::evaluate(st, "MO-Swimmer-v2", 1, 5);
    EXPECT_EQ(again.mean_objectives, manifest[i]) << files[i];
  }
  EXPECT_GT(admitted, 0) << "no blend entered the archive";
  // the gap filling's folder at the budget's iteration count: the filled archive and every blend, as
  // six-decimal text (the learning curve's last point)
  EXPECT_EQ(::files(dir / std::to_string(kTotal)), (std::set<std::string>{"ep/objs.txt", "gap_fill/blends.txt"}));
  const auto sixDecimals = [](const pgmorl::Front& f) {
    std::ostringstream o;
    pgmorl::writeFront(o, f, 6);
    return o.str();
  };
  {
    // the file is in task order, the recorder's list in the order the learners finished
    const auto sortedLines = [](const std::string& text) {
      std::multiset<std::string> out;
      std::istringstream in(text);
      for (std::string l; std::getline(in, l);) out.insert(l);
      return out;
    };
    EXPECT_EQ(sortedLines(slurp(dir / std::to_string(kTotal) / "gap_fill" / "blends.txt")), sortedLines(sixDecimals(blends)));
  }
  {
    std::ifstream in(dir / std::to_string(kTotal) / "ep" / "objs.txt");
    const pgmorl::Front filled = pgmorl::parseFront(in, "objs.txt");
    std::ostringstream want;
    pgmorl::writeFront(want, manifest, 6);
    std::istringstream back(want.str());
    const pgmorl::Front rounded = pgmorl::parseFront(back, "manifest");
    EXPECT_EQ(std::set<pgmorl::Objectives>(filled.begin(), filled.end()),
              std::set<pgmorl::Objectives>(rounded.begin(), rounded.end()));
  }
  // a resume of the finished run does the gap filling again, to the same files
  const std::string manifest_bytes = slurp(dir / "policies" / "manifest.csv");
  const std::string summary_first = summaryWithout(dir / "run_summary.txt", {"wall_seconds", "lost_learners"});
  s.resume = true;
  StartedRun again(makeNodeParams(c, s));
  EXPECT_FALSE(again.loop.step());
  again.loop.finish();
  EXPECT_EQ(slurp(dir / "policies" / "manifest.csv"), manifest_bytes);
  EXPECT_EQ(summaryWithout(dir / "run_summary.txt", {"wall_seconds", "lost_learners"}), summary_first);
  EXPECT_EQ(static_cast<std::size_t>(again.ev.results), blends.size());  // only the blends were evaluated again
}

TEST(RunLoopLocal, ResumedFromACheckpointWritesTheSameFiles) {
  const Finished& ref = reference();
  const fs::path dir = scratch("resumed");
  {
    // stopped after the warm-up and generation 1 (stages 0 and 1)
    Logged log;
    Evaluated ev;
    RunLoop loop(params(dir, 2), observer(log), "test");
    auto p = pool(loop, 2, ev);
    loop.open();
    loop.lockOutput();
    loop.start(*p);
    ASSERT_TRUE(loop.step());
    ASSERT_TRUE(loop.step());
    EXPECT_FALSE(loop.done());
    EXPECT_FALSE(fs::exists(dir / "run_summary.txt"));
  }
  Logged log;
  Evaluated ev;
  RunLoop loop(params(dir, 2, true), observer(log), "test");
  auto p = pool(loop, 2, ev);
  loop.open();
  EXPECT_TRUE(loop.resumed());
  loop.lockOutput();
  loop.start(*p);
  EXPECT_EQ(loop.nextStage(), 2u);
  EXPECT_TRUE(log.has("test: resumed from " + (dir / "checkpoint.bin").string() + " after stage 1"));
  int stages = 0;
  while (loop.step()) ++stages;
  EXPECT_EQ(stages, 2);
  loop.finish();
  EXPECT_EQ(ev.results, 2 * 6);  // only the stages after the checkpoint ran again
  expectSameRun(ref.dir, dir);
}

// A recorded run: its folder says what made it (provenance.txt against the build record and
// /proc/cpuinfo, config.yaml reading back to the same settings), its checkpoint refuses a resume with
// an edited learner setting naming it, and the same settings resume.
TEST(RunLoopLocal, RecordedRunHasProvenanceAndResumesOnlyWithItsSettings) {
  const fs::path dir = scratch("recorded");
  const ConfigValue root = parseYaml("problem: MO-Swimmer-v2\nlearner: {lr: 3.0e-4, gamma: 0.995}\n", "t");
  {
    Logged log;
    Evaluated ev;
    RunLoop loop(params(dir, 2), observer(log), "test");
    loop.record(runRecord(root, loop.params(), nodeParamKeys(), false));
    auto p = pool(loop, 2, ev);
    loop.open();
    loop.lockOutput();
    loop.start(*p);
    ASSERT_TRUE(loop.step());
  }
  const auto prov = readProvenance(dir.string());
  EXPECT_EQ(prov.at("code_version"), pgmorl::buildInfo().codeVersion());
  EXPECT_EQ(prov.at("commit"), pgmorl::buildInfo().commit);
  EXPECT_EQ(prov.at("cxx_flags"), pgmorl::buildInfo().cxx_flags);
  EXPECT_EQ(prov.at("cpu"), pgmorl::cpuModel());
  EXPECT_EQ(prov.count("resumed_by"), 0u);
  EXPECT_EQ(flattenConfig(readYamlFile((dir / "config.yaml").string())), flattenConfig(root));
  const Checkpoint c = loadCheckpoint((dir / "checkpoint.bin").string());
  EXPECT_EQ(c.code_version, pgmorl::buildInfo().codeVersion());
  const auto lr = std::find_if(c.settings.begin(), c.settings.end(), [](const auto& kv) { return kv.first == "learner/lr"; });
  ASSERT_NE(lr, c.settings.end());
  EXPECT_EQ(std::stod(lr->second), 3.0e-4);

  ConfigValue edited = parseYaml("problem: MO-Swimmer-v2\nlearner: {lr: 1.0e-4, gamma: 0.995}\n", "t");
  {
    Logged log;
    RunLoop loop(params(dir, 2, true), observer(log), "test");
    loop.record(runRecord(edited, loop.params(), nodeParamKeys(), false));
    try {
      loop.open();
      ADD_FAILURE() << "a resume with another lr was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("learner/lr: checkpoint 0.00029999999999999997, this run 0.0001"),
                std::string::npos)
          << e.what();
    }
  }
  Logged log;
  Evaluated ev;
  RunLoop loop(params(dir, 2, true), observer(log), "test");
  loop.record(runRecord(root, loop.params(), nodeParamKeys(), false));
  auto p = pool(loop, 2, ev);
  loop.open();
  EXPECT_TRUE(loop.resumed());
  loop.lockOutput();
  loop.start(*p);
  while (loop.step()) {
  }
  loop.finish();
  EXPECT_TRUE(fs::exists(dir / "run_summary.txt"));
  EXPECT_EQ(readProvenance(dir.string()).count("resumed_by"), 0u);  // the same code resumed it
}

TEST(RunLoopLocal, LearnerDyingMidTaskLosesItsTaskToAnother) {
  const Finished& ref = reference();
  const fs::path dir = scratch("failover");
  Logged log;
  Evaluated ev;
  std::vector<Recorded*> learners;
  RunLoop loop(params(dir, 2), observer(log), "test");
  auto p = pool(loop, 2, ev, &learners);
  // learner 0 dies before iteration 2 of its first warm-up task; learner 1's first generation task
  // throws before its first iteration (a failure: the task is retried)
  bool thrown = false;
  learners[0]->inner().setIterationHook([](LocalLearner& self, const pgmorl_learner::LearnerTask& t, uint32_t i) {
    if (t.iterations == kWarmup && i == 2) self.kill();
  });
  learners[1]->inner().setIterationHook([&thrown](LocalLearner&, const pgmorl_learner::LearnerTask& t, uint32_t i) {
    if (!thrown && t.iterations == kUpdate && i == 1) {
      thrown = true;
      throw std::runtime_error("simulated failure");
    }
  });
  loop.runAll(*p);
  EXPECT_TRUE(thrown);
  EXPECT_FALSE(learners[0]->connected());
  EXPECT_EQ(p->lostLearners(), 1);
  EXPECT_TRUE(log.has("test: learner local_0 lost")) << log.lines.size();
  EXPECT_TRUE(log.has("simulated failure"));
  EXPECT_TRUE(log.has("retrying"));
  EXPECT_EQ(loop.run().failedTasks(), 0);
  expectSameRun(ref.dir, dir);
  EXPECT_NE(slurp(dir / "run_summary.txt").find("lost_learners 1"), std::string::npos);
}

TEST(RunLoopLocal, LearnerJoiningMidRunTakesTasks) {
  const Finished& ref = reference();
  const fs::path dir = scratch("joined");
  Logged log;
  Evaluated ev;
  RunLoop loop(params(dir, 2), observer(log), "test");
  auto p = pool(loop, 1, ev);
  // the second learner joins once the first generation has started
  LocalLearner* joined = nullptr;
  p->onMembership(
      [&](LearnerPool& members) {
        if (joined || loop.nextStage() < 1 || !loop.run().evolution().iterationsDone()) return;
        auto l = std::make_unique<LocalLearner>("local_1", loop.params().problem,
                                                [&loop](const Task& t) { return loop.goal(t); });
        joined = l.get();
        members.add(std::make_unique<Recorded>(std::move(l), ev));
      },
      0.0);
  loop.runAll(*p);
  ASSERT_NE(joined, nullptr);
  EXPECT_EQ(p->size(), 2u);
  EXPECT_EQ(p->joinedLearners(), 1);
  EXPECT_GT(joined->tasksSent(), 0);
  EXPECT_TRUE(log.has("test: learner local_1 joined (2 learners)"));
  expectSameRun(ref.dir, dir);
}

// A learner refuses a goal of another problem, as learner_node does, with the reason.
TEST(RunLoopLocal, LocalLearnerRefusesAnotherProblemsGoal) {
  Logged log;
  RunLoop loop(params(scratch("unused"), 1), observer(log), "test");
  const pgmorl_learner::LearnerTask ok = [&] {
    pgmorl_evolution::Run run(runSettings(loop.params()));
    const std::vector<Task> roots = run.rootTasks(5);
    return learnerTask(run, loop.params(), roots[0], 0, 0);
  }();
  EXPECT_EQ(localTaskError(ok, "MO-Swimmer-v2"), "");
  EXPECT_EQ(ok.task_id, 0u);
  EXPECT_EQ(ok.problem, "MO-Swimmer-v2");
  EXPECT_EQ(ok.config.total_iterations, kTotal);
  const std::string why = localTaskError(ok, "MO-Hopper-v3");
  EXPECT_NE(why.find("goal is for problem MO-Swimmer-v2 but this learner trains MO-Hopper-v3"), std::string::npos)
      << why;
  pgmorl_learner::LearnerTask late = ok;
  late.global_iteration_offset = kTotal;
  late.iterations = 1;
  late.snapshot_iterations = {1};
  EXPECT_NE(localTaskError(late, "MO-Swimmer-v2").find("more than total_iterations 10"), std::string::npos);
  EXPECT_THROW(LocalLearner("x", "MO-No-Such-v0", [&loop](const Task& t) { return loop.goal(t); }),
               std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  fs::remove_all(fs::temp_directory_path() / ("pgmorl_run_loop_" + std::to_string(::getpid())));
  return rc;
}
