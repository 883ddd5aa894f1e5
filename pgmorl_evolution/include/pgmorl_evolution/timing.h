#pragma once
// Where a run's wall time goes: one row per task per stage in <output_dir>/timing.csv (the learners'
// own breakdown of each task, when the pool sent it and took its result, and what the stage's end
// cost), and the summary of such a file over a whole run (bench_run_speed prints it beside the
// physics limit). Timing only: nothing a run computes depends on it.
#include <cstdint>
#include <string>
#include <vector>

#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

struct StageTiming {
  int stage = 0;               // the stage's number; -1 for the warm-up roots' evaluation [-]
  double start = 0.0;          // since the run started (the run's elapsed clock, continued on resume) [s]
  double seconds = 0.0;        // the stage's tasks, first sent to last result taken [s]
  double selection = 0.0;      // Run::finishStage: archive, prediction, selection, pruning [s]
  double checkpoint = 0.0;     // stage files and checkpoint written [s]
  double end = 0.0;            // all of the stage's end until the next stage can start [s]
  struct TaskRow {
    int task = 0;              // index in the stage
    std::string learner;       // who returned it ("" if dropped)
    double sent_at = -1.0;     // since the stage started [s]
    double returned_at = -1.0;
    uint64_t env_steps = 0;    // rollout steps [steps]
    TaskTiming t;
  };
  std::vector<TaskRow> tasks;
};

// Appends the stage's rows to `path`, writing the header line first when the file is new or empty.
// Throws std::runtime_error naming the file on an I/O failure.
void appendStageTiming(const std::string& path, const StageTiming& s);
// Reads such a file back. Throws std::runtime_error naming the file and line on a malformed line.
std::vector<StageTiming> readStageTimings(const std::string& path);

// A run's time, summed over its stages and learners. learner_seconds is the time the learners had:
// each learner's span from the first stage's start to the last stage's end (a learner that joins
// later counts from its first task). Every other field is a share of that time [s].
struct TimingSummary {
  int stages = 0, tasks = 0, learners = 0;
  uint64_t env_steps = 0, eval_steps = 0;
  uint64_t wide_rollouts = 0;     // rollouts stepped on more than one thread [-]
  double run_seconds = 0.0;       // first stage's start to last stage's end [s]
  double learner_seconds = 0.0;
  double physics = 0.0, policy = 0.0, sim_other = 0.0, rollout_transport = 0.0;
  double update = 0.0, sim_eval = 0.0, eval_transport = 0.0, feedback = 0.0, setup = 0.0;
  double learner_other = 0.0;     // task wall not in any part above [s]
  double dispatch = 0.0;          // sent to result taken, beyond the learner's own wall: goal and result transport [s]
  double idle_in_stage = 0.0;     // a learner without a task while its stage ran (the stage's tail) [s]
  double stage_end = 0.0;         // every learner waiting for the stage's end (selection, checkpoint, ...) [s]
  double selection = 0.0, checkpoint = 0.0;  // of the stage ends, summed once (not per learner) [s]
};
TimingSummary summarizeTiming(const std::vector<StageTiming>& stages);

}  // namespace pgmorl_evolution
