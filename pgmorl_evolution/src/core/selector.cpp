// The five task selectors (selector.h) over the rules of selection.cpp.
#include "pgmorl_evolution/selector.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "pgmorl/weights.h"
#include "pgmorl_evolution/prediction.h"

namespace pgmorl_evolution {

namespace {

Task makeTask(std::size_t index, int64_t policy, int node, std::vector<double> weight, int iterations) {
  Task t;
  t.index = static_cast<int>(index);
  t.parent_policy = policy;
  t.parent_node = node;
  t.weight = std::move(weight);
  t.iterations = iterations;
  return t;
}

// Choices that index the population.
std::vector<Task> fromPopulation(const SelectionInput& in, const std::vector<TaskChoice>& choices) {
  std::vector<Task> out;
  for (const TaskChoice& c : choices) {
    const Member& m = in.population[c.member];
    out.push_back(makeTask(out.size(), m.policy_id, m.node, c.weight, in.iterations));
  }
  return out;
}

// Choices that index the last stage's tasks (their final policies).
std::vector<Task> fromLastPolicies(const SelectionInput& in, const std::vector<TaskChoice>& choices) {
  std::vector<Task> out;
  for (const TaskChoice& c : choices) {
    out.push_back(makeTask(out.size(), in.last_policy[c.member], in.last_node[c.member], c.weight, in.iterations));
  }
  return out;
}

// The first grid weights, one per task of the last stage.
std::vector<std::vector<double>> gridForLastTasks(const SelectionInput& in) {
  return std::vector<std::vector<double>>(in.grid.begin(),
                                          in.grid.begin() + std::min(in.grid.size(), in.last_policy.size()));
}

bool emptyPopulation(const SelectionInput& in, SelectionReport& report) {
  if (!in.population.empty()) return false;
  report.notes.push_back("empty population: no tasks");
  return true;
}

// RA: every task continues with its fixed grid weight.
class RaSelector : public Selector {
 public:
  Algorithm algorithm() const override { return Algorithm::kRa; }
  std::vector<Task> select(const SelectionInput& in, std::mt19937_64&, SelectionReport& report) const override {
    if (in.last_policy.size() != in.grid.size()) {
      report.notes.push_back("RA: " + std::to_string(in.last_policy.size()) + " tasks ran, grid has " +
                             std::to_string(in.grid.size()));
    }
    return fromLastPolicies(in, selectRa(gridForLastTasks(in)));
  }
};

// PFA: every task continues with its grid weight shifted along the front as the run progresses.
class PfaSelector : public Selector {
 public:
  Algorithm algorithm() const override { return Algorithm::kPfa; }
  std::vector<Task> select(const SelectionInput& in, std::mt19937_64&, SelectionReport&) const override {
    const auto& sc = in.cfg.schedule;
    return fromLastPolicies(in, selectPfa(gridForLastTasks(in), in.cfg.delta_weight, in.iterations_done, sc.update_iter,
                                          sc.warmup_iters, sc.total_iters));
  }
};

// MOEA/D: per grid weight, the population member with the best weighted sum.
class MoeadSelector : public Selector {
 public:
  Algorithm algorithm() const override { return Algorithm::kMoead; }
  std::vector<Task> select(const SelectionInput& in, std::mt19937_64&, SelectionReport& report) const override {
    if (emptyPopulation(in, report)) return {};
    pgmorl::Front f;
    for (const auto& m : in.population) f.push_back(m.objectives);
    return fromPopulation(in, selectMoead(f, in.grid));
  }
};

// RANDOM: random members with random weights.
class RandomSelector : public Selector {
 public:
  Algorithm algorithm() const override { return Algorithm::kRandom; }
  std::vector<Task> select(const SelectionInput& in, std::mt19937_64& rng, SelectionReport& report) const override {
    if (emptyPopulation(in, report)) return {};
    const auto& c = in.cfg;
    return fromPopulation(in, selectRandom(static_cast<int>(in.population.size()), c.num_tasks, c.obj_dim, c.min_weight,
                                           c.max_weight, rng));
  }
};

// PGMORL: candidate weights per population member with one prediction fit each, then the greedy
// selection over the predicted improvements of the archive.
class PgmorlSelector : public Selector {
 public:
  PgmorlSelector(bool reference, Algorithm a) : reference_(reference), algorithm_(a) {}
  Algorithm algorithm() const override { return algorithm_; }

