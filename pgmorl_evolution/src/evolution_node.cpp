// evolution_node: one PGMORL run (or a baseline) over any number of learner_nodes. Reads the
// problem config (loaded into the private namespace by the launch file) and the launch
// overrides, hands each stage's tasks to the learners as they become free, feeds every
// iteration's snapshot to pgmorl_evolution::Evolution, publishes the archive, the population and
// statistics (latched) per stage, writes the reference's text layout per stage and, at the end,
// the archive's policy states with a manifest. Single-threaded main loop; actionlib clients
// spin their own thread. Exit code 0 on a finished run, 1 on bad parameters or a failed task.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <pgmorl/hypervolume.h>
#include <pgmorl/policy_state.h>
#include <pgmorl/weights.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_evolution/evolution.h>
#include <pgmorl_evolution/output.h>
#include <pgmorl_msgs/GenerationStats.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>

namespace
{
using Clock = std::chrono::steady_clock;
using TaskClient = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;

double secondsSince(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Everything the node reads at start, validated before anything is written.
struct NodeParams
{
  std::string problem;                 // registry name
  std::string algorithm_name = "pgmorl";
  uint64_t seed = 0;                   // run seed (network inits, selection RNG, env seeds)
  std::string profile = "paper";       // budget profile section profile_<name>
  std::string output_dir;              // run folder (created at the first stage end)
  std::vector<std::string> learners;   // action namespaces of the learner_nodes
  double env_steps_per_task = 0;       // per-task budget [env steps]
  int steps_per_env = 2048;            // rollout length per env per iteration [steps]
  int num_envs = 4;                    // envs per task [-]
  int eval_episodes = 1;               // root evaluation episodes [-]
  double server_timeout = 60.0;        // wait for each learner's action server [s]
  int wait_subscribers = 0;            // front subscribers to wait for before starting [-]
  double linger = 2.0;                 // stay up after the last publication [s]
  pgmorl_evolution::EvolutionConfig evo;
};

// Reads one parameter of the private namespace. required: missing -> error; present with the
// wrong type -> error; both name the full key.
template <typename T>
bool readParam(const ros::NodeHandle& pnh, const std::string& key, T& out, bool required)
{
  if (!pnh.hasParam(key))
  {
    if (required)
      throw std::invalid_argument("evolution_node: required parameter " + pnh.resolveName(key) +
                                  " is missing (is the problem config loaded?)");
    return false;
  }
  if (!pnh.getParam(key, out))
  {
    XmlRpc::XmlRpcValue v;
    pnh.getParam(key, v);
    std::string shown = v.valid() ? v.toXml() : "?";
    if (shown.size() > 80)
      shown = shown.substr(0, 80) + "...";
    throw std::invalid_argument("evolution_node: parameter " + pnh.resolveName(key) + " has the wrong type: " +
                                shown +
                                (v.getType() == XmlRpc::XmlRpcValue::TypeString
                                     ? " (a string; note YAML 1.1 reads 1.0e6 as a string, write 1.0e+6)"
                                     : ""));
  }
  return true;
}

[[noreturn]] void badValue(const ros::NodeHandle& pnh, const std::string& key, const std::string& why)
{
  throw std::invalid_argument("evolution_node: parameter " + pnh.resolveName(key) + " " + why);
}

// All parameters; throws std::invalid_argument naming the first bad key.
NodeParams readParameters(const ros::NodeHandle& pnh)
{
  NodeParams p;
  readParam(pnh, "problem", p.problem, true);
  pgmorl_sim::ProblemInfo info;
  const pgmorl_evolution::ProblemSettings* settings = nullptr;
  try
  {
    info = pgmorl_sim::problemInfo(p.problem);
    settings = &pgmorl_evolution::problemSettings(p.problem);
  }
  catch (const std::exception& e)
  {
    badValue(pnh, "problem", "= '" + p.problem + "' is not a known problem (" + e.what() + ")");
  }
  readParam(pnh, "algorithm", p.algorithm_name, false);
  pgmorl_evolution::Algorithm alg;
  try
  {
    alg = pgmorl_evolution::parseAlgorithm(p.algorithm_name);
  }
  catch (const std::exception& e)
  {
    badValue(pnh, "algorithm", "= '" + p.algorithm_name + "' is unknown (pgmorl|ra|pfa|moead|random)");
  }
  int seed = 0;
  if (readParam(pnh, "seed", seed, false) && seed < 0)
    badValue(pnh, "seed", "must be >= 0, got " + std::to_string(seed));
  p.seed = static_cast<uint64_t>(seed);
  p.evo = pgmorl_evolution::EvolutionConfig::fromProblem(*settings, alg, p.seed);

  // evolution section of the config, then the num_tasks override
  auto positiveInt = [&](const std::string& key, int& v, bool required) {
    if (readParam(pnh, key, v, required) && v < 1)
      badValue(pnh, key, "must be >= 1, got " + std::to_string(v));
  };
  positiveInt("evolution/num_tasks", p.evo.num_tasks, true);
  readParam(pnh, "evolution/delta_weight", p.evo.delta_weight, true);
  if (!(p.evo.delta_weight > 0.0 && p.evo.delta_weight <= 1.0))
    badValue(pnh, "evolution/delta_weight", "must be in (0, 1], got " + std::to_string(p.evo.delta_weight));
  readParam(pnh, "evolution/min_weight", p.evo.min_weight, true);
  readParam(pnh, "evolution/max_weight", p.evo.max_weight, true);
  if (!(p.evo.min_weight >= 0.0 && p.evo.min_weight < p.evo.max_weight && p.evo.max_weight <= 1.0))
    badValue(pnh, "evolution/min_weight", "and max_weight must satisfy 0 <= min < max <= 1");
  positiveInt("evolution/pbuffer_num", p.evo.pbuffer_num, true);
  positiveInt("evolution/pbuffer_size", p.evo.pbuffer_size, true);
  positiveInt("evolution/num_weight_candidates", p.evo.num_weight_candidates, true);
  readParam(pnh, "evolution/sparsity_weight", p.evo.sparsity_alpha, true);
  if (!(p.evo.sparsity_alpha >= 0.0) || !std::isfinite(p.evo.sparsity_alpha))
    badValue(pnh, "evolution/sparsity_weight", "must be finite and >= 0");
  positiveInt("num_tasks", p.evo.num_tasks, false);

  // budget profile
  readParam(pnh, "profile", p.profile, false);
  const std::string prof = "profile_" + p.profile;
  if (!pnh.hasParam(prof))
    badValue(pnh, prof, "is missing: profile '" + p.profile + "' is not in the config (paper|quick)");
  readParam(pnh, prof + "/env_steps_per_task", p.env_steps_per_task, true);
  if (!(p.env_steps_per_task > 0.0) || !std::isfinite(p.env_steps_per_task))
    badValue(pnh, prof + "/env_steps_per_task", "must be a positive budget, got " + std::to_string(p.env_steps_per_task));
  int warmup = 0, update = 0;
  positiveInt(prof + "/warmup_iterations", warmup, true);
  positiveInt(prof + "/update_iterations", update, true);
  positiveInt("ppo/num_steps", p.steps_per_env, true);
  positiveInt("ppo/num_envs", p.num_envs, true);
  positiveInt(prof + "/steps_per_env", p.steps_per_env, false);
  positiveInt(prof + "/num_envs", p.num_envs, false);
  positiveInt("eval_episodes", p.eval_episodes, true);
  try
  {
    p.evo.schedule = pgmorl_evolution::makeSchedule(p.env_steps_per_task, p.steps_per_env, p.num_envs, warmup, update);
  }
  catch (const std::exception& e)
  {
    badValue(pnh, prof, std::string("gives no valid schedule: ") + e.what());
  }

  readParam(pnh, "output_dir", p.output_dir, true);
  if (p.output_dir.empty())
    badValue(pnh, "output_dir", "must not be empty");
  readParam(pnh, "learners", p.learners, true);
  if (p.learners.empty())
    badValue(pnh, "learners", "must name at least one learner action");
  for (const auto& l : p.learners)
    if (l.empty())
      badValue(pnh, "learners", "contains an empty action name");
  readParam(pnh, "server_timeout", p.server_timeout, false);
  if (!(p.server_timeout > 0.0))
    badValue(pnh, "server_timeout", "must be > 0 s");
  readParam(pnh, "wait_subscribers", p.wait_subscribers, false);
  readParam(pnh, "linger", p.linger, false);
  if (info.obj_dim != p.evo.obj_dim)
    badValue(pnh, "problem", "has " + std::to_string(info.obj_dim) + " objectives in the simulator but " +
                                 std::to_string(p.evo.obj_dim) + " in the evolution settings");
  return p;
}

// Creates a folder and its parents; throws std::runtime_error naming it.
void makeDirs(const std::string& path)
{
  std::string cur;
  std::stringstream ss(path);
  std::string part;
  if (!path.empty() && path[0] == '/')
    cur = "/";
  while (std::getline(ss, part, '/'))
  {
    if (part.empty())
      continue;
    cur += part + "/";
    if (mkdir(cur.c_str(), 0775) != 0 && errno != EEXIST)
      throw std::runtime_error("evolution_node: cannot create folder " + cur);
  }
}

// What the node keeps per live policy id.
struct PolicyRecord
{
  pgmorl_msgs::PolicyState state;  // full state (empty arrays once dropped)
  std::vector<double> weight;      // weight of the task that produced it (roots: their grid weight)
  uint32_t generation = 0;         // stage in which it was produced
};

class EvolutionNode
{
public:
  EvolutionNode(ros::NodeHandle& nh, NodeParams params)
    : p_(std::move(params)), info_(pgmorl_sim::problemInfo(p_.problem)), evo_(p_.evo)
  {
    front_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);
    pop_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/population", 1, true);
    stats_pub_ = nh.advertise<pgmorl_msgs::GenerationStats>("/pgmorl/generation_stats", 1, true);
  }

  // Runs to the end; throws std::runtime_error on a failed task or I/O error.
  void run()
  {
    connectLearners();
    makeDirs(p_.output_dir);  // parameters and learners are fine: the recorder may start now
    waitForSubscribers();
    t_start_ = Clock::now();
    const auto& sched = p_.evo.schedule;
    budget_steps_ = static_cast<uint64_t>(p_.evo.num_tasks) * sched.total_iters *
                    static_cast<uint64_t>(p_.steps_per_env) * p_.num_envs;
    ROS_INFO("evolution_node: %s, %s, seed %lu, profile %s: %d tasks, T_total %d iterations (warm-up %d, %d "
             "generations of %d), %d x %d env steps per iteration, budget %lu env steps, %zu learner(s), output %s",
             p_.problem.c_str(), p_.algorithm_name.c_str(), static_cast<unsigned long>(p_.seed), p_.profile.c_str(),
             p_.evo.num_tasks, sched.total_iters, sched.warmup_iters, sched.numGenerations(), sched.update_iter,
             p_.steps_per_env, p_.num_envs, static_cast<unsigned long>(budget_steps_), clients_.size(),
             p_.output_dir.c_str());

    // warm-up roots: one fresh policy per grid weight, evaluated here (graph roots only)
    const auto grid = pgmorl::simplexWeightGrid(p_.evo.obj_dim, p_.evo.delta_weight, p_.evo.min_weight,
                                                p_.evo.max_weight);
    std::vector<int64_t> roots;
    pgmorl::Front root_f;
    const pgmorl::NetShape shape{ info_.obs_dim, info_.act_dim, info_.obj_dim, 64 };
    for (std::size_t k = 0; k < grid.size(); ++k)
    {
      const pgmorl::PolicyState st = pgmorl::PolicyState::fresh(shape, p_.seed * 1000003ULL + k);
      const auto ev = pgmorl_sim::evaluate(st, p_.problem, p_.eval_episodes, p_.seed);
      const int64_t id = next_id_++;
      PolicyRecord rec;
      pgmorl::toMsg(st, rec.state);
      rec.weight = grid[k];
      policies_[id] = std::move(rec);
      roots.push_back(id);
      root_f.push_back(ev.mean_objectives);
    }
    std::vector<pgmorl_evolution::Task> tasks = evo_.start(roots, root_f);
    uint32_t stage = 0;
    while (!tasks.empty() && ros::ok())
    {
      const int offset = evo_.iterationsDone();
      const auto t_rl = Clock::now();
      const auto snaps = runStage(tasks, stage, offset);
      const double rl_s = secondsSince(t_rl);
      const auto t_sel = Clock::now();
      tasks = evo_.finishStage(snaps);
      const double sel_s = secondsSince(t_sel);
      for (const auto& n : evo_.notes())
        ROS_DEBUG("evolution_node: %s", n.c_str());
      prune(tasks);
      pgmorl_evolution::writeStageFiles(p_.output_dir, evo_);
      publish(stage, rl_s, sel_s, static_cast<uint32_t>(snaps.size()));
      ++stage;
    }
    if (!ros::ok())
      throw std::runtime_error("evolution_node: shut down before the run finished (stage " + std::to_string(stage) + ")");
    savePolicies();
    ROS_INFO("evolution_node: finished in %.1f s: %zu archive points, HV %.6g, %lu env steps; output in %s",
             secondsSince(t_start_), evo_.archive().size(), last_hv_, static_cast<unsigned long>(env_steps_),
             p_.output_dir.c_str());
    ros::WallDuration(p_.linger).sleep();
  }

private:
  void connectLearners()
  {
    for (const auto& name : p_.learners)
    {
      auto c = std::make_unique<TaskClient>(name, true);
      if (!c->waitForServer(ros::Duration(p_.server_timeout)))
        throw std::runtime_error("evolution_node: learner action server " + name + " did not appear within " +
                                 std::to_string(p_.server_timeout) + " s");
      clients_.push_back(std::move(c));
    }
  }

  void waitForSubscribers()
  {
    const auto t0 = Clock::now();
    while (ros::ok() && static_cast<int>(front_pub_.getNumSubscribers()) < p_.wait_subscribers)
    {
      if (secondsSince(t0) > 30.0)
      {
        ROS_WARN("evolution_node: only %u of %d front subscribers after 30 s, starting anyway",
                 front_pub_.getNumSubscribers(), p_.wait_subscribers);
        return;
      }
      ros::WallDuration(0.05).sleep();
    }
  }

  // Trains the stage's tasks on the free learners; returns every task's per-iteration snapshots.
  std::vector<std::vector<pgmorl_evolution::Snapshot>> runStage(const std::vector<pgmorl_evolution::Task>& tasks,
                                                               uint32_t stage, int offset)
  {
    std::vector<std::vector<pgmorl_evolution::Snapshot>> out(tasks.size());
    std::vector<int> running(clients_.size(), -1);  // task index per learner, -1 idle
    std::size_t next = 0, finished = 0;
    while (finished < tasks.size())
    {
      if (!ros::ok())
        throw std::runtime_error("evolution_node: shut down during stage " + std::to_string(stage));
      for (std::size_t l = 0; l < clients_.size(); ++l)
      {
        if (running[l] < 0 && next < tasks.size())
        {
          clients_[l]->sendGoal(makeGoal(tasks[next], stage, offset));
          running[l] = static_cast<int>(next++);
          continue;
        }
        if (running[l] < 0)
          continue;
        const auto state = clients_[l]->getState();
        if (!state.isDone())
          continue;
        const auto res = clients_[l]->getResult();
        const int t = running[l];
        if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !res || !res->success)
          throw std::runtime_error("evolution_node: task " + std::to_string(t) + " of stage " + std::to_string(stage) +
                                   " failed on learner " + p_.learners[l] + " (" + state.toString() +
                                   "): " + (res ? res->message : std::string("no result")));
        out[t] = collect(tasks[t], *res, stage);
        env_steps_ += res->env_steps;
        running[l] = -1;
        ++finished;
      }
      ros::WallDuration(0.005).sleep();
    }
    return out;
  }

