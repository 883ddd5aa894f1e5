// evolution_node: one PGMORL run (or a baseline) over any number of learner_nodes; a thin adapter
// over ROS-free libraries. Reads the problem config (loaded into the private namespace by the
// launch file) and the launch overrides into pgmorl_evolution::NodeSettings, which
// makeNodeParams checks; pgmorl_evolution::Run owns the run (policies, roots, stages, checkpoint,
// outputs) and pgmorl_evolution::LearnerPool hands each stage's tasks, the roots' evaluations
// first, to the learners as they become free (a learner that dies or stops sending feedback loses
// its task to another; a failed task is retried). The node sends goals and converts results
// through the Task action, publishes the archive, the population and statistics (latched) per
// stage, writes the reference's text layout per stage, checkpoints every stage
// (<output_dir>/checkpoint.bin, atomic) and resumes from it (~resume), and at the end writes the
// archive's policy states with a manifest and the run summary. ~pick answers from a
// pgmorl_evolution::PickArchive: the archived policy nearest an objective vector or best for a
// preference, or an interpolated one on the continuous front.
// Single-threaded main loop; actionlib clients spin their own thread; the pick service runs on a
// one-thread spinner and only reads the PickArchive (mutex-guarded).
// Exit code 0 on a finished run, 1 on bad parameters, a bad checkpoint or a failed task.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl/ros/params.h>
#include <pgmorl_evolution/checkpoint.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/evolution.h>
#include <pgmorl_evolution/front_report.h>
#include <pgmorl_evolution/learner_discovery.h>
#include <pgmorl_evolution/learner_pool.h>
#include <pgmorl_evolution/node_params.h>
#include <pgmorl_evolution/output.h>
#include <pgmorl_evolution/pick.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_evolution/run.h>
#include <pgmorl_evolution/timing.h>
#include <pgmorl_msgs/GenerationStats.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/PickPolicy.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_learner/conversions.h>

