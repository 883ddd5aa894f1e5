// meta_node: the META baseline (pgmorl_learner::runMeta) in the ROS graph. run.launch starts it
// instead of evolution_node when algorithm:=meta. The outer TRPO update, the budget plan, the
// checkpoint and the outputs are runMeta's; every meta-batch and the adaptation go to the
// learners as META goals of pgmorl_msgs/Task (one goal per task, the free learners in turn), so
// the tasks of a meta-batch are collected in parallel and the run gives the numbers of the
// in-process run (pgmorl_meta) with the same settings and seed.
// The budget is the PGMORL run's on the same problem and profile (num_tasks x steps_per_env x
// num_envs x T_total of the config); docs/META.md has the split and the settings.
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <pgmorl/hypervolume.h>
#include <pgmorl/pareto.h>
#include <pgmorl/ros/params.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/front_report.h>
#include <pgmorl_evolution/output.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_learner/meta.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_sim/env.h>

namespace
{
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using TaskClient = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;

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
  // dispatch
  int task_attempts = 3;
  double heartbeat_timeout = 600.0, lost_timeout = 5.0, server_timeout = 60.0;
  pgmorl_learner::MetaConfig meta;  // problem, budget and eval_episodes from the config
};

// Every private parameter meta_node reads; any other one is refused (a misspelt setting would
// otherwise be ignored and the run made with the default).
const std::set<std::string>& knownParams()
{
  static const std::set<std::string> k = {
    "config_file", "config_problem", "output_dir", "profile", "seed", "num_tasks", "learners", "resume", "overwrite",
    "wait_subscribers", "linger", "task_attempts", "heartbeat_timeout", "lost_timeout", "server_timeout",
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
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& n : names)
  {
    if (n.compare(0, prefix.size(), prefix) != 0)
      continue;
    const std::string key = n.substr(prefix.size(), n.find('/', prefix.size()) - prefix.size());
    if (!knownParams().count(key))
    {
      std::string known;
      for (const std::string& k : knownParams())
        known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("meta_node: unknown parameter " + pnh.resolveName(key) + " (known: " + known + ")");
    }
  }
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
  readParam(pnh, "task_attempts", p.task_attempts, false);
  if (p.task_attempts < 1 || p.task_attempts > 100)
    badValue(pnh, "task_attempts", "must be in 1..100");
  for (auto [key, val] : { std::pair<const char*, double*>{ "heartbeat_timeout", &p.heartbeat_timeout },
                           { "lost_timeout", &p.lost_timeout },
                           { "server_timeout", &p.server_timeout } })
  {
    readParam(pnh, key, *val, false);
    if (!(*val > 0) || !std::isfinite(*val))
      badValue(pnh, key, "must be finite and > 0");
  }

  // the run's config: problem, PGMORL's budget of this profile, the evaluation episodes
  const pgmorl_evolution::ProblemConfig pc = pgmorl_evolution::loadProblemConfig(p.config_file);
  if (!p.config_problem.empty())
    pgmorl_evolution::checkConfigProblem(pc, p.config_file, p.config_problem);
  const pgmorl_evolution::RunConfig rc = pc.run(p.profile);
  pgmorl_learner::MetaConfig& m = p.meta;
  m.problem = rc.problem;
  m.seed = p.seed;
  const int tasks = p.num_tasks > 0 ? p.num_tasks : rc.evolution.num_tasks;
  m.env_steps = static_cast<uint64_t>(tasks) * static_cast<uint64_t>(rc.learner.steps_per_env) *
                static_cast<uint64_t>(rc.learner.num_envs) * static_cast<uint64_t>(rc.evolution.schedule.total_iters);
  m.eval_episodes = rc.learner.eval_episodes;
  // META's own settings (defaults: docs/META.md); env_steps replaces the budget (short test runs)
  int env_steps = 0;
  if (readParam(pnh, "env_steps", env_steps, false))
  {
    if (env_steps < 1)
      badValue(pnh, "env_steps", "must be >= 1, got " + std::to_string(env_steps));
    m.env_steps = static_cast<uint64_t>(env_steps);
  }
  readParam(pnh, "meta_batch", m.meta_batch, false);
  readParam(pnh, "fast_batch", m.fast_batch, false);
  readParam(pnh, "inner_steps", m.inner_steps, false);
  readParam(pnh, "fast_lr", m.fast_lr, false);
  readParam(pnh, "first_order", m.first_order, false);
  readParam(pnh, "max_kl", m.max_kl, false);
  readParam(pnh, "adapt_fraction", m.adapt_fraction, false);
  readParam(pnh, "adapt_weights", m.adapt_weights, false);
  readParam(pnh, "adapt_steps", m.adapt_steps, false);
  readParam(pnh, "rollout_steps", m.rollout_steps, false);
  // the outer update's threads: every core by default (the learners idle meanwhile; the count never
  // changes a result)
  m.num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  readParam(pnh, "num_threads", m.num_threads, false);
  try
  {
    pgmorl_learner::planMeta(m);  // validates too
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument(std::string("meta_node: ") + e.what());
  }
  return p;
}

