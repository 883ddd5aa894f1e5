// evolution_node: one PGMORL run (or a baseline) over any number of learner_nodes; a thin adapter
// over ROS-free libraries. Reads the problem config (loaded into the private namespace by the launch
// file) and the launch overrides into NodeSettings, which makeNodeParams checks; RunLoop drives the run
// (roots, stages, stage files, checkpoint every stage and resume from it, timing, policies, summary)
// over a LearnerPool (dispatch, failover, retries). The node adds the transport (ActionLearner: the
// Task action), learner discovery, the latched topics (archive, population, statistics per stage) and
// ~pick, answered from a PickArchive. Single-threaded main loop; actionlib clients spin their own
// thread; the pick service runs on a one-thread spinner and only reads the PickArchive (mutex-guarded).
// Exit code 0 on a finished run, 1 on bad parameters, a bad checkpoint or a failed task.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <set>
#include <string>
#include <vector>

#include <ros/ros.h>

#include <pgmorl/ros/params.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/learner_discovery.h>
#include <pgmorl_evolution/node_params.h>
#include <pgmorl_evolution/pick.h>
#include <pgmorl_evolution/ros/action_learner.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_evolution/ros/node_parameters.h>
#include <pgmorl_evolution/provenance.h>
#include <pgmorl_evolution/run_loop.h>

namespace
{
using pgmorl_evolution::NodeParams;

void logLine(pgmorl_evolution::RunLoopObserver::Level level, const std::string& line)
{
  using L = pgmorl_evolution::RunLoopObserver::Level;
  if (level == L::kDebug)
    ROS_DEBUG("%s", line.c_str());
  else if (level == L::kInfo)
    ROS_INFO("%s", line.c_str());
  else if (level == L::kWarn)
    ROS_WARN("%s", line.c_str());
  else
    ROS_ERROR("%s", line.c_str());
}

class EvolutionNode
{
public:
  EvolutionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params)
    : p_(params), loop_(params, observer()), pick_(p_.problem, p_.evo.obj_dim)
  {
    front_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 1, true);
    pop_pub_ = nh.advertise<pgmorl_msgs::ParetoFront>("/pgmorl/population", 1, true);
    stats_pub_ = nh.advertise<pgmorl_msgs::GenerationStats>("/pgmorl/generation_stats", 1, true);
    pick_srv_ = pnh.advertiseService("pick", &EvolutionNode::pick, this);
  }

  // open() before anything else: with ~resume the checkpoint is loaded and checked (nothing written)
  pgmorl_evolution::RunLoop& loop()
  {
    return loop_;
  }

  // Runs to the end; throws std::runtime_error on a failed task or I/O error.
  void run()
  {
    connectLearners();
    loop_.lockOutput();  // parameters and learners are fine: the recorder may start now
    waitForSubscribers();
    try
    {
      loop_.start(*pool_);
      while (!loop_.done() && keepGoing())
        loop_.step();
    }
    catch (const std::runtime_error&)
    {
      if (master_lost_)
        throw std::runtime_error(masterGone());
      throw;
    }
    if (master_lost_)
      throw std::runtime_error(masterGone());
    if (!ros::ok())
      throw std::runtime_error("evolution_node: shut down before the run finished (stage " +
                               std::to_string(loop_.nextStage()) + ")");
    loop_.finish();
    ros::WallDuration(p_.linger).sleep();
  }

