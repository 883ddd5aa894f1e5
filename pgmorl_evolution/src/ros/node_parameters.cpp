// evolution_node's parameters: the problem config (loaded into the private namespace, or read from
// ~config_file / ~config_problem), the launch's overrides and the node's own keys, checked by
// makeNodeParams; and how the run was started, for its checkpoint and provenance (RunRecord).
#include "pgmorl_evolution/ros/node_parameters.h"

#include <stdexcept>

#include <pgmorl/ros/params.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/ros/conversions.h>

namespace pgmorl_evolution
{
namespace
{
// Reads one parameter of the private namespace (pgmorl::readParam: missing required key or wrong
// type -> std::invalid_argument naming the full key).
template <typename T>
bool readParam(const ros::NodeHandle& pnh, const std::string& key, T& out, bool required)
{
  return pgmorl::readParam(pnh, key, out, required, "evolution_node", " (is the problem config loaded?)");
}

}  // namespace

const std::set<std::string>& operationalKeys()
{
  static const std::set<std::string> keys = [] {
    std::set<std::string> k = nodeParamKeys();
    k.insert("resume_other_code");  // a resume by other code goes on (recorded in provenance.txt)
    return k;
  }();
  return keys;
}

// All parameters; throws std::invalid_argument naming the first bad key. The problem config
// (config/<problem>.yaml, loaded into the private namespace by the launch file) is read by the
// same strict loader as the files themselves; the node's own keys are the others allowed there.
NodeParams readNodeParameters(const ros::NodeHandle& pnh, RunRecord* record)
{
  std::string config_file, config_problem;
  readParam(pnh, "config_file", config_file, false);
  readParam(pnh, "config_problem", config_problem, false);
  XmlRpc::XmlRpcValue tree;
  if (!ros::param::get(pnh.getNamespace(), tree) || tree.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("evolution_node: no parameters under " + pnh.getNamespace() +
                                " (is the problem config loaded?)");
  ConfigValue root = fromXmlRpc(tree);
  ConfigSource source{ "evolution_node: parameters of " + pnh.getNamespace() +
                                             (config_file.empty() ? "" : " (config " + config_file + ")"),
                                         pnh.getNamespace() + "/" };
  // Without a loaded config, the node reads ~config_file, or the config of ~config_problem that its
  // package provides (run.launch without config:=), with the same strict loader.
  if (!root.find("problem"))
  {
    if (config_file.empty() && config_problem.empty())
      throw std::invalid_argument("evolution_node: no problem config: load one into " + pnh.getNamespace() +
                                  ", or set ~config_file or ~config_problem");
    if (config_file.empty())
      config_file = problemConfigPath(config_problem);
    const ConfigValue file = readYamlFile(config_file);
    if (file.type != ConfigValue::Type::kMap)
      throw std::invalid_argument(config_file + ": expected a map of settings at the top, got " + file.typeName());
    root.map.insert(root.map.begin(), file.map.begin(), file.map.end());
    source = { config_file, "" };
  }
  const ProblemConfig config =
      parseProblemConfig(root, source, operationalKeys());
  if (!config_problem.empty())
    checkConfigProblem(config, source.name, config_problem);
  NodeSettings s;
  readParam(pnh, "algorithm", s.algorithm, false);
  readParam(pnh, "seed", s.seed, false);
  readParam(pnh, "profile", s.profile, false);
  int num_tasks = 0;
  if (readParam(pnh, "num_tasks", num_tasks, false))
    s.num_tasks = num_tasks;
  readParam(pnh, "output_dir", s.output_dir, true);
  readParam(pnh, "discover", s.discover, false);
  readParam(pnh, "discover_namespace", s.discover_namespace, false);
  readParam(pnh, "discover_interval", s.discover_interval, false);
  readParam(pnh, "learners", s.learners, !s.discover);
  readParam(pnh, "server_timeout", s.server_timeout, false);
  readParam(pnh, "wait_subscribers", s.wait_subscribers, false);
  readParam(pnh, "linger", s.linger, false);
  readParam(pnh, "resume", s.resume, false);
  readParam(pnh, "overwrite", s.overwrite, false);
  readParam(pnh, "heartbeat_timeout", s.heartbeat_timeout, false);
  readParam(pnh, "lost_timeout", s.lost_timeout, false);
  readParam(pnh, "task_attempts", s.task_attempts, false);
  readParam(pnh, "learner_failures", s.learner_failures, false);
  readParam(pnh, "hang_factor", s.hang_factor, false);
  readParam(pnh, "hang_floor", s.hang_floor, false);
  bool resume_other_code = false;
  readParam(pnh, "resume_other_code", resume_other_code, false);
  NodeParams p;
  try
  {
    p = makeNodeParams(config, s);
  }
  catch (const BadNodeParam& e)
  {
    throw std::invalid_argument("evolution_node: parameter " + pnh.resolveName(e.key) + " " + e.why());
  }
  *record = runRecord(root, p, operationalKeys(), resume_other_code);
  return p;
}

}  // namespace pgmorl_evolution
