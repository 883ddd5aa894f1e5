#pragma once
// Experiment plans (problems x algorithms x seeds x profile), the state of a run folder, and the
// summary metrics of a finished run. ROS-free: the runner program (pgmorl_experiment) starts each
// run through the problem's launch file; everything it decides is here and unit-tested.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl_evolution {

// A plan that cannot run: the message names the file, the entry and the problem.
struct PlanError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Launch-file name of a registry problem, by rule: "MO-HalfCheetah-v2" -> "half_cheetah_v2".
std::string launchName(const std::string& registry_name);
// Registry name of a launch-file name ("hopper_v3" -> "MO-Hopper-v3"), or of a registry name
// itself; throws PlanError listing the known names otherwise.
std::string registryName(const std::string& launch_or_registry_name);

struct PlannedRun {
  std::string problem;    // launch-file name, e.g. "swimmer_v2"
  std::string algorithm;  // pgmorl | ra | pfa | moead | random | meta
  uint64_t seed = 0;
  std::string profile;    // quick | paper
  std::string dir;        // run folder: <output_root>/<problem>_<profile>/<algorithm>/<seed>
  std::vector<std::pair<std::string, std::string>> launch_args;  // extra name:=value arguments
  double time_limit_s = 0;  // wall-time limit of one launch [s]; 0: none
  std::string tag() const;  // "swimmer_v2/pgmorl/seed 0 (paper)"
};

struct Plan {
  std::string file;         // where it was read from
  std::string output_root;  // run folders go below
  std::string results_csv;  // one row per finished run (default <output_root>/results.csv)
  int nice = 19;            // niceness of every run (0..19)
  std::vector<PlannedRun> runs;  // in execution order
};

// Every process descending from `root` (children, their children, ...; `root` itself not included), from
// the parent links in /proc. roslaunch starts each node in a session of its own, so the process group of
// a launch does not hold its nodes; this does.
std::vector<int> descendantProcesses(int root);
// Puts `pid` at niceness `nice`: its own priority and, where the kernel groups processes by session for
// scheduling (autogroup, /proc/<pid>/autogroup), its session's group too. With autogroups a process's
// nice value only orders it against the processes of its own session, and roslaunch gives every node a
// session of its own: without the group's nice a niced run's nodes take as much of the CPU as anything
// else. False when neither could be set (the process has ended, or no permission).
bool applyNice(int pid, int nice);

// Parses a plan (YAML):
//   output_root: ~/pgmorl_runs        # required; "~/" is the home folder
//   profile: paper                    # default for every entry (quick | paper)
//   results: results.csv              # optional; relative paths are below output_root
//   nice: 19                          # optional
//   time_limit: 2h                    # optional wall-time limit of each run: seconds, or with s/m/h
//   runs:                             # entries expand to problems x algorithms x seeds, in order
//     - problems: [swimmer_v2, half_cheetah_v2]
//       algorithms: [pgmorl, ra]      # default [pgmorl]
//       seeds: [0, 1, 2]              # or "0-5"; default [0]
//       profile: quick                # optional, overrides the plan's
//       launch_args: {num_learners: 2}  # optional, passed to the launch file as name:=value
//       time_limit: 90m               # optional, overrides the plan's
// Unknown keys, unknown problems or algorithms, PFA on a 3-objective problem, bad seeds and
// duplicate runs (same problem, algorithm, seed and profile) are PlanErrors naming the entry.
// Nothing is created or written.
Plan parsePlan(const std::string& yaml_text, const std::string& file = "<plan>");
Plan loadPlan(const std::string& path);

// Makes output_root (and the results file's folder) and checks that a file can be written
// there; throws PlanError naming the folder otherwise.
void checkWritable(const Plan& plan);

// "90", "90s", "15m", "2h" -> seconds; throws PlanError naming `where` on anything else (<= 0 too).
double parseDuration(const std::string& text, const std::string& where);

// One runner per output root: holds an exclusive lock on <output_root>/.pgmorl_experiment.lock
// (the kernel releases it when the process ends, however it ends) with the holder's pid inside.
// Throws PlanError naming the root and the running runner's pid when another one holds it.
class ExperimentLock {
 public:
  explicit ExperimentLock(const std::string& output_root);
  ~ExperimentLock();
  ExperimentLock(const ExperimentLock&) = delete;
  ExperimentLock& operator=(const ExperimentLock&) = delete;

 private:
  int fd_ = -1;
};

enum class RunState {
  kNew,        // nothing usable in the folder
  kResumable,  // a checkpoint of an unfinished run
  kFinished    // run_summary.txt is present
};
RunState runState(const std::string& dir);
const char* runStateName(RunState s);

// The key/value lines of <dir>/run_summary.txt (written by evolution_node at the end of a run);
// throws std::runtime_error naming the file if it is missing or malformed.
std::map<std::string, std::string> readRunSummary(const std::string& dir);

// The final archive: objective columns of <dir>/policies/manifest.csv (obj_* columns).
pgmorl::Front readManifestFront(const std::string& dir);

// Expected utility: mean over `samples` weights drawn uniformly from the simplex (flat
// Dirichlet, fixed seed) of max over the front of w . F. 0 for an empty front.
double expectedUtility(const pgmorl::Front& front, int samples = 10000, uint64_t seed = 12345);
// Number of distinct non-dominated points of the front.
std::size_t cardinality(const pgmorl::Front& front);

// One row of the results table.
struct ResultRow {
  std::string problem, algorithm, profile;
  uint64_t seed = 0;
  uint64_t env_steps = 0;
  double wall_seconds = 0.0;
  std::size_t archive_size = 0;
  double hypervolume = 0.0, sparsity = 0.0, expected_utility = 0.0;
  std::size_t cardinality = 0;
  int failed_tasks = 0;
  // the code that ran it: provenance.txt's code_version ("A+B" when code B resumed a run of A),
  // "unknown" for a folder without provenance
  std::string code_version = "unknown";
};
std::string resultHeader();             // CSV header line (no newline)
std::string resultLine(const ResultRow& r);  // CSV line (no newline)
// Row of a finished run folder (run summary + manifest + provenance); throws std::runtime_error if
// unfinished.
ResultRow summarizeRun(const PlannedRun& run);
// Records the row: one row per problem/algorithm/seed/profile, the current one. A row of the same
// run that differs (a run redone, or a stale copy) is replaced, duplicates are removed, a table of
// the older header (without code_version) is rewritten with code version "unknown" for its rows;
// the file is created with its header when missing. Written whole under a temporary name and
// renamed. Returns true if the file changed; throws std::runtime_error naming the file on a bad
// header or a write error (the file is then untouched).
bool appendResult(const std::string& csv, const ResultRow& r);

// Per-stage learning curve of a run folder from its stage files (<iterations>/ep/objs.txt):
// iterations, env steps (iterations x num_tasks x steps per iteration), HV and sparsity of the
// archive after that stage. Sorted by iterations.
struct CurvePoint {
  int iterations = 0;
  uint64_t env_steps = 0;
  double hypervolume = 0.0, sparsity = 0.0;
  std::size_t points = 0;
};
std::vector<CurvePoint> learningCurve(const std::string& dir, uint64_t env_steps_per_iteration);
// Writes <dir>/curve.csv (stage, iterations, env_steps, points, hypervolume, sparsity).
void writeLearningCurve(const std::string& dir, const std::vector<CurvePoint>& curve);

}  // namespace pgmorl_evolution
