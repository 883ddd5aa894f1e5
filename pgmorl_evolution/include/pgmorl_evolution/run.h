#pragma once
// One evolution run as a ROS-free object: the Evolution state machine plus everything the run owns
// around it — the policy store and its ids, the warm-up roots, the stage log, the counters, pruning,
// the checkpoint and the archive's files (manifest, policies). evolution_node is a thin
// adapter: it reads parameters, sends each task to a learner and hands the results back here.
// Not thread-safe.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/policy_state.h"
#include "pgmorl_evolution/checkpoint.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_learner/task.h"

namespace pgmorl_evolution {

struct RunSettings {
  EvolutionConfig evo;
  std::string problem;                    // registry name
  pgmorl::NetShape shape;                 // every policy's network shape
  int steps_per_env = 2048;               // rollout length per env per iteration [steps]
  int num_envs = 4;                       // envs per task [-]
  int eval_episodes = 1;                  // evaluation episodes per snapshot [-]
  int horizon = 0;                        // the problem's time limit: the most steps an evaluation episode takes [steps]
  std::vector<std::string> objective_names;  // for the manifest header
};

// A policy the run keeps: its full state, the weight of the task that produced it (roots: their
// grid weight) and the stage that produced it.
struct StoredPolicy {
  pgmorl::PolicyState state;
  std::vector<double> weight;
  uint32_t generation = 0;
};

// Where a learner's time on one task went, as it reports it (pgmorl_msgs/TaskTiming): its own clocks,
// and the simulator's shares as the simulator's replies state them [s]. The learner's own struct, so
// that timing crosses from a learner to the run without a copy field by field.
using TaskTiming = pgmorl_learner::TaskTimes;

// What a learner returned for one task: per iteration, in order, the evaluated objectives and the
// policy state after it; the env steps it simulated.
struct TaskResult {
  std::vector<pgmorl::Objectives> objectives;
  std::vector<pgmorl::PolicyState> states;
  uint64_t env_steps = 0;
  uint64_t eval_steps = 0;  // env steps of the snapshots' evaluation episodes (gap filling counts them)
  TaskTiming timing;  // timing only: nothing of the run depends on it
};

// A learner's outcome as the run takes it: the snapshots' objectives and states in order, the env
// steps and the timing (task_id, success and message are the dispatcher's).
TaskResult taskResultOf(pgmorl_learner::TaskOutcome&& outcome);

// Objectives of a policy, evaluated as every snapshot is (deterministic episodes of the problem).
using RootEvaluator = std::function<pgmorl::Objectives(const pgmorl::PolicyState&)>;

class Run {
 public:
  explicit Run(RunSettings settings);  // throws std::invalid_argument as Evolution does

  const RunSettings& settings() const { return s_; }
  const RunIdentity& identity() const { return identity_; }

  // A fresh run in two steps, so that the roots are evaluated where every snapshot is (by the
  // learners). rootTasks stores one fresh policy per warm-up grid weight and start (root k:
  // weight k mod the grid's size, seed * 1000003 + k) and
  // returns one evaluation task per root: iterations 0 (evaluate only), parent_policy its id,
  // weight its grid weight, parent_node -1. startFromRoots takes their results (one objective
  // vector each, as checkResult says) and returns the warm-up tasks; it throws
  // std::invalid_argument naming the root whose result is missing or does not fit.
  std::vector<Task> rootTasks(uint64_t seed);
  std::vector<Task> startFromRoots(const std::vector<Task>& roots,
                                   const std::vector<std::optional<TaskResult>>& results);
  // Both steps with the roots evaluated by `evaluate` in this process.
  std::vector<Task> start(const RootEvaluator& evaluate, uint64_t seed);
  // Continues from a checkpoint of this run: identity checked, stages replayed into the evolution
  // and verified, policies and counters restored. Returns the next stage's tasks. Throws
  // std::invalid_argument naming the problem; the Run is then unusable.
  std::vector<Task> resume(const Checkpoint& c);

  // Every setting the run was started with (flattenConfig of the configuration as loaded, plus the
  // launch's choices) and the code version running it: written into every checkpoint, and required
  // of a resume, which is refused naming the first key that differs. With allow_other_code a resume
  // by another code version goes on (the caller records that it did). Call before resume().
  void recordSettings(std::vector<std::pair<std::string, std::string>> settings, std::string code_version,
                      bool allow_other_code = false);
  // After resume(): what it could not check or let pass, for the log ("" when nothing).
  const std::string& resumeNote() const { return resume_note_; }

