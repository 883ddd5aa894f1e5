// One run from its settings to its last file, stage by stage (run_loop.h).
#include "pgmorl_evolution/run_loop.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "pgmorl_evolution/checkpoint.h"

namespace pgmorl_evolution {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  va_list a;
  va_start(a, fmt);
  va_list b;
  va_copy(b, a);
  const int n = std::vsnprintf(nullptr, 0, fmt, a);
  va_end(a);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, b);
  va_end(b);
  return s;
}

}  // namespace

pgmorl_learner::LearnerTask learnerTask(const Run& run, const NodeParams& p, const Task& t, uint32_t stage,
                                        int offset) {
  pgmorl_learner::LearnerTask task;
  task.task_id = (static_cast<uint64_t>(stage) << 32) | static_cast<uint32_t>(t.index);
  task.policy = run.policy(t.parent_policy).state;
  task.weight = t.weight;
  task.iterations = static_cast<uint32_t>(t.iterations);
  task.global_iteration_offset = static_cast<uint32_t>(offset);
  task.seed = p.seed;
  for (int i = 1; i <= t.iterations; ++i) task.snapshot_iterations.push_back(static_cast<uint32_t>(i));
  task.feedback_policy = false;
  task.config = stage == 0 && p.warmup_learner ? *p.warmup_learner : p.learner;
  // the learning rate decays over a lineage's iterations (T_total unless the warm-up has several starts)
  task.config.total_iterations = p.evo.schedule.lineageIters();
  task.problem = p.problem;
  return task;
}

PoolSettings poolSettings(const NodeParams& p) {
  PoolSettings ps;
  ps.task_attempts = p.task_attempts;
  ps.learner_failures = p.learner_failures;
  ps.hang_factor = p.hang_factor;
  ps.hang_floor = p.hang_floor;
  ps.heartbeat_timeout = p.heartbeat_timeout;
  ps.lost_timeout = p.lost_timeout;
  ps.server_timeout = p.server_timeout;
  return ps;
}

RunLoop::RunLoop(NodeParams params, RunLoopObserver observer, std::string name)
    : p_(std::move(params)), obs_(std::move(observer)), name_(std::move(name)), run_(runSettings(p_)) {
  checkpoint_path_ = checkpointPath(p_.output_dir);
}

void RunLoop::log(RunLoopObserver::Level level, const std::string& line) const {
  if (obs_.log) obs_.log(level, name_ + ": " + line);
}

double RunLoop::elapsedSeconds() const { return secondsSince(t_start_); }

pgmorl_learner::LearnerTask RunLoop::goal(const Task& t) const {
  return learnerTask(run_, p_, t, goal_stage_, goal_offset_);
}

void RunLoop::record(RunRecord r) {
  run_.recordSettings(r.settings, r.code_version, r.allow_other_code);
  record_ = std::move(r);
}

void RunLoop::open() {
  std::optional<Checkpoint> c;
  try {
    c = openRunDir(p_.output_dir, p_.resume, p_.overwrite);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name_ + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(name_ + ": " + e.what());
  }
  if (!c) return;
  try {
    tasks_ = run_.resume(*c);  // checks the identity, then replays and verifies
  } catch (const std::exception& e) {
    throw std::invalid_argument(name_ + ": checkpoint " + checkpoint_path_ + ": " + e.what() +
                                "; nothing was changed");
  }
  resumed_ = true;
  resumed_elapsed_ = c->elapsed_seconds;
  if (!run_.resumeNote().empty()) log(RunLoopObserver::Level::kWarn, "resume: " + run_.resumeNote());
}

void RunLoop::lockOutput() {
  try {
    makeDirs(p_.output_dir);
    lock_.emplace(p_.output_dir);
    // what made the folder, written once the folder is this run's
    if (record_) recordProvenance(p_.output_dir, record_->config_yaml, resumed_);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(name_ + ": " + e.what());
  }
}

