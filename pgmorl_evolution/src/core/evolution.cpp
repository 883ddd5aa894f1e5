// PGMORL run state machine (supplement Algorithm 4).
#include "pgmorl_evolution/evolution.h"

#include <cmath>
#include <stdexcept>

#include "pgmorl/weights.h"
#include "pgmorl_evolution/selector.h"

namespace pgmorl_evolution {

Algorithm parseAlgorithm(const std::string& name) {
  if (name == "pgmorl" || name == "prediction-guided") return Algorithm::kPgmorl;
  if (name == "ra") return Algorithm::kRa;
  if (name == "pfa") return Algorithm::kPfa;
  if (name == "moead") return Algorithm::kMoead;
  if (name == "random") return Algorithm::kRandom;
  if (name == "pgmorl_plus") return Algorithm::kPgmorlPlus;
  throw std::invalid_argument("parseAlgorithm: unknown algorithm '" + name + "' (" + algorithmNames(", ") + ")");
}

std::string algorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kPgmorl: return "pgmorl";
    case Algorithm::kRa: return "ra";
    case Algorithm::kPfa: return "pfa";
    case Algorithm::kMoead: return "moead";
    case Algorithm::kRandom: return "random";
    case Algorithm::kPgmorlPlus: return "pgmorl_plus";
  }
  return "?";
}

std::string algorithmNames(const std::string& separator) {
  std::string out;
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kPfa, Algorithm::kMoead, Algorithm::kRandom,
                      Algorithm::kPgmorlPlus})
    out += (out.empty() ? "" : separator) + algorithmName(a);
  return out;
}

bool predictionGuided(Algorithm a) { return a == Algorithm::kPgmorl || a == Algorithm::kPgmorlPlus; }

Evolution::Evolution(const EvolutionConfig& cfg)
    : cfg_(cfg),
      selector_(makeSelector(cfg.algorithm)),
      grid_(pgmorl::simplexWeightGrid(cfg.obj_dim, cfg.delta_weight, cfg.min_weight, cfg.max_weight)),
      graph_(cfg.obj_dim),
      archive_(cfg.obj_dim),
      buffer_(cfg.obj_dim, cfg.pbuffer_num, cfg.pbuffer_size),
      rng_(cfg.seed) {
  if (cfg.num_tasks < 1) {
    throw std::invalid_argument("Evolution::Evolution: num_tasks must be >= 1, got " +
                                std::to_string(cfg.num_tasks));
  }
  if (static_cast<int>(grid_.size()) != cfg.num_tasks) {
    throw std::invalid_argument("Evolution::Evolution: the warm-up grid (m = " +
                                std::to_string(cfg.obj_dim) + ", delta " +
                                std::to_string(cfg.delta_weight) + ") has " +
                                std::to_string(grid_.size()) + " weights but num_tasks is " +
                                std::to_string(cfg.num_tasks));
  }
  if (cfg.algorithm == Algorithm::kPfa && cfg.obj_dim != 2) {
    throw std::invalid_argument("Evolution::Evolution: PFA needs 2 objectives, got " +
                                std::to_string(cfg.obj_dim));
  }
  if (cfg.schedule.total_iters < 1 || cfg.schedule.warmup_iters < 1 || cfg.schedule.update_iter < 1) {
    throw std::invalid_argument("Evolution::Evolution: empty schedule (use makeSchedule)");
  }
  if (cfg.schedule.warmup_starts > 1 && !predictionGuided(cfg.algorithm)) {
    // the baselines continue or pick one task per grid weight; several starts per weight are a
    // choice of the prediction-guided selection, which takes its parents from the population
    throw std::invalid_argument("Evolution::Evolution: " + std::to_string(cfg.schedule.warmup_starts) +
                                " warm-up starts per weight need a prediction-guided algorithm, not " +
                                algorithmName(cfg.algorithm));
  }
  if (cfg.num_weight_candidates < 2) {
    throw std::invalid_argument("Evolution::Evolution: num_weight_candidates must be >= 2");
  }
}

