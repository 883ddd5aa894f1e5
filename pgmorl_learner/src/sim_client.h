// The learner_node's client of one sim_node (rollout and evaluate services) for one task.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ros/ros.h>

#include <pgmorl/actor_policy.h>
#include <pgmorl_learner/goal_validation.h>
#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>

namespace pgmorl_learner
{
// Service-backed rollouts and evaluations for one task (one vector session on the sim_node).
// Satisfies pgmorl_learner::RolloutFn / EvalFn. A call that fails at the transport level is
// retried after reconnecting (max_retries); if the node came back without the session, a new
// session is opened (its episodes restart). Throws std::runtime_error with the node's message
// when a call still fails or the node answers success=false, and naming the problem and the field
// when an evaluation answer does not fit the problem or the request (evalFromMsg, sim_reply.h). A call not answered within
// sim_call_timeout is given up: its connection is dropped, timedOut() becomes true and
// std::runtime_error names the service and the timeout (no retry: a hung node stays hung).
class SimClient
{
public:
  SimClient(const LearnerServerParams& params, const pgmorl_sim::ProblemInfo& info, int num_envs, uint64_t env_seed);
  // Closes the session on the sim_node (best effort, bounded by sim_call_timeout; skipped after a
  // timeout).
  ~SimClient();
  void rollout(const pgmorl::ActorPolicy& policy, int steps_per_env, uint64_t noise_seed, pgmorl_sim::Trajectory& out);
  pgmorl_sim::EvalResult evaluate(const pgmorl::ActorPolicy& policy, int episodes, uint64_t seed);
  // Service calls that failed at the transport level and were retried after a reconnect [-].
  int reconnects() const { return reconnects_; }
  // Sessions the sim_node forgot (it restarted) and that were replaced by new ones [-].
  int sessionsLost() const { return sessions_lost_; }
  // A call timed out; the client is unusable and its session (if any) was left open.
  bool timedOut() const { return timed_out_; }
  // The sim_node session of this client (0: none opened yet).
  uint32_t sessionId() const { return session_id_; }
  // Closes sessions an earlier client left open (best effort: ids the node no longer knows are
  // dropped with a warning); each id handled is removed from `ids`. Throws like rollout().
  void closeSessions(std::vector<uint32_t>& ids);

private:
  template <typename Srv>
  void call(ros::ServiceClient& client, const std::string& name, Srv& srv);
  // client.call(srv) waited for at most sim_call_timeout; throws after a timeout (see above).
  template <typename Srv>
  bool timedCall(ros::ServiceClient& client, const std::string& service, Srv& srv);
  LearnerServerParams params_;
  pgmorl_sim::ProblemInfo info_;  // what an answer must fit (objectives)
  std::string problem_;
  int num_envs_;
  uint64_t env_seed_;
  uint32_t session_id_ = 0;
  ros::NodeHandle nh_;
  ros::ServiceClient rollout_client_, eval_client_;
  int reconnects_ = 0;
  int sessions_lost_ = 0;
  bool timed_out_ = false;
};
}  // namespace pgmorl_learner
