// Reads SimServerParams from a node's private namespace (~problem, ~num_threads, ~adaptive_threads,
// ~max_threads, ~seed,
// ~max_envs, ~max_steps, ~max_sessions, ~max_episodes, ~session_idle_timeout,
// ~session_reclaim_idle) and advertises SimServer's services; shared by sim_node and the tests.
#pragma once

#include <stdexcept>
#include <string>

#include <pgmorl/ros/params.h>
#include <ros/ros.h>

#include <pgmorl_sim/sim_server.h>

namespace pgmorl_sim
{
// Fills params from rosparam; throws std::invalid_argument naming the missing or invalid key.
inline SimServerParams readSimParameters(const ros::NodeHandle& pnh)
{
  SimServerParams p;
  pgmorl::readParam(pnh, "problem", p.problem, true, "sim_node");
  // integers must be integers (num_threads 1.5 is refused, not rounded); numbers take integers too
  auto readInt = [&](const char* key, int& value) { pgmorl::readParam(pnh, key, value, false, "sim_node"); };
  auto readDouble = [&](const char* key, double& value) { pgmorl::readParam(pnh, key, value, false, "sim_node"); };
  int seed = 0;
  readInt("num_threads", p.num_threads);
  pgmorl::readParam(pnh, "adaptive_threads", p.adaptive_threads, false, "sim_node");
  readInt("max_threads", p.max_threads);
  readInt("seed", seed);
  readInt("max_envs", p.max_envs);
  readInt("max_steps", p.max_steps);
  readInt("max_sessions", p.max_sessions);
  readInt("max_episodes", p.max_episodes);
  readDouble("session_idle_timeout", p.session_idle_timeout);
  readDouble("session_reclaim_idle", p.session_reclaim_idle);
  if (seed < 0)
    throw std::invalid_argument("sim_node: parameter " + pnh.resolveName("seed") + " is negative");
  p.seed = static_cast<uint64_t>(seed);
  try
  {
    problemInfo(p.problem);  // checked here so that the message names the parameter
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("sim_node: parameter " + pnh.resolveName("problem") + ": " + e.what());
  }
  const std::string why = p.validate();
  if (!why.empty())
    throw std::invalid_argument("sim_node: invalid parameters: " + why);
  return p;
}

// Advertises the six services of `server` under `nh` (info, reset, step, rollout, evaluate, close).
// The returned servers must be kept alive.
inline std::vector<ros::ServiceServer> advertiseSimServices(ros::NodeHandle& nh, SimServer& server)
{
  using namespace pgmorl_msgs;
  std::vector<ros::ServiceServer> s;
  s.push_back(nh.advertiseService<SimInfo::Request, SimInfo::Response>(
      "info", [&server](SimInfo::Request& q, SimInfo::Response& r) { return server.info(q, r); }));
  s.push_back(nh.advertiseService<SimReset::Request, SimReset::Response>(
      "reset", [&server](SimReset::Request& q, SimReset::Response& r) { return server.reset(q, r); }));
  s.push_back(nh.advertiseService<SimStep::Request, SimStep::Response>(
      "step", [&server](SimStep::Request& q, SimStep::Response& r) { return server.step(q, r); }));
  s.push_back(nh.advertiseService<Rollout::Request, Rollout::Response>(
      "rollout", [&server](Rollout::Request& q, Rollout::Response& r) { return server.rollout(q, r); }));
  s.push_back(nh.advertiseService<Evaluate::Request, Evaluate::Response>(
      "evaluate", [&server](Evaluate::Request& q, Evaluate::Response& r) { return server.evaluate(q, r); }));
  s.push_back(nh.advertiseService<SimClose::Request, SimClose::Response>(
      "close", [&server](SimClose::Request& q, SimClose::Response& r) { return server.close(q, r); }));
  return s;
}
}  // namespace pgmorl_sim
