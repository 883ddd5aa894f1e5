#pragma once
// Learners in the evolution's own process: the MOPG task of a Task goal trained on MuJoCo envs of
// the problem registry, as learner_node's execute() trains it (the same MopgLearner, rollouts and
// evaluations, iterations, snapshots and env-step count), so a run over LocalLearners has the same
// bits as the same run over learner_nodes. ROS-free; links MuJoCo (pgmorl_sim's envs), which is why
// it is a library of its own (pgmorl_evolution_local) next to pgmorl_evolution_core.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pgmorl_evolution/learner_pool.h"
#include "pgmorl_evolution/run.h"
#include "pgmorl_learner/task.h"

struct mjModel_;

namespace pgmorl_evolution {

// "" if a learner of `problem` takes `task`, else why not (the goal checks of learner_node that a
// task built in this process can fail: the problem's name and sizes, the weight, the iteration
// counts against T_total, the learner settings).
std::string localTaskError(const pgmorl_learner::LearnerTask& task, const std::string& problem);

// Trains `task` (checked by localTaskError: std::invalid_argument otherwise) on `model` (the
// problem's, loaded when null) with `num_threads` env-stepping threads. Before iteration i (1-based)
// `before(i)` is asked whether to go on (false: no result); after it `after(i)` is told. A task of 0
// iterations evaluates the policy as sent (one objective vector, its state unchanged).
std::optional<TaskResult> trainLocally(pgmorl_learner::LearnerTask task,
                                       std::shared_ptr<const struct mjModel_> model = nullptr, int num_threads = 1,
                                       const std::function<bool(uint32_t)>& before = nullptr,
                                       const std::function<void(uint32_t)>& after = nullptr);

// One in-process learner as the LearnerPool sees it: send() takes the task's goal (GoalFn, e.g.
// RunLoop::goal) on the pool's thread and trains it on a thread of its own; poll() reports it.
// kill() is the learner_node's death: the task in progress is abandoned (no result, no more
// feedback) and connected() says false from then on, so the pool loses the learner and its task
// goes to another (a revive() brings it back, as a respawned node).
class LocalLearner : public LearnerClient {
 public:
  using GoalFn = std::function<pgmorl_learner::LearnerTask(const Task&)>;
  // Called on the learner's thread before iteration i (1-based) of every task, with the goal; may
  // kill() the learner or throw (the task then fails with the exception's message).
  using IterationHook = std::function<void(LocalLearner&, const pgmorl_learner::LearnerTask&, uint32_t)>;

  // Throws std::invalid_argument for a problem the registry does not know.
  LocalLearner(std::string name, std::string problem, GoalFn goal, int num_threads = 1);
  ~LocalLearner() override;

  std::string name() const override { return name_; }
  bool connected() override { return alive_.load(); }
  void send(const Task& task) override;
  TaskPoll poll() override;
  uint64_t heard() override { return heard_.load(); }
  void reset() override;

  void kill() { alive_ = false; }
  void revive() { alive_ = true; }
  void setIterationHook(IterationHook hook) { hook_ = std::move(hook); }
  int tasksSent() const { return sent_; }

 private:
  struct Job {
    std::mutex m;
    std::atomic<bool> cancel{false};
    bool finished = false;
    std::optional<TaskResult> result;
    std::string error;
  };
  void stop();

  std::string name_;
  std::string problem_;
  GoalFn goal_;
  int num_threads_;
  std::shared_ptr<const struct mjModel_> model_;
  IterationHook hook_;
  std::atomic<bool> alive_{true};
  std::atomic<uint64_t> heard_{0};
  int sent_ = 0;
  std::shared_ptr<Job> job_;
  std::thread worker_;
};

}  // namespace pgmorl_evolution
