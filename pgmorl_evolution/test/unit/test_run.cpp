// Run without a roscore: a tiny MO-Swimmer-v2 run whose tasks are trained by the real in-process
// MOPG learner (real MuJoCo). Checked against brute force: ids fixed per task in task order, the
// policy store after pruning is exactly archive + population + next parents, env-step counters,
// checkpoint -> resume continues identically, the manifest and policy files, the pick archive, the
// run summary, refusals of results that do not fit their task, and the warm-up roots evaluated as
// tasks of 0 iterations by the learner giving bit-identically the in-process start.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/hypervolume.h"
#include "pgmorl/weights.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/output.h"
#include "pgmorl_evolution/run.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

using namespace pgmorl_evolution;
namespace fs = std::filesystem;

namespace {

const char* kProblem = "MO-Swimmer-v2";
constexpr int kSteps = 64, kEnvs = 2;

// A PGMORL run of `problem` with the evolution settings of config/<config>, seed 3, rollouts of
// steps x kEnvs (the schedule is the caller's).
RunSettings settingsOf(const char* problem, const std::string& config, int steps) {
  const auto& info = pgmorl_sim::problemInfo(problem);
  RunSettings s;
  s.problem = problem;
  s.evo = pgmorl_evolution::loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/" + config).evolution;
  s.evo.algorithm = Algorithm::kPgmorl;
  s.evo.seed = 3;
  s.shape = pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64};
  s.steps_per_env = steps;
  s.num_envs = kEnvs;
  s.horizon = info.horizon;
  s.objective_names = info.objective_names;
  return s;
}

RunSettings tinySettings() {
  RunSettings s = settingsOf(kProblem, "swimmer_v2.yaml", kSteps);
  s.evo.schedule = makeSchedule(6.0 * kSteps * kEnvs, kSteps, kEnvs, 2, 2);  // warm-up 2 + 2 generations of 2
  return s;
}

pgmorl::Objectives evaluateRoot(const pgmorl::PolicyState& st) {
  return pgmorl_sim::evaluate(st, kProblem, 1, 3).mean_objectives;
}

// A task trained by the real learner, as learner_node does for a goal (the run's problem and rollout size).
TaskResult train(const pgmorl_evolution::Run& run, const Task& t, int offset) {
  const RunSettings& s = run.settings();
  pgmorl_learner::MopgConfig cfg;
  cfg.total_iterations = s.evo.schedule.lineageIters();
  cfg.steps_per_env = s.steps_per_env;
  cfg.num_envs = s.num_envs;
  const uint64_t env_seed = 3 * 1000 + static_cast<uint64_t>(t.index);
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(s.problem, s.num_envs, env_seed);
  pgmorl_learner::MopgLearner learner(cfg, run.policy(t.parent_policy).state, t.weight, env_seed, sim.rollout,
                                      sim.evaluate);
  TaskResult r;
  for (int i = 0; i < t.iterations; ++i) {
    const auto rep = learner.iterate(static_cast<uint32_t>(offset + i));
    r.objectives.push_back(rep.objectives);
    r.states.push_back(learner.state());
    r.env_steps += rep.env_steps;
  }
  return r;
}

// Every stage of `run` from `tasks` on, each task trained by the real learner.
void trainToTheEnd(pgmorl_evolution::Run& run, std::vector<Task> tasks) {
  while (!tasks.empty()) {
    const int offset = run.evolution().iterationsDone();
    const auto base = run.reserveIds(tasks);
    std::vector<std::optional<TaskResult>> results;
    for (const Task& t : tasks) results.push_back(train(run, t, offset));
    tasks = run.finishStage(tasks, base, results);
  }
}

void expectPrunedExactly(const pgmorl_evolution::Run& run, const std::vector<Task>& next) {
  std::set<int64_t> keep;
  for (int64_t id : run.evolution().archive().ids()) keep.insert(id);
  for (const auto& m : run.evolution().population()) keep.insert(m.policy_id);
  for (const auto& t : next) keep.insert(t.parent_policy);
  EXPECT_EQ(run.numPolicies(), keep.size());
  for (int64_t id : keep) EXPECT_TRUE(run.hasPolicy(id)) << id;
}