void RunLoop::start(LearnerPool& pool) {
  using L = RunLoopObserver::Level;
  pool_ = &pool;
  pool_->onEvent([this](const PoolEvent& e) { logPoolEvent(e); });
  t_start_ = Clock::now();
  const auto& sched = p_.evo.schedule;
  const std::string starts = sched.warmup_starts > 1 ? format(" x %d starts", sched.warmup_starts) : std::string();
  log(L::kInfo, format("%s, %s, seed %lu, profile %s: %d tasks, T_total %d iterations (warm-up %d%s, %d "
                       "generations of %d), %d x %d env steps per iteration, budget %lu env steps, %zu learner(s), "
                       "output %s",
                       p_.problem.c_str(), p_.algorithm_name.c_str(), static_cast<unsigned long>(p_.seed),
                       p_.profile.c_str(), p_.evo.num_tasks, sched.total_iters, sched.warmup_iters, starts.c_str(),
                       sched.numGenerations(), sched.update_iter, p_.learner.steps_per_env, p_.learner.num_envs,
                       static_cast<unsigned long>(run_.budgetEnvSteps()), pool_->size(), p_.output_dir.c_str()));
  started_ = true;
  if (resumed_) {
    // everything was rebuilt by open(); counters continue
    t_start_ -= std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(resumed_elapsed_));
    stage_ = static_cast<uint32_t>(run_.stagesDone());
    log(L::kInfo, format("resumed from %s after stage %u (%d iterations done, %zu archive points, %lu env "
                         "steps, %zu policy states)",
                         checkpoint_path_.c_str(), stage_ - 1, run_.evolution().iterationsDone(),
                         run_.evolution().archive().size(), static_cast<unsigned long>(run_.envSteps()),
                         run_.numPolicies()));
    if (stage_ > 0) report(stage_ - 1, 0.0, 0.0, 0);
    return;
  }
  if (p_.overwrite && std::ifstream(checkpoint_path_).good())
    log(L::kWarn, "overwrite:=true: the earlier run's checkpoint " + checkpoint_path_ + " will be replaced");
  std::remove(runSummaryPath(p_.output_dir).c_str());      // this run is not finished
  std::remove((p_.output_dir + "/timing.csv").c_str());  // nor timed
  // warm-up roots: one fresh policy per grid weight (graph roots only), evaluated by the learners as
  // every snapshot is (tasks of 0 iterations)
  const std::vector<Task> roots = run_.rootTasks(p_.seed);
  const double t_roots = secondsSince(t_start_);
  auto evaluations = runStage(roots, 0, 0);
  StageTiming timing = stageTiming(-1, t_roots, secondsSince(t_start_) - t_roots, evaluations);
  const auto t_end = Clock::now();
  try {
    tasks_ = run_.startFromRoots(roots, evaluations);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(name_ + ": " + e.what());
  }
  timing.selection = timing.end = secondsSince(t_end);
  writeTiming(timing);
  log(L::kInfo, format("%zu warm-up roots evaluated by the learners", roots.size()));
}

bool RunLoop::step() {
  using L = RunLoopObserver::Level;
  if (!started_) throw std::logic_error(name_ + ": RunLoop::step before start");
  if (tasks_.empty()) return false;
  const uint32_t stage = stage_;
  const int offset = run_.evolution().iterationsDone();
  const auto t_rl = Clock::now();
  const double t_stage = secondsSince(t_start_);
  const std::vector<int64_t> base = run_.reserveIds(tasks_);
  auto results = runStage(tasks_, stage, offset);
  const double rl_s = secondsSince(t_rl);
  StageTiming timing = stageTiming(static_cast<int>(stage), t_stage, rl_s, results);
  const auto t_sel = Clock::now();
  const std::size_t ran = tasks_.size();
  tasks_ = run_.finishStage(tasks_, base, std::move(results));
  const double sel_s = secondsSince(t_sel);
  for (const auto& n : run_.evolution().notes()) log(L::kDebug, n);
  const auto t_ck = Clock::now();
  writeStageFiles(p_.output_dir, run_.evolution());
  saveCheckpoint(run_.checkpoint(secondsSince(t_start_)), checkpoint_path_);
  timing.checkpoint = secondsSince(t_ck);
  log(L::kDebug, format("stage files and checkpoint of stage %u written in %.3f s", stage, timing.checkpoint));
  report(stage, rl_s, sel_s, static_cast<uint32_t>(ran));
  timing.selection = sel_s;
  timing.end = secondsSince(t_sel);
  writeTiming(timing);
  ++stage_;
  return true;
}

