#pragma once
// Checkpoint of one evolution run, written after every stage: the run's identity (problem,
// algorithm, seed, sizes, schedule), the warm-up roots, every finished stage's snapshots (the
// complete input history of Evolution, so replaying it rebuilds the archive, population,
// optimisation graph, performance buffer and selection RNG exactly), the saved archive /
// population / next tasks / graph size to verify that replay, the caller's counters and every
// policy state the run still needs. One binary file, FNV-1a checksummed, written atomically
// (temp name + fsync + rename). ROS-free; not thread-safe.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl/policy_state.h"
#include "pgmorl_evolution/evolution.h"

namespace pgmorl_evolution {

// What must match between a checkpoint and the run resuming it.
struct RunIdentity {
  std::string problem;             // registry name
  std::string algorithm;           // algorithmName()
  uint64_t seed = 0;               // run seed
  int obj_dim = 0;                 // m
  int num_tasks = 0;               // n
  int total_iters = 0;             // schedule T_total [iterations]
  int warmup_iters = 0;            // [iterations]
  int update_iter = 0;             // [iterations]
  int steps_per_env = 0;           // rollout length [steps]
  int num_envs = 0;                // envs per task [-]
  int eval_episodes = 0;           // root evaluation episodes [-]
  double delta_weight = 0, min_weight = 0, max_weight = 0, sparsity_alpha = 0;
  int pbuffer_num = 0, pbuffer_size = 0, num_weight_candidates = 0;

  // Identity of a run with these settings.
  static RunIdentity of(const EvolutionConfig& cfg, const std::string& problem, int steps_per_env, int num_envs,
                        int eval_episodes);
  // "" when equal, else "<field>: checkpoint <a>, this run <b>" for the first differing field.
  std::string mismatch(const RunIdentity& run) const;
};

// One policy the run still needs (archive, population, parents of the next tasks).
struct CheckpointPolicy {
  int64_t id = -1;                 // caller's policy id
  pgmorl::PolicyState state;       // full state
  std::vector<double> weight;      // weight of the task that produced it, m entries
  uint32_t generation = 0;         // stage that produced it
};

struct Checkpoint {
  RunIdentity identity;
  // Every setting the run was started with, flattened and sorted ("learner/lr" -> "0.0003"; see
  // flattenConfig in config.h), and the code version that ran it (pgmorl::BuildInfo::codeVersion).
  // Empty in a checkpoint of format 1, which recorded only the identity.
  std::vector<std::pair<std::string, std::string>> settings;
  std::string code_version;
  std::vector<int64_t> root_ids;                        // warm-up roots, grid order, start by start
  pgmorl::Front root_objectives;                        // their evaluated F
  std::vector<std::vector<std::vector<Snapshot>>> stages;  // [stage][task][iteration] fed to finishStage
  std::vector<CheckpointPolicy> policies;               // states still needed, id order
  int64_t next_id = 0;                                  // next free policy id
  uint64_t env_steps = 0;                               // env steps consumed so far [steps]
  double elapsed_seconds = 0;                           // wall time of the run so far [s]
  std::vector<std::pair<int64_t, pgmorl::Objectives>> archive;  // after the last stage (verification)
  std::vector<Member> population;                       // after the last stage (verification)
  std::vector<Task> next_tasks;                         // tasks of the next stage (verification)
  int graph_size = 0;                                   // optimisation-graph nodes (verification)

  // Fills archive/population/next_tasks/graph_size from `evo` (after its last finishStage).
  void captureVerification(const Evolution& evo);
};

// Writes `c` to path atomically (path + ".tmp", fsync, rename). Throws std::runtime_error naming
// the path on an I/O error (the previous file at `path` is then left untouched).
void saveCheckpoint(const Checkpoint& c, const std::string& path);

// Reads a checkpoint. Throws std::runtime_error naming the path if it cannot be opened and
// std::invalid_argument("loadCheckpoint: <path>: ...") on a file that is not a checkpoint, of
// another version, truncated, or whose checksum does not match (corrupt).
Checkpoint loadCheckpoint(const std::string& path);

// Rebuilds `evo` (freshly constructed from the run's config, not started) from c: start() with the
// roots, then finishStage() with every recorded stage. Checks the result against the saved
// archive, population, graph size and next tasks; throws std::invalid_argument("replayCheckpoint:
// ...") naming the first difference. Returns the next tasks (empty when the run had finished).
std::vector<Task> replayCheckpoint(const Checkpoint& c, Evolution& evo);

}  // namespace pgmorl_evolution
