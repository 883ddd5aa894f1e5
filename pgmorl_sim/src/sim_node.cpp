// sim_node: serves one multi-objective MuJoCo problem (services ~info, ~reset, ~step, ~rollout,
// ~evaluate; see pgmorl_msgs/srv). All logic lives in SimServer.
#include <cstdio>
#include <ros/ros.h>

#include "sim_node_params.h"

int main(int argc, char** argv)
{
  // line-buffered stdout: with output="screen" the log lines (per-generation progress) reach a pipe or
  // file (run.sh tees them, CI logs them) as they are written, not in 4 KB blocks
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle pnh("~");
  try
  {
    pgmorl_sim::installMujocoHandlers();
    const pgmorl_sim::SimServerParams p = pgmorl_sim::readSimParameters(pnh);
    pgmorl_sim::SimServer server(p);
    ROS_INFO("sim_node: problem %s (obs %d, act %d, obj %d), num_threads %d, seed %lu, max_envs %d, max_steps %d, "
             "max_sessions %d, max_episodes %d",
             p.problem.c_str(), server.info().obs_dim, server.info().act_dim, server.info().obj_dim, p.num_threads,
             static_cast<unsigned long>(p.seed), p.max_envs, p.max_steps, p.max_sessions, p.max_episodes);
    const auto services = pgmorl_sim::advertiseSimServices(pnh, server);
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