std::string tempDir(const std::string& name) {
  const std::string d = testing::TempDir() + "pgmorl_run_" + name + "_" + std::to_string(getpid());
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Run, StagesIdsPruningCheckpointResumeAndOutputs) {
  pgmorl_evolution::Run run(tinySettings());
  std::vector<Task> tasks = run.start(evaluateRoot, 3);
  ASSERT_EQ(tasks.size(), 6u);  // the m = 2 warm-up grid of delta 0.2
  EXPECT_EQ(run.numPolicies(), 6u);
  std::vector<std::vector<std::optional<TaskResult>>> all_results;
  std::vector<std::vector<Task>> all_tasks;
  std::optional<Checkpoint> after_first;
  std::vector<Task> tasks_after_first;
  uint64_t steps = 0;
  while (!tasks.empty()) {
    const int offset = run.evolution().iterationsDone();
    const auto base = run.reserveIds(tasks);
    // ids: consecutive blocks in task order, after the ids used so far
    for (std::size_t t = 1; t < tasks.size(); ++t) EXPECT_EQ(base[t], base[t - 1] + tasks[t - 1].iterations);
    std::vector<std::optional<TaskResult>> results;
    for (const Task& t : tasks) {
      results.push_back(train(run, t, offset));
      steps += results.back()->env_steps;
    }
    all_tasks.push_back(tasks);
    all_results.push_back(results);
    tasks = run.finishStage(tasks, base, results);
    expectPrunedExactly(run, tasks);
    for (const auto& e : run.evolution().archive().entries()) {  // archive ids are this run's snapshot ids
      EXPECT_GE(e.id, 6);
      EXPECT_EQ(run.policy(e.id).state.shape, run.settings().shape);
    }
    if (run.stagesDone() == 1) {
      after_first = run.checkpoint(1.5);
      tasks_after_first = tasks;
    }
  }
  EXPECT_EQ(run.stagesDone(), 3);
  EXPECT_EQ(run.envSteps(), steps);
  EXPECT_EQ(run.envSteps(), run.selectedEnvSteps());
  // selected = the stages' tasks x iterations x steps (the selection may return fewer than 6 tasks)
  uint64_t selected = 0;
  for (const auto& st : all_tasks) selected += st.size() * st.front().iterations * kSteps * kEnvs;
  EXPECT_EQ(run.selectedEnvSteps(), selected);
  EXPECT_LE(run.selectedEnvSteps(), run.budgetEnvSteps());
  EXPECT_EQ(run.budgetEnvSteps(), 6u * 6u * kSteps * kEnvs);
  EXPECT_EQ(run.failedTasks(), 0);

  // resume from the checkpoint after the warm-up and feed the same results: the same run
  ASSERT_TRUE(after_first.has_value());
  EXPECT_DOUBLE_EQ(after_first->elapsed_seconds, 1.5);
  pgmorl_evolution::Run resumed(tinySettings());
  std::vector<Task> next = resumed.resume(*after_first);
  ASSERT_EQ(next.size(), tasks_after_first.size());
  for (std::size_t t = 0; t < next.size(); ++t) {
    EXPECT_EQ(next[t].parent_policy, tasks_after_first[t].parent_policy);
    EXPECT_EQ(next[t].weight, tasks_after_first[t].weight);
  }
  for (std::size_t st = 1; st < all_tasks.size(); ++st) {
    const auto base = resumed.reserveIds(next);
    next = resumed.finishStage(next, base, all_results[st]);
  }
  EXPECT_TRUE(next.empty());
  EXPECT_EQ(resumed.evolution().archive().ids(), run.evolution().archive().ids());
  EXPECT_EQ(resumed.evolution().archive().objectives(), run.evolution().archive().objectives());
  EXPECT_EQ(resumed.envSteps(), run.envSteps());
  EXPECT_EQ(resumed.selectedEnvSteps(), run.selectedEnvSteps());
  EXPECT_EQ(resumed.numPolicies(), run.numPolicies());

  // manifest and policy files: one line and one loadable, equal file per archive member, no temporaries
  const std::string dir = tempDir("out") + "/policies";
  run.savePolicies(dir);
  std::ifstream mf(dir + "/manifest.csv");
  std::string header, line;
  std::getline(mf, header);
  EXPECT_EQ(header, "policy_id,obj_" + std::string("Forward_Speed") + ",obj_Energy_Efficiency,w1,w2,generation,file");
  std::size_t rows = 0;
  while (std::getline(mf, line)) {
    std::stringstream ss(line);
    std::string id;
    std::getline(ss, id, ',');
    const pgmorl::PolicyState loaded = pgmorl::PolicyState::load(dir + "/" + id + ".policy");
    EXPECT_EQ(loaded.actor, run.policy(std::stoll(id)).state.actor);
    ++rows;
  }
  EXPECT_EQ(rows, run.evolution().archive().size());
  for (const auto& f : fs::directory_iterator(dir)) EXPECT_NE(f.path().extension(), ".tmp") << f.path();
  // the run summary: every counter as the Run says, HV and sparsity by second methods
  const std::string summary = tempDir("summary") + "_run_summary.txt";
  writeRunSummary(summary, run, {"tiny", 12.5, 2});
  std::map<std::string, std::string> kv;
  {
    std::ifstream in(summary);
    std::string k, v;
    while (in >> k >> v) kv[k] = v;
  }
  EXPECT_FALSE(fs::exists(summary + ".tmp"));
  EXPECT_EQ(kv.size(), 16u);
  EXPECT_EQ(kv["problem"], kProblem);
  EXPECT_EQ(kv["algorithm"], "pgmorl");
  EXPECT_EQ(kv["seed"], "3");
  EXPECT_EQ(kv["profile"], "tiny");
  EXPECT_EQ(kv["num_tasks"], "6");
  EXPECT_EQ(kv["env_steps"], std::to_string(steps));
  EXPECT_EQ(kv["budget_env_steps"], std::to_string(6u * 6u * kSteps * kEnvs));
  EXPECT_EQ(kv["selected_env_steps"], std::to_string(selected));
  EXPECT_EQ(kv["env_steps_per_iteration"], std::to_string(6 * kSteps * kEnvs));
  EXPECT_EQ(std::stod(kv["wall_seconds"]), 12.5);
  EXPECT_EQ(kv["stages"], "3");
  EXPECT_EQ(kv["archive_size"], std::to_string(run.evolution().archive().size()));
  EXPECT_EQ(kv["failed_tasks"], "0");
  EXPECT_EQ(kv["lost_learners"], "2");
  const pgmorl::Front af = run.evolution().archive().objectives();
  const double hv = pgmorl::hypervolumeBruteForce(af);
  EXPECT_NEAR(std::stod(kv["hypervolume"]), hv, 1e-9 * (1.0 + hv));
  double sp = 0.0;  // sorted per objective, squared gaps over N - 1
  for (int k = 0; k < 2 && af.size() > 1; ++k) {
    std::vector<double> col;
    for (const auto& f : af) col.push_back(f[k]);
    std::sort(col.begin(), col.end());
    for (std::size_t i = 1; i < col.size(); ++i) sp += (col[i] - col[i - 1]) * (col[i] - col[i - 1]);
  }
  if (af.size() > 1) sp /= static_cast<double>(af.size() - 1);
  EXPECT_NEAR(std::stod(kv["sparsity"]), sp, 1e-9 * (1.0 + sp));
  EXPECT_THROW(writeRunSummary("/proc/pgmorl_no/run_summary.txt", run, {}), std::runtime_error);

  // the pick archive lists the archive in order with the stored weights and states
  std::vector<pgmorl::PolicyState> states;
  const pgmorl::Manifest pm = run.pickArchive(&states);
  ASSERT_EQ(pm.entries.size(), run.evolution().archive().size());
  ASSERT_EQ(states.size(), pm.entries.size());
  for (std::size_t i = 0; i < pm.entries.size(); ++i) {
    EXPECT_EQ(pm.entries[i].policy_id, run.evolution().archive().entries()[i].id);
    EXPECT_EQ(pm.entries[i].weight, run.policy(pm.entries[i].policy_id).weight);
    EXPECT_EQ(states[i].actor, run.policy(pm.entries[i].policy_id).state.actor);
  }
}

