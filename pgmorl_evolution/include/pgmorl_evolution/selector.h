#pragma once
// The task-selection step of Evolution behind one interface: after each stage a Selector turns the
// state of the run (warm-up grid, optimisation graph, archive, population, the last tasks' final
// policies) into the next generation's tasks. One implementation per algorithm: PGMORL
// (prediction-guided), RA, PFA, MOEA/D and RANDOM; the rules themselves are the functions of
// selection.h. Selectors hold no state (the run's random stream is passed in), so one instance may
// be shared by copies of an Evolution. ROS-free.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/opt_graph.h"
#include "pgmorl_evolution/selection.h"

namespace pgmorl_evolution {

// What a selector sees at the end of a stage: references into the Evolution's own state, valid during the call.
struct SelectionInput {
  const EvolutionConfig& cfg;
  const std::vector<std::vector<double>>& grid;  // warm-up weights, task order
  const OptGraph& graph;
  const pgmorl::ParetoArchive& archive;
  const std::vector<Member>& population;    // after this stage's rebuild
  const std::vector<int64_t>& last_policy;  // per task of the stage: its final policy (failed: its parent)
  const std::vector<int>& last_node;        // and that policy's graph node
  int iterations_done = 0;                  // iterations of every finished stage
  int iterations = 0;                       // PPO iterations of the next generation
};

// What a selector reports besides the tasks.
struct SelectionReport {
  std::vector<std::string> notes;  // failed or relaxed prediction fits, too few candidates, ...
  bool greedy_ran = false;         // the PGMORL greedy step ran (the two fields below are set)
  GreedyStats greedy_stats;
  double greedy_seconds = 0.0;  // wall time of the greedy step [s]
  // PGMORL: candidates (with a usable fit) whose prediction would raise the archive's hypervolume
  // (countHypervolumeRaisingPredictions); -1 where the greedy step did not run.
  int raising_predictions = -1;
  // PGMORL: every candidate task with its prediction, in population order and each member's
  // candidate-weight order (those of members whose fit failed included), and each population
  // member's fit status. With 3 or more objectives the candidate weights depend on the run's
  // random stream, so this is the only record of what the selection chose from (pgmorl_history
  // writes it out).
  std::vector<Candidate> candidates;
  std::vector<Predictor::Status> fit_status;
};

class Selector {
 public:
  virtual ~Selector() = default;
  virtual Algorithm algorithm() const = 0;
  // The next generation's tasks (index = position, iterations = in.iterations); empty when nothing
  // can be selected (a note says why). Draws from `rng` where the algorithm is randomised.
  virtual std::vector<Task> select(const SelectionInput& in, std::mt19937_64& rng, SelectionReport& report) const = 0;
};

// The selector of an algorithm (PGMORL with the fast greedy step).
std::shared_ptr<const Selector> makeSelector(Algorithm a);

// PGMORL with the straightforward greedy step (greedySelectReference): the oracle the fast path is
// checked against by tests and benchmarks (Evolution::setSelector); same tasks, slower. No
// configuration chooses it.
std::shared_ptr<const Selector> makeReferencePgmorlSelector();

}  // namespace pgmorl_evolution
