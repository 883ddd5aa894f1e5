#pragma once
// LearnerPool: hands the tasks of one stage to a set of learners and collects their results, ROS-free.
// A queue of the stage's tasks; the next free, connected learner gets the next task. A learner that
// is lost (its server gone for lost_timeout, no sign of life for heartbeat_timeout, or the transport
// reports the goal lost) gives its task back to the front of the queue and is reset; a task whose
// learner reports a failure (or whose result does not pass the check) goes to the back of the queue
// and is dropped after task_attempts failures (an empty result, as Run::finishStage expects).
// Results are stored per task index, so they do not depend on which learner ran a task or on the
// order in which tasks finish. Learners may join and leave while a run goes on (add/remove, e.g.
// from a membership callback that runStage calls between its rounds): a new learner is used from
// the next dispatch on, a removed one's task goes back to the front of the queue. evolution_node
// implements LearnerClient with actionlib; the gtest with in-process learners. Single-threaded:
// runStage polls every client from the calling thread (a client may do its work on other threads).
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

// What a learner says about the task it was sent.
struct TaskPoll {
  enum class State {
    kRunning,    // still at work
    kSucceeded,  // finished: `result` holds the result
    kFailed,     // finished without a usable result: `message` says why
    kLost,       // the transport lost the goal (the learner is treated as lost)
  };
  State state = State::kRunning;
  std::optional<TaskResult> result;
  std::string message;
};

// One learner as the pool sees it. All calls come from the pool's thread.
class LearnerClient {
 public:
  virtual ~LearnerClient() = default;
  virtual std::string name() const = 0;
  // Whether the learner can be reached now (a task is only sent to a connected learner).
  virtual bool connected() = 0;
  // Starts `task`; the learner is idle (a new client, or after a finished poll or reset()).
  virtual void send(const Task& task) = 0;
  // State of the task sent last. Called only while a task is out.
  virtual TaskPoll poll() = 0;
  // Count of signs of life (progress feedback) so far; the pool only watches it change.
  virtual uint64_t heard() = 0;
  // Abandons the running task (if any) and starts over, e.g. with a new connection: a restarted
  // learner under the same name is used again once connected() says so.
  virtual void reset() = 0;
};

struct PoolSettings {
  int task_attempts = 3;             // failures of a task before the stage goes on without it [-]
  double heartbeat_timeout = 600.0;  // a task with no sign of life for this long loses its learner [s]
  double lost_timeout = 5.0;         // a busy learner unreachable for this long is lost [s]
  double server_timeout = 60.0;      // no learner reachable for this long ends the stage (throws) [s]
  double poll_interval = 0.005;      // sleep between two rounds over the learners [s]
  void validate() const;             // throws std::invalid_argument naming the field
};

// Something the pool did that its owner may want to log.
struct PoolEvent {
  enum class Kind {
    kLost,     // `learner` lost (`message` says why); `task` goes back to the queue
    kRetry,    // `task` failed on `learner` (attempt `attempt` of task_attempts); queued again
    kDropped,  // `task` failed task_attempts times; its result stays empty
    kJoined,   // `learner` was added (add)
    kLeft,     // `learner` was removed (remove); `task` (-1: none) goes back to the queue
  };
  Kind kind = Kind::kLost;
  uint32_t stage = 0;
  int task = -1;
  std::string learner;
  int attempt = 0;
  std::string message;
};

// Per task of the last stage: how often it failed and which learner finished it.
struct TaskRecord {
  int failures = 0;
  int losses = 0;           // times its learner was lost while running it
  std::string finished_by;  // learner that returned its result ("" if dropped)
  // when the attempt that returned the result was sent, and when its result was taken, since the
  // stage started (-1 if dropped) [s]
  double sent_at = -1.0, returned_at = -1.0;
};

class LearnerPool {
 public:
  // "" if a result fits its task, else why not (e.g. Run::checkResult).
  using ResultCheck = std::function<std::string(const Task&, const TaskResult&)>;
  // false stops the stage (runStage throws std::runtime_error).
  using KeepGoing = std::function<bool()>;
  using EventSink = std::function<void(const PoolEvent&)>;
  // Brings the pool's membership up to date (calls add() and remove()); see onMembership.
  using Membership = std::function<void(LearnerPool&)>;

  // Throws std::invalid_argument on bad settings, a null client or two clients of one name. The
  // list may be empty when learners are to join later (a stage then waits for them as for a
  // learner that is not connected: server_timeout).
  LearnerPool(std::vector<std::unique_ptr<LearnerClient>> clients, PoolSettings settings);

  void onEvent(EventSink sink) { sink_ = std::move(sink); }
  // runStage calls `fn` when a stage starts and then every `interval` s between two rounds over the
  // learners (never from within a client's call); interval must be finite and >= 0.
  void onMembership(Membership fn, double interval);

  // A learner that joins: it gets tasks from the next dispatch on (event kJoined). Throws
  // std::invalid_argument for a null client or a name already in the pool. Not to be called from a
  // LearnerClient's own methods.
  void add(std::unique_ptr<LearnerClient> client);
  // A learner that leaves: reset() (its running task is abandoned), then destroyed; the task goes back
  // to the front of the queue, as a lost learner's does (event kLeft). false if no learner has that
  // name. Not to be called from a LearnerClient's own methods.
  bool remove(const std::string& name);
  bool contains(const std::string& name) const;

  // Runs the stage's tasks (task t = tasks[t]) to the end; returns one entry per task: its result,
  // or empty if it failed task_attempts times. Throws std::runtime_error when keep_going returns
  // false or no learner was connected for server_timeout; the tasks still out are then abandoned
  // as they are (no client is reset) and the pool is not to be used again.
  std::vector<std::optional<TaskResult>> runStage(const std::vector<Task>& tasks, uint32_t stage,
                                                  const ResultCheck& check = nullptr,
                                                  const KeepGoing& keep_going = nullptr);

  std::size_t size() const { return slots_.size(); }
  LearnerClient& client(std::size_t i) { return *slots_.at(i).client; }
  int lostLearners() const { return lost_; }  // losses over every stage
  int joinedLearners() const { return joined_; }  // add() calls over the pool's life
  int leftLearners() const { return left_; }      // remove() calls that removed a learner
  const std::vector<TaskRecord>& lastStage() const { return records_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Slot {
    std::unique_ptr<LearnerClient> client;
    int task = -1;               // index of the task it runs, -1 idle
    uint64_t heard = 0;          // client's heard() when last seen changed
    Clock::time_point heard_at;  // when it last changed (or the task was sent)
    Clock::time_point sent_at;   // when its task was sent
    bool gone = false;           // seen unreachable while busy
    Clock::time_point gone_since;
  };
  void lose(Slot& s, std::deque<int>& queue, uint32_t stage, const std::string& why);
  void refreshMembership(bool force);
  void emit(PoolEvent e) const {
    if (sink_) sink_(e);
  }

  std::vector<Slot> slots_;
  PoolSettings s_;
  EventSink sink_;
  int lost_ = 0;
  int joined_ = 0, left_ = 0;
  std::vector<TaskRecord> records_;
  Membership membership_;
  double membership_interval_ = 0.0;
  Clock::time_point membership_at_{};
  // the running stage's queue and number (remove() gives a busy learner's task back to it)
  bool in_stage_ = false;
  std::deque<int> queue_;
  uint32_t stage_ = 0;
};

}  // namespace pgmorl_evolution
