#pragma once
// ActionMetaLearner: one learner_node behind its Task action as meta_node's MetaPool sees it (the
// META modes of pgmorl_msgs/Task, meta_msg.h's conversions). Header-only, for meta_node.
#include <atomic>
#include <memory>
#include <string>

#include <actionlib/client/simple_action_client.h>

#include <pgmorl_evolution/meta_run.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_evolution
{
// The feedback callback runs on actionlib's thread and only counts; everything else runs on the
// pool's (the main) thread.
class ActionMetaLearner : public MetaLearnerClient
{
  using TaskClient = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;

public:
  ActionMetaLearner(std::string name, std::shared_ptr<uint64_t> ids) : name_(std::move(name)), ids_(std::move(ids))
  {
    reset();
  }

  std::string name() const override { return name_; }
  bool connected() override { return client_->isServerConnected(); }

  void send(const pgmorl_learner::MetaTaskSpec& spec) override
  {
    pgmorl_msgs::TaskGoal g;
    g.task_id = ++*ids_;
    pgmorl_learner::toGoal(spec, g);
    obs_dim_ = spec.policy.shape.obs_dim;
    auto heard = heard_;
    client_->sendGoal(g, TaskClient::SimpleDoneCallback(), TaskClient::SimpleActiveCallback(),
                      [heard](const pgmorl_msgs::TaskFeedbackConstPtr&) { ++*heard; });
  }

  MetaTaskPoll poll() override
  {
    using State = TaskPollState;
    MetaTaskPoll p;
    const actionlib::SimpleClientGoalState st = client_->getState();
    if (!st.isDone())
      return p;
    const auto res = client_->getResult();
    p.state = st == actionlib::SimpleClientGoalState::LOST ? State::kLost : State::kFailed;
    if (st == actionlib::SimpleClientGoalState::LOST)
      p.message = "the goal was lost";
    else if (st != actionlib::SimpleClientGoalState::SUCCEEDED)
      p.message = st.toString() + ": " + (res && !res->message.empty() ? res->message : st.getText());
    else if (!res || !res->success)
      p.message = res ? res->message : "no result";
    else
    {
      try
      {
        p.result = pgmorl_learner::outcomeFromResult(*res, obs_dim_);
        p.state = State::kSucceeded;
      }
      catch (const std::exception& e)
      {
        p.message = e.what();  // an outcome that does not convert: a failure of the task
      }
    }
    return p;
  }

  uint64_t heard() override { return heard_->load(); }

  // A new client: a restarted learner under the same name is used again once it is connected.
  void reset() override
  {
    if (client_)
      client_->cancelAllGoals();
    client_ = std::make_unique<TaskClient>(name_, true);
    heard_ = std::make_shared<std::atomic<uint64_t>>(0);
  }

private:
  std::string name_;
  std::shared_ptr<uint64_t> ids_;  // goal ids, shared by every learner of the run
  std::unique_ptr<TaskClient> client_;
  std::shared_ptr<std::atomic<uint64_t>> heard_;
  int obs_dim_ = 0;
};

}  // namespace pgmorl_evolution