  std::vector<Task> select(const SelectionInput& in, std::mt19937_64& rng, SelectionReport& report) const override {
    if (emptyPopulation(in, report)) return {};
    const EvolutionConfig& cfg = in.cfg;
    const auto grid3 = cfg.obj_dim >= 3 ? pgmorl::simplexWeightGrid(cfg.obj_dim, cfg.delta_weight / 2.0)
                                        : std::vector<std::vector<double>>{};
    std::vector<Candidate> cands;     // members with a usable prediction model
    std::vector<Candidate> fallback;  // members whose fit failed: only to fill up the tasks
    for (std::size_t i = 0; i < in.population.size(); ++i) {
      const GraphNode& node = in.graph.node(in.population[i].node);
      std::vector<std::vector<double>> tried;
      for (int ch : node.children) tried.push_back(in.graph.node(ch).weight);
      const auto weights = cfg.obj_dim == 2
                               ? candidateWeights2d(node.weight, tried, cfg.num_weight_candidates)
                               : candidateWeights3d(node.weight, tried, cfg.num_weight_candidates, grid3, rng);
      const Predictor pred = Predictor::build(in.graph, in.population[i].node, cfg.prediction);
      if (pred.status() != Predictor::Status::kOk) {
        report.notes.push_back(
            "member " + std::to_string(i) + " (policy " + std::to_string(in.population[i].policy_id) +
            "): " + pred.message() +
            (pred.status() == Predictor::Status::kFailed ? " -> candidates only used to fill up the tasks" : ""));
      }
      auto& dest = pred.status() == Predictor::Status::kFailed ? fallback : cands;
      for (const auto& w : weights) dest.push_back({static_cast<int>(i), w, pred.predict(w)});
      report.fit_status.push_back(pred.status());
      report.candidates.insert(report.candidates.end(), dest.end() - static_cast<std::ptrdiff_t>(weights.size()),
                               dest.end());
    }
    const pgmorl::Front archive = in.archive.objectives();
    report.raising_predictions = countHypervolumeRaisingPredictions(archive, cands);
    if (report.raising_predictions == 0 && !cands.empty())
      report.notes.push_back("no candidate's prediction raises the archive's hypervolume: the greedy scores differ by "
                             "sparsity alone, and where no prediction changes the archive the tasks are the first "
                             "candidates in population order");
    const auto g0 = std::chrono::steady_clock::now();
    report.greedy_ran = true;
    report.greedy_stats = GreedyStats{};
    const std::vector<int> picks = reference_
                                       ? greedySelectReference(archive, cands, cfg.num_tasks,
                                                               cfg.sparsity_alpha, nullptr, cfg.selection_threads)
                                       : greedySelect(archive, cands, cfg.num_tasks, cfg.sparsity_alpha,
                                                      nullptr, cfg.selection_threads, &report.greedy_stats);
    if (reference_) {
      report.greedy_stats.reference = true;
      report.greedy_stats.rounds = static_cast<int>(picks.size());
    }
    report.greedy_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    std::vector<const Candidate*> chosen;
    for (int p : picks) chosen.push_back(&cands[p]);
    for (std::size_t f = 0; f < fallback.size() && static_cast<int>(chosen.size()) < cfg.num_tasks; ++f) {
      chosen.push_back(&fallback[f]);
    }
    if (static_cast<int>(chosen.size()) < cfg.num_tasks) {
      report.notes.push_back("Too few candidates: " + std::to_string(chosen.size()) + " of " +
                             std::to_string(cfg.num_tasks) + " tasks");
    }
    std::vector<Task> out;
    for (const Candidate* c : chosen) {
      const Member& m = in.population[c->member];
      Task t = makeTask(out.size(), m.policy_id, m.node, c->weight, in.iterations);
      t.prediction = c->prediction;
      out.push_back(std::move(t));
    }
    return out;
  }

 private:
  bool reference_;  // greedySelectReference instead of greedySelect
  Algorithm algorithm_;
};

}  // namespace

std::shared_ptr<const Selector> makeSelector(Algorithm a) {
  switch (a) {
    case Algorithm::kPgmorl:
    case Algorithm::kPgmorlPlus: return std::make_shared<PgmorlSelector>(false, a);
    case Algorithm::kRa: return std::make_shared<RaSelector>();
    case Algorithm::kPfa: return std::make_shared<PfaSelector>();
    case Algorithm::kMoead: return std::make_shared<MoeadSelector>();
    case Algorithm::kRandom: return std::make_shared<RandomSelector>();
  }
  throw std::invalid_argument("makeSelector: unknown algorithm " + std::to_string(static_cast<int>(a)));
}

std::shared_ptr<const Selector> makeReferencePgmorlSelector() { return std::make_shared<PgmorlSelector>(true, Algorithm::kPgmorl); }

}  // namespace pgmorl_evolution