void RunLoop::finish() {
  using L = RunLoopObserver::Level;
  if (!done())
    throw std::logic_error(name_ + ": RunLoop::finish before the last stage (stage " + std::to_string(stage_) + ")");
  if (p_.evo.schedule.gap_fill_iters > 0) fillGaps();
  const std::string policies = p_.output_dir + "/policies";
  run_.savePolicies(policies);
  try {
    writeRunSummary(runSummaryPath(p_.output_dir), run_,
                    {p_.profile, secondsSince(t_start_), pool_ ? pool_->lostLearners() : 0});
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(name_ + ": " + e.what());
  }
  log(L::kInfo, format("finished in %.1f s: %zu archive points, HV %.6g, %lu env steps, %d failed task(s); "
                       "output in %s (archive policies and manifest.csv in %s, summary %s)",
                       secondsSince(t_start_), run_.evolution().archive().size(), last_hv_,
                       static_cast<unsigned long>(run_.envSteps()), run_.failedTasks(), p_.output_dir.c_str(),
                       policies.c_str(), runSummaryPath(p_.output_dir).c_str()));
}

void RunLoop::fillGaps() {
  using L = RunLoopObserver::Level;
  const auto t0 = Clock::now();
  const uint64_t left = run_.budgetEnvSteps() - std::min(run_.budgetEnvSteps(), run_.envSteps());
  log(L::kInfo, format("gap filling: %lu env steps of the budget left for evaluating blends of neighbouring "
                       "archive points",
                       static_cast<unsigned long>(left)));
  // rounds of num_tasks evaluations, each round's blends chosen on the archive the last one left;
  // their goals are numbered as stages after the last
  uint32_t round_stage = stage_;
  for (;;) {
    if (obs_.keep_going && !obs_.keep_going())
      throw std::runtime_error(name_ + ": shut down during gap filling (stage " + std::to_string(round_stage) + ")");
    std::vector<Task> tasks = run_.gapFillTasks(std::max(1, p_.evo.num_tasks));
    if (tasks.empty()) break;
    const double t_round = secondsSince(t_start_);
    auto results = runStage(tasks, round_stage, run_.evolution().iterationsDone());
    StageTiming timing = stageTiming(static_cast<int>(round_stage), t_round, secondsSince(t_start_) - t_round, results);
    const auto t_sel = Clock::now();
    try {
      run_.finishGapFill(tasks, std::move(results));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(name_ + ": " + e.what());
    }
    timing.selection = timing.end = secondsSince(t_sel);
    writeTiming(timing);
    ++round_stage;
  }
  const Run::GapFillCounts& g = run_.gapFill();
  writeGapFillFiles(p_.output_dir, run_);
  log(L::kInfo, format("gap filling done in %.1f s: %d blends in %d rounds, %d of them in the archive at their "
                       "round's end, %lu env steps",
                       secondsSince(t0), g.candidates, g.rounds, g.admitted, static_cast<unsigned long>(g.env_steps)));
  report(stage_, secondsSince(t0), 0.0, static_cast<uint32_t>(g.candidates));
}