  pgmorl_msgs::TaskGoal makeGoal(const pgmorl_evolution::Task& t, uint32_t stage, int offset)
  {
    pgmorl_msgs::TaskGoal g;
    g.task_id = (static_cast<uint64_t>(stage) << 32) | static_cast<uint32_t>(t.index);
    g.policy = policies_.at(t.parent_policy).state;
    g.weight = t.weight;
    g.iterations = static_cast<uint32_t>(t.iterations);
    g.global_iteration_offset = static_cast<uint32_t>(offset);
    g.total_iterations = static_cast<uint32_t>(p_.evo.schedule.total_iters);
    g.seed = p_.seed;
    // every iteration's state comes back (any snapshot may enter the archive); prune() keeps
    // only the ones still needed
    for (int i = 1; i <= t.iterations; ++i)
      g.snapshot_iterations.push_back(static_cast<uint32_t>(i));
    g.feedback_policy = false;
    g.steps_per_env = static_cast<uint32_t>(p_.steps_per_env);
    g.num_envs = static_cast<uint32_t>(p_.num_envs);
    return g;
  }

  std::vector<pgmorl_evolution::Snapshot> collect(const pgmorl_evolution::Task& t, const pgmorl_msgs::TaskResult& res,
                                                 uint32_t stage)
  {
    if (res.snapshots.size() != static_cast<std::size_t>(t.iterations))
      throw std::runtime_error("evolution_node: learner returned " + std::to_string(res.snapshots.size()) +
                               " snapshots for a task of " + std::to_string(t.iterations) + " iterations");
    std::vector<pgmorl_evolution::Snapshot> out;
    for (const auto& s : res.snapshots)
    {
      if (s.objectives.size() != static_cast<std::size_t>(p_.evo.obj_dim) || s.policy.actor_params.empty())
        throw std::runtime_error("evolution_node: learner snapshot of iteration " + std::to_string(s.iteration) +
                                 " lacks objectives or its policy state");
      const int64_t id = next_id_++;
      PolicyRecord rec;
      rec.state = s.policy;
      rec.weight = t.weight;
      rec.generation = stage;
      policies_[id] = std::move(rec);
      out.push_back({ id, s.objectives });
    }
    return out;
  }

