#pragma once
// BasicLearnerPool: hands the tasks of one stage to a set of learners and collects their results,
// ROS-free and generic over what a task carries (LearnerPool: evolution_node's Task/TaskResult;
// MetaPool, meta_run.h: META's specs and outcomes). A queue of the stage's tasks; the next free,
// connected learner that has not been set aside gets the next task.
//
// Failover. A learner that is lost (its server gone for lost_timeout, no sign of life within the
// hang deadline, or the transport reports the goal lost) gives its task back to the front of the
// queue and is reset; a task whose learner reports a failure (or whose result does not pass the
// check) goes to the back of the queue and is dropped after task_attempts counted failures (an
// empty result, as Run::finishStage expects). A learner does not take a task it failed or lost
// since its last success while another connected learner could take that task.
//
// Hang deadline. A learner sends feedback per iteration; the pool measures every gap between two
// signs of life of a healthy learner (send to first feedback, feedback to feedback, last feedback
// to result) and keeps the slowest. A busy, connected learner is lost when it has been silent for
//   min(heartbeat_timeout, max(hang_floor, hang_factor x slowest gap)),
// or for heartbeat_timeout while no gap has been measured yet: a stopped or deadlocked learner
// loses its task within a few iteration times instead of a fixed heartbeat_timeout.
//
// Bad learners. Each learner keeps a row of what went wrong since its last success: every loss,
// and every failed task not already in the row (a task failing again on the same learner says
// more about the task than about the learner). At learner_failures it is set aside (event
// kSetAside with its last message) and gets no task again while it is in the pool. A failure uses
// up one of the task's attempts only when the row was empty (nobody can tell a bad task from a bad
// learner yet) or held that task already; the failure of a further task by a learner whose row is
// not empty is charged to the learner, not to the task (PoolEvent::counted false,
// TaskRecord::uncounted). So a bad learner costs a task at most one attempt, while a bad task still
// fails on every learner and is dropped after task_attempts. Losses use up no attempt, as before.
// A stage whose learners have all been set aside ends with std::runtime_error naming each one and
// its last failure.
//
// Results are stored per task index, so they do not depend on which learner ran a task or on the
// order in which tasks finish. Learners may join and leave while a run goes on (add/remove, e.g.
// from a membership callback that runStage calls between its rounds): a new learner is used from
// the next dispatch on, a removed one's task goes back to the front of the queue. Every time is
// read from PoolSettings::clock (steady_clock by default), so the timeouts can be tested with a
// clock the test advances. Single-threaded: runStage polls every client from the calling thread
// (a client may do its work on other threads).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

// What a learner says about the task it was sent (the same states for every task type).
enum class TaskPollState {
  kRunning,    // still at work
  kSucceeded,  // finished: `result` holds the result
  kFailed,     // finished without a usable result: `message` says why
  kLost,       // the transport lost the goal (the learner is treated as lost)
};

template <class ResultT>
struct BasicTaskPoll {
  using State = TaskPollState;
  State state = State::kRunning;
  std::optional<ResultT> result;
  std::string message;
};

// One learner as the pool sees it. All calls come from the pool's thread.
template <class TaskT, class ResultT>
class BasicLearnerClient {
 public:
  virtual ~BasicLearnerClient() = default;
  virtual std::string name() const = 0;
  // Whether the learner can be reached now (a task is only sent to a connected learner).
  virtual bool connected() = 0;
  // Starts `task`; the learner is idle (a new client, or after a finished poll or reset()).
  virtual void send(const TaskT& task) = 0;
  // State of the task sent last. Called only while a task is out.
  virtual BasicTaskPoll<ResultT> poll() = 0;
  // Count of signs of life (progress feedback) so far; the pool only watches it change.
  virtual uint64_t heard() = 0;
  // Abandons the running task (if any) and starts over, e.g. with a new connection: a restarted
  // learner under the same name is used again once connected() says so.
  virtual void reset() = 0;
};

