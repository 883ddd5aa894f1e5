// learner_node's logic: an actionlib ActionServer on pgmorl_msgs/Task that trains one task at a
// time with pgmorl_learner::MopgLearner. A goal that does not fit the problem is REJECTED at once
// (status text and result message name the field and both numbers); a valid goal waits (PENDING)
// until the worker thread takes it (ACTIVE), and a newer goal preempts the running one, as with a
// SimpleActionServer. Rollouts and evaluations go through a sim_node's services (SimClient:
// persistent clients, reconnect on failure, every call bounded by sim_call_timeout) or, with
// in_process, through the simulator library.
// Thread rules: goals run in the server's own worker thread; the caller must spin (ros::spin /
// AsyncSpinner) for the action callbacks and the service clients.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/server/action_server.h>
#include <ros/ros.h>

#include <pgmorl_learner/mopg.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_learner
{
// Parameters of one learner_node (rosparam names = field names, in the node's private namespace).
struct LearnerServerParams
{
  std::string problem;              // registry name of the problem trained (required)
  bool in_process = false;          // true: simulate in this process, false: through sim_node
  std::string sim_node = "/sim_node";  // namespace of the sim_node services (rollout, evaluate, info)
  int num_threads = 1;              // env-stepping threads of in-process rollouts [-]
  double service_timeout = 30.0;    // wait for a (re)appearing sim_node service [s]
  int max_retries = 3;              // reconnect attempts per failed service call [-]
  double sim_call_timeout = 300.0;  // longest wait for the answer to one sim_node service call [s]
  // Limits of a goal (validateGoal); far above the paper's tasks (2048 x 4 steps, <= ~1220 iterations).
  int max_envs = 64;                // largest num_envs (in process each env is one mjData) [-]
  int max_iterations = 100000;      // largest iterations and total_iterations [-]
  int max_batch_mib = 2048;         // largest rollout + update memory, E * T * batchBytesPerStep [MiB]
  int max_result_mib = 512;         // largest result: its snapshots' serialised policy states [MiB]
  // "" when usable, otherwise a message that starts with the first bad field's name.
  std::string validate() const;
  static constexpr int kMaxEnvs = 1024;  // upper end of max_envs [-]
  // Upper end of max_result_mib: roscpp drops any message over 10^9 bytes (953.7 MiB) as a lost
  // stream, so a larger result could never reach the caller [MiB].
  static constexpr int kMaxResultMib = 900;
};

// Service-backed rollouts and evaluations for one task (one vector session on the sim_node).
// Satisfies pgmorl_learner::RolloutFn / EvalFn. A call that fails at the transport level is
// retried after reconnecting (max_retries); if the node came back without the session, a new
// session is opened (its episodes restart). Throws std::runtime_error with the node's message
// when a call still fails or the node answers success=false. A call not answered within
// sim_call_timeout is given up: its connection is dropped, timedOut() becomes true and
// std::runtime_error names the service and the timeout (no retry: a hung node stays hung).
class SimClient
{
public:
  SimClient(const LearnerServerParams& params, const pgmorl_sim::ProblemInfo& info, int num_envs, uint64_t env_seed);
  // Closes the session on the sim_node (best effort, bounded by sim_call_timeout; skipped after a
  // timeout).
  ~SimClient();
  void rollout(const pgmorl::PolicyState& policy, int steps_per_env, uint64_t noise_seed, pgmorl_sim::Trajectory& out);
  pgmorl_sim::EvalResult evaluate(const pgmorl::PolicyState& policy, int episodes, uint64_t seed);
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

// Checks a goal against the problem and the limits in `limits` (max_*); "" if it can be trained,
// otherwise a message naming the field and both numbers, or the limit (problem name, dimensions,
// weight length, weight sign/sum, iterations, rollout sizes and memory, snapshots, result size);
// a META goal (mode MODE_META_*) by MetaTaskSpec::check, ~max_envs and ~max_result_mib.
std::string validateGoal(const pgmorl_msgs::TaskGoal& goal, const pgmorl_sim::ProblemInfo& info,
                         const LearnerServerParams& limits = LearnerServerParams());

class LearnerServer
{
public:
  // Advertises the action `action_name` under nh. Throws std::invalid_argument for bad params.
  LearnerServer(ros::NodeHandle& nh, const LearnerServerParams& params, const std::string& action_name = "task");
  // Stops the running goal (PREEMPTED) and the worker thread.
  ~LearnerServer();
  LearnerServer(const LearnerServer&) = delete;
  LearnerServer& operator=(const LearnerServer&) = delete;
  const LearnerServerParams& params() const { return params_; }

private:
  using Server = actionlib::ActionServer<pgmorl_msgs::TaskAction>;
  using GoalHandle = Server::GoalHandle;
  void onGoal(GoalHandle gh);    // action callbacks (spinner thread, the server's lock held)
  void onCancel(GoalHandle gh);
  void workerLoop();
  void execute(GoalHandle& gh);  // worker thread
  void executeMeta(GoalHandle& gh);  // a META goal (pgmorl_learner::runMetaTask), worker thread
  bool stopRequested();          // the running goal was cancelled or preempted, or shutdown
  LearnerServerParams params_;
  pgmorl_sim::ProblemInfo info_;
  std::shared_ptr<const mjModel> model_;  // in-process only
  // sim_node sessions of goals whose calls timed out, closed at the next goal (worker thread only)
  std::vector<uint32_t> orphaned_sessions_;
  std::mutex mu_;                         // guards the fields below (never held while calling a GoalHandle
                                          // from the worker: the server's lock is taken before mu_)
  std::condition_variable cv_;
  std::optional<GoalHandle> pending_;     // the newest valid goal not yet started
  std::string running_id_;                // goal id of the goal being trained ("" when idle)
  bool stop_running_ = false;
  bool shutdown_ = false;
  Server server_;
  std::thread worker_;
};
}  // namespace pgmorl_learner