std::vector<std::vector<double>> Evolution::rootWeights() const {
  // warmup_starts roots per grid weight, start by start: root k has grid weight k mod grid size
  std::vector<std::vector<double>> w;
  for (int s = 0; s < cfg_.schedule.warmup_starts; ++s) w.insert(w.end(), grid_.begin(), grid_.end());
  return w;
}

std::vector<Task> Evolution::start(const std::vector<int64_t>& root_policies,
                                   const pgmorl::Front& root_objectives) {
  if (started_) throw std::invalid_argument("Evolution::start: already started");
  const std::vector<std::vector<double>> weights = rootWeights();
  const std::size_t num_roots = weights.size();
  if (root_policies.size() != num_roots || root_objectives.size() != num_roots) {
    throw std::invalid_argument("Evolution::start: " + std::to_string(root_policies.size()) +
                                " root policies and " + std::to_string(root_objectives.size()) +
                                " root objective vectors for " + std::to_string(grid_.size()) +
                                " warm-up weights x " + std::to_string(cfg_.schedule.warmup_starts) +
                                " start(s)");
  }
  for (std::size_t k = 0; k < root_objectives.size(); ++k) {
    if (static_cast<int>(root_objectives[k].size()) != cfg_.obj_dim) {
      throw std::invalid_argument("Evolution::start: root " + std::to_string(k) + " has " +
                                  std::to_string(root_objectives[k].size()) +
                                  " objectives, expected " + std::to_string(cfg_.obj_dim));
    }
  }
  tasks_.clear();
  for (std::size_t k = 0; k < num_roots; ++k) {
    const std::vector<double>& w = weights[k];
    Task t;
    t.index = static_cast<int>(k);
    t.parent_policy = root_policies[k];
    t.parent_node = graph_.addNode(w, root_objectives[k], -1);
    t.weight = w;
    t.iterations = cfg_.schedule.warmup_iters;
    tasks_.push_back(std::move(t));
  }
  started_ = true;
  return tasks_;
}

std::size_t Evolution::admit(const std::vector<Snapshot>& evaluated) {
  pgmorl::Front f;
  std::vector<int64_t> ids;
  for (const Snapshot& s : evaluated) {
    f.push_back(s.objectives);
    ids.push_back(s.policy_id);
  }
  return archive_.update(f, ids);
}