using TaskPoll = BasicTaskPoll<TaskResult>;
using LearnerClient = BasicLearnerClient<Task, TaskResult>;

struct PoolSettings {
  int task_attempts = 3;             // counted failures of a task before the stage goes on without it [-]
  double heartbeat_timeout = 600.0;  // the longest a busy learner may be silent (the hang deadline's cap) [s]
  double lost_timeout = 5.0;         // a busy learner unreachable for this long is lost [s]
  double server_timeout = 60.0;      // no learner reachable for this long ends the stage (throws) [s]
  double poll_interval = 0.005;      // sleep between two rounds over the learners [s]
  int learner_failures = 3;          // losses and distinct failed tasks in a row that set a learner aside [-]
  double hang_factor = 4.0;          // hang deadline: this many times the slowest gap between signs of life [-]
  double hang_floor = 30.0;          // ... but never shorter than this [s]
  // Seconds of a monotonic clock; empty: std::chrono::steady_clock.
  std::function<double()> clock;
  void validate() const;  // throws std::invalid_argument naming the field
};

// Something the pool did that its owner may want to log.
struct PoolEvent {
  enum class Kind {
    kLost,      // `learner` lost (`message` says why); `task` goes back to the queue
    kRetry,     // `task` failed on `learner` (attempt `attempt` of task_attempts); queued again
    kDropped,   // `task` failed task_attempts times; its result stays empty
    kJoined,    // `learner` was added (add)
    kLeft,      // `learner` was removed (remove); `task` (-1: none) goes back to the queue
    kSetAside,  // `learner` failed `attempt` tasks in a row and gets no more tasks; `message`: its last failure
  };
  Kind kind = Kind::kLost;
  uint32_t stage = 0;
  int task = -1;
  std::string learner;
  int attempt = 0;
  std::string message;
  // kRetry: false when the failure did not use up one of the task's attempts (the learner was
  // failing other tasks already; `attempt` is then the count so far)
  bool counted = true;
};

// Per task of the last stage: how often it failed and which learner finished it.
struct TaskRecord {
  int failures = 0;          // failures that used up an attempt
  int uncounted = 0;         // failures charged to a failing learner instead
  int losses = 0;            // times its learner was lost while running it
  std::string finished_by;   // learner that returned its result ("" if dropped)
  std::string last_failure;  // message of its last failure ("" if none)
  // when the attempt that returned the result was sent, and when its result was taken, since the
  // stage started (-1 if dropped) [s]
  double sent_at = -1.0, returned_at = -1.0;
};

// Time and text helpers of the pool (learner_pool.cpp).
namespace pool_detail {
double steadySeconds();
std::string seconds(double s);
}  // namespace pool_detail

template <class TaskT, class ResultT>
class BasicLearnerPool {
 public:
  using Client = BasicLearnerClient<TaskT, ResultT>;
  using Poll = BasicTaskPoll<ResultT>;
  // "" if a result fits its task, else why not (e.g. Run::checkResult).
  using ResultCheck = std::function<std::string(const TaskT&, const ResultT&)>;
  // false stops the stage (runStage throws std::runtime_error).
  using KeepGoing = std::function<bool()>;
  using EventSink = std::function<void(const PoolEvent&)>;
  // Brings the pool's membership up to date (calls add() and remove()); see onMembership.
  using Membership = std::function<void(BasicLearnerPool&)>;

  // Throws std::invalid_argument on bad settings, a null client or two clients of one name. The
  // list may be empty when learners are to join later (a stage then waits for them as for a
  // learner that is not connected: server_timeout).
  BasicLearnerPool(std::vector<std::unique_ptr<Client>> clients, PoolSettings settings);

  void onEvent(EventSink sink) { sink_ = std::move(sink); }
  // runStage calls `fn` when a stage starts and then every `interval` s between two rounds over the
  // learners (never from within a client's call); interval must be finite and >= 0.
  void onMembership(Membership fn, double interval);

