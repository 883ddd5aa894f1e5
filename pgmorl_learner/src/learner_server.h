// learner_node's logic: an actionlib ActionServer on pgmorl_msgs/Task that trains one task at a
// time with pgmorl_learner::MopgLearner. A goal that does not fit the problem is REJECTED at once
// (status text and result message name the field and both numbers); a valid goal waits (PENDING)
// until the worker thread takes it (ACTIVE), and a newer goal preempts the running one, as with a
// SimpleActionServer. Rollouts and evaluations go through a sim_node's services (SimClient:
// persistent clients, reconnect on failure, every call bounded by sim_call_timeout) or, with
// in_process, through the simulator library. The parts live in their own files: the checks of
// parameters and goals (learner_goal_validation.cpp, declared in goal_validation.h), the sim_node
// client (sim_client.cpp), an MOPG task (learner_server_mopg.cpp), a META task
// (learner_server_meta.cpp) and this action server shell (learner_server.cpp).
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

#include <pgmorl_learner/goal_validation.h>
#include <pgmorl_learner/mopg.h>
#include <pgmorl_learner/task.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_msgs/TaskAction.h>

#include "sim_client.h"

namespace pgmorl_learner
{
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
  void execute(GoalHandle& gh, LearnerTask& task);  // worker thread; `task`: the goal, converted (MOPG goals)
  void executeMeta(GoalHandle& gh);                  // a META goal (pgmorl_learner::runMetaTask), worker thread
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
  LearnerTask pending_task_;              // ... converted by validateGoal
  std::string running_id_;                // goal id of the goal being trained ("" when idle)
  bool stop_running_ = false;
  bool shutdown_ = false;
  Server server_;
  std::thread worker_;
};
}  // namespace pgmorl_learner
