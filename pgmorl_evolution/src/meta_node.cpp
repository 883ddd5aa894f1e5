// meta_node: the META baseline (pgmorl_learner::runMeta) in the ROS graph. run.launch starts it
// instead of evolution_node when algorithm:=meta. The outer TRPO update, the budget plan, the
// checkpoint and the outputs are runMeta's; every meta-batch and the adaptation go to the
// learners as META goals of pgmorl_msgs/Task (one goal per task, the free learners in turn), so
// the tasks of a meta-batch are collected in parallel and the run gives the numbers of the
// in-process run (pgmorl_meta) with the same settings and seed. The dispatch (failover, retries,
// learners set aside, the hang deadline) is MetaPool's (meta_run.h, with the run folder and the
// summary), each learner an ActionMetaLearner; this node reads its parameters and runs the topics.
// The budget is the PGMORL run's on the same problem and profile (num_tasks x steps_per_env x
// num_envs x T_total of the config); docs/META.md has the split and the settings.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <ros/ros.h>

#include <pgmorl/ros/params.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/meta_run.h>
#include <pgmorl_evolution/provenance.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_evolution/ros/meta_learner.h>
#include <pgmorl_learner/meta.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_sim/env.h>

namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <typename T>
bool readParam(const ros::NodeHandle& pnh, const std::string& key, T& out, bool required)
{
  return pgmorl::readParam(pnh, key, out, required, "meta_node");
}

[[noreturn]] void badValue(const ros::NodeHandle& pnh, const std::string& key, const std::string& why)
{
  throw std::invalid_argument("meta_node: parameter " + pnh.resolveName(key) + " " + why);
}

struct NodeParams
{
  std::string config_file, config_problem, profile = "quick", output_dir;
  uint64_t seed = 0;
  int num_tasks = 0;  // 0: the config's evolution/num_tasks
  std::vector<std::string> learners;
  bool resume = false, overwrite = false;
  int wait_subscribers = 0;
  double linger = 2.0;
  pgmorl_evolution::PoolSettings pool;  // the dispatch: attempts, timeouts, learners set aside
  pgmorl_learner::MetaConfig meta;  // problem, budget and eval_episodes from the config
};

// Every private parameter meta_node reads; any other one is refused (a misspelt setting would
// otherwise be ignored and the run made with the default).
const std::set<std::string>& knownParams()
{
  static const std::set<std::string> k = {
    "config_file", "config_problem", "output_dir", "profile", "seed", "num_tasks", "learners", "resume", "overwrite",
    "wait_subscribers", "linger", "task_attempts", "heartbeat_timeout", "lost_timeout", "server_timeout",
    "learner_failures", "hang_factor", "hang_floor",
    "env_steps", "meta_batch", "fast_batch", "inner_steps", "fast_lr", "first_order", "max_kl", "adapt_fraction",
    "adapt_weights", "adapt_steps", "rollout_steps", "num_threads"
  };
  return k;
}