  // Drops the states no longer needed: keeps archive members, population members and parents.
  void prune(const std::vector<pgmorl_evolution::Task>& next)
  {
    std::set<int64_t> keep;
    for (int64_t id : evo_.archive().ids())
      keep.insert(id);
    for (const auto& m : evo_.population())
      keep.insert(m.policy_id);
    for (const auto& t : next)
      keep.insert(t.parent_policy);
    for (auto it = policies_.begin(); it != policies_.end();)
      it = keep.count(it->first) ? std::next(it) : policies_.erase(it);
  }

  pgmorl_msgs::ParetoFront frontMsg(uint32_t stage, const std::vector<std::pair<int64_t, pgmorl::Objectives>>& pts,
                                    double hv, double sp) const
  {
    pgmorl_msgs::ParetoFront m;
    m.header.stamp = ros::Time::now();
    m.generation = stage;
    m.num_generations = static_cast<uint32_t>(p_.evo.schedule.numGenerations());
    m.total_env_steps = env_steps_;
    m.budget_env_steps = budget_steps_;
    m.problem = p_.problem;
    m.algorithm = pgmorl_evolution::algorithmName(p_.evo.algorithm);
    m.objective_names = info_.objective_names;
    for (const auto& pt : pts)
    {
      pgmorl_msgs::ObjectiveVector v;
      v.policy_id = static_cast<uint64_t>(pt.first);
      v.objectives = pt.second;
      const auto it = policies_.find(pt.first);
      if (it != policies_.end())
      {
        v.weight = it->second.weight;
        v.generation = it->second.generation;
      }
      m.points.push_back(std::move(v));
    }
    m.hypervolume = hv;
    m.sparsity = sp;
    m.reference_point.assign(p_.evo.obj_dim, 0.0);
    return m;
  }