namespace
{
using Clock = std::chrono::steady_clock;
using TaskClient = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;

double secondsSince(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using pgmorl_evolution::NodeParams;

// Reads one parameter of the private namespace (pgmorl::readParam: missing required key or wrong
// type -> std::invalid_argument naming the full key).
template <typename T>
bool readParam(const ros::NodeHandle& pnh, const std::string& key, T& out, bool required)
{
  return pgmorl::readParam(pnh, key, out, required, "evolution_node", " (is the problem config loaded?)");
}

// The private parameter tree in the config loader's types.
pgmorl_evolution::ConfigValue fromXmlRpc(XmlRpc::XmlRpcValue& v)
{
  using T = pgmorl_evolution::ConfigValue::Type;
  pgmorl_evolution::ConfigValue c;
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

// All parameters; throws std::invalid_argument naming the first bad key. The problem config
// (config/<problem>.yaml, loaded into the private namespace by the launch file) is read by the
// same strict loader as the files themselves; the node's own keys are the others allowed there.
NodeParams readParameters(const ros::NodeHandle& pnh)
{
  std::string config_file, config_problem;
  readParam(pnh, "config_file", config_file, false);
  readParam(pnh, "config_problem", config_problem, false);
  XmlRpc::XmlRpcValue tree;
  if (!ros::param::get(pnh.getNamespace(), tree) || tree.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("evolution_node: no parameters under " + pnh.getNamespace() +
                                " (is the problem config loaded?)");
  pgmorl_evolution::ConfigValue root = fromXmlRpc(tree);
  pgmorl_evolution::ConfigSource source{ "evolution_node: parameters of " + pnh.getNamespace() +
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
      config_file = pgmorl_evolution::problemConfigPath(config_problem);
    const pgmorl_evolution::ConfigValue file = pgmorl_evolution::readYamlFile(config_file);
    if (file.type != pgmorl_evolution::ConfigValue::Type::kMap)
      throw std::invalid_argument(config_file + ": expected a map of settings at the top, got " + file.typeName());
    root.map.insert(root.map.begin(), file.map.begin(), file.map.end());
    source = { config_file, "" };
  }
  const pgmorl_evolution::ProblemConfig config =
      pgmorl_evolution::parseProblemConfig(root, source, pgmorl_evolution::nodeParamKeys());
  if (!config_problem.empty())
    pgmorl_evolution::checkConfigProblem(config, source.name, config_problem);
  pgmorl_evolution::NodeSettings s;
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
  try
  {
    return pgmorl_evolution::makeNodeParams(config, s);
  }
  catch (const pgmorl_evolution::BadNodeParam& e)
  {
    throw std::invalid_argument("evolution_node: parameter " + pnh.resolveName(e.key) + " " + e.why());
  }
}

// One learner_node behind its Task action, as the LearnerPool sees it. The feedback callback runs on
// actionlib's thread and only counts; everything else runs on the pool's (the main) thread.
class ActionLearner : public pgmorl_evolution::LearnerClient
{
public:
  using GoalFn = std::function<pgmorl_msgs::TaskGoal(const pgmorl_evolution::Task&)>;
  // converts a successful result to core types; throws std::exception (a failure of the task) when it
  // does not convert
  using ResultFn = std::function<pgmorl_evolution::TaskResult(const pgmorl_msgs::TaskResult&)>;

  ActionLearner(std::string name, GoalFn goal, ResultFn result)
    : name_(std::move(name))
    , goal_(std::move(goal))
    , result_(std::move(result))
    , client_(std::make_unique<TaskClient>(name_, true))
    , heard_(std::make_shared<std::atomic<uint64_t>>(0))
  {
  }

  bool waitForServer(double seconds)
  {
    return client_->waitForServer(ros::Duration(seconds));
  }

  std::string name() const override
  {
    return name_;
  }

  bool connected() override
  {
    return client_->isServerConnected();
  }

  void send(const pgmorl_evolution::Task& task) override
  {
    auto heard = heard_;
    client_->sendGoal(goal_(task), TaskClient::SimpleDoneCallback(), TaskClient::SimpleActiveCallback(),
                      [heard](const pgmorl_msgs::TaskFeedbackConstPtr&) { ++*heard; });
  }

  pgmorl_evolution::TaskPoll poll() override
  {
    using State = pgmorl_evolution::TaskPoll::State;
    pgmorl_evolution::TaskPoll p;
    const auto state = client_->getState();
    if (!state.isDone())
      return p;
    if (state == actionlib::SimpleClientGoalState::LOST)
    {
      p.state = State::kLost;
      p.message = "goal state LOST";
      return p;
    }
    const auto res = client_->getResult();
    p.state = State::kFailed;
    if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !res || !res->success)
    {
      p.message = state.toString() + ": " + (res ? res->message : std::string("no result"));
      return p;
    }
    try
    {
      p.result = result_(*res);
      p.state = State::kSucceeded;
    }
    catch (const std::exception& e)
    {
      p.message = e.what();
    }
    return p;
  }

  uint64_t heard() override
  {
    return heard_->load();
  }

  // A lost learner's client is recreated: a restarted learner under the same name is used again
  // once its server is connected.
  void reset() override
  {
    client_->cancelAllGoals();
    client_ = std::make_unique<TaskClient>(name_, true);
  }

private:
  std::string name_;
  GoalFn goal_;
  ResultFn result_;
  std::unique_ptr<TaskClient> client_;
  std::shared_ptr<std::atomic<uint64_t>> heard_;  // feedback messages received
};

class EvolutionNode
{
public:
  EvolutionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeParams params)
    : p_(std::move(params)), run_(pgmorl_evolution::runSettings(p_)), pick_(p_.problem, p_.evo.obj_dim)
  {
    front_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);
    pop_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/population", 1, true);
    stats_pub_ = nh.advertise<pgmorl_msgs::GenerationStats>("/pgmorl/generation_stats", 1, true);
    pick_srv_ = pnh.advertiseService("pick", &EvolutionNode::pick, this);
    checkpoint_path_ = pgmorl_evolution::checkpointPath(p_.output_dir);
  }

  // With ~resume: loads and checks the checkpoint before anything else happens; without, refuses
  // to replace an earlier run unless ~overwrite (throws std::invalid_argument / std::runtime_error
  // naming the file and the problem; nothing written).
  void loadResume()
  {
    std::optional<pgmorl_evolution::Checkpoint> c;
    try
    {
      c = pgmorl_evolution::openRunDir(p_.output_dir, p_.resume, p_.overwrite);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(std::string("evolution_node: ") + e.what());
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error(std::string("evolution_node: ") + e.what());
    }
    if (!c)
      return;
    try
    {
      resume_tasks_ = run_.resume(*c);  // checks the identity, then replays and verifies
    }
    catch (const std::exception& e)
    {
      throw std::invalid_argument("evolution_node: checkpoint " + checkpoint_path_ + ": " + e.what() +
                                  "; nothing was changed");
    }
    resumed_ = true;
    resumed_elapsed_ = c->elapsed_seconds;
  }

  // Runs to the end; throws std::runtime_error on a failed task or I/O error.
  void run()
  {
    connectLearners();
    // parameters and learners are fine: the recorder may start now
    try
    {
      pgmorl_evolution::makeDirs(p_.output_dir);
      lock_.emplace(p_.output_dir);
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error(std::string("evolution_node: ") + e.what());
    }
    waitForSubscribers();
    t_start_ = Clock::now();
    const auto& sched = p_.evo.schedule;
    ROS_INFO("evolution_node: %s, %s, seed %lu, profile %s: %d tasks, T_total %d iterations (warm-up %d, %d "
             "generations of %d), %d x %d env steps per iteration, budget %lu env steps, %zu learner(s), output %s",
             p_.problem.c_str(), p_.algorithm_name.c_str(), static_cast<unsigned long>(p_.seed), p_.profile.c_str(),
             p_.evo.num_tasks, sched.total_iters, sched.warmup_iters, sched.numGenerations(), sched.update_iter,
             p_.learner.steps_per_env, p_.learner.num_envs, static_cast<unsigned long>(run_.budgetEnvSteps()),
             pool_->size(), p_.output_dir.c_str());

    std::vector<pgmorl_evolution::Task> tasks;
    uint32_t stage = 0;
    if (resumed_)
    {
      // everything was rebuilt by loadResume(); counters continue
      t_start_ -= std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(resumed_elapsed_));
      stage = static_cast<uint32_t>(run_.stagesDone());
      tasks = resume_tasks_;
      ROS_INFO("evolution_node: resumed from %s after stage %u (%d iterations done, %zu archive points, %lu env "
               "steps, %zu policy states)",
               checkpoint_path_.c_str(), stage - 1, run_.evolution().iterationsDone(),
               run_.evolution().archive().size(), static_cast<unsigned long>(run_.envSteps()), run_.numPolicies());
      if (stage > 0)
        publish(stage - 1, 0.0, 0.0, 0);
    }
    else
    {
      if (p_.overwrite && std::ifstream(checkpoint_path_).good())
        ROS_WARN("evolution_node: overwrite:=true: the earlier run's checkpoint %s will be replaced",
                 checkpoint_path_.c_str());
      std::remove(pgmorl_evolution::runSummaryPath(p_.output_dir).c_str());  // this run is not finished
      std::remove((p_.output_dir + "/timing.csv").c_str());                   // nor timed
      // warm-up roots: one fresh policy per grid weight (graph roots only), evaluated by the
      // learners as every snapshot is (tasks of 0 iterations)
      const std::vector<pgmorl_evolution::Task> roots = run_.rootTasks(p_.seed);
      const double t_roots = secondsSince(t_start_);
      auto evaluations = runStage(roots, 0, 0);
      pgmorl_evolution::StageTiming timing = stageTiming(-1, t_roots, secondsSince(t_start_) - t_roots, evaluations);
      const auto t_end = Clock::now();
      try
      {
        tasks = run_.startFromRoots(roots, evaluations);
      }
      catch (const std::invalid_argument& e)
      {
        throw std::runtime_error(std::string("evolution_node: ") + e.what());
      }
      timing.selection = timing.end = secondsSince(t_end);
      writeTiming(timing);
      ROS_INFO("evolution_node: %zu warm-up roots evaluated by the learners", roots.size());
    }
    while (!tasks.empty() && ros::ok())
    {
      const int offset = run_.evolution().iterationsDone();
      const auto t_rl = Clock::now();
      const double t_stage = secondsSince(t_start_);
      const std::vector<int64_t> base = run_.reserveIds(tasks);
      auto results = runStage(tasks, stage, offset);
      const double rl_s = secondsSince(t_rl);
      pgmorl_evolution::StageTiming timing = stageTiming(static_cast<int>(stage), t_stage, rl_s, results);
      const auto t_sel = Clock::now();
      const std::size_t ran = tasks.size();
      tasks = run_.finishStage(tasks, base, std::move(results));
      const double sel_s = secondsSince(t_sel);
      for (const auto& n : run_.evolution().notes())
        ROS_DEBUG("evolution_node: %s", n.c_str());
      const auto t_ck = Clock::now();
      pgmorl_evolution::writeStageFiles(p_.output_dir, run_.evolution());
      pgmorl_evolution::saveCheckpoint(run_.checkpoint(secondsSince(t_start_)), checkpoint_path_);
      timing.checkpoint = secondsSince(t_ck);
      ROS_DEBUG("evolution_node: stage files and checkpoint of stage %u written in %.3f s", stage, timing.checkpoint);
      publish(stage, rl_s, sel_s, static_cast<uint32_t>(ran));
      timing.selection = sel_s;
      timing.end = secondsSince(t_sel);
      writeTiming(timing);
      ++stage;
    }
    if (!ros::ok())
      throw std::runtime_error("evolution_node: shut down before the run finished (stage " + std::to_string(stage) + ")");
    run_.savePolicies(p_.output_dir + "/policies");
    try
    {
      pgmorl_evolution::writeRunSummary(pgmorl_evolution::runSummaryPath(p_.output_dir), run_,
                                        { p_.profile, secondsSince(t_start_), pool_->lostLearners() });
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error(std::string("evolution_node: ") + e.what());
    }
    ROS_INFO("evolution_node: finished in %.1f s: %zu archive points, HV %.6g, %lu env steps, %d failed task(s); "
             "output in %s",
             secondsSince(t_start_), run_.evolution().archive().size(), last_hv_,
             static_cast<unsigned long>(run_.envSteps()), run_.failedTasks(), p_.output_dir.c_str());
    ros::WallDuration(p_.linger).sleep();
  }

private:
  std::unique_ptr<ActionLearner> makeLearner(const std::string& name)
  {
    return std::make_unique<ActionLearner>(
        name, [this](const pgmorl_evolution::Task& t) { return makeGoal(t, goal_stage_, goal_offset_); },
        [](const pgmorl_msgs::TaskResult& r) { return pgmorl_evolution::fromMsg(r); });
  }

