// learner_node: trains one pgmorl_msgs/Task goal at a time (action ~task); rollouts through a
// sim_node (~sim_node, default /sim_node) or in process (~in_process:=true). Logic: LearnerServer.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <pgmorl/ros/params.h>
#include <ros/ros.h>

#include "learner_server.h"

namespace
{
// Fills the parameters from the private namespace (pgmorl::readParam: integers must be integers);
// throws naming the missing or invalid key.
pgmorl_learner::LearnerServerParams readParameters(const ros::NodeHandle& pnh)
{
  const std::string who = "learner_node";
  pgmorl_learner::LearnerServerParams p;
  pgmorl::readParam(pnh, "problem", p.problem, true, who);
  try
  {
    pgmorl_sim::problemInfo(p.problem);
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument("learner_node: parameter " + pnh.resolveName("problem") + ": " + e.what());
  }
  pgmorl::readParam(pnh, "in_process", p.in_process, false, who);
  pgmorl::readParam(pnh, "sim_node", p.sim_node, false, who);
  pgmorl::readParam(pnh, "num_threads", p.num_threads, false, who);
  pgmorl::readParam(pnh, "service_timeout", p.service_timeout, false, who);
  pgmorl::readParam(pnh, "max_retries", p.max_retries, false, who);
  pgmorl::readParam(pnh, "sim_call_timeout", p.sim_call_timeout, false, who);
  pgmorl::readParam(pnh, "max_envs", p.max_envs, false, who);
  pgmorl::readParam(pnh, "max_iterations", p.max_iterations, false, who);
  pgmorl::readParam(pnh, "max_batch_mib", p.max_batch_mib, false, who);
  pgmorl::readParam(pnh, "max_result_mib", p.max_result_mib, false, who);
  const std::string why = p.validate();
  if (!why.empty())  // the message starts with the field name: name the full key
    throw std::invalid_argument("learner_node: invalid parameter " + pnh.resolveName(why.substr(0, why.find(' '))) +
                                ": " + why);
  return p;
}
}  // namespace

int main(int argc, char** argv)
{
  // line-buffered stdout: with output="screen" the log lines (per-generation progress) reach a pipe or
  // file (run.sh tees them, CI logs them) as they are written, not in 4 KB blocks
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "learner_node");
  ros::NodeHandle pnh("~");
  try
  {
    pgmorl_sim::installMujocoHandlers();
    const pgmorl_learner::LearnerServerParams p = readParameters(pnh);
    pgmorl_learner::LearnerServer server(pnh, p);
    ROS_INFO("learner_node: problem %s, %s, num_threads %d, service_timeout %.1f s, max_retries %d, "
             "sim_call_timeout %.1f s, max_envs %d, max_iterations %d, max_batch_mib %d, max_result_mib %d",
             p.problem.c_str(), p.in_process ? "in process" : ("rollouts through " + p.sim_node).c_str(),
             p.num_threads, p.service_timeout, p.max_retries, p.sim_call_timeout, p.max_envs, p.max_iterations,
             p.max_batch_mib, p.max_result_mib);
    ros::AsyncSpinner spinner(2);  // service replies and action callbacks while a goal executes
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
