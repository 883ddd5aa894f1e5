#pragma once
// RunLoop: one PGMORL run (or a baseline) from its checked settings to its last file, ROS-free, in
// steps that a node or a test drives: open() (the run folder; with resume the checkpoint is loaded
// and checked), lockOutput() (the folder created and locked), start() (the roots evaluated by the
// learners, or the resumed run's state), step() (one stage: ids reserved, the tasks run on the
// LearnerPool, the stage finished, its files, checkpoint and timing rows written) until it says
// there is nothing left, and finish() (the archive's policies and the run summary). Whatever the
// owner does per stage (publishing, updating a pick archive) goes through the observer; the log
// lines are handed to it too, already formatted, so that every owner says the same things.
// The goals a learner trains come from learnerTask() (run, task, stage, global iteration offset).
// Not thread-safe: every call comes from one thread, the pool's.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgmorl_evolution/front_report.h"
#include "pgmorl_evolution/learner_pool.h"
#include "pgmorl_evolution/node_params.h"
#include "pgmorl_evolution/output.h"
#include "pgmorl_evolution/provenance.h"
#include "pgmorl_evolution/run.h"
#include "pgmorl_evolution/timing.h"
#include "pgmorl_learner/task.h"

namespace pgmorl_evolution {

// The goal of task `t` of stage `stage` whose first iteration has global index `offset`: the parent's
// whole state, every iteration's snapshot (any snapshot may enter the archive; Run::finishStage keeps
// only the ones still needed), the run's learner settings with T_total, and the problem's name (a
// learner of another problem with the same sizes refuses it). task_id = stage << 32 | task index.
pgmorl_learner::LearnerTask learnerTask(const Run& run, const NodeParams& p, const Task& t, uint32_t stage,
                                        int offset);

// The pool settings of the node's parameters (task_attempts, heartbeat_timeout, lost_timeout,
// server_timeout).
PoolSettings poolSettings(const NodeParams& p);

// What one finished stage looked like, for the observer (the archive as published).
struct StageReport {
  uint32_t stage = 0;          // 0: the warm-up
  double rl_seconds = 0.0;     // the learners' part [s]
  double selection_seconds = 0.0;
  uint32_t num_tasks = 0;      // tasks the stage ran (0 for the stage a resumed run re-announces)
  double elapsed_seconds = 0.0;  // since the run started, earlier sessions included [s]
  double eta_seconds = 0.0;      // estimate of the rest of the run [s]
  FrontReport archive;           // archiveReport(run, stage)
};

struct RunLoopObserver {
  enum class Level { kDebug, kInfo, kWarn, kError };
  // a log line, already prefixed with the loop's name
  std::function<void(Level, const std::string&)> log;
  // after every stage's files and checkpoint (and once after a resume, for the last stage done)
  std::function<void(const Run&, const StageReport&)> stage;
  // false stops the run: the stage in progress throws std::runtime_error ("shut down during stage N")
  std::function<bool()> keep_going;
};

class RunLoop {
 public:
  // `name` prefixes every log line and error message ("evolution_node" for the node). Throws
  // std::invalid_argument as Run does.
  RunLoop(NodeParams params, RunLoopObserver observer, std::string name = "evolution_node");

  // How the run was started (settings, configuration as loaded, code version): recorded in every
  // checkpoint and required of a resume, and written to the run folder (provenance.txt, config.yaml)
  // by lockOutput(). Call before open(); without it a run records nothing of the kind.
  void record(RunRecord r);
  // With resume: loads and checks the checkpoint (nothing else happens yet); without, refuses to
  // replace an earlier run unless overwrite. Throws std::invalid_argument / std::runtime_error naming
  // the file and the problem; nothing is written.
  void open();
  // Creates the run folder and holds its lock until the loop is destroyed (std::runtime_error).
  void lockOutput();
  // Starts the clock and the run on `pool` (which must outlive the loop's use of it; its events are
  // logged from now on): the resumed run re-announces its last stage, a fresh one has its roots
  // evaluated by the learners. Throws std::runtime_error on a failed stage.
  void start(LearnerPool& pool);
  // One stage. false (nothing done) once the run has no tasks left; throws std::runtime_error on a
  // failed stage or I/O error.
  bool step();
  // With gap filling (schedule.gap_fill_iters > 0) first the blends of Run::gapFillTasks, evaluated
  // by the learners round by round (num_tasks per round) until it has none left, and the filled
  // archive written (writeGapFillFiles) and reported as the stage after the last. Then the archive's policies and the run summary;
  // the last log line says where they are. Gap filling is not checkpointed: it depends only on the
  // last stage's state, so a resume after it (or during it) does it again and ends with the same files.
  void finish();
  // open, lockOutput, start, step until done, finish.
  void runAll(LearnerPool& pool);

  const Run& run() const { return run_; }
  const NodeParams& params() const { return p_; }
  const std::string& name() const { return name_; }
  // the goal of `t` in the stage being run (for the learner clients' send())
  pgmorl_learner::LearnerTask goal(const Task& t) const;
  uint32_t nextStage() const { return stage_; }
  bool done() const { return started_ && tasks_.empty(); }
  bool resumed() const { return resumed_; }
  double lastHypervolume() const { return last_hv_; }
  double elapsedSeconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  void log(RunLoopObserver::Level level, const std::string& line) const;
  std::vector<std::optional<TaskResult>> runStage(const std::vector<Task>& tasks, uint32_t stage, int offset);
  StageTiming stageTiming(int stage, double start, double seconds,
                          const std::vector<std::optional<TaskResult>>& results) const;
  void writeTiming(const StageTiming& s);
  void report(uint32_t stage, double rl_s, double sel_s, uint32_t num_tasks);
  void logPoolEvent(const PoolEvent& e) const;
  void fillGaps();

  NodeParams p_;
  RunLoopObserver obs_;
  std::string name_;
  Run run_;
  LearnerPool* pool_ = nullptr;
  std::string checkpoint_path_;
  bool resumed_ = false;          // open() restored run_ from the checkpoint
  double resumed_elapsed_ = 0.0;  // wall time of the run before the resume [s]
  bool started_ = false;
  std::vector<Task> tasks_;       // the next stage's tasks
  uint32_t stage_ = 0;            // the next stage's number
  uint32_t goal_stage_ = 0;       // stage and global iteration offset of the goals being sent
  int goal_offset_ = 0;
  std::optional<OutputDirLock> lock_;
  std::optional<RunRecord> record_;
  double last_hv_ = 0.0;
  bool timing_warned_ = false;
  Clock::time_point t_start_ = Clock::now();
};

}  // namespace pgmorl_evolution