  // A learner that joins: it gets tasks from the next dispatch on (event kJoined). Throws
  // std::invalid_argument for a null client or a name already in the pool. Not to be called from a
  // client's own methods.
  void add(std::unique_ptr<Client> client);
  // A learner that leaves: reset() (its running task is abandoned), then destroyed; the task goes back
  // to the front of the queue, as a lost learner's does (event kLeft). false if no learner has that
  // name. Not to be called from a client's own methods. A learner set aside and then removed and
  // added again starts with a clean record.
  bool remove(const std::string& name);
  bool contains(const std::string& name) const;

  // Runs the stage's tasks (task t = tasks[t]) to the end; returns one entry per task: its result,
  // or empty if it failed task_attempts times. Throws std::runtime_error when keep_going returns
  // false, no learner was connected for server_timeout, or every learner has been set aside; the
  // tasks still out are then abandoned as they are (no client is reset) and the pool is not to be
  // used again.
  std::vector<std::optional<ResultT>> runStage(const std::vector<TaskT>& tasks, uint32_t stage,
                                               const ResultCheck& check = nullptr,
                                               const KeepGoing& keep_going = nullptr);

  std::size_t size() const { return slots_.size(); }
  Client& client(std::size_t i) { return *slots_.at(i).client; }
  int lostLearners() const { return lost_; }      // losses over every stage
  int joinedLearners() const { return joined_; }  // add() calls over the pool's life
  int leftLearners() const { return left_; }      // remove() calls that removed a learner
  int setAsideLearners() const { return set_aside_; }
  bool isSetAside(const std::string& name) const {
    auto it = find(name);
    return it != slots_.end() && it->aside;
  }
  const std::vector<TaskRecord>& lastStage() const { return records_; }
  // The slowest gap between two signs of life measured so far (-1: none yet) and the hang deadline
  // that follows from it (see the top of this file) [s].
  double slowestGap() const { return slowest_gap_; }
  double hangDeadline() const {
    if (slowest_gap_ < 0.0) return s_.heartbeat_timeout;
    return std::min(s_.heartbeat_timeout, std::max(s_.hang_floor, s_.hang_factor * slowest_gap_));
  }

 private:
  struct Slot {
    std::unique_ptr<Client> client;
    int task = -1;          // index of the task it runs, -1 idle
    uint64_t heard = 0;     // client's heard() when last seen changed
    double heard_at = 0.0;  // when it last changed (or the task was sent)
    double sent_at = 0.0;   // when its task was sent
    bool gone = false;      // seen unreachable while busy
    double gone_since = 0.0;
    int row = 0;                                 // losses and distinct failed tasks since its last success
    std::set<std::pair<uint32_t, int>> failing;  // (stage, task) of those; a success clears both
    std::string last_failure;
    bool aside = false;  // set aside: no more tasks
  };
  typename std::vector<Slot>::const_iterator find(const std::string& name) const {
    return std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.client->name() == name; });
  }
  double now() const { return clock_(); }
  // Adds task t to the learner's row (a loss always, a failure when t is not in it yet); true when
  // a failure is charged to the task.
  bool noteFailure(Slot& s, int t, const std::string& why, bool loss);
  void maybeSetAside(Slot& s);
  // The queued task slot i takes: the first one not in its row of failures, or one in it that no
  // other connected learner could take instead (a learner that just failed a task should not grab
  // it again while another could try it); queue_.end() if none.
  std::deque<int>::iterator pick(std::size_t i, const std::vector<char>& up);
  void lose(Slot& s, const std::string& why);
  void measureGap(Slot& s, double t) { slowest_gap_ = std::max(slowest_gap_, t - s.heard_at); }
  void refreshMembership(bool force);
  void emit(PoolEvent e) const {
    if (sink_) sink_(e);
  }

  std::vector<Slot> slots_;
  PoolSettings s_;
  std::function<double()> clock_;
  EventSink sink_;
  int lost_ = 0;
  int joined_ = 0, left_ = 0, set_aside_ = 0;
  double slowest_gap_ = -1.0;
  std::vector<TaskRecord> records_;
  Membership membership_;
  double membership_interval_ = 0.0;
  double membership_at_ = 0.0;
  bool membership_ran_ = false;
  // the running stage's queue and number (remove() gives a busy learner's task back to it)
  bool in_stage_ = false;
  std::deque<int> queue_;
  uint32_t stage_ = 0;
};