  // Waits for every learner's action server, then hands them to the pool; with ~discover the pool
  // also takes the learners that the master lists later (pgmorl_evolution::LearnerDiscovery).
  void connectLearners()
  {
    std::vector<std::unique_ptr<pgmorl_evolution::LearnerClient>> clients;
    for (const auto& name : p_.learners)
    {
      auto c = makeLearner(name);
      if (!c->waitForServer(p_.server_timeout))
        throw std::runtime_error("evolution_node: learner action server " + name + " did not appear within " +
                                 std::to_string(p_.server_timeout) + " s");
      clients.push_back(std::move(c));
    }
    pgmorl_evolution::PoolSettings ps;
    ps.task_attempts = p_.task_attempts;
    ps.heartbeat_timeout = p_.heartbeat_timeout;
    ps.lost_timeout = p_.lost_timeout;
    ps.server_timeout = p_.server_timeout;
    pool_ = std::make_unique<pgmorl_evolution::LearnerPool>(std::move(clients), ps);
    pool_->onEvent([this](const pgmorl_evolution::PoolEvent& e) { logPoolEvent(e); });
    if (!p_.discover)
      return;
    discovery_ = std::make_unique<pgmorl_evolution::LearnerDiscovery>(
        p_.learners, p_.discover_namespace, [this](const std::string& action_ns) -> std::string {
          const std::string key = pgmorl_evolution::learnerNodeOf(action_ns) + "/problem";
          std::string problem;
          if (!ros::param::get(key, problem))
            return "no string parameter " + key + " (not a learner_node?)";
          return pgmorl_evolution::learnerProblemMismatch(problem, p_.problem);
        });
    pool_->onMembership([this](pgmorl_evolution::LearnerPool& pool) { discoverLearners(pool); },
                        p_.discover_interval);
  }