private:
  pgmorl_evolution::RunLoopObserver observer()
  {
    pgmorl_evolution::RunLoopObserver o;
    o.log = logLine;
    o.stage = [this](const pgmorl_evolution::Run& run, const pgmorl_evolution::StageReport& r) { publish(run, r); };
    o.keep_going = [this] { return keepGoing(); };
    return o;
  }

  // ros::ok() and, every 2 s, whether the master still answers: a run whose master went away (killed,
  // its host gone) stops with an error instead of waiting on it.
  bool keepGoing()
  {
    if (!ros::ok() || master_lost_)
      return false;
    const ros::WallTime now = ros::WallTime::now();
    if ((now - last_master_check_).toSec() >= 2.0)
    {
      last_master_check_ = now;
      master_lost_ = !ros::master::check();
    }
    return !master_lost_;
  }

  std::string masterGone() const
  {
    return "evolution_node: the ROS master at " + ros::master::getURI() + " is gone; the run stops at stage " +
           std::to_string(loop_.nextStage()) + " (its last checkpoint stays: resume:=true continues it)";
  }

  std::unique_ptr<pgmorl_evolution::ActionLearner> makeLearner(const std::string& name)
  {
    return std::make_unique<pgmorl_evolution::ActionLearner>(
        name, [this](const pgmorl_evolution::Task& t) { return loop_.goal(t); });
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
    pool_ = std::make_unique<pgmorl_evolution::LearnerPool>(std::move(clients), pgmorl_evolution::poolSettings(p_));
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

  void waitForSubscribers()
  {
    const ros::WallTime t0 = ros::WallTime::now();
    while (ros::ok() && static_cast<int>(front_pub_.getNumSubscribers()) < p_.wait_subscribers)
    {
      if ((ros::WallTime::now() - t0).toSec() > 30.0)
      {
        ROS_WARN("evolution_node: only %u of %d front subscribers after 30 s, starting anyway",
                 front_pub_.getNumSubscribers(), p_.wait_subscribers);
        return;
      }
      ros::WallDuration(0.05).sleep();
    }
  }

  pgmorl_msgs::ParetoFront frontMsg(const pgmorl_evolution::FrontReport& r) const
  {
    pgmorl_msgs::ParetoFront m;
    pgmorl_evolution::toMsg(r, m);
    m.header.stamp = ros::Time::now();
    return m;
  }

  // After every stage (and the last one of a resumed run): the pick archive, the latched topics.
  void publish(const pgmorl_evolution::Run& run, const pgmorl_evolution::StageReport& r)
  {
    pick_.update(run);
    front_pub_.publish(frontMsg(r.archive));
    pop_pub_.publish(frontMsg(pgmorl_evolution::populationReport(run, r.stage)));
    pgmorl_msgs::GenerationStats s;
    pgmorl_evolution::toMsg(run, r, s);
    s.header.stamp = ros::Time::now();
    stats_pub_.publish(s);
  }

  // ~pick: the request and the answer converted; PickArchive checks and picks.
  bool pick(pgmorl_msgs::PickPolicy::Request& req, pgmorl_msgs::PickPolicy::Response& res)
  {
    const pgmorl_evolution::PickResult r = pick_.pick(pgmorl_evolution::fromMsg(req));
    if (!r.success)
    {
      res.success = false;
      res.message = "evolution_node ~pick: " + r.message;
      ROS_WARN("%s", res.message.c_str());
      return true;
    }
    pgmorl_evolution::toMsg(r, res);
    return true;
  }

  NodeParams p_;
  pgmorl_evolution::RunLoop loop_;  // the run itself: stages, checkpoint, outputs
  std::unique_ptr<pgmorl_evolution::LearnerPool> pool_;  // the learners: dispatch and failover
  std::unique_ptr<pgmorl_evolution::LearnerDiscovery> discovery_;  // with ~discover: learners joining and leaving
  pgmorl_evolution::PickArchive pick_;  // the pick service's copy of the archive (updated after every stage)
  ros::ServiceServer pick_srv_;
  ros::Publisher front_pub_, pop_pub_, stats_pub_;
  bool master_lost_ = false;
  ros::WallTime last_master_check_ = ros::WallTime::now();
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
    pgmorl_evolution::RunRecord record;
    const NodeParams p = pgmorl_evolution::readNodeParameters(pnh, &record);
    // a master call that cannot reach the master fails after this long instead of retrying forever
    ros::master::setRetryTimeout(ros::WallDuration(10.0));
    EvolutionNode node(nh, pnh, p);  // Evolution's own checks (RA/PFA sizes, ...) throw here
    node.loop().record(std::move(record));
    node.loop().open();                     // a bad checkpoint stops here, before anything is written
    ros::AsyncSpinner spinner(1);    // the ~pick service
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