void RunLoop::runAll(LearnerPool& pool) {
  open();
  lockOutput();
  start(pool);
  const auto going = [this] { return !obs_.keep_going || obs_.keep_going(); };
  while (!done() && going()) step();
  if (!going())
    throw std::runtime_error(name_ + ": shut down before the run finished (stage " + std::to_string(stage_) + ")");
  finish();
}

std::vector<std::optional<TaskResult>> RunLoop::runStage(const std::vector<Task>& tasks, uint32_t stage,
                                                         int offset) {
  using L = RunLoopObserver::Level;
  goal_stage_ = stage;
  goal_offset_ = offset;
  // progress inside the stage: a line per accepted result (a long warm-up would say nothing for its
  // whole length otherwise)
  const auto t0 = Clock::now();
  const uint64_t steps_before = run_.envSteps();
  uint64_t stage_steps = 0;
  std::size_t finished = 0;
  const std::size_t n = tasks.size();
  const bool evaluations = !tasks.empty() && tasks[0].iterations == 0;
  const bool gap_fill = evaluations && stage > 0;  // the roots are stage 0's evaluations
  const std::string what = !evaluations ? std::string("task")
                           : stage == 0 && offset == 0 ? std::string("root evaluation")
                                                       : std::string("gap-filling evaluation");
  try {
    return pool_->runStage(
        tasks, stage,
        [&](const Task& t, const TaskResult& r) {
          std::string why = gap_fill ? run_.checkGapFillResult(t, r) : run_.checkResult(t, r);
          if (!why.empty()) return name_ + ": " + why;
          ++finished;
          stage_steps += r.env_steps;
          const double s = secondsSince(t0);
          const double eta = s / static_cast<double>(finished) * static_cast<double>(n - finished);
          // gap filling evaluates hundreds of blends in a few seconds: a line each is for debugging only
          log(gap_fill ? L::kDebug : L::kInfo,
              format("stage %u: %s %d done (%zu of %zu), env steps %lu/%lu, stage %.0f s, ETA of the "
                               "stage %.0f s",
                               stage, what.c_str(), t.index, finished, n,
                               static_cast<unsigned long>(steps_before + stage_steps),
                               static_cast<unsigned long>(run_.budgetEnvSteps()), s, eta));
          return std::string();
        },
        [this] { return !obs_.keep_going || obs_.keep_going(); });
  } catch (const std::runtime_error& e) {
    if (obs_.keep_going && !obs_.keep_going())
      throw std::runtime_error(name_ + ": shut down during stage " + std::to_string(stage));
    throw std::runtime_error(name_ + ": " + e.what());
  }
}

StageTiming RunLoop::stageTiming(int stage, double start, double seconds,
                                 const std::vector<std::optional<TaskResult>>& results) const {
  StageTiming s;
  s.stage = stage;
  s.start = start;
  s.seconds = seconds;
  const std::vector<TaskRecord>& rec = pool_->lastStage();
  for (std::size_t t = 0; t < results.size() && t < rec.size(); ++t) {
    StageTiming::TaskRow r;
    r.task = static_cast<int>(t);
    r.learner = rec[t].finished_by;
    r.sent_at = rec[t].sent_at;
    r.returned_at = rec[t].returned_at;
    if (results[t]) {
      r.env_steps = results[t]->env_steps;
      r.t = results[t]->timing;
    }
    s.tasks.push_back(std::move(r));
  }
  return s;
}

void RunLoop::writeTiming(const StageTiming& s) {
  // timing.csv is a record for the user, not part of the run: a failure to write it is reported
  // (once), not fatal
  try {
    appendStageTiming(p_.output_dir + "/timing.csv", s);
  } catch (const std::exception& e) {
    if (!timing_warned_) log(RunLoopObserver::Level::kWarn, e.what());
    timing_warned_ = true;
  }
}