  void publish(uint32_t stage, double rl_s, double sel_s, uint32_t num_tasks)
  {
    const pgmorl::Front af = evo_.archive().objectives();
    const double hv = pgmorl::hypervolume(af);
    const double sp = pgmorl::sparsity(af);
    last_hv_ = hv;
    std::vector<std::pair<int64_t, pgmorl::Objectives>> apts, ppts;
    for (const auto& e : evo_.archive().entries())
      apts.emplace_back(e.id, e.objectives);
    pgmorl::Front pf;
    for (const auto& m : evo_.population())
    {
      ppts.emplace_back(m.policy_id, m.objectives);
      pf.push_back(m.objectives);
    }
    std::sort(ppts.begin(), ppts.end(), [](const auto& a, const auto& b) { return a.second[0] < b.second[0]; });
    front_pub_.publish(frontMsg(stage, apts, hv, sp));
    pop_pub_.publish(frontMsg(stage, ppts, pgmorl::hypervolume(pf), pgmorl::sparsity(pf)));

    const double elapsed = secondsSince(t_start_);
    const int done = evo_.iterationsDone(), total = p_.evo.schedule.total_iters;
    const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
    pgmorl_msgs::GenerationStats s;
    s.header.stamp = ros::Time::now();
    s.generation = stage;
    s.num_generations = static_cast<uint32_t>(p_.evo.schedule.numGenerations());
    s.total_env_steps = env_steps_;
    s.budget_env_steps = budget_steps_;
    s.population_size = static_cast<uint32_t>(evo_.population().size());
    s.archive_size = static_cast<uint32_t>(evo_.archive().size());
    s.num_tasks = num_tasks;
    s.hypervolume = hv;
    s.sparsity = sp;
    s.rl_seconds = rl_s;
    s.selection_seconds = sel_s;
    s.elapsed_seconds = elapsed;
    s.eta_seconds = eta;
    stats_pub_.publish(s);
    ROS_INFO("evolution_node: generation %u/%d%s | env steps %lu/%lu | archive %zu | HV %.6g | sparsity %.6g | "
             "elapsed %.0f s | ETA %.0f s (RL %.1f s, selection %.2f s)",
             stage, p_.evo.schedule.numGenerations(), stage == 0 ? " (warm-up)" : "",
             static_cast<unsigned long>(env_steps_), static_cast<unsigned long>(budget_steps_), evo_.archive().size(),
             hv, sp, elapsed, eta, rl_s, sel_s);
  }