NodeParams readParameters(const ros::NodeHandle& pnh)
{
  NodeParams p;
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string unknown = pgmorl_evolution::unknownParam(names, pnh.getNamespace(), knownParams());
  if (!unknown.empty())
    throw std::invalid_argument("meta_node: unknown parameter " + unknown);
  // ~config_file, or the config that ~config_problem's package provides (run.launch without config:=)
  readParam(pnh, "config_file", p.config_file, false);
  readParam(pnh, "config_problem", p.config_problem, false);
  if (p.config_file.empty() && p.config_problem.empty())
    badValue(pnh, "config_file", "is missing (give it, or ~config_problem, whose package provides the config)");
  if (p.config_file.empty())
    p.config_file = pgmorl_evolution::problemConfigPath(p.config_problem);
  readParam(pnh, "output_dir", p.output_dir, true);
  readParam(pnh, "profile", p.profile, false);
  int seed = 0;
  readParam(pnh, "seed", seed, false);
  if (seed < 0)
    badValue(pnh, "seed", "must be >= 0, got " + std::to_string(seed));
  p.seed = static_cast<uint64_t>(seed);
  readParam(pnh, "num_tasks", p.num_tasks, false);
  if (p.num_tasks < 0 || p.num_tasks > pgmorl_evolution::kMaxTasks)
    badValue(pnh, "num_tasks", "must be in 1.." + std::to_string(pgmorl_evolution::kMaxTasks));
  readParam(pnh, "learners", p.learners, true);
  if (p.learners.empty())
    badValue(pnh, "learners", "is empty (at least one learner action is needed)");
  readParam(pnh, "resume", p.resume, false);
  readParam(pnh, "overwrite", p.overwrite, false);
  if (p.resume && p.overwrite)
    badValue(pnh, "overwrite", "cannot be true together with resume");
  readParam(pnh, "wait_subscribers", p.wait_subscribers, false);
  if (p.wait_subscribers < 0 || p.wait_subscribers > 1000)
    badValue(pnh, "wait_subscribers", "must be in 0..1000, got " + std::to_string(p.wait_subscribers));
  readParam(pnh, "linger", p.linger, false);
  if (!(p.linger >= 0 && p.linger <= 3600))
    badValue(pnh, "linger", "must be in [0, 3600] s");
  // the dispatch's settings (names and defaults of PoolSettings)
  pgmorl_evolution::PoolSettings& ps = p.pool;
  ps.poll_interval = 0.002;
  for (auto [key, val] : { std::pair<const char*, int*>{ "task_attempts", &ps.task_attempts },
                           { "learner_failures", &ps.learner_failures } })
    readParam(pnh, key, *val, false);
  for (auto [key, val] : { std::pair<const char*, double*>{ "heartbeat_timeout", &ps.heartbeat_timeout },
                           { "lost_timeout", &ps.lost_timeout }, { "server_timeout", &ps.server_timeout },
                           { "hang_factor", &ps.hang_factor }, { "hang_floor", &ps.hang_floor } })
    readParam(pnh, key, *val, false);
  try
  {
    ps.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("meta_node: a parameter under " + pnh.getNamespace() + " is bad: " + e.what());
  }
  // the run's config: problem, PGMORL's budget of this profile, the evaluation episodes
  const pgmorl_evolution::ProblemConfig pc = pgmorl_evolution::loadProblemConfig(p.config_file);
  if (!p.config_problem.empty())
    pgmorl_evolution::checkConfigProblem(pc, p.config_file, p.config_problem);
  const pgmorl_evolution::RunConfig rc = pc.run(p.profile);
  pgmorl_learner::MetaConfig& m = p.meta;
  m = pgmorl_evolution::metaConfigOf(rc, p.num_tasks);
  m.seed = p.seed;
  // META's own settings (defaults: docs/META.md); env_steps replaces the budget (short test runs)
  int env_steps = 0;
  if (readParam(pnh, "env_steps", env_steps, false))
  {
    if (env_steps < 1)
      badValue(pnh, "env_steps", "must be >= 1, got " + std::to_string(env_steps));
    m.env_steps = static_cast<uint64_t>(env_steps);
  }
  // the outer update's threads: every core by default (the learners idle meanwhile; the count never
  // changes a result)
  m.num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // the batch sizes a user gives are kept; the others are fitted to a small budget below
  pgmorl_learner::MetaFixed fixed;
  fixed.meta_batch = readParam(pnh, "meta_batch", m.meta_batch, false);
  fixed.fast_batch = readParam(pnh, "fast_batch", m.fast_batch, false);
  for (auto [key, val] : { std::pair<const char*, int*>{ "inner_steps", &m.inner_steps },
                           { "adapt_weights", &m.adapt_weights }, { "adapt_steps", &m.adapt_steps },
                           { "rollout_steps", &m.rollout_steps }, { "num_threads", &m.num_threads } })
    readParam(pnh, key, *val, false);
  for (auto [key, val] : { std::pair<const char*, double*>{ "fast_lr", &m.fast_lr }, { "max_kl", &m.max_kl },
                           { "adapt_fraction", &m.adapt_fraction } })
    readParam(pnh, key, *val, false);
  readParam(pnh, "first_order", m.first_order, false);
  try
  {
    std::string note;
    m = pgmorl_learner::fitMetaToBudget(m, fixed, &note);  // validates too
    if (!note.empty())
      ROS_INFO("meta_node: %s", note.c_str());
    pgmorl_learner::planMeta(m);
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument(std::string("meta_node: ") + e.what());
  }
  return p;
}

void logPoolEvent(const pgmorl_evolution::PoolEvent& e, const NodeParams& p)
{
  using Kind = pgmorl_evolution::PoolEvent::Kind;
  if (e.kind == Kind::kLost)
    ROS_WARN("meta_node: learner %s lost (%s); its task %d goes back to the queue", e.learner.c_str(),
             e.message.c_str(), e.task);
  else if (e.kind == Kind::kRetry)
    ROS_WARN("meta_node: task %d failed on %s (attempt %d of %d%s): %s", e.task, e.learner.c_str(), e.attempt,
             p.pool.task_attempts, e.counted ? "" : ", not counted: the learner fails other tasks too",
             e.message.c_str());
  else if (e.kind == Kind::kDropped)
    ROS_ERROR("meta_node: task %d failed %d times, the run ends: %s", e.task, e.attempt, e.message.c_str());
  else if (e.kind == Kind::kSetAside)
    ROS_ERROR("meta_node: learner %s is set aside after %d tasks failed in a row; last: %s", e.learner.c_str(),
              e.attempt, e.message.c_str());
}

