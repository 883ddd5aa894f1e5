// Task dispatch and failover over a set of learners (learner_pool.h).
#include "pgmorl_evolution/learner_pool.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace pgmorl_evolution {

namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

void checkSeconds(const char* field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("PoolSettings: ") + field + " must be a finite time > 0 s, got " +
                                seconds(v));
  }
}

}  // namespace

void PoolSettings::validate() const {
  if (task_attempts < 1) {
    throw std::invalid_argument("PoolSettings: task_attempts must be >= 1, got " + std::to_string(task_attempts));
  }
  checkSeconds("heartbeat_timeout", heartbeat_timeout);
  checkSeconds("lost_timeout", lost_timeout);
  checkSeconds("server_timeout", server_timeout);
  if (!(poll_interval >= 0.0 && poll_interval <= 1.0)) {
    throw std::invalid_argument("PoolSettings: poll_interval must be in [0, 1] s, got " + seconds(poll_interval));
  }
}

LearnerPool::LearnerPool(std::vector<std::unique_ptr<LearnerClient>> clients, PoolSettings settings) : s_(settings) {
  s_.validate();
  for (auto& c : clients) {
    if (!c) throw std::invalid_argument("LearnerPool: a learner client is null");
    if (contains(c->name())) throw std::invalid_argument("LearnerPool: two learners are named " + c->name());
    Slot slot;
    slot.client = std::move(c);
    slots_.push_back(std::move(slot));
  }
}

void LearnerPool::onMembership(Membership fn, double interval) {
  if (!(interval >= 0.0) || !std::isfinite(interval)) {
    throw std::invalid_argument("LearnerPool: the membership interval must be a finite time >= 0 s, got " +
                                seconds(interval));
  }
  membership_ = std::move(fn);
  membership_interval_ = interval;
}

bool LearnerPool::contains(const std::string& name) const {
  return std::any_of(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.client->name() == name; });
}

void LearnerPool::add(std::unique_ptr<LearnerClient> client) {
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

bool LearnerPool::remove(const std::string& name) {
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

void LearnerPool::refreshMembership(bool force) {
  if (!membership_) return;
  const auto now = Clock::now();
  if (!force && std::chrono::duration<double>(now - membership_at_).count() < membership_interval_) return;
  membership_at_ = now;
  membership_(*this);
}

void LearnerPool::lose(Slot& s, std::deque<int>& queue, uint32_t stage, const std::string& why) {
  PoolEvent e;
  e.kind = PoolEvent::Kind::kLost;
  e.stage = stage;
  e.task = s.task;
  e.learner = s.client->name();
  e.message = why;
  emit(e);
  s.client->reset();
  // to the front: the task was handed out before every queued one and should not wait behind them
  queue.push_front(s.task);
  ++records_[static_cast<std::size_t>(s.task)].losses;
  s.task = -1;
  s.gone = false;
  ++lost_;
}

std::vector<std::optional<TaskResult>> LearnerPool::runStage(const std::vector<Task>& tasks, uint32_t stage,
                                                             const ResultCheck& check, const KeepGoing& keep_going) {
  const std::size_t n = tasks.size();
  std::vector<std::optional<TaskResult>> out(n);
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
  const auto t_stage = Clock::now();
  auto none_since = t_stage;
  auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  while (finished < n) {
    if (keep_going && !keep_going()) {
      throw std::runtime_error("LearnerPool: stopped during stage " + std::to_string(stage) + " (" +
                               std::to_string(n - finished) + " tasks left)");
    }
    refreshMembership(false);
    bool any_connected = false;
    for (auto& s : slots_) {
      LearnerClient& c = *s.client;
      const bool connected = c.connected();
      any_connected = any_connected || connected;
      if (s.task < 0) {
        if (!queue.empty() && connected) {
          s.task = queue.front();
          queue.pop_front();
          s.heard = c.heard();
          s.heard_at = Clock::now();
          s.sent_at = s.heard_at;
          s.gone = false;
          c.send(tasks[static_cast<std::size_t>(s.task)]);
        }
        continue;
      }
      TaskPoll p = c.poll();
      if (p.state == TaskPoll::State::kLost) {
        lose(s, queue, stage, p.message.empty() ? std::string("goal lost") : p.message);
        continue;
      }
      if (p.state == TaskPoll::State::kSucceeded || p.state == TaskPoll::State::kFailed) {
        const int t = s.task;
        const auto ti = static_cast<std::size_t>(t);
        s.task = -1;
        std::string failure;
        if (p.state == TaskPoll::State::kFailed) {
          failure = p.message.empty() ? std::string("the learner reported a failure") : p.message;
        } else if (!p.result) {
          failure = "the learner reported success but returned no result";
        } else if (check) {
          failure = check(tasks[ti], *p.result);
        }
        if (failure.empty()) {
          out[ti] = std::move(p.result);
          records_[ti].finished_by = c.name();
          records_[ti].sent_at = std::chrono::duration<double>(s.sent_at - t_stage).count();
          records_[ti].returned_at = since(t_stage);
          ++finished;
          continue;
        }
        // one failed task must not end a run of hours: try it again (another learner may take it),
        // and after task_attempts failures go on without it
        const int attempt = ++records_[ti].failures;
        PoolEvent e;
        e.stage = stage;
        e.task = t;
        e.learner = c.name();
        e.attempt = attempt;
        e.message = failure;
        if (attempt < s_.task_attempts) {
          e.kind = PoolEvent::Kind::kRetry;
          queue.push_back(t);
        } else {
          e.kind = PoolEvent::Kind::kDropped;
          out[ti].reset();
          ++finished;
        }
        emit(e);
        continue;
      }
      if (!connected) {
        if (!s.gone) {
          s.gone = true;
          s.gone_since = Clock::now();
        } else if (since(s.gone_since) > s_.lost_timeout) {
          lose(s, queue, stage, "its action server has been gone for " + seconds(s_.lost_timeout) + " s");
        }
        continue;
      }
      s.gone = false;
      const uint64_t h = c.heard();
      if (h != s.heard) {
        s.heard = h;
        s.heard_at = Clock::now();
      } else if (since(s.heard_at) > s_.heartbeat_timeout) {
        lose(s, queue, stage, "no feedback for " + seconds(s_.heartbeat_timeout) + " s");
      }
    }
    if (any_connected) {
      none_since = Clock::now();
    } else if (since(none_since) > s_.server_timeout) {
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

}  // namespace pgmorl_evolution