  // <output_dir>/policies/<id>.policy for every archive member + policies/manifest.csv.
  void savePolicies()
  {
    const std::string dir = p_.output_dir + "/policies";
    makeDirs(dir);
    const std::string manifest = dir + "/manifest.csv";
    std::ofstream mf(manifest);
    if (!mf)
      throw std::runtime_error("evolution_node: cannot write " + manifest);
    mf << "policy_id";
    for (std::string n : info_.objective_names)  // "Running Speed" -> obj_Running_Speed
    {
      std::replace(n.begin(), n.end(), ' ', '_');
      mf << ",obj_" << n;
    }
    for (int k = 0; k < p_.evo.obj_dim; ++k)
      mf << ",w" << k + 1;
    mf << ",generation,file\n";
    mf.precision(17);
    for (const auto& e : evo_.archive().entries())
    {
      const PolicyRecord& rec = policies_.at(e.id);
      const std::string file = std::to_string(e.id) + ".policy";
      pgmorl::fromMsg(rec.state).save(dir + "/" + file);
      mf << e.id;
      for (double f : e.objectives)
        mf << "," << f;
      for (double w : rec.weight)
        mf << "," << w;
      mf << "," << rec.generation << "," << file << "\n";
    }
    if (!mf)
      throw std::runtime_error("evolution_node: write error on " + manifest);
  }

  NodeParams p_;
  pgmorl_sim::ProblemInfo info_;
  pgmorl_evolution::Evolution evo_;
  std::vector<std::unique_ptr<TaskClient>> clients_;
  std::map<int64_t, PolicyRecord> policies_;
  int64_t next_id_ = 0;
  uint64_t env_steps_ = 0;
  uint64_t budget_steps_ = 0;
  double last_hv_ = 0.0;
  Clock::time_point t_start_ = Clock::now();
  ros::Publisher front_pub_, pop_pub_, stats_pub_;
};
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "evolution_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try
  {
    pgmorl_sim::installMujocoHandlers();
    NodeParams p = readParameters(pnh);
    EvolutionNode node(nh, std::move(p));  // Evolution's own checks (RA/PFA sizes, ...) throw here
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