// The learners as a MetaDispatchFn: a queue of the list's specs; the next free, connected learner
// gets the next spec. A learner that is lost (server gone for lost_timeout, no feedback for
// heartbeat_timeout, or the goal lost) gives its spec back to the front of the queue; a spec that
// fails (ABORTED, REJECTED, PREEMPTED, or an outcome that does not fit) goes to the back and ends
// the run after task_attempts failures (the outer update needs every task).
class LearnerDispatch
{
public:
  explicit LearnerDispatch(const NodeParams& p) : p_(p)
  {
    for (const std::string& name : p_.learners)
    {
      Slot s;
      s.name = name;
      s.client = std::make_unique<TaskClient>(name, true);
      slots_.push_back(std::move(s));
    }
  }

  // Waits up to server_timeout for at least one learner.
  void connect()
  {
    const auto t0 = Clock::now();
    while (ros::ok())
    {
      int n = 0;
      for (Slot& s : slots_)
        n += s.client->isServerConnected() ? 1 : 0;
      if (n > 0)
      {
        ros::WallDuration(0.5).sleep();  // let the others come up too
        n = 0;
        for (Slot& s : slots_)
          n += s.client->isServerConnected() ? 1 : 0;
        ROS_INFO("meta_node: %d of %zu learner(s) connected", n, slots_.size());
        return;
      }
      if (secondsSince(t0) > p_.server_timeout)
        throw std::runtime_error("meta_node: no learner action server came up within ~server_timeout = " +
                                 std::to_string(p_.server_timeout) + " s");
      ros::WallDuration(0.05).sleep();
    }
  }

  std::vector<pgmorl_learner::MetaTaskOutcome> operator()(const std::vector<pgmorl_learner::MetaTaskSpec>& specs)
  {
    const size_t n = specs.size();
    std::vector<std::optional<pgmorl_learner::MetaTaskOutcome>> out(n);
    std::vector<int> failures(n, 0);
    std::deque<size_t> queue;
    for (size_t i = 0; i < n; ++i)
      queue.push_back(i);
    size_t done = 0;
    auto none_since = Clock::now();
    while (done < n)
    {
      if (!ros::ok())
        throw std::runtime_error("meta_node: shut down while tasks were out");
      bool any_connected = false;
      for (Slot& s : slots_)
      {
        const bool up = s.client->isServerConnected();
        any_connected = any_connected || up;
        if (s.task < 0)
        {
          if (!up || queue.empty())
            continue;
          s.task = static_cast<int>(queue.front());
          queue.pop_front();
          send(s, specs[static_cast<size_t>(s.task)]);
          continue;
        }
        const size_t t = static_cast<size_t>(s.task);
        // lost: unreachable for lost_timeout, silent for heartbeat_timeout
        if (!up)
        {
          if (!s.gone)
            s.gone = true, s.gone_since = Clock::now();
        }
        else
          s.gone = false;
        const uint64_t heard = s.heard->load();
        if (heard != s.heard_count)
          s.heard_count = heard, s.heard_at = Clock::now();
        std::string lost;
        if (s.gone && secondsSince(s.gone_since) > p_.lost_timeout)
          lost = "its action server is gone";
        else if (secondsSince(s.heard_at) > p_.heartbeat_timeout)
          lost = "no feedback for ~heartbeat_timeout";
        const actionlib::SimpleClientGoalState st = s.client->getState();
        if (lost.empty() && st == actionlib::SimpleClientGoalState::LOST)
          lost = "the goal was lost";
        if (!lost.empty())
        {
          ROS_WARN("meta_node: learner %s lost (%s); its task %zu goes back to the queue", s.name.c_str(), lost.c_str(),
                   t);
          ++lost_learners_;
          reset(s);
          queue.push_front(t);
          continue;
        }
        if (!st.isDone())
          continue;
        std::string why;
        if (st == actionlib::SimpleClientGoalState::SUCCEEDED)
        {
          const auto res = s.client->getResult();
          try
          {
            if (!res || !res->success)
              throw std::runtime_error(res ? res->message : "no result");
            pgmorl_learner::MetaTaskOutcome o =
                pgmorl_learner::outcomeFromResult(*res, specs[t].policy.shape.obs_dim);
            why = o.check(specs[t]);
            if (why.empty())
              out[t] = std::move(o), ++done;
          }
          catch (const std::exception& e)
          {
            why = e.what();
          }
        }
        else
        {
          const auto res = s.client->getResult();
          why = st.toString() + ": " + (res && !res->message.empty() ? res->message : st.getText());
        }
        s.task = -1;
        if (!why.empty())
        {
          ++failures[t];
          ROS_WARN("meta_node: task %zu failed on %s (attempt %d of %d): %s", t, s.name.c_str(), failures[t],
                   p_.task_attempts, why.c_str());
          if (failures[t] >= p_.task_attempts)
            throw std::runtime_error("meta_node: task " + std::to_string(t) + " failed " +
                                     std::to_string(failures[t]) + " times, last: " + why);
          queue.push_back(t);
        }
      }
      if (any_connected)
        none_since = Clock::now();
      else if (secondsSince(none_since) > p_.server_timeout)
        throw std::runtime_error("meta_node: no learner reachable for ~server_timeout = " +
                                 std::to_string(p_.server_timeout) + " s");
      ros::WallDuration(0.002).sleep();
    }
    std::vector<pgmorl_learner::MetaTaskOutcome> res;
    res.reserve(n);
    for (auto& o : out)
      res.push_back(std::move(*o));
    return res;
  }