std::vector<Task> Evolution::finishStage(const std::vector<std::vector<Snapshot>>& snapshots) {
  if (!started_ || tasks_.empty()) throw std::invalid_argument("Evolution::finishStage: no stage is running");
  if (snapshots.size() != tasks_.size()) {
    throw std::invalid_argument("Evolution::finishStage: results for " +
                                std::to_string(snapshots.size()) + " tasks, " +
                                std::to_string(tasks_.size()) + " are running");
  }
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    if (!snapshots[t].empty() && static_cast<int>(snapshots[t].size()) != tasks_[t].iterations) {
      throw std::invalid_argument("Evolution::finishStage: task " + std::to_string(t) + " has " +
                                  std::to_string(snapshots[t].size()) + " snapshots, expected " +
                                  std::to_string(tasks_[t].iterations));
    }
    for (const Snapshot& s : snapshots[t]) {
      if (static_cast<int>(s.objectives.size()) != cfg_.obj_dim) {
        throw std::invalid_argument("Evolution::finishStage: a snapshot of task " + std::to_string(t) +
                                    " has " + std::to_string(s.objectives.size()) +
                                    " objectives, expected " + std::to_string(cfg_.obj_dim));
      }
      for (double v : s.objectives) {
        if (!std::isfinite(v)) {
          throw std::invalid_argument("Evolution::finishStage: a snapshot of task " +
                                      std::to_string(t) + " has a non-finite objective");
        }
      }
    }
  }
  // archive: every snapshot, task by task
  pgmorl::Front all;
  std::vector<int64_t> ids;
  for (const auto& task_snaps : snapshots) {
    for (const Snapshot& s : task_snaps) {
      all.push_back(s.objectives);
      ids.push_back(s.policy_id);
    }
  }
  archive_.update(all, ids);
  last_snapshots_ = all;
  // offspring: graph nodes chained per task; population candidates
  std::vector<Member> candidates = population_;
  last_offspring_.clear();
  std::vector<int64_t> last_policy(tasks_.size());
  std::vector<int> last_node(tasks_.size());
  std::vector<std::string> failed_notes;
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    int node = tasks_[t].parent_node;
    if (snapshots[t].empty()) {
      // a failed task: nothing enters the archive or the graph; a baseline that continues its
      // tasks continues this one from its parent
      failed_notes.push_back("task " + std::to_string(t) + " of stage " + std::to_string(stage_) +
                             " failed: no snapshots, continued from its parent policy " +
                             std::to_string(tasks_[t].parent_policy));
      last_policy[t] = tasks_[t].parent_policy;
      last_node[t] = node;
      continue;
    }
    for (int it : offspringIterations(tasks_[t].iterations, cfg_.schedule.update_iter)) {
      const Snapshot& s = snapshots[t][it - 1];
      node = graph_.addNode(tasks_[t].weight, s.objectives, node);
      candidates.push_back({s.policy_id, node, s.objectives});
      last_offspring_.push_back(s.objectives);
    }
    last_policy[t] = snapshots[t].back().policy_id;
    last_node[t] = node;
  }
  pgmorl::Front cand_f;
  std::vector<int64_t> cand_ids;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    cand_f.push_back(candidates[i].objectives);
    cand_ids.push_back(static_cast<int64_t>(i));
  }
  buffer_.rebuild(cand_f, cand_ids);
  std::vector<Member> pop;
  for (int64_t i : buffer_.populationIds()) pop.push_back(candidates[i]);
  population_ = std::move(pop);
  iterations_done_ += tasks_.front().iterations;
  ++stage_;
  tasks_ = selectNext(last_policy, last_node);
  notes_.insert(notes_.begin(), failed_notes.begin(), failed_notes.end());
  for (const Task& t : tasks_) {
    const std::string why = pgmorl::preferenceWeightError(t.weight, static_cast<std::size_t>(cfg_.obj_dim));
    if (!why.empty()) {
      throw std::logic_error("Evolution::finishStage: selected task " + std::to_string(t.index) +
                             " has no valid preference weight: " + why);
    }
  }
  return tasks_;
}

void Evolution::setSelector(std::shared_ptr<const Selector> s) {
  if (!s) throw std::invalid_argument("Evolution::setSelector: null selector");
  if (s->algorithm() != cfg_.algorithm) {
    throw std::invalid_argument("Evolution::setSelector: a " + algorithmName(s->algorithm()) +
                                " selector for a " + algorithmName(cfg_.algorithm) + " run");
  }
  selector_ = std::move(s);
}

std::vector<Task> Evolution::selectNext(const std::vector<int64_t>& last_policy,
                                        const std::vector<int>& last_node) {
  notes_.clear();
  const int g = stage_ - 1;  // index of the next generation
  if (g >= cfg_.schedule.numGenerations()) return {};
  const SelectionInput in{cfg_,      grid_,     graph_,           archive_,
                          population_, last_policy, last_node, iterations_done_,
                          cfg_.schedule.generation_lengths[g]};
  SelectionReport report;
  std::vector<Task> out = selector_->select(in, rng_, report);
  notes_ = std::move(report.notes);
  if (report.greedy_ran) {
    last_greedy_stats_ = report.greedy_stats;
    last_greedy_seconds_ = report.greedy_seconds;
  }
  return out;
}

}  // namespace pgmorl_evolution
