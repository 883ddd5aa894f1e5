#include <pgmorl_evolution/ros/conversions.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/conversions.h>

namespace pgmorl_evolution
{
namespace
{
[[noreturn]] void bad(const std::string& what)
{
  throw std::invalid_argument("pgmorl_evolution::fromMsg: " + what);
}
}  // namespace

void toMsg(const TaskResult& in, pgmorl_msgs::TaskResult& out, uint32_t first_global_iteration)
{
  if (in.objectives.size() != in.states.size())
    throw std::invalid_argument("pgmorl_evolution::toMsg: TaskResult has " + std::to_string(in.objectives.size()) +
                                " objective vectors but " + std::to_string(in.states.size()) + " states");
  out.snapshots.clear();
  for (std::size_t i = 0; i < in.objectives.size(); ++i)
  {
    pgmorl_msgs::Snapshot s;
    s.iteration = static_cast<uint32_t>(i + 1);
    s.global_iteration = first_global_iteration + static_cast<uint32_t>(i);
    s.objectives = in.objectives[i];
    pgmorl::toMsg(in.states[i], s.policy);
    out.snapshots.push_back(std::move(s));
  }
  // the struct keeps only the evaluation steps' sum: it travels as the last snapshot's one length
  if (in.eval_steps > 0 && !out.snapshots.empty())
    out.snapshots.back().episode_lengths = { static_cast<double>(in.eval_steps) };
  out.env_steps = in.env_steps;
  pgmorl_learner::toMsg(in.timing, out.timing);
}

TaskResult fromMsg(const pgmorl_msgs::TaskResult& in)
{
  TaskResult r;
  r.env_steps = in.env_steps;
  r.timing = pgmorl_learner::fromMsg(in.timing);
  for (const auto& sn : in.snapshots)
  {
    if (sn.policy.actor_params.empty())
      bad("TaskResult snapshot of iteration " + std::to_string(sn.iteration) + " lacks its policy state");
    r.objectives.push_back(sn.objectives);
    r.states.push_back(pgmorl::fromMsg(sn.policy));
    // gap filling counts these steps against the budget: each must be a whole, positive step count
    for (std::size_t k = 0; k < sn.episode_lengths.size(); ++k)
    {
      const double len = sn.episode_lengths[k];
      if (!(len >= 1.0 && len <= 1e12 && std::floor(len) == len))
        bad("TaskResult snapshot of iteration " + std::to_string(sn.iteration) + ": episode_lengths[" +
            std::to_string(k) + "] = " + std::to_string(len) + " is not a step count");
      r.eval_steps += static_cast<uint64_t>(len);
    }
  }
  return r;
}

void toMsg(const FrontReport& in, pgmorl_msgs::ParetoFront& out)
{
  out.generation = in.generation;
  out.num_generations = in.num_generations;
  out.total_env_steps = in.total_env_steps;
  out.budget_env_steps = in.budget_env_steps;
  out.problem = in.problem;
  out.algorithm = in.algorithm;
  out.objective_names = in.objective_names;
  out.points.clear();
  for (const auto& p : in.points)
  {
    pgmorl_msgs::ObjectiveVector v;
    v.policy_id = static_cast<uint64_t>(p.policy_id);
    v.objectives = p.objectives;
    v.weight = p.weight;
    v.generation = p.generation;
    out.points.push_back(std::move(v));
  }
  out.hypervolume = in.hypervolume;
  out.sparsity = in.sparsity;
  out.reference_point = in.reference_point;
}

FrontReport fromMsg(const pgmorl_msgs::ParetoFront& in)
{
  const std::size_t m = in.objective_names.size();
  FrontReport r;
  r.generation = in.generation;
  r.num_generations = in.num_generations;
  r.total_env_steps = in.total_env_steps;
  r.budget_env_steps = in.budget_env_steps;
  r.problem = in.problem;
  r.algorithm = in.algorithm;
  r.objective_names = in.objective_names;
  for (std::size_t i = 0; i < in.points.size(); ++i)
  {
    const auto& v = in.points[i];
    if (v.objectives.size() != m)
      bad("ParetoFront.points[" + std::to_string(i) + "].objectives has " + std::to_string(v.objectives.size()) +
          " values, expected " + std::to_string(m) + " (one per objective name)");
    if (!v.weight.empty() && v.weight.size() != m)
      bad("ParetoFront.points[" + std::to_string(i) + "].weight has " + std::to_string(v.weight.size()) +
          " values, expected " + std::to_string(m) + " or none");
    FrontPoint p;
    p.policy_id = static_cast<int64_t>(v.policy_id);
    p.objectives = v.objectives;
    p.weight = v.weight;
    p.generation = v.generation;
    r.points.push_back(std::move(p));
  }
  if (in.reference_point.size() != m)
    bad("ParetoFront.reference_point has " + std::to_string(in.reference_point.size()) + " values, expected " +
        std::to_string(m));
  r.hypervolume = in.hypervolume;
  r.sparsity = in.sparsity;
  r.reference_point = in.reference_point;
  return r;
}

PickRequest fromMsg(const pgmorl_msgs::PickPolicy::Request& in)
{
  PickRequest q;
  q.objectives = in.objectives;
  q.weight = in.weight;
  q.normalized = in.normalized;
  q.interpolate = in.interpolate;
  q.blend_across = in.blend_across;
  if (in.tolerance != 0.0)
    q.tolerance = in.tolerance;
  return q;
}

void toMsg(const PickResult& in, pgmorl_msgs::PickPolicy::Response& out)
{
  out.success = in.success;
  out.message = in.message;
  out.policy_id = static_cast<uint64_t>(in.policy_id);
  out.objectives = in.objectives;
  out.weight = in.weight;
  out.generation = in.generation;
  out.score = in.score;
  pgmorl::toMsg(in.policy, out.policy);
  out.interpolated = in.interpolated;
  out.between_families = in.between_families;
  out.corner_ids.assign(in.corner_ids.begin(), in.corner_ids.end());
  out.coefficients = in.coefficients;
  out.corner_families.assign(in.corner_families.begin(), in.corner_families.end());
  out.num_families = static_cast<uint32_t>(in.num_families);
}

ConfigValue fromXmlRpc(XmlRpc::XmlRpcValue& v)
{
  using T = ConfigValue::Type;
  ConfigValue c;
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      c.type = T::kBool;
      c.b = static_cast<bool>(v);
      break;
    case XmlRpc::XmlRpcValue::TypeInt:
      c.type = T::kInt;
      c.i = static_cast<int>(v);
      break;
    case XmlRpc::XmlRpcValue::TypeDouble:
      c.type = T::kDouble;
      c.d = static_cast<double>(v);
      break;
    case XmlRpc::XmlRpcValue::TypeString:
      c.type = T::kString;
      c.s = static_cast<std::string>(v);
      break;
    case XmlRpc::XmlRpcValue::TypeStruct:
      c.type = T::kMap;
      for (auto& kv : v)
        c.map.emplace_back(kv.first, fromXmlRpc(kv.second));
      break;
    case XmlRpc::XmlRpcValue::TypeArray:
      c.type = T::kList;
      for (int i = 0; i < v.size(); ++i)
        c.list.push_back(fromXmlRpc(v[i]));
      break;
    default:
      c.type = T::kString;
      c.s = v.toXml();
  }
  return c;
}

void toMsg(const Run& run, const StageReport& r, pgmorl_msgs::GenerationStats& out)
{
  out.generation = r.stage;
  out.num_generations = static_cast<uint32_t>(run.settings().evo.schedule.numGenerations());
  out.total_env_steps = run.envSteps();
  out.budget_env_steps = run.budgetEnvSteps();
  out.population_size = static_cast<uint32_t>(run.evolution().population().size());
  out.archive_size = static_cast<uint32_t>(run.evolution().archive().size());
  out.num_tasks = r.num_tasks;
  out.hypervolume = r.archive.hypervolume;
  out.sparsity = r.archive.sparsity;
  out.rl_seconds = r.rl_seconds;
  out.selection_seconds = r.selection_seconds;
  out.elapsed_seconds = r.elapsed_seconds;
  out.eta_seconds = r.eta_seconds;
}
}  // namespace pgmorl_evolution
