#pragma once
// A run's output folder: the reference's per-stage text output, so its
// plotting scripts read our runs (<root>/<I>/ with I = cumulative PPO iterations at the end of the
// stage); the folder's lock, the check that a fresh run does not replace another, and the run
// summary that marks a finished run.
#include <optional>
#include <string>

#include "pgmorl_evolution/checkpoint.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

// Writes, for the stage evo has just finished (call right after Evolution::finishStage):
//   ep/objs.txt             archive objectives, one per line, comma-separated, 6 decimals
//   population/objs.txt     population objectives
//   population/optgraph.txt node count; "w1,..;f1,..;parent" per node (weights L2-normalised);
//                           member count; one node id per member
//   elites/elites.txt       objectives of the parents chosen for the NEXT stage
//   elites/weights.txt      their weights (sum 1)
//   elites/predictions.txt  their predicted objectives (PGMORL only)
//   elites/offsprings.txt   objectives of every snapshot of the stage just finished, task by task
// Returns the stage folder. Throws std::runtime_error naming the path on an I/O failure.
std::string writeStageFiles(const std::string& root, const Evolution& evo);

// After gap filling: <root>/<stageEnds().back() + gap_fill_iters>/ep/objs.txt, the filled archive (so
// that learning curves end with it, at the iteration count whose env steps it spent), and
// gap_fill/blends.txt there, every blend's objectives in evaluation order. Returns the folder.
std::string writeGapFillFiles(const std::string& root, const Run& run);

// Creates a folder and its parents. Throws std::runtime_error naming it.
void makeDirs(const std::string& path);

// Holds <dir>/.lock (flock, the holder's pid inside) while it lives, so two runs never share a
// folder (their checkpoints, manifests and temporary files would overwrite each other). The kernel
// drops the lock when the process ends, however it ends. Throws std::runtime_error naming the
// folder and the holder's pid when another open lock holds it (another process, or another
// OutputDirLock of this one).
class OutputDirLock {
 public:
  explicit OutputDirLock(const std::string& dir);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

 private:
  int fd_ = -1;
};

// <dir>/checkpoint.bin and <dir>/run_summary.txt.
std::string checkpointPath(const std::string& dir);
std::string runSummaryPath(const std::string& dir);

// What a run in `dir` starts from. resume: the checkpoint (std::runtime_error when there is none;
// loadCheckpoint's errors otherwise). Otherwise nothing: std::invalid_argument when dir already
// holds a checkpoint or a finished run and overwrite is false (nothing is changed).
std::optional<Checkpoint> openRunDir(const std::string& dir, bool resume, bool overwrite);

// What the summary says beyond the Run itself.
struct RunSummaryInfo {
  std::string profile;
  double wall_seconds = 0.0;
  int lost_learners = 0;
};
// <path> (run_summary.txt), written under a temporary name and renamed, so that its presence marks
// a finished run (the experiment runner skips such runs); one "key value" pair per line: problem,
// algorithm, seed, profile, num_tasks, env_steps, budget_env_steps, selected_env_steps,
// env_steps_per_iteration, wall_seconds, stages, archive_size, hypervolume, sparsity, failed_tasks,
// lost_learners. Throws std::runtime_error naming the file.
void writeRunSummary(const std::string& path, const Run& run, const RunSummaryInfo& info);

}  // namespace pgmorl_evolution