  int lostLearners() const { return lost_learners_; }

private:
  struct Slot
  {
    std::string name;
    std::unique_ptr<TaskClient> client;
    int task = -1;
    std::shared_ptr<std::atomic<uint64_t>> heard = std::make_shared<std::atomic<uint64_t>>(0);
    uint64_t heard_count = 0;
    Clock::time_point heard_at;
    bool gone = false;
    Clock::time_point gone_since;
  };

  void send(Slot& s, const pgmorl_learner::MetaTaskSpec& spec)
  {
    pgmorl_msgs::TaskGoal g;
    g.task_id = ++next_id_;
    pgmorl_learner::toGoal(spec, g);
    auto heard = s.heard;
    s.client->sendGoal(g, TaskClient::SimpleDoneCallback(), TaskClient::SimpleActiveCallback(),
                       [heard](const pgmorl_msgs::TaskFeedbackConstPtr&) { ++*heard; });
    s.heard_at = Clock::now();
    s.heard_count = s.heard->load();
    s.gone = false;
  }

  void reset(Slot& s)
  {
    s.client->cancelAllGoals();
    s.client = std::make_unique<TaskClient>(s.name, true);
    s.heard = std::make_shared<std::atomic<uint64_t>>(0);
    s.task = -1;
    s.gone = false;
  }

  const NodeParams& p_;
  std::vector<Slot> slots_;
  uint64_t next_id_ = 0;
  int lost_learners_ = 0;
};

void writeAtomically(const std::string& path, const std::string& text)
{
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!(f << text))
      throw std::runtime_error("meta_node: cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("meta_node: cannot rename " + tmp + " to " + path);
}