using LearnerPool = BasicLearnerPool<Task, TaskResult>;

// ---- implementation ----

template <class TaskT, class ResultT>
BasicLearnerPool<TaskT, ResultT>::BasicLearnerPool(std::vector<std::unique_ptr<Client>> clients, PoolSettings settings)
    : s_(std::move(settings)) {
  s_.validate();
  clock_ = s_.clock ? s_.clock : std::function<double()>(&pool_detail::steadySeconds);
  for (auto& c : clients) {
    if (!c) throw std::invalid_argument("LearnerPool: a learner client is null");
    if (contains(c->name())) throw std::invalid_argument("LearnerPool: two learners are named " + c->name());
    Slot slot;
    slot.client = std::move(c);
    slots_.push_back(std::move(slot));
  }
}

template <class TaskT, class ResultT>
void BasicLearnerPool<TaskT, ResultT>::onMembership(Membership fn, double interval) {
  if (!(interval >= 0.0) || !std::isfinite(interval)) {
    throw std::invalid_argument("LearnerPool: the membership interval must be a finite time >= 0 s, got " +
                                pool_detail::seconds(interval));
  }
  membership_ = std::move(fn);
  membership_interval_ = interval;
}

template <class TaskT, class ResultT>
bool BasicLearnerPool<TaskT, ResultT>::contains(const std::string& name) const {
  return find(name) != slots_.end();
}

template <class TaskT, class ResultT>
void BasicLearnerPool<TaskT, ResultT>::add(std::unique_ptr<Client> client) {
  if (!client) throw std::invalid_argument("LearnerPool: a learner client is null");
  if (contains(client->name())) {
    throw std::invalid_argument("LearnerPool: a learner named " + client->name() + " is already in the pool");
  }
  PoolEvent e;
  e.kind = PoolEvent::Kind::kJoined;
  e.stage = stage_;
  e.learner = client->name();
  Slot slot;
  slot.client = std::move(client);
  slots_.push_back(std::move(slot));
  ++joined_;
  emit(e);
}

template <class TaskT, class ResultT>
bool BasicLearnerPool<TaskT, ResultT>::remove(const std::string& name) {
  auto it = std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.client->name() == name; });
  if (it == slots_.end()) return false;
  PoolEvent e;
  e.kind = PoolEvent::Kind::kLeft;
  e.stage = stage_;
  e.learner = name;
  e.task = in_stage_ ? it->task : -1;
  it->client->reset();
  if (e.task >= 0) {
    // like a lost learner's task: it was handed out before every queued one
    queue_.push_front(e.task);
    ++records_[static_cast<std::size_t>(e.task)].losses;
  }
  slots_.erase(it);
  ++left_;
  emit(e);
  return true;
}

template <class TaskT, class ResultT>
void BasicLearnerPool<TaskT, ResultT>::refreshMembership(bool force) {
  if (!membership_) return;
  const double t = now();
  if (!force && membership_ran_ && t - membership_at_ < membership_interval_) return;
  membership_at_ = t;
  membership_ran_ = true;
  membership_(*this);
}

template <class TaskT, class ResultT>
bool BasicLearnerPool<TaskT, ResultT>::noteFailure(Slot& s, int t, const std::string& why, bool loss) {
  s.last_failure = why;
  const bool first = s.row == 0;
  const bool repeat = !s.failing.insert({stage_, t}).second;
  if (loss || !repeat) ++s.row;
  return first || repeat;
}