TEST(Run, FailedTasksAndResultsThatDoNotFit) {
  pgmorl_evolution::Run run(tinySettings());
  std::vector<Task> tasks = run.start(evaluateRoot, 3);
  const auto base = run.reserveIds(tasks);
  std::vector<std::optional<TaskResult>> results;
  for (const Task& t : tasks) results.push_back(train(run, t, 0));
  // one snapshot too few, a NaN objective, another network shape: refused, nothing changed
  auto bad = results;
  bad[1]->objectives.pop_back();
  EXPECT_NE(run.checkResult(tasks[1], *bad[1]).find("returned 1 snapshots"), std::string::npos);
  EXPECT_THROW(run.finishStage(tasks, base, bad), std::invalid_argument);
  bad = results;
  bad[2]->objectives[0][1] = std::nan("");
  EXPECT_NE(run.checkResult(tasks[2], *bad[2]).find("non-finite"), std::string::npos);
  EXPECT_THROW(run.finishStage(tasks, base, bad), std::invalid_argument);
  bad = results;
  bad[0]->states[1] = pgmorl::PolicyState::fresh(pgmorl::NetShape{3, 2, 2, 64}, 1);
  EXPECT_NE(run.checkResult(tasks[0], *bad[0]).find("shape"), std::string::npos);
  EXPECT_THROW(run.finishStage(tasks, base, bad), std::invalid_argument);
  EXPECT_EQ(run.stagesDone(), 0);
  EXPECT_EQ(run.envSteps(), 0u);
  // task 4 failed (no result): counted, its steps are not, its ids stay unused
  const uint64_t lost = results[4]->env_steps;
  uint64_t total = 0;
  for (const auto& r : results) total += r->env_steps;
  results[4].reset();
  const auto next = run.finishStage(tasks, base, results);
  EXPECT_EQ(run.failedTasks(), 1);
  EXPECT_EQ(run.envSteps(), total - lost);
  for (int64_t id = base[4]; id < base[4] + tasks[4].iterations; ++id) EXPECT_FALSE(run.hasPolicy(id));
  expectPrunedExactly(run, next);
  // a checkpoint of another run is refused
  RunSettings other = tinySettings();
  other.evo.seed = 4;
  pgmorl_evolution::Run wrong(other);
  try {
    wrong.resume(run.checkpoint(0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
  // a resumed run recounts the failed task from the stage log
  pgmorl_evolution::Run again(tinySettings());
  again.resume(run.checkpoint(0));
  EXPECT_EQ(again.failedTasks(), 1);
}

// The checkpoint carries every setting and the code version; a resume with a setting changed (one the
// identity does not hold, e.g. the learner's lr) or by other code is refused naming it, through a
// saved and reloaded file too.
TEST(Run, ResumeRequiresTheSameSettingsAndCode) {
  using Settings = std::vector<std::pair<std::string, std::string>>;
  const Settings started = {{"seed", "3"}, {"learner/lr", "0.00029999999999999997"}, {"learner/gamma", "0.995"}};
  pgmorl_evolution::Run run(tinySettings());
  run.recordSettings(started, "abc123");
  std::vector<Task> tasks = run.start(evaluateRoot, 3);
  const auto base = run.reserveIds(tasks);
  std::vector<std::optional<TaskResult>> results;
  for (const Task& t : tasks) results.push_back(train(run, t, 0));
  run.finishStage(tasks, base, results);
  const std::string path = ::testing::TempDir() + "/settings_checkpoint.bin";
  pgmorl_evolution::saveCheckpoint(run.checkpoint(0), path);
  const Checkpoint c = pgmorl_evolution::loadCheckpoint(path);
  EXPECT_EQ(c.code_version, "abc123");
  Settings sorted = started;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(c.settings, sorted);

  Settings changed = started;
  changed[1].second = "0.0001";
  pgmorl_evolution::Run other_lr(tinySettings());
  other_lr.recordSettings(changed, "abc123");
  try {
    other_lr.resume(c);
    ADD_FAILURE() << "a resume with another lr was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("learner/lr: checkpoint 0.00029999999999999997, this run 0.0001"),
              std::string::npos)
        << e.what();
  }
  Settings more = started;
  more.emplace_back("learner/new_key", "1");
  pgmorl_evolution::Run extra(tinySettings());
  extra.recordSettings(more, "abc123");
  try {
    extra.resume(c);
    ADD_FAILURE() << "a resume with an added setting was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("learner/new_key: checkpoint (absent), this run 1"), std::string::npos)
        << e.what();
  }
  pgmorl_evolution::Run other_code(tinySettings());
  other_code.recordSettings(started, "def456");
  try {
    other_code.resume(c);
    ADD_FAILURE() << "a resume by other code was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("started by code version abc123, this is def456"), std::string::npos)
        << e.what();
  }
  pgmorl_evolution::Run allowed(tinySettings());
  allowed.recordSettings(started, "def456", true);
  EXPECT_EQ(allowed.resume(c).size(), run.evolution().tasks().size());
  EXPECT_NE(allowed.resumeNote().find("abc123"), std::string::npos) << allowed.resumeNote();
  pgmorl_evolution::Run same(tinySettings());
  same.recordSettings(started, "abc123");
  same.resume(c);
  EXPECT_EQ(same.resumeNote(), "");
  EXPECT_EQ(same.evolution().archive().ids(), run.evolution().archive().ids());
}

// The roots as evaluation tasks (0 iterations) evaluated by the real learner's evaluate(), as a
// learner_node does for such a goal: the same policies, ids and objectives bit for bit as the
// in-process start, hence the same warm-up tasks.
TEST(Run, RootsEvaluatedAsTasksEqualTheInProcessStart) {
  pgmorl_evolution::Run direct(tinySettings());
  const std::vector<Task> expected = direct.start(evaluateRoot, 3);

  pgmorl_evolution::Run run(tinySettings());
  const std::vector<Task> roots = run.rootTasks(3);
  const auto grid = pgmorl::simplexWeightGrid(2, run.settings().evo.delta_weight, run.settings().evo.min_weight,
                                              run.settings().evo.max_weight);
  ASSERT_EQ(roots.size(), grid.size());
  std::vector<std::optional<TaskResult>> results;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    EXPECT_EQ(roots[k].index, static_cast<int>(k));
    EXPECT_EQ(roots[k].parent_policy, static_cast<int64_t>(k));
    EXPECT_EQ(roots[k].iterations, 0);
    EXPECT_EQ(roots[k].weight, grid[k]);
    EXPECT_TRUE(run.policy(roots[k].parent_policy).state == pgmorl::PolicyState::fresh(run.settings().shape, 3 * 1000003ULL + k));
    pgmorl_learner::MopgConfig cfg;
    cfg.total_iterations = run.settings().evo.schedule.total_iters;
    cfg.steps_per_env = kSteps;
    cfg.num_envs = kEnvs;
    cfg.eval_episodes = 1;
    pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(kProblem, kEnvs, 3);
    pgmorl_learner::MopgLearner learner(cfg, run.policy(roots[k].parent_policy).state, roots[k].weight, 3,
                                        sim.rollout, sim.evaluate);
    TaskResult r;
    r.objectives.push_back(learner.evaluate().mean_objectives);
    r.states.push_back(learner.state());
    EXPECT_EQ(run.checkResult(roots[k], r), "");
    results.push_back(std::move(r));
  }
  // a missing evaluation or one that does not fit is refused, naming the root
  {
    pgmorl_evolution::Run other(tinySettings());
    const auto other_roots = other.rootTasks(3);
    auto missing = results;
    missing[2].reset();
    try {
      other.startFromRoots(other_roots, missing);
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("root 2 could not be evaluated"), std::string::npos) << e.what();
    }
    auto two = results;
    two[1]->objectives.push_back(two[1]->objectives[0]);
    two[1]->states.push_back(two[1]->states[0]);
    EXPECT_NE(other.checkResult(other_roots[1], *two[1]).find("returned 2 snapshots"), std::string::npos);
    EXPECT_THROW(other.startFromRoots(other_roots, two), std::invalid_argument);
    EXPECT_THROW(other.rootTasks(3), std::logic_error);  // roots exist already
  }
  const std::vector<Task> tasks = run.startFromRoots(roots, results);
  ASSERT_EQ(tasks.size(), expected.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    EXPECT_EQ(tasks[t].parent_policy, expected[t].parent_policy);
    EXPECT_EQ(tasks[t].weight, expected[t].weight);
    EXPECT_EQ(tasks[t].iterations, expected[t].iterations);
  }
  const Checkpoint a = run.checkpoint(0), b = direct.checkpoint(0);
  EXPECT_EQ(a.root_ids, b.root_ids);
  ASSERT_EQ(a.root_objectives.size(), b.root_objectives.size());
  for (std::size_t k = 0; k < a.root_objectives.size(); ++k) {
    ASSERT_EQ(a.root_objectives[k].size(), 2u);
    for (int i = 0; i < 2; ++i)  // bit-identical, not merely close
      EXPECT_EQ(std::memcmp(&a.root_objectives[k][i], &b.root_objectives[k][i], sizeof(double)), 0) << k;
  }
  EXPECT_EQ(run.selectedEnvSteps(), direct.selectedEnvSteps());
}


