#include <pgmorl_evolution/ros/action_learner.h>

#include <exception>

#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_learner/conversions.h>

namespace pgmorl_evolution
{
ActionLearner::ActionLearner(std::string name, GoalFn goal)
  : name_(std::move(name))
  , goal_(std::move(goal))
  , client_(std::make_unique<TaskClient>(name_, true))
  , heard_(std::make_shared<std::atomic<uint64_t>>(0))
{
}

bool ActionLearner::waitForServer(double seconds)
{
  return client_->waitForServer(ros::Duration(seconds));
}

bool ActionLearner::connected()
{
  return client_->isServerConnected();
}

void ActionLearner::send(const Task& task)
{
  pgmorl_msgs::TaskGoal g;
  pgmorl_learner::toMsg(goal_(task), g);
  auto heard = heard_;
  client_->sendGoal(g, TaskClient::SimpleDoneCallback(), TaskClient::SimpleActiveCallback(),
                    [heard](const pgmorl_msgs::TaskFeedbackConstPtr&) { ++*heard; });
}

TaskPoll ActionLearner::poll()
{
  using State = TaskPoll::State;
  TaskPoll p;
  const auto state = client_->getState();
  if (!state.isDone())
    return p;
  if (state == actionlib::SimpleClientGoalState::LOST)
  {
    p.state = State::kLost;
    p.message = "goal state LOST";
    return p;
  }
  const auto res = client_->getResult();
  p.state = State::kFailed;
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !res || !res->success)
  {
    p.message = state.toString() + ": " + (res ? res->message : std::string("no result"));
    return p;
  }
  try
  {
    p.result = fromMsg(*res);
    p.state = State::kSucceeded;
  }
  catch (const std::exception& e)
  {
    p.message = e.what();
  }
  return p;
}

void ActionLearner::reset()
{
  client_->cancelAllGoals();
  client_ = std::make_unique<TaskClient>(name_, true);
}
}  // namespace pgmorl_evolution
