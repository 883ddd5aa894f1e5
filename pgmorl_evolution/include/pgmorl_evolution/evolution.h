#pragma once
// One PGMORL run as a state machine the caller drives stage by stage (Algorithm 4 of the
// supplement): warm-up tasks, then after each stage the caller
// reports every task's per-iteration snapshots and receives the next tasks. Policies are opaque
// ids owned by the caller (the node maps them to policy states). ROS-free; not thread-safe.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl/performance_buffer.h"
#include "pgmorl/settings.h"
#include "pgmorl_evolution/opt_graph.h"
#include "pgmorl_evolution/prediction.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_evolution/selection.h"

namespace pgmorl_evolution {

// kPgmorlPlus: the beyond-the-paper algorithm (docs/BEYOND.md). It selects tasks by PGMORL's rules
// and trains them with the learner settings of the config's optional `pgmorl_plus:` section in place
// of the paper's, so that `pgmorl` itself stays the paper's algorithm.
enum class Algorithm { kPgmorl, kRa, kPfa, kMoead, kRandom, kPgmorlPlus };
// "pgmorl" (or "prediction-guided"), "ra", "pfa", "moead", "random", "pgmorl_plus"; throws
// std::invalid_argument naming an unknown one.
Algorithm parseAlgorithm(const std::string& name);
std::string algorithmName(Algorithm a);
// Every algorithm's name, in the enum's order, joined by `separator` (for messages that list them).
std::string algorithmNames(const std::string& separator);
// The algorithms whose tasks carry a prediction (PGMORL's prediction-guided selection).
bool predictionGuided(Algorithm a);

struct EvolutionConfig {
  int obj_dim = 2;                 // m
  // the `evolution:` section's settings: num_tasks (n), delta_weight, min_weight, max_weight,
  // pbuffer_num (P_num), pbuffer_size (P_size), num_weight_candidates (K), sparsity_alpha; their
  // defaults, ranges and meanings are declared in PGMORL_EVOLUTION_SETTINGS (pgmorl/settings.h)
#define PGMORL_EVOLUTION_FIELD(name, type, def, ...) type name = def;
  PGMORL_EVOLUTION_SETTINGS(PGMORL_EVOLUTION_FIELD)
#undef PGMORL_EVOLUTION_FIELD
  Algorithm algorithm = Algorithm::kPgmorl;
  uint64_t seed = 0;               // selection RNG (3-D candidate shuffles, RANDOM)
  Schedule schedule;               // warm-up and generation lengths
  PredictionConfig prediction;     // neighbourhood / fit settings
  int selection_threads = 0;       // threads scoring candidates (<= 0: all hardware threads)
};

// One task handed to a learner: train parent_policy with weight for `iterations` PPO iterations.
struct Task {
  int index = 0;                   // position in this stage's task list
  int64_t parent_policy = -1;      // caller's id of the policy to continue
  int parent_node = -1;            // its optimisation-graph node
  std::vector<double> weight;      // sums to 1, m entries
  int iterations = 0;              // PPO iterations of this stage
  pgmorl::Objectives prediction;   // predicted objectives (PGMORL only, else empty)
};

// Result of one PPO iteration of a task: the snapshot's policy id and evaluated objectives.
struct Snapshot {
  int64_t policy_id = -1;
  pgmorl::Objectives objectives;   // F [objective units], m entries
};

// A population member.
struct Member {
  int64_t policy_id = -1;
  int node = -1;                   // optimisation-graph node
  pgmorl::Objectives objectives;
};

class Selector;  // selector.h

class Evolution {
 public:
  // Throws std::invalid_argument on inconsistent settings (sizes, an empty schedule, PFA with
  // m != 2, RA/PFA with num_tasks != grid size). Selects with makeSelector(cfg.algorithm).
  explicit Evolution(const EvolutionConfig& cfg);

