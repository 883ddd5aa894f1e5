// One learner_node behind its Task action, as the LearnerPool sees it (evolution_node's transport).
// The goal of a task comes from a GoalFn (RunLoop::goal) and goes out as a pgmorl_msgs::TaskGoal;
// a successful result is converted back with fromMsg (a result that does not convert is a failure
// of the task). The feedback callback runs on actionlib's thread and only counts; everything else
// runs on the pool's thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <pgmorl_evolution/learner_pool.h>
#include <pgmorl_learner/task.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_evolution
{
class ActionLearner : public LearnerClient
{
public:
  using GoalFn = std::function<pgmorl_learner::LearnerTask(const Task&)>;

  ActionLearner(std::string name, GoalFn goal);

  bool waitForServer(double seconds);
  std::string name() const override
  {
    return name_;
  }
  bool connected() override;
  void send(const Task& task) override;
  TaskPoll poll() override;
  uint64_t heard() override
  {
    return heard_->load();
  }
  // A lost learner's client is recreated: a restarted learner under the same name is used again
  // once its server is connected.
  void reset() override;

private:
  using TaskClient = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;
  std::string name_;
  GoalFn goal_;
  std::unique_ptr<TaskClient> client_;
  std::shared_ptr<std::atomic<uint64_t>> heard_;  // feedback messages received
};
}  // namespace pgmorl_evolution