// Gap filling after the last stage (schedule.gap_fill_iters > 0), on a real tiny run: the blends are
// the largest front gaps first (the gaps recomputed here by hand: neighbours along the first
// objective, |dg1 - dg2| / sqrt(2) in objectives normalised over the archive), each the centre blend
// of its two corners bit for bit, with their mean weight; no more than the budget left covers at one
// full-length episode each; the archive afterwards is the brute-force Pareto set of the archive
// before and the evaluated blends; every evaluation step counts and the budget is never exceeded.
TEST(Run, GapFillingBlendsTheLargestGapsFirstWithinTheBudgetLeft) {
  RunSettings settings = tinySettings();
  // T_total 8: warm-up 2, 2 iterations left for gap filling, the generations get the other 4
  settings.evo.schedule = makeSchedule(8.0 * kSteps * kEnvs, kSteps, kEnvs, 2, 2, 1, 2);
  ASSERT_EQ(settings.evo.schedule.generation_lengths, (std::vector<int>{2, 2}));
  settings.eval_episodes = 1;
  pgmorl_evolution::Run run(settings);
  std::vector<Task> tasks = run.start(evaluateRoot, 3);
  EXPECT_TRUE(run.gapFillTasks(6).empty());  // not before the last stage
  trainToTheEnd(run, tasks);
  const uint64_t budget = run.budgetEnvSteps();
  ASSERT_EQ(budget, 6u * kSteps * kEnvs * 8);
  // the generations selected at most 6 tasks of 2 iterations each: at least 2 iterations per task are left
  ASSERT_EQ(run.envSteps(), run.selectedEnvSteps());
  ASSERT_LE(run.envSteps(), 6u * kSteps * kEnvs * 6);
  const uint64_t horizon = static_cast<uint64_t>(settings.horizon);
  const uint64_t evaluations = (budget - run.envSteps()) / horizon;  // >= 1536 / 500 = 3
  ASSERT_GE(evaluations, 3u);
  ASSERT_GE(run.evolution().archive().size(), 3u);

  uint64_t evaluated_total = 0;
  int rounds = 0;
  std::set<std::pair<int64_t, int64_t>> tried;
  for (int round = 0;; ++round) {
    ASSERT_LT(round, 100);
    // the gaps by hand, on the archive as it stands
    auto entries = run.evolution().archive().entries();
    std::sort(entries.begin(), entries.end(),
              [](const pgmorl::ArchiveEntry& a, const pgmorl::ArchiveEntry& b) { return a.objectives[0] < b.objectives[0]; });
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const auto& e : entries)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], e.objectives[k]), hi[k] = std::max(hi[k], e.objectives[k]);
    std::vector<std::pair<double, std::pair<int64_t, int64_t>>> gaps;
    for (std::size_t i = 0; i + 1 < entries.size(); ++i) {
      double d[2];
      for (int k = 0; k < 2; ++k) {
        const double span = hi[k] > lo[k] ? hi[k] - lo[k] : 1.0;
        d[k] = (entries[i + 1].objectives[k] - entries[i].objectives[k]) / span;
      }
      gaps.push_back({std::abs(d[0] - d[1]) / std::sqrt(2.0),
                      {std::min(entries[i].id, entries[i + 1].id), std::max(entries[i].id, entries[i + 1].id)}});
    }
    std::sort(gaps.begin(), gaps.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

    const pgmorl::Front archive_before = run.evolution().archive().objectives();
    const std::vector<int64_t> ids_before = run.evolution().archive().ids();
    const uint64_t steps_before = run.envSteps();
    std::size_t untried = 0;
    for (const auto& g : gaps) untried += tried.count(g.second) == 0 && g.first > 0;
    const std::vector<Task> fill = run.gapFillTasks(2);
    // two blends (max_tasks) a round, fewer once the budget left or the untried gaps run short
    const std::size_t expected = std::min<std::size_t>({2, evaluations - evaluated_total, untried});
    ASSERT_EQ(fill.size(), expected) << "round " << round;
    if (fill.empty()) break;
    ++rounds;
    std::vector<std::optional<TaskResult>> results;
    pgmorl::Front offered;
    std::vector<int64_t> offered_ids;
    for (std::size_t t = 0; t < fill.size(); ++t) {
      EXPECT_EQ(fill[t].iterations, 0);
      EXPECT_EQ(fill[t].index, static_cast<int>(t));
      // the largest gap of the archive as it stands that no earlier blend was made of
      std::size_t g = 0;
      while (g < gaps.size() && tried.count(gaps[g].second)) ++g;
      ASSERT_LT(g, gaps.size());
      const auto pair = gaps[g].second;
      tried.insert(pair);
      const StoredPolicy& a = run.policy(pair.first);
      const StoredPolicy& b = run.policy(pair.second);
      const StoredPolicy& blend = run.policy(fill[t].parent_policy);
      EXPECT_TRUE(blend.state == pgmorl::analysis::blendPolicies({&a.state, &b.state}, {0.5, 0.5}))
          << "round " << round << " task " << t << " is not the centre blend of gap " << pair.first << "-"
          << pair.second;
      for (int k = 0; k < 2; ++k) EXPECT_NEAR(blend.weight[k], 0.5 * (a.weight[k] + b.weight[k]), 1e-12);
      EXPECT_EQ(blend.generation, static_cast<uint32_t>(run.stagesDone()));
      const pgmorl_sim::EvalResult ev = pgmorl_sim::evaluate(blend.state, kProblem, 1, 3);
      TaskResult r;
      r.objectives.push_back(ev.mean_objectives);
      r.states.push_back(blend.state);
      for (uint32_t len : ev.episode_lengths) r.eval_steps += len;
      EXPECT_EQ(r.eval_steps, horizon);  // Swimmer never ends an episode early
      offered.push_back(ev.mean_objectives);
      offered_ids.push_back(fill[t].parent_policy);
      results.push_back(std::move(r));
    }
    if (round == 0) {
      // a result that does not fit is refused and changes nothing
      auto bad = results;
      bad[1]->objectives[0].push_back(1.0);
      EXPECT_THROW(run.finishGapFill(fill, bad), std::invalid_argument);
      // so is one that reports no evaluation steps (it would cost the budget nothing), or more than its
      // episodes can take
      for (uint64_t steps : {uint64_t{0}, horizon + 1}) {
        auto uncounted = results;
        uncounted[0]->eval_steps = steps;
        EXPECT_NE(run.checkGapFillResult(fill[0], *uncounted[0]).find("evaluation steps"), std::string::npos);
        EXPECT_EQ(run.checkResult(fill[0], *uncounted[0]), "");  // a plain evaluation does not count them
        EXPECT_THROW(run.finishGapFill(fill, uncounted), std::invalid_argument);
      }
      EXPECT_EQ(run.envSteps(), steps_before);
      EXPECT_EQ(run.evolution().archive().ids(), ids_before);
    }
    run.finishGapFill(fill, results);
    evaluated_total += fill.size();
    EXPECT_EQ(run.envSteps(), steps_before + fill.size() * horizon);
    EXPECT_LE(run.envSteps(), budget);
    // brute force: the non-dominated points (all objectives >= 0) of before + offered
    pgmorl::Front all = archive_before;
    std::vector<int64_t> all_ids = ids_before;
    all.insert(all.end(), offered.begin(), offered.end());
    all_ids.insert(all_ids.end(), offered_ids.begin(), offered_ids.end());
    std::set<int64_t> want;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i][0] < 0 || all[i][1] < 0) continue;
      bool dominated = false;
      for (std::size_t j = 0; j < all.size() && !dominated; ++j)
        dominated = j != i && all[j][0] >= all[i][0] && all[j][1] >= all[i][1] &&
                    (all[j][0] > all[i][0] || all[j][1] > all[i][1]);
      if (!dominated) want.insert(all_ids[i]);
    }
    const std::vector<int64_t> got_ids = run.evolution().archive().ids();
    EXPECT_EQ(std::set<int64_t>(got_ids.begin(), got_ids.end()), want) << "round " << round;
    for (int64_t id : offered_ids) EXPECT_EQ(run.hasPolicy(id), want.count(id) == 1) << id;
  }
  EXPECT_EQ(evaluated_total, evaluations);  // Swimmer's archive has more gaps than the budget left covers
  EXPECT_EQ(static_cast<uint64_t>(run.gapFill().candidates), evaluated_total);
  EXPECT_EQ(run.gapFill().rounds, rounds);
  EXPECT_EQ(run.gapFill().env_steps, evaluated_total * horizon);
  EXPECT_GT(budget - run.envSteps(), 0u);
  EXPECT_LT(budget - run.envSteps(), horizon);

  // a run without gap filling never blends
  pgmorl_evolution::Run plain(tinySettings());
  trainToTheEnd(plain, plain.start(evaluateRoot, 3));
  EXPECT_TRUE(plain.gapFillTasks(6).empty());
}