  // Starts the warm-up: root_policies[k] is the fresh policy for grid weight k mod the grid's size
  // (schedule.warmup_starts roots per weight, start by start) and root_objectives[k] its evaluated F
  // (they become graph roots, not archive/population members).
  // Returns the warm-up tasks. Throws std::invalid_argument on size mismatches or if called twice.
  std::vector<Task> start(const std::vector<int64_t>& root_policies, const pgmorl::Front& root_objectives);
  // The grid weight of each root start() takes, in its order: the warm-up grid once per start.
  std::vector<std::vector<double>> rootWeights() const;

  // Ends the running stage: snapshots[t] are task t's per-iteration snapshots in order (exactly
  // task.iterations), or empty for a task that failed (it adds nothing; RA/PFA continue it from
  // its parent policy, and notes() names it). Every task returned carries a weight that passes
  // pgmorl::preferenceWeightError. Every snapshot is offered to the archive; the ones at multiples of
  // update_iter become offspring (graph nodes chained per task, population candidates); the
  // population is rebuilt; then the next tasks are chosen (empty when the budget is spent).
  // PGMORL: members whose prediction fit failed (Predictor::Status::kFailed) are not scored;
  // their candidates (prediction = no change) only fill up the tasks if the greedy selection
  // ran out, and notes() says so.
  // Throws std::invalid_argument (state unchanged) on a count or size mismatch.
  std::vector<Task> finishStage(const std::vector<std::vector<Snapshot>>& snapshots);

  // Offers evaluated policies to the archive alone (gap filling after the last stage: the population,
  // graph and tasks are left as they are). Returns how many of them the archive holds afterwards.
  // Throws std::invalid_argument as the archive does (nothing changed).
  std::size_t admit(const std::vector<Snapshot>& evaluated);
  int stage() const { return stage_; }  // stages finished so far (0 = warm-up running)
  int iterationsDone() const { return iterations_done_; }
  bool done() const { return started_ && tasks_.empty(); }
  const std::vector<Task>& tasks() const { return tasks_; }  // tasks of the running stage
  const OptGraph& graph() const { return graph_; }
  const pgmorl::ParetoArchive& archive() const { return archive_; }
  const std::vector<Member>& population() const { return population_; }
  // Offspring objectives of the last finished stage, task by task (reference's offsprings.txt).
  const pgmorl::Front& lastOffspring() const { return last_offspring_; }
  // Objectives of every snapshot of the last finished stage, task by task, iteration order.
  const pgmorl::Front& lastSnapshots() const { return last_snapshots_; }
  // Notes of the last selection (failed or relaxed prediction fits, too few candidates).
  const std::vector<std::string>& notes() const { return notes_; }
  const EvolutionConfig& config() const { return cfg_; }
  // Threads scoring the greedy candidates from the next selection on (<= 0: all hardware threads).
  void setSelectionThreads(int n) { cfg_.selection_threads = n; }
  // From the next selection on, selects with `s` (e.g. makeReferencePgmorlSelector() in tests and
  // benchmarks); throws std::invalid_argument if it is null or of another algorithm.
  void setSelector(std::shared_ptr<const Selector> s);
  // The last PGMORL selection's greedy step: its counters and wall time [s] (0 before one ran).
  const GreedyStats& lastGreedyStats() const { return last_greedy_stats_; }
  double lastGreedySeconds() const { return last_greedy_seconds_; }

 private:
  std::vector<Task> selectNext(const std::vector<int64_t>& last_policy, const std::vector<int>& last_node);

  EvolutionConfig cfg_;
  std::shared_ptr<const Selector> selector_;  // stateless, shared by copies
  std::vector<std::vector<double>> grid_;  // warm-up weights
  OptGraph graph_;
  pgmorl::ParetoArchive archive_;
  pgmorl::PerformanceBuffer buffer_;
  std::vector<Member> population_;
  std::vector<Task> tasks_;
  pgmorl::Front last_offspring_;
  pgmorl::Front last_snapshots_;
  std::vector<std::string> notes_;
  GreedyStats last_greedy_stats_;
  double last_greedy_seconds_ = 0.0;
  std::mt19937_64 rng_;
  bool started_ = false;
  int stage_ = 0;
  int iterations_done_ = 0;
};

}  // namespace pgmorl_evolution
