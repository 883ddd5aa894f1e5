// Fronts as published after a stage (front_report.h).
#include "pgmorl_evolution/front_report.h"

#include <algorithm>
#include <utility>

#include "pgmorl/hypervolume.h"

namespace pgmorl_evolution {

namespace {

// metrics: the front HV and sparsity are computed on, in the order the run holds it
FrontReport report(const Run& run, uint32_t stage, const std::vector<std::pair<int64_t, pgmorl::Objectives>>& pts,
                   const pgmorl::Front& metrics) {
  const RunSettings& s = run.settings();
  FrontReport r;
  r.generation = stage;
  r.num_generations = static_cast<uint32_t>(s.evo.schedule.numGenerations());
  r.total_env_steps = run.envSteps();
  r.budget_env_steps = run.budgetEnvSteps();
  r.problem = s.problem;
  r.algorithm = algorithmName(s.evo.algorithm);
  r.objective_names = s.objective_names;
  for (const auto& pt : pts) {
    FrontPoint p;
    p.policy_id = pt.first;
    p.objectives = pt.second;
    if (run.hasPolicy(pt.first)) {
      p.weight = run.policy(pt.first).weight;
      p.generation = run.policy(pt.first).generation;
    }
    r.points.push_back(std::move(p));
  }
  r.hypervolume = pgmorl::hypervolume(metrics);
  r.sparsity = pgmorl::sparsity(metrics);
  r.reference_point.assign(static_cast<std::size_t>(s.evo.obj_dim), 0.0);
  return r;
}

}  // namespace

FrontReport archiveReport(const Run& run, uint32_t stage) {
  std::vector<std::pair<int64_t, pgmorl::Objectives>> pts;
  for (const auto& e : run.evolution().archive().entries()) pts.emplace_back(e.id, e.objectives);
  return report(run, stage, pts, run.evolution().archive().objectives());
}

FrontReport populationReport(const Run& run, uint32_t stage) {
  std::vector<std::pair<int64_t, pgmorl::Objectives>> pts;
  pgmorl::Front f;
  for (const auto& m : run.evolution().population()) {
    pts.emplace_back(m.policy_id, m.objectives);
    f.push_back(m.objectives);
  }
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.second[0] < b.second[0]; });
  return report(run, stage, pts, f);
}

}  // namespace pgmorl_evolution