template <class TaskT, class ResultT>
void BasicLearnerPool<TaskT, ResultT>::maybeSetAside(Slot& s) {
  if (s.aside || s.row < s_.learner_failures) return;
  s.aside = true;
  ++set_aside_;
  PoolEvent e;
  e.kind = PoolEvent::Kind::kSetAside;
  e.stage = stage_;
  e.learner = s.client->name();
  e.attempt = s.row;
  e.message = s.last_failure;
  emit(e);
}

template <class TaskT, class ResultT>
std::deque<int>::iterator BasicLearnerPool<TaskT, ResultT>::pick(std::size_t i, const std::vector<char>& up) {
  for (auto it = queue_.begin(); it != queue_.end(); ++it) {
    const std::pair<uint32_t, int> key{stage_, *it};
    if (!slots_[i].failing.count(key)) return it;
    bool other = false;
    for (std::size_t j = 0; j < slots_.size() && !other; ++j) other = j != i && up[j] && !slots_[j].failing.count(key);
    if (!other) return it;
  }
  return queue_.end();
}

template <class TaskT, class ResultT>
void BasicLearnerPool<TaskT, ResultT>::lose(Slot& s, const std::string& why) {
  PoolEvent e;
  e.kind = PoolEvent::Kind::kLost;
  e.stage = stage_;
  e.task = s.task;
  e.learner = s.client->name();
  e.message = why;
  emit(e);
  s.client->reset();
  // to the front: the task was handed out before every queued one and should not wait behind them
  queue_.push_front(s.task);
  ++records_[static_cast<std::size_t>(s.task)].losses;
  // a loss uses up no attempt of the task (the learner, not the task, went wrong) but counts in the
  // learner's row: one that crashes or hangs on task after task is set aside
  noteFailure(s, s.task, "lost: " + why, true);
  s.task = -1;
  s.gone = false;
  ++lost_;
  maybeSetAside(s);
}