// Gap filling with three objectives on a real tiny MO-Hopper-v3 run (whose episodes end when the
// hopper falls, so the steps are counted as they come): the blends are centroid blends of three archive members (found by
// brute force over every triple), a round never asks more evaluations than the budget left covers at
// full episode length, the env steps grow by the episodes' actual lengths, the archive after each
// round is the brute-force Pareto set, and blending stops only when the budget or the untried
// triangles run out.
TEST(Run, GapFillingWithThreeObjectivesCountsTheStepsEpisodesTake) {
  const char* problem = "MO-Hopper-v3";
  const auto& info = pgmorl_sim::problemInfo(problem);
  constexpr int kHopperSteps = 512;  // policies that differ enough to leave several archive points
  RunSettings st = settingsOf(problem, "hopper_v3.yaml", kHopperSteps);
  st.evo.selection_threads = 1;
  st.evo.schedule = makeSchedule(6.0 * kHopperSteps * kEnvs, kHopperSteps, kEnvs, 3, 1, 1, 2);  // warm-up 3, 1 generation, 2 left
  st.eval_episodes = 1;
  pgmorl_evolution::Run run(st);
  const auto eval = [&](const pgmorl::PolicyState& p) { return pgmorl_sim::evaluate(p, problem, 1, 3); };
  trainToTheEnd(run, run.start([&](const pgmorl::PolicyState& p) { return eval(p).mean_objectives; }, 3));
  const uint64_t budget = run.budgetEnvSteps(), horizon = static_cast<uint64_t>(info.horizon);
  ASSERT_GE(run.evolution().archive().size(), 4u) << "too few archive points for triangles";
  int rounds = 0;
  for (;; ++rounds) {
    ASSERT_LT(rounds, 1000);
    const uint64_t left = budget - run.envSteps();
    const auto entries = run.evolution().archive().entries();
    const std::vector<Task> fill = run.gapFillTasks(4);
    EXPECT_LE(fill.size() * horizon, left);
    if (fill.empty()) break;
    std::vector<std::optional<TaskResult>> results;
    pgmorl::Front all = run.evolution().archive().objectives();
    std::vector<int64_t> all_ids = run.evolution().archive().ids();
    uint64_t steps = 0;
    for (const Task& t : fill) {
      const pgmorl::PolicyState& blend = run.policy(t.parent_policy).state;
      if (rounds == 0) {
        bool found = false;  // the centroid of some three archive members
        for (std::size_t a = 0; a < entries.size() && !found; ++a)
          for (std::size_t b = a + 1; b < entries.size() && !found; ++b)
            for (std::size_t c = b + 1; c < entries.size() && !found; ++c)
            {
              // corners in ascending id order, as the run blends them (float sums depend on the order)
              std::vector<int64_t> tri = {entries[a].id, entries[b].id, entries[c].id};
              std::sort(tri.begin(), tri.end());
              found = blend == pgmorl::analysis::blendPolicies(
                                   {&run.policy(tri[0]).state, &run.policy(tri[1]).state, &run.policy(tri[2]).state},
                                   {1.0 / 3, 1.0 / 3, 1.0 / 3});
            }
        EXPECT_TRUE(found) << "blend " << t.parent_policy << " is no centroid of three archive members";
      }
      const pgmorl_sim::EvalResult ev = eval(blend);
      TaskResult r;
      r.objectives.push_back(ev.mean_objectives);
      r.states.push_back(blend);
      for (uint32_t len : ev.episode_lengths) r.eval_steps += len;
      EXPECT_LE(r.eval_steps, horizon);
      steps += r.eval_steps;
      all.push_back(ev.mean_objectives);
      all_ids.push_back(t.parent_policy);
      results.push_back(std::move(r));
    }
    const uint64_t before = run.envSteps();
    run.finishGapFill(fill, results);
    EXPECT_EQ(run.envSteps(), before + steps);
    std::set<int64_t> want;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (std::any_of(all[i].begin(), all[i].end(), [](double v) { return v < 0; })) continue;
      bool dominated = false;
      for (std::size_t j = 0; j < all.size() && !dominated; ++j) {
        bool ge = true, gt = false;
        for (int k = 0; k < 3; ++k) ge = ge && all[j][k] >= all[i][k], gt = gt || all[j][k] > all[i][k];
        dominated = j != i && ge && gt;
      }
      if (!dominated) want.insert(all_ids[i]);
    }
    const auto ids = run.evolution().archive().ids();
    EXPECT_EQ(std::set<int64_t>(ids.begin(), ids.end()), want) << "round " << rounds;
  }
  EXPECT_GT(rounds, 0);
  EXPECT_LE(run.envSteps(), budget);
  EXPECT_EQ(run.gapFill().rounds, rounds);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
