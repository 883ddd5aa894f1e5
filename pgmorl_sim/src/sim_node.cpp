// sim_node: serves one multi-objective MuJoCo problem (services ~info, ~reset, ~step, ~rollout,
// ~evaluate, ~close; see pgmorl_msgs/srv). All logic lives in SimServer; the node adds a timer
// that frees idle sessions while no requests come.
#include <algorithm>
#include <cstdio>
#include <ros/ros.h>

#include <pgmorl_sim/sim_node_params.h>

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
             "max_sessions %d, max_episodes %d, session_idle_timeout %g s, session_reclaim_idle %g s",
             p.problem.c_str(), server.info().obs_dim, server.info().act_dim, server.info().obj_dim, p.num_threads,
             static_cast<unsigned long>(p.seed), p.max_envs, p.max_steps, p.max_sessions, p.max_episodes,
             p.session_idle_timeout, p.session_reclaim_idle);
    const auto services = pgmorl_sim::advertiseSimServices(pnh, server);
    // Requests free expired sessions themselves; the timer returns their memory when none come
    // (a tenth of the timeout late at most, within 0.1..10 s) and logs what was freed either way.
    const double period = std::clamp(p.session_idle_timeout / 10.0, 0.1, 10.0);
    pgmorl_sim::SessionCounts logged;
    const ros::WallTimer sweeper = pnh.createWallTimer(ros::WallDuration(period), [&](const ros::WallTimerEvent&) {
      server.expireIdle();
      const pgmorl_sim::SessionCounts c = server.sessionCounts();
      if (c.expired != logged.expired)
        ROS_INFO("sim_node: freed %lu sessions unused for %g s (session_idle_timeout); %zu open",
                 static_cast<unsigned long>(c.expired - logged.expired), p.session_idle_timeout, server.numSessions());
      if (c.reclaimed != logged.reclaimed)
        ROS_INFO("sim_node: reclaimed %lu least recently used sessions at max_sessions %d",
                 static_cast<unsigned long>(c.reclaimed - logged.reclaimed), p.max_sessions);
      logged = c;
    });
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