template <class TaskT, class ResultT>
std::vector<std::optional<ResultT>> BasicLearnerPool<TaskT, ResultT>::runStage(const std::vector<TaskT>& tasks,
                                                                               uint32_t stage, const ResultCheck& check,
                                                                               const KeepGoing& keep_going) {
  using pool_detail::seconds;
  const std::size_t n = tasks.size();
  std::vector<std::optional<ResultT>> out(n);
  records_.assign(n, TaskRecord{});
  std::deque<int>& queue = queue_;
  queue.clear();
  for (std::size_t t = 0; t < n; ++t) queue.push_back(static_cast<int>(t));
  for (auto& s : slots_) s.task = -1;
  stage_ = stage;
  in_stage_ = true;
  struct StageEnd {
    bool& flag;
    ~StageEnd() { flag = false; }
  } stage_end{in_stage_};
  if (n > 0) refreshMembership(true);
  std::size_t finished = 0;
  const double t_stage = now();
  double none_since = t_stage;
  while (finished < n) {
    if (keep_going && !keep_going()) {
      throw std::runtime_error("LearnerPool: stopped during stage " + std::to_string(stage) + " (" +
                               std::to_string(n - finished) + " tasks left)");
    }
    refreshMembership(false);
    if (!slots_.empty() && std::all_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.aside; })) {
      std::string who;
      for (const Slot& s : slots_) {
        who += (who.empty() ? "" : "; ") + s.client->name() + " (" + std::to_string(s.row) +
               " tasks failed in a row, last: " + s.last_failure + ")";
      }
      throw std::runtime_error("LearnerPool: every learner has been set aside during stage " + std::to_string(stage) +
                               " (" + std::to_string(n - finished) + " tasks left): " + who);
    }
    std::vector<char> up(slots_.size(), 0);
    for (std::size_t i = 0; i < slots_.size(); ++i) up[i] = !slots_[i].aside && slots_[i].client->connected();
    const bool any_connected = std::find(up.begin(), up.end(), 1) != up.end();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Slot& s = slots_[i];
      if (s.aside) continue;
      Client& c = *s.client;
      const bool connected = up[i] != 0;
      if (s.task < 0) {
        const auto next = connected ? pick(i, up) : queue.end();
        if (next != queue.end()) {
          s.task = *next;
          queue.erase(next);
          s.heard = c.heard();
          s.heard_at = now();
          s.sent_at = s.heard_at;
          s.gone = false;
          c.send(tasks[static_cast<std::size_t>(s.task)]);
        }
        continue;
      }
      Poll p = c.poll();
      if (p.state == TaskPollState::kLost) {
        lose(s, p.message.empty() ? std::string("goal lost") : p.message);
        continue;
      }
      if (p.state == TaskPollState::kSucceeded || p.state == TaskPollState::kFailed) {
        const int t = s.task;
        const auto ti = static_cast<std::size_t>(t);
        const double t_now = now();
        measureGap(s, t_now);  // the last stretch of a healthy task, as long as evaluation takes
        s.task = -1;
        std::string failure;
        if (p.state == TaskPollState::kFailed) {
          failure = p.message.empty() ? std::string("the learner reported a failure") : p.message;
        } else if (!p.result) {
          failure = "the learner reported success but returned no result";
        } else if (check) {
          failure = check(tasks[ti], *p.result);
        }
        if (failure.empty()) {
          out[ti] = std::move(p.result);
          records_[ti].finished_by = c.name();
          records_[ti].sent_at = s.sent_at - t_stage;
          records_[ti].returned_at = t_now - t_stage;
          s.failing.clear();
          s.row = 0;
          ++finished;
          continue;
        }
        // one failed task must not end a run of hours: try it again (another learner may take it),
        // and after task_attempts failures go on without it
        PoolEvent e;
        e.stage = stage;
        e.task = t;
        e.learner = c.name();
        e.message = failure;
        records_[ti].last_failure = failure;
        e.counted = noteFailure(s, t, failure, false);
        if (e.counted) {
          e.attempt = ++records_[ti].failures;
        } else {
          ++records_[ti].uncounted;
          e.attempt = records_[ti].failures;
        }
        if (!e.counted || e.attempt < s_.task_attempts) {
          e.kind = PoolEvent::Kind::kRetry;
          queue.push_back(t);
        } else {
          e.kind = PoolEvent::Kind::kDropped;
          out[ti].reset();
          ++finished;
        }
        emit(e);
        maybeSetAside(s);
        continue;
      }
      if (!connected) {
        if (!s.gone) {
          s.gone = true;
          s.gone_since = now();
        } else if (now() - s.gone_since > s_.lost_timeout) {
          lose(s, "its action server has been gone for " + seconds(s_.lost_timeout) + " s");
        }
        continue;
      }
      s.gone = false;
      const uint64_t h = c.heard();
      const double t_now = now();
      if (h != s.heard) {
        measureGap(s, t_now);
        s.heard = h;
        s.heard_at = t_now;
      } else if (t_now - s.heard_at > hangDeadline()) {
        std::string rule = slowest_gap_ < 0.0 ? "heartbeat_timeout, no gap measured yet"
                                              : seconds(s_.hang_factor) + " x the slowest gap between feedback, " +
                                                    seconds(slowest_gap_) + " s, at least " + seconds(s_.hang_floor) +
                                                    " s, at most " + seconds(s_.heartbeat_timeout) + " s";
        lose(s, "no feedback for " + seconds(hangDeadline()) + " s (" + rule + ")");
      }
    }
    const double t_now = now();
    if (any_connected) {
      none_since = t_now;
    } else if (t_now - none_since > s_.server_timeout) {
      throw std::runtime_error("LearnerPool: no learner has been connected for " + seconds(s_.server_timeout) +
                               " s during stage " + std::to_string(stage) + " (" + std::to_string(n - finished) +
                               " tasks left)");
    }
    if (finished < n && s_.poll_interval > 0.0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(s_.poll_interval));
    }
  }
  return out;
}

extern template class BasicLearnerPool<Task, TaskResult>;

}  // namespace pgmorl_evolution
