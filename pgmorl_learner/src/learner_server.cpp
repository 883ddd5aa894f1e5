// The learner_node's action server shell: goals checked on arrival (validateGoal), one pending
// goal at a time, a worker thread that runs them (learner_server_mopg.cpp, learner_server_meta.cpp).
#include "learner_server.h"

#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

#include <pgmorl_learner/conversions.h>

namespace pgmorl_learner
{
LearnerServer::LearnerServer(ros::NodeHandle& nh, const LearnerServerParams& params, const std::string& action_name)
  : params_(params)
  , info_(pgmorl_sim::problemInfo(params.problem))
  , server_(nh, action_name, [this](GoalHandle gh) { onGoal(gh); }, [this](GoalHandle gh) { onCancel(gh); }, false)
{
  const std::string why = params_.validate();
  if (!why.empty())
    throw std::invalid_argument("LearnerServer: " + why);
  if (params_.in_process)
    model_ = pgmorl_sim::loadModel(info_);
  worker_ = std::thread([this] { workerLoop(); });
  server_.start();
}

LearnerServer::~LearnerServer()
{
  {
    std::lock_guard<std::mutex> lk(mu_);
    shutdown_ = true;
    stop_running_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
}

void LearnerServer::onGoal(GoalHandle gh)
{
  const pgmorl_msgs::TaskGoalConstPtr goal = gh.getGoal();
  LearnerTask task;
  const std::string why = validateGoal(*goal, info_, params_, &task);
  if (!why.empty())
  {
    ROS_WARN("learner: task %lu rejected: %s", static_cast<unsigned long>(goal->task_id), why.c_str());
    gh.setRejected(statusResult(goal->task_id, false, why), why);
    return;
  }
  std::lock_guard<std::mutex> lk(mu_);
  if (pending_)
  {
    const std::string message = "replaced by a newer goal before it started";
    pending_->setCanceled(statusResult(pending_->getGoal()->task_id, false, message), message);
  }
  pending_ = gh;
  pending_task_ = std::move(task);
  if (!running_id_.empty())
    stop_running_ = true;  // a newer goal preempts the running one (SimpleActionServer semantics)
  cv_.notify_all();
}

void LearnerServer::onCancel(GoalHandle gh)
{
  std::lock_guard<std::mutex> lk(mu_);
  const std::string id = gh.getGoalID().id;
  if (pending_ && pending_->getGoalID().id == id)
  {
    const std::string message = "cancelled before it started";
    pending_->setCanceled(statusResult(pending_->getGoal()->task_id, false, message), message);
    pending_.reset();
    pending_task_ = LearnerTask();
  }
  else if (!running_id_.empty() && running_id_ == id)
  {
    stop_running_ = true;
  }
}

bool LearnerServer::stopRequested()
{
  std::lock_guard<std::mutex> lk(mu_);
  return stop_running_ || shutdown_ || !ros::ok();
}

void LearnerServer::workerLoop()
{
  for (;;)
  {
    GoalHandle gh;
    LearnerTask task;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait_for(lk, std::chrono::milliseconds(200), [this] { return shutdown_ || pending_.has_value(); });
      if (shutdown_)
        return;
      if (!pending_)
      {
        if (!ros::ok())
          return;
        continue;
      }
      gh = *pending_;
      task = std::move(pending_task_);
      pending_.reset();
      pending_task_ = LearnerTask();
      running_id_ = gh.getGoalID().id;
      stop_running_ = false;
    }
    gh.setAccepted("training");
    execute(gh, task);
    std::lock_guard<std::mutex> lk(mu_);
    running_id_.clear();
  }
}
}  // namespace pgmorl_learner