void RunLoop::report(uint32_t stage, double rl_s, double sel_s, uint32_t num_tasks) {
  using L = RunLoopObserver::Level;
  StageReport r;
  r.stage = stage;
  r.rl_seconds = rl_s;
  r.selection_seconds = sel_s;
  r.num_tasks = num_tasks;
  r.archive = archiveReport(run_, stage);
  last_hv_ = r.archive.hypervolume;
  r.elapsed_seconds = secondsSince(t_start_);
  // by env steps: a warm-up with several starts takes more of the budget than its iterations say
  const double done = static_cast<double>(run_.envSteps()), total = static_cast<double>(run_.budgetEnvSteps());
  r.eta_seconds = done > 0 ? r.elapsed_seconds / done * std::max(0.0, total - done) : 0.0;
  if (obs_.stage) obs_.stage(run_, r);
  const char* kind = stage == 0 ? " (warm-up)"
                     : static_cast<int>(stage) > p_.evo.schedule.numGenerations() ? " (gap filling)"
                                                                                 : "";
  log(L::kInfo, format("generation %u/%d%s | env steps %lu/%lu | archive %zu | HV %.6g | sparsity %.6g | "
                       "elapsed %.0f s | ETA %.0f s (RL %.1f s, selection %.2f s)",
                       stage, p_.evo.schedule.numGenerations(), kind,
                       static_cast<unsigned long>(run_.envSteps()), static_cast<unsigned long>(run_.budgetEnvSteps()),
                       run_.evolution().archive().size(), r.archive.hypervolume, r.archive.sparsity,
                       r.elapsed_seconds, r.eta_seconds, rl_s, sel_s));
  // The archive keeps only policies whose objectives all exceed the hypervolume's reference point,
  // the origin (the paper's rule): a problem whose returns are negative ends with nothing, so say why.
  if (run_.evolution().archive().size() == 0)
    log(L::kWarn,
        "the archive is empty: no policy has every objective above 0, the reference point of the archive and "
        "the hypervolume. A problem whose episode returns can be negative needs a constant term per step that "
        "keeps them positive (pgmorl_problems --check shows their ranges)");
}

void RunLoop::logPoolEvent(const PoolEvent& e) const {
  using Kind = PoolEvent::Kind;
  using L = RunLoopObserver::Level;
  switch (e.kind) {
    case Kind::kLost:
      log(L::kWarn, format("learner %s lost (%s); task %d of stage %u goes to another learner", e.learner.c_str(),
                           e.message.c_str(), e.task, e.stage));
      break;
    case Kind::kRetry:
      if (e.counted)
        log(L::kWarn, format("task %d of stage %u failed on learner %s (attempt %d of %d), retrying: %s", e.task,
                             e.stage, e.learner.c_str(), e.attempt, p_.task_attempts, e.message.c_str()));
      else
        log(L::kWarn, format("task %d of stage %u failed on learner %s, which has been failing (not counted against "
                             "the task), retrying: %s",
                             e.task, e.stage, e.learner.c_str(), e.message.c_str()));
      break;
    case Kind::kSetAside:
      log(L::kError, format("learner %s is set aside after %d tasks failed in a row; last: %s", e.learner.c_str(),
                            e.attempt, e.message.c_str()));
      break;
    case Kind::kDropped:
      log(L::kError, format("task %d of stage %u failed %d times, the run goes on without it: %s", e.task, e.stage,
                            e.attempt, e.message.c_str()));
      break;
    case Kind::kJoined:
      log(L::kInfo, format("learner %s joined (%zu learners)", e.learner.c_str(), pool_->size()));
      break;
    case Kind::kLeft:
      if (e.task >= 0)
        log(L::kWarn, format("learner %s left (%zu learners); task %d of stage %u goes to another learner",
                             e.learner.c_str(), pool_->size(), e.task, e.stage));
      else
        log(L::kInfo, format("learner %s left (%zu learners)", e.learner.c_str(), pool_->size()));
      break;
  }
}

}  // namespace pgmorl_evolution