  // Asks the master which Task servers exist and brings the pool up to date.
  void discoverLearners(pgmorl_evolution::LearnerPool& pool)
  {
    ros::master::V_TopicInfo info;
    if (!ros::master::getTopics(info))
    {
      ROS_WARN_THROTTLE(30.0, "evolution_node: the master did not list its topics; learners are not discovered now");
      return;
    }
    std::vector<pgmorl_evolution::PublishedTopic> topics;
    topics.reserve(info.size());
    for (const auto& t : info)
      topics.push_back({ t.name, t.datatype });
    const auto change = discovery_->update(pgmorl_evolution::taskServers(topics));
    for (const auto& r : change.refused)
      ROS_WARN("evolution_node: learner %s is not used: %s", r.first.c_str(), r.second.c_str());
    for (const auto& name : change.left)
      pool.remove(name);
    for (const auto& name : change.joined)
      pool.add(makeLearner(name));
  }

  void logPoolEvent(const pgmorl_evolution::PoolEvent& e) const
  {
    using Kind = pgmorl_evolution::PoolEvent::Kind;
    switch (e.kind)
    {
      case Kind::kLost:
        ROS_WARN("evolution_node: learner %s lost (%s); task %d of stage %u goes to another learner",
                 e.learner.c_str(), e.message.c_str(), e.task, e.stage);
        break;
      case Kind::kRetry:
        ROS_WARN("evolution_node: task %d of stage %u failed on learner %s (attempt %d of %d), retrying: %s", e.task,
                 e.stage, e.learner.c_str(), e.attempt, p_.task_attempts, e.message.c_str());
        break;
      case Kind::kDropped:
        ROS_ERROR("evolution_node: task %d of stage %u failed %d times, the run goes on without it: %s", e.task,
                  e.stage, e.attempt, e.message.c_str());
        break;
      case Kind::kJoined:
        ROS_INFO("evolution_node: learner %s joined (%zu learners)", e.learner.c_str(), pool_->size());
        break;
      case Kind::kLeft:
        if (e.task >= 0)
          ROS_WARN("evolution_node: learner %s left (%zu learners); task %d of stage %u goes to another learner",
                   e.learner.c_str(), pool_->size(), e.task, e.stage);
        else
          ROS_INFO("evolution_node: learner %s left (%zu learners)", e.learner.c_str(), pool_->size());
        break;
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

  // Trains the stage's tasks on the learners (LearnerPool: dispatch, failover, retries); returns
  // every task's result (empty for a task that failed task_attempts times).
  std::vector<std::optional<pgmorl_evolution::TaskResult>> runStage(const std::vector<pgmorl_evolution::Task>& tasks,
                                                                   uint32_t stage, int offset)
  {
    goal_stage_ = stage;
    goal_offset_ = offset;
    try
    {
      return pool_->runStage(
          tasks, stage,
          [this](const pgmorl_evolution::Task& t, const pgmorl_evolution::TaskResult& r) {
            const std::string why = run_.checkResult(t, r);
            return why.empty() ? why : "evolution_node: " + why;
          },
          [] { return ros::ok(); });
    }
    catch (const std::runtime_error& e)
    {
      if (!ros::ok())
        throw std::runtime_error("evolution_node: shut down during stage " + std::to_string(stage));
      throw std::runtime_error(std::string("evolution_node: ") + e.what());
    }
  }

  // The stage's rows for timing.csv, from the pool's record of who ran what when and the learners' own figures.
  pgmorl_evolution::StageTiming stageTiming(int stage, double start, double seconds,
                                            const std::vector<std::optional<pgmorl_evolution::TaskResult>>& results) const
  {
    pgmorl_evolution::StageTiming s;
    s.stage = stage;
    s.start = start;
    s.seconds = seconds;
    const std::vector<pgmorl_evolution::TaskRecord>& rec = pool_->lastStage();
    for (std::size_t t = 0; t < results.size() && t < rec.size(); ++t)
    {
      pgmorl_evolution::StageTiming::TaskRow r;
      r.task = static_cast<int>(t);
      r.learner = rec[t].finished_by;
      r.sent_at = rec[t].sent_at;
      r.returned_at = rec[t].returned_at;
      if (results[t])
      {
        r.env_steps = results[t]->env_steps;
        r.t = results[t]->timing;
      }
      s.tasks.push_back(std::move(r));
    }
    return s;
  }

  // timing.csv is a record for the user, not part of the run: a failure to write it is reported, not fatal
  void writeTiming(const pgmorl_evolution::StageTiming& s)
  {
    try
    {
      pgmorl_evolution::appendStageTiming(p_.output_dir + "/timing.csv", s);
    }
    catch (const std::exception& e)
    {
      ROS_WARN_THROTTLE(600, "evolution_node: %s", e.what());
    }
  }

  pgmorl_msgs::TaskGoal makeGoal(const pgmorl_evolution::Task& t, uint32_t stage, int offset)
  {
    pgmorl_learner::LearnerTask task;
    task.task_id = (static_cast<uint64_t>(stage) << 32) | static_cast<uint32_t>(t.index);
    task.policy = run_.policy(t.parent_policy).state;
    task.weight = t.weight;
    task.iterations = static_cast<uint32_t>(t.iterations);
    task.global_iteration_offset = static_cast<uint32_t>(offset);
    task.seed = p_.seed;
    // every iteration's state comes back (any snapshot may enter the archive); prune() keeps
    // only the ones still needed
    for (int i = 1; i <= t.iterations; ++i)
      task.snapshot_iterations.push_back(static_cast<uint32_t>(i));
    task.feedback_policy = false;
    task.config = p_.learner;
    task.config.total_iterations = p_.evo.schedule.total_iters;
    task.problem = p_.problem;  // a learner of another problem with the same sizes refuses the goal
    pgmorl_msgs::TaskGoal g;
    pgmorl_learner::toMsg(task, g);
    return g;
  }

  pgmorl_msgs::ParetoFront frontMsg(const pgmorl_evolution::FrontReport& r) const
  {
    pgmorl_msgs::ParetoFront m;
    pgmorl_evolution::toMsg(r, m);
    m.header.stamp = ros::Time::now();
    return m;
  }

  void publish(uint32_t stage, double rl_s, double sel_s, uint32_t num_tasks)
  {
    const pgmorl_evolution::FrontReport archive = pgmorl_evolution::archiveReport(run_, stage);
    const double hv = archive.hypervolume;
    const double sp = archive.sparsity;
    last_hv_ = hv;
    pick_.update(run_);
    front_pub_.publish(frontMsg(archive));
    pop_pub_.publish(frontMsg(pgmorl_evolution::populationReport(run_, stage)));

    const double elapsed = secondsSince(t_start_);
    const int done = run_.evolution().iterationsDone(), total = p_.evo.schedule.total_iters;
    const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
    pgmorl_msgs::GenerationStats s;
    s.header.stamp = ros::Time::now();
    s.generation = stage;
    s.num_generations = static_cast<uint32_t>(p_.evo.schedule.numGenerations());
    s.total_env_steps = run_.envSteps();
    s.budget_env_steps = run_.budgetEnvSteps();
    s.population_size = static_cast<uint32_t>(run_.evolution().population().size());
    s.archive_size = static_cast<uint32_t>(run_.evolution().archive().size());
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
             static_cast<unsigned long>(run_.envSteps()), static_cast<unsigned long>(run_.budgetEnvSteps()), run_.evolution().archive().size(),
             hv, sp, elapsed, eta, rl_s, sel_s);
    // The archive keeps only policies whose objectives all exceed the hypervolume's reference point,
    // the origin (the paper's rule): a problem whose returns are negative ends with nothing, so say why.
    if (run_.evolution().archive().size() == 0)
      ROS_WARN("evolution_node: the archive is empty: no policy has every objective above 0, the reference point "
               "of the archive and the hypervolume. A problem whose episode returns can be negative needs a "
               "constant term per step that keeps them positive (pgmorl_problems --check shows their ranges)");
  }

  // ~pick: the request and the answer converted; PickArchive checks and picks.
  bool pick(pgmorl_msgs::PickPolicy::Request& req, pgmorl_msgs::PickPolicy::Response& res)
  {
    pgmorl_evolution::PickRequest q;
    q.objectives = req.objectives;
    q.weight = req.weight;
    q.normalized = req.normalized;
    q.interpolate = req.interpolate;
    q.blend_across = req.blend_across;
    if (req.tolerance != 0.0)
      q.tolerance = req.tolerance;
    const pgmorl_evolution::PickResult r = pick_.pick(q);
    res.success = r.success;
    if (!r.success)
    {
      res.message = "evolution_node ~pick: " + r.message;
      ROS_WARN("%s", res.message.c_str());
      return true;
    }
    res.message = r.message;
    res.policy_id = static_cast<uint64_t>(r.policy_id);
    res.objectives = r.objectives;
    res.weight = r.weight;
    res.generation = r.generation;
    res.score = r.score;
    pgmorl::toMsg(r.policy, res.policy);
    res.interpolated = r.interpolated;
    res.between_families = r.between_families;
    res.corner_ids.assign(r.corner_ids.begin(), r.corner_ids.end());
    res.coefficients = r.coefficients;
    res.corner_families.assign(r.corner_families.begin(), r.corner_families.end());
    res.num_families = static_cast<uint32_t>(r.num_families);
    return true;
  }

  NodeParams p_;
  pgmorl_evolution::Run run_;  // the run itself: evolution, policies, counters, checkpoint, outputs
  std::unique_ptr<pgmorl_evolution::LearnerPool> pool_;  // the learners: dispatch and failover
  std::unique_ptr<pgmorl_evolution::LearnerDiscovery> discovery_;  // with ~discover: learners joining and leaving
  uint32_t goal_stage_ = 0;  // stage and global iteration offset of the goals being sent
  int goal_offset_ = 0;
  std::string checkpoint_path_;
  bool resumed_ = false;             // loadResume() restored run_ from the checkpoint
  double resumed_elapsed_ = 0.0;     // wall time of the run before the resume [s]
  std::vector<pgmorl_evolution::Task> resume_tasks_;
  std::optional<pgmorl_evolution::OutputDirLock> lock_;  // held until the process ends
  ros::ServiceServer pick_srv_;
  pgmorl_evolution::PickArchive pick_;  // the pick service's copy of the archive (updated after every stage)
  double last_hv_ = 0.0;
  Clock::time_point t_start_ = Clock::now();
  ros::Publisher front_pub_, pop_pub_, stats_pub_;
};
}  // namespace

int main(int argc, char** argv)
{
  // line-buffered stdout: with output="screen" the log lines (per-generation progress) reach a pipe or
  // file (run.sh tees them, CI logs them) as they are written, not in 4 KB blocks
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "evolution_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try
  {
    NodeParams p = readParameters(pnh);
    EvolutionNode node(nh, pnh, std::move(p));  // Evolution's own checks (RA/PFA sizes, ...) throw here
    node.loadResume();                           // a bad checkpoint stops here, before anything is written
    ros::AsyncSpinner spinner(1);                // the ~pick service
    spinner.start();
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