  // Fixes the policy ids of a stage before any result arrives: task t's snapshots get ids
  // base[t], base[t] + 1, ... (so ids do not depend on which learner finishes first).
  std::vector<int64_t> reserveIds(const std::vector<Task>& tasks);
  // "" if `r` fits task `t` (one objective vector of obj_dim finite values and one state of the
  // run's shape per iteration; one of each for an evaluation task of 0 iterations), else why not.
  std::string checkResult(const Task& t, const TaskResult& r) const;
  // Ends the stage: results[t] is task t's result, or empty for a task that failed. Stores the
  // snapshots' policies, runs the evolution's stage end, prunes the policies no longer needed
  // (kept: archive, population, parents of the next tasks) and returns the next tasks.
  // Throws std::invalid_argument (nothing changed) if a result does not pass checkResult.
  std::vector<Task> finishStage(const std::vector<Task>& tasks, const std::vector<int64_t>& base,
                                std::vector<std::optional<TaskResult>> results);

  // Gap filling (schedule.gap_fill_iters > 0), once the last stage is done: the env steps the
  // generations left of the budget (budgetEnvSteps() - envSteps()) evaluate policies blended between
  // neighbouring archive points. gapFillTasks takes the front's elements (with 2 objectives the
  // segments between neighbours along the first objective, with 3 the triangles of its triangulation;
  // analysis::ContinuousFront, one family) largest first by their size in normalised objective
  // space, skips those tried before, blends each one's corner policies at its centre
  // (analysis::blendPolicies), stores the blends under fresh ids (weight: the corners' mean,
  // generation: stagesDone()) and returns one evaluation task (iterations 0) per blend: at most
  // max_tasks, and no more than the budget left covers at eval_episodes x horizon steps each. Empty
  // when nothing is left to try, the budget covers no evaluation, or the run does no gap filling.
  std::vector<Task> gapFillTasks(int max_tasks);
  // Takes their results (empty for a failed evaluation; each as checkResult says, else
  // std::invalid_argument and nothing changed): every evaluation's env steps count against the budget,
  // the blends enter the archive by its rule, and those it does not keep are dropped.
  void finishGapFill(const std::vector<Task>& tasks, std::vector<std::optional<TaskResult>> results);
  // checkResult, and for a gap-filling evaluation also at least one step per evaluation episode (its
  // steps are counted against the budget, so a result that reports none could never end the gap filling)
  std::string checkGapFillResult(const Task& t, const TaskResult& r) const;
  struct GapFillCounts {
    int rounds = 0;          // gapFillTasks calls that returned tasks
    int candidates = 0;      // blends evaluated
    int admitted = 0;        // blends in the archive when their round ended
    uint64_t env_steps = 0;  // env steps of their evaluations
    pgmorl::Front evaluated; // every blend's objectives, in the order they were evaluated
  };
  const GapFillCounts& gapFill() const { return gap_; }

  // The checkpoint of the state after the last finished stage.
  Checkpoint checkpoint(double elapsed_seconds) const;
  // <dir>/<id>.policy for every archive member and <dir>/manifest.csv (policy_id, obj_<name>..., w1...,
  // generation, file), each written under a temporary name and renamed, the manifest last.
  void savePolicies(const std::string& dir) const;
  // The archive as a pick manifest (files empty) and the states in the same order.
  pgmorl::Manifest pickArchive(std::vector<pgmorl::PolicyState>* states) const;

  const Evolution& evolution() const { return evo_; }
  bool hasPolicy(int64_t id) const { return policies_.count(id) != 0; }
  const StoredPolicy& policy(int64_t id) const;  // throws std::out_of_range naming the id
  std::size_t numPolicies() const { return policies_.size(); }
  int stagesDone() const { return static_cast<int>(stage_log_.size()); }
  uint64_t envSteps() const { return env_steps_; }
  // env steps of every task selected so far (= the budget unless a selection ran short)
  uint64_t selectedEnvSteps() const { return selected_steps_; }
  uint64_t budgetEnvSteps() const;
  int failedTasks() const { return failed_tasks_; }
  uint64_t envStepsPerIteration() const;  // num_tasks x steps_per_env x num_envs

 private:
  uint64_t stageIterations(std::size_t stage) const;
  void prune(const std::vector<Task>& next);

  RunSettings s_;
  RunIdentity identity_;
  Evolution evo_;
  std::map<int64_t, StoredPolicy> policies_;
  std::vector<int64_t> root_ids_;
  pgmorl::Front root_f_;
  std::vector<std::vector<std::vector<Snapshot>>> stage_log_;  // every finishStage input
  int64_t next_id_ = 0;
  uint64_t env_steps_ = 0;
  uint64_t selected_steps_ = 0;
  int failed_tasks_ = 0;
  std::vector<std::pair<std::string, std::string>> settings_;
  std::string code_version_;
  bool allow_other_code_ = false;
  std::string resume_note_;
  GapFillCounts gap_;
  std::set<std::vector<int64_t>> gap_tried_;  // front elements blended so far, by their sorted corner ids
};

}  // namespace pgmorl_evolution
