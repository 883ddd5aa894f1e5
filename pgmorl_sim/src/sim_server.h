// Service logic of sim_node, free of NodeHandles so it can be driven by a gtest or a node alike:
// each handler validates its request and answers success=false with a message naming the
// problem; it never throws and never lets a request allocate beyond the configured limits.
// Thread rules: handlers may be called from any thread; they are serialised by one mutex.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/SimInfo.h>
#include <pgmorl_msgs/SimReset.h>
#include <pgmorl_msgs/SimStep.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>

namespace pgmorl_sim
{
// Parameters of one sim_node (rosparam names in brackets are the field names).
struct SimServerParams
{
  std::string problem;         // registry name served, e.g. "MO-Hopper-v2" (required)
  int num_threads = 2;         // threads stepping each vector session, incl. the calling one [-]
  uint64_t seed = 0;           // offset added to every env seed (new sessions, reset, evaluate) [-]
  int max_envs = 64;           // largest num_envs of a rollout [-]
  int max_steps = 32768;       // largest num_envs * steps_per_env of one rollout call [steps]
  int max_sessions = 32;       // sessions (single-env and vector) open at once [-]
  int max_episodes = 100;      // largest num_episodes of one evaluate call [-]
  // "" when usable, otherwise the first bad field and its value (problem is checked by SimServer).
  std::string validate() const;
};

class SimServer
{
public:
  // Loads the problem's model once (shared by every session). Throws std::invalid_argument
  // naming the field for bad params or an unknown problem.
  explicit SimServer(const SimServerParams& params);
  ~SimServer();

  // Each handler fills res (success, message, payload) and returns true (the ROS call succeeded).
  bool info(pgmorl_msgs::SimInfo::Request& req, pgmorl_msgs::SimInfo::Response& res);
  bool reset(pgmorl_msgs::SimReset::Request& req, pgmorl_msgs::SimReset::Response& res);
  bool step(pgmorl_msgs::SimStep::Request& req, pgmorl_msgs::SimStep::Response& res);
  bool rollout(pgmorl_msgs::Rollout::Request& req, pgmorl_msgs::Rollout::Response& res);
  bool evaluate(pgmorl_msgs::Evaluate::Request& req, pgmorl_msgs::Evaluate::Response& res);

  const ProblemInfo& info() const { return info_; }
  const SimServerParams& params() const { return params_; }
  // Open sessions of both kinds [-].
  size_t numSessions() const;

private:
  struct SingleSession
  {
    std::unique_ptr<Env> env;
    bool episode_over = true;  // set by terminated / truncated / unstable: the next call must be a reset
  };
  // "" if a new session may be opened, otherwise why not.
  std::string canOpenSession() const;
  // Network shape of the problem's policies (hidden 64).
  pgmorl::NetShape policyShape() const;

  SimServerParams params_;
  ProblemInfo info_;
  std::shared_ptr<const mjModel> model_;
  mutable std::mutex mu_;
  uint32_t next_id_ = 1;
  std::map<uint32_t, SingleSession> single_;
  std::map<uint32_t, std::unique_ptr<RolloutSession>> vector_;
};
}  // namespace pgmorl_sim
