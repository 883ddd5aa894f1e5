// Service logic of sim_node, free of NodeHandles so it can be driven by a gtest or a node alike:
// each handler validates its request and answers success=false with a message naming the
// problem; it never throws and never lets a request allocate beyond the configured limits.
// Thread rules: handlers may be called from any thread; they are serialised by one mutex.
// Sessions of both kinds share one SessionTable (session_table.h has the rules): every handler first
// frees the sessions idle for session_idle_timeout, and a new session at max_sessions reclaims the
// least recently used one if it has been idle for session_reclaim_idle.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <pgmorl/actor_policy.h>
#include <pgmorl_msgs/ActorPolicy.h>
#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/SimClose.h>
#include <pgmorl_msgs/SimInfo.h>
#include <pgmorl_msgs/SimReset.h>
#include <pgmorl_msgs/SimStep.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>
#include <pgmorl_sim/session_table.h>

namespace pgmorl_sim
{
// Parameters of one sim_node (rosparam names in brackets are the field names).
struct SimServerParams
{
  std::string problem;         // registry name served, e.g. "MO-Hopper-v2" (required)
  int num_threads = 2;         // threads stepping each vector session, incl. the calling one [-]
  // With adaptive_threads, a rollout steps on more threads when cores are free at its start (the
  // machine's runnable threads, /proc/loadavg), up to max_threads (0: the machine's cores) [-]
  bool adaptive_threads = false;
  int max_threads = 0;
  uint64_t seed = 0;           // offset added to every env seed (new sessions, reset, evaluate) [-]
  int max_envs = 64;           // largest num_envs of a rollout [-]
  int max_steps = 32768;       // largest num_envs * steps_per_env of one rollout call [steps]
  int max_sessions = 32;       // sessions (single-env and vector) open at once [-]
  int max_episodes = 100;      // largest num_episodes of one evaluate call [-]
  // Sessions whose clients vanish without closing them are freed after this long unused [s].
  double session_idle_timeout = 600.0;
  // With max_sessions open, a new session reclaims the least recently used one if it has been
  // unused this long [s]; long enough that a client between two requests keeps its session.
  double session_reclaim_idle = 60.0;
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
  bool close(pgmorl_msgs::SimClose::Request& req, pgmorl_msgs::SimClose::Response& res);

  // Frees the sessions unused for session_idle_timeout (every request does this too; a node calls
  // it periodically so memory is returned while no requests come). Returns how many.
  size_t expireIdle();

  const ProblemInfo& info() const { return info_; }
  const SimServerParams& params() const { return params_; }
  // Open sessions of both kinds [-].
  size_t numSessions() const;
  // Sessions opened, closed, expired, reclaimed and dropped after failures since construction.
  SessionCounts sessionCounts() const;

private:
  // One entry of the session table: a single-env session (env set) or a rollout session (rollout set).
  struct Session
  {
    std::unique_ptr<Env> env;
    bool episode_over = true;  // set by terminated / truncated / unstable: the next call must be a reset
    std::unique_ptr<RolloutSession> rollout;
  };
  // "" if a new session may be opened (possibly after reclaiming one, whose id goes to *note as a
  // sentence for the response), otherwise why not.
  std::string makeRoom(SessionClock::time_point now, std::string* note);
  // The one check of a rollout or evaluate request's policy: "" and `out` set when it is
  // well-formed and fits the problem served (any hidden width up to a limit), otherwise why not.
  std::string takePolicy(const pgmorl_msgs::ActorPolicy& msg, pgmorl::ActorPolicy& out) const;

  SimServerParams params_;
  ProblemInfo info_;
  std::shared_ptr<const mjModel> model_;
  mutable std::mutex mu_;
  SessionTable<Session> sessions_;
};
}  // namespace pgmorl_sim
