// learner_node: trains one pgmorl_msgs/Task goal at a time (action ~task); rollouts through a
// sim_node (~sim_node, default /sim_node) or in process (~in_process:=true). Logic: LearnerServer.
#include <cstdio>
#include <ros/ros.h>

#include "learner_server.h"

namespace
{
// Fills the parameters from the private namespace; throws naming the missing or invalid key.
pgmorl_learner::LearnerServerParams readParameters(const ros::NodeHandle& pnh)
{
  pgmorl_learner::LearnerServerParams p;
  if (!pnh.getParam("problem", p.problem))
    throw std::invalid_argument("learner_node: required parameter " + pnh.resolveName("problem") + " is missing");
  auto check = [&](const char* key, bool ok) {
    if (pnh.hasParam(key) && !ok)
      throw std::invalid_argument(std::string("learner_node: parameter ") + pnh.resolveName(key) +
                                  " has the wrong type");
  };
  check("in_process", pnh.getParam("in_process", p.in_process));
  check("sim_node", pnh.getParam("sim_node", p.sim_node));
  check("num_threads", pnh.getParam("num_threads", p.num_threads));
  check("service_timeout", pnh.getParam("service_timeout", p.service_timeout));
  check("max_retries", pnh.getParam("max_retries", p.max_retries));
  const std::string why = p.validate();
  if (!why.empty())
    throw std::invalid_argument("learner_node: invalid parameters: " + why);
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
    ROS_INFO("learner_node: problem %s, %s, num_threads %d, service_timeout %.1f s, max_retries %d", p.problem.c_str(),
             p.in_process ? "in process" : ("rollouts through " + p.sim_node).c_str(), p.num_threads,
             p.service_timeout, p.max_retries);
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