int run(ros::NodeHandle& nh, const NodeParams& p)
{
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(p.meta.problem);
  const std::string summary = p.output_dir + "/run_summary.txt";
  // one run per folder: a second node on an existing output_dir stops here, before it reads or changes
  // anything; a new folder is locked when it is made (below)
  std::optional<pgmorl_evolution::OutputDirLock> lock;
  if (fs::exists(p.output_dir))
    lock.emplace(p.output_dir);
  const bool has_run = fs::exists(p.output_dir + "/meta_checkpoint/state.txt") ||
                       fs::exists(p.output_dir + "/policies/manifest.csv") || fs::exists(summary);
  if (has_run && !p.resume && !p.overwrite)
    throw std::invalid_argument("meta_node: " + p.output_dir +
                                " already holds a run: pass resume:=true to continue it or overwrite:=true to start "
                                "over (or choose another output_dir); nothing was changed");
  if (p.resume && !fs::exists(p.output_dir + "/meta_checkpoint/state.txt"))
    throw std::runtime_error("meta_node: resume:=true but there is no checkpoint " + p.output_dir +
                             "/meta_checkpoint/state.txt");
  ros::Publisher front_pub = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);
  LearnerDispatch learners(p);
  learners.connect();  // nothing is written before a learner is there
  if (p.overwrite && has_run)
  {
    ROS_WARN("meta_node: overwrite:=true: the earlier run in %s is replaced", p.output_dir.c_str());
    for (const char* f : { "meta_checkpoint", "policies", "run_summary.txt", "front.txt", "adapted.csv", "meta_log.csv",
                           "meta.policy" })
      fs::remove_all(p.output_dir + "/" + f);
  }
  fs::create_directories(p.output_dir);
  if (!lock)
    lock.emplace(p.output_dir);
  fs::remove(summary);
  const auto tw = Clock::now();
  while (ros::ok() && static_cast<int>(front_pub.getNumSubscribers()) < p.wait_subscribers && secondsSince(tw) < 30.0)
    ros::WallDuration(0.05).sleep();

  const pgmorl_learner::MetaPlan plan = pgmorl_learner::planMeta(p.meta);
  const auto t0 = Clock::now();
  const pgmorl_learner::MetaResult r = pgmorl_learner::runMeta(
      p.meta, p.output_dir, p.resume, [](const std::string& s) { ROS_INFO("meta_node: %s", s.c_str()); },
      [&learners](const std::vector<pgmorl_learner::MetaTaskSpec>& specs) { return learners(specs); });
  if (!ros::ok())
    throw std::runtime_error("meta_node: shut down before the run finished");

  // the front, as the other algorithms publish their archive
  pgmorl::ParetoArchive archive(info.obj_dim);
  for (const pgmorl_learner::AdaptedPolicy& a : r.adapted)
    archive.update({ a.objectives }, { a.id });
  pgmorl_evolution::FrontReport rep;
  rep.generation = static_cast<uint32_t>(plan.meta_iterations);
  rep.num_generations = static_cast<uint32_t>(plan.meta_iterations);
  rep.total_env_steps = r.env_steps;
  rep.budget_env_steps = p.meta.env_steps;
  rep.problem = info.name;
  rep.algorithm = "meta";
  rep.objective_names = info.objective_names;
  for (const pgmorl::ArchiveEntry& e : archive.entries())
  {
    pgmorl_evolution::FrontPoint fp;
    fp.policy_id = e.id;
    fp.objectives = e.objectives;
    fp.weight = r.adapted[static_cast<size_t>(e.id)].weight;
    fp.generation = rep.generation;
    rep.points.push_back(std::move(fp));
  }
  const pgmorl::Front front = archive.objectives();
  rep.hypervolume = pgmorl::hypervolume(front);
  rep.sparsity = pgmorl::sparsity(front);
  rep.reference_point.assign(static_cast<size_t>(info.obj_dim), 0.0);
  pgmorl_msgs::ParetoFront msg;
  pgmorl_evolution::toMsg(rep, msg);
  msg.header.stamp = ros::Time::now();
  front_pub.publish(msg);

  std::ostringstream o;
  o.precision(17);
  o << "problem " << info.name << "\n"
    << "algorithm meta\n"
    << "seed " << p.seed << "\n"
    << "profile " << p.profile << "\n"
    << "env_steps " << r.env_steps << "\n"
    << "budget_env_steps " << p.meta.env_steps << "\n"
    << "meta_iterations " << plan.meta_iterations << "\n"
    << "meta_env_steps " << plan.meta_steps << "\n"
    << "adapt_weights " << plan.adapt_weights << "\n"
    << "adapt_env_steps " << plan.adapt_steps << "\n"
    << "wall_seconds " << secondsSince(t0) << "\n"
    << "archive_size " << front.size() << "\n"
    << "hypervolume " << rep.hypervolume << "\n"
    << "sparsity " << rep.sparsity << "\n"
    << "failed_tasks 0\n"
    << "lost_learners " << learners.lostLearners() << "\n";
  writeAtomically(summary, o.str());  // last: its presence marks a finished run
  ROS_INFO("meta_node: finished in %.1f s: %zu front points of %d adapted policies, HV %.6g, sparsity %.6g, %lu env "
           "steps of %lu; output in %s",
           secondsSince(t0), front.size(), plan.adapt_weights, rep.hypervolume, rep.sparsity,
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
    ROS_FATAL("%s", e.what());
    return 1;
  }
}