// Waits up to server_timeout for at least one learner (nothing is written before one is there).
void waitForLearners(pgmorl_evolution::MetaPool& pool, double server_timeout)
{
  auto count = [&pool] {
    size_t n = 0;
    for (size_t i = 0; i < pool.size(); ++i)
      n += pool.client(i).connected() ? 1 : 0;
    return n;
  };
  for (const auto t0 = Clock::now(); ros::ok() && count() == 0; ros::WallDuration(0.05).sleep())
    if (secondsSince(t0) > server_timeout)
      throw std::runtime_error("meta_node: no learner action server came up within ~server_timeout = " +
                               std::to_string(server_timeout) + " s");
  ros::WallDuration(0.5).sleep();  // let the others come up too
  ROS_INFO("meta_node: %zu of %zu learner(s) connected", count(), pool.size());
}

int run(ros::NodeHandle& nh, const NodeParams& p)
{
  const pgmorl_sim::ProblemDescription& info = pgmorl_sim::describe(p.meta.problem);
  pgmorl_evolution::MetaRunFolder folder(p.output_dir, p.resume, p.overwrite);
  ros::Publisher front_pub = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);
  std::vector<std::unique_ptr<pgmorl_evolution::MetaLearnerClient>> clients;
  auto ids = std::make_shared<uint64_t>(0);
  for (const std::string& name : p.learners)
    clients.push_back(std::make_unique<pgmorl_evolution::ActionMetaLearner>(name, ids));
  pgmorl_evolution::MetaPool pool(std::move(clients), p.pool);
  pool.onEvent([&p](const pgmorl_evolution::PoolEvent& e) { logPoolEvent(e, p); });
  waitForLearners(pool, p.pool.server_timeout);
  if (folder.prepare())
    ROS_WARN("meta_node: overwrite:=true: the earlier run in %s is replaced", p.output_dir.c_str());
  // the code, build, machine and settings that make this run, before it computes anything
  pgmorl_evolution::recordProvenance(
      p.output_dir, pgmorl_evolution::metaConfigYaml(pgmorl_evolution::readYamlFile(p.config_file), p.meta), p.resume);
  const auto tw = Clock::now();
  while (ros::ok() && static_cast<int>(front_pub.getNumSubscribers()) < p.wait_subscribers && secondsSince(tw) < 30.0)
    ros::WallDuration(0.05).sleep();

  const auto t0 = Clock::now();
  const pgmorl_learner::MetaResult r = pgmorl_learner::runMeta(
      p.meta, p.output_dir, p.resume, [](const std::string& s) { ROS_INFO("meta_node: %s", s.c_str()); },
      pgmorl_evolution::poolDispatch(pool, [] { return ros::ok(); }));
  if (!ros::ok())
    throw std::runtime_error("meta_node: shut down before the run finished");

  const pgmorl_evolution::FrontReport rep = pgmorl_evolution::metaFrontReport(r, info, p.meta.env_steps);
  pgmorl_msgs::ParetoFront msg;
  pgmorl_evolution::toMsg(rep, msg);
  msg.header.stamp = ros::Time::now();
  front_pub.publish(msg);
  const double wall = secondsSince(t0);
  // last: its presence marks a finished run
  pgmorl_evolution::writeMetaSummary(
      p.output_dir, pgmorl_evolution::metaSummaryText(rep, r.plan, { p.seed, p.profile, wall, pool.lostLearners() }));
  ROS_INFO("meta_node: finished in %.1f s: %zu front points of %d adapted policies, HV %.6g, sparsity %.6g, %lu env "
           "steps of %lu; output in %s",
           wall, rep.points.size(), r.plan.adapt_weights, rep.hypervolume, rep.sparsity,
           static_cast<unsigned long>(r.env_steps), static_cast<unsigned long>(p.meta.env_steps),
           p.output_dir.c_str());
  ros::WallDuration(p.linger).sleep();
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines reach a pipe as they are written
  ros::init(argc, argv, "meta_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try
  {
    pgmorl_sim::installMujocoHandlers();
    const NodeParams p = readParameters(pnh);
    return run(nh, p);
  }
  catch (const std::exception& e)
  {
    // the library's messages (run folder, dispatch) do not name the node
    const std::string what = e.what();
    ROS_FATAL("%s%s", what.rfind("meta_node: ", 0) == 0 ? "" : "meta_node: ", what.c_str());
    return 1;
  }
}
