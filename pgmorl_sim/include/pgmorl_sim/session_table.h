#pragma once
// The open sessions of a server: a bounded table with an idle expiry and least-recently-used
// reclaiming at the limit, so sessions of clients that vanish without closing them (killed,
// crashed, or never written to close) cannot fill the table for good. Free of ROS and of the
// session type, so the rules are testable on their own.
//
// The caller passes the time of every operation (a steady clock in the server): the rules then
// depend only on the sequence of calls and their times, not on how fast the caller runs.
// Not thread-safe; the owner serialises the calls.
//
// Rules (times in seconds, "unused" = now minus the session's last use):
// - expire(now) frees every session unused for idle_timeout or longer;
// - makeRoom(now) with the table full reclaims the session unused longest (ties: lowest id),
//   provided it has been unused for reclaim_idle or longer; otherwise it refuses;
// - a session's last use is its opening or its latest touch() (the owner touches a session at
//   the end of each request it served successfully, when the client's idle time begins).
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace pgmorl_sim {

using SessionClock = std::chrono::steady_clock;

struct SessionLimits {
  size_t max_sessions = 32;   // sessions open at once [-]
  double idle_timeout = 600;  // a session unused this long is freed [s]
  double reclaim_idle = 60;   // at the limit, a session unused this long may be reclaimed [s]
  // "" when usable, otherwise the first bad field and its value.
  std::string validate() const {
    std::ostringstream os;
    if (max_sessions < 1)
      os << "max_sessions is 0, expected >= 1";
    else if (!std::isfinite(idle_timeout) || !(idle_timeout > 0))
      os << "idle_timeout is " << idle_timeout << ", expected a finite number > 0";
    else if (!std::isfinite(reclaim_idle) || !(reclaim_idle >= 0))
      os << "reclaim_idle is " << reclaim_idle << ", expected a finite number >= 0";
    return os.str();
  }
};

// How a session left the table.
enum class SessionEnd { closed, expired, reclaimed, failed };

// Counts of sessions since the table was made [-].
struct SessionCounts {
  uint64_t opened = 0, closed = 0, expired = 0, reclaimed = 0, failed = 0;
};

template <typename T>
class SessionTable {
 public:
  // Throws std::invalid_argument naming the bad limit.
  explicit SessionTable(const SessionLimits& limits) : limits_(limits) {
    const std::string why = limits_.validate();
    if (!why.empty()) throw std::invalid_argument("SessionTable: " + why);
  }

  const SessionLimits& limits() const { return limits_; }
  size_t size() const { return open_.size(); }
  const SessionCounts& counts() const { return counts_; }

  // The session, or nullptr if `id` is not open. Does not count as a use.
  T* find(uint32_t id) {
    auto it = open_.find(id);
    return it == open_.end() ? nullptr : &it->second.value;
  }

  // Marks a use of an open session at `now` (no-op for an id that is not open).
  void touch(uint32_t id, SessionClock::time_point now) {
    auto it = open_.find(id);
    if (it != open_.end()) it->second.last_used = now;
  }

  // Frees the sessions unused for idle_timeout or longer; returns how many.
  size_t expire(SessionClock::time_point now) {
    size_t n = 0;
    for (auto it = open_.begin(); it != open_.end();) {
      const double unused = seconds(now - it->second.last_used);
      if (unused >= limits_.idle_timeout) {
        it = drop(it, SessionEnd::expired, now);
        ++n;
      } else {
        ++it;
      }
    }
    return n;
  }

  // Makes room for one new session (expiring first, then reclaiming at the limit): "" when
  // insert() may follow, otherwise why not (the table is then unchanged apart from expiry).
  // `reclaimed` (if given) receives the id freed to make room, 0 if none.
  std::string makeRoom(SessionClock::time_point now, uint32_t* reclaimed = nullptr) {
    if (reclaimed) *reclaimed = 0;
    expire(now);
    if (open_.size() < limits_.max_sessions) return "";
    auto lru = open_.end();
    for (auto it = open_.begin(); it != open_.end(); ++it)  // ascending ids: ties go to the lowest
      if (lru == open_.end() || it->second.last_used < lru->second.last_used) lru = it;
    const double unused = seconds(now - lru->second.last_used);
    if (unused < limits_.reclaim_idle) {
      std::ostringstream os;
      os << "too many sessions: " << open_.size() << " open, the limit is " << limits_.max_sessions
         << ", and none has been unused for " << fmt(limits_.reclaim_idle) << " s (the least recently used, session "
         << lru->first << ", was used " << fmt(unused) << " s ago)";
      return os.str();
    }
    if (reclaimed) *reclaimed = lru->first;
    drop(lru, SessionEnd::reclaimed, now);
    return "";
  }

  // Adds an open session used at `now`; returns its id (never 0, never one that is open).
  // Call makeRoom() first: insert() itself does not enforce the limit.
  uint32_t insert(T value, SessionClock::time_point now) {
    while (next_id_ == 0 || open_.count(next_id_)) ++next_id_;  // 0 means "new session" to clients
    const uint32_t id = next_id_++;
    open_.emplace(id, Entry{std::move(value), now});
    ++counts_.opened;
    return id;
  }

  // Frees an open session (closed by its client, or dropped after a failure); false if not open.
  bool erase(uint32_t id, SessionEnd why, SessionClock::time_point now) {
    auto it = open_.find(id);
    if (it == open_.end()) return false;
    drop(it, why, now);
    return true;
  }

  // "unknown session <id>", followed for a recently freed id by how and when it was freed, e.g.
  // "unknown session 7 (freed 3.0 s ago after 600.0 s unused: idle timeout 600.0 s)".
  std::string unknown(uint32_t id, SessionClock::time_point now) const {
    std::ostringstream os;
    os << "unknown session " << id;
    for (auto it = freed_.rbegin(); it != freed_.rend(); ++it) {
      if (it->id != id) continue;
      const std::string ago = fmt(seconds(now - it->when));
      switch (it->why) {
        case SessionEnd::closed: os << " (closed " << ago << " s ago)"; break;
        case SessionEnd::failed: os << " (closed " << ago << " s ago after a failed request)"; break;
        case SessionEnd::expired:
          os << " (freed " << ago << " s ago after " << fmt(it->unused) << " s unused: idle timeout "
             << fmt(limits_.idle_timeout) << " s)";
          break;
        case SessionEnd::reclaimed:
          os << " (reclaimed for a new session " << ago << " s ago after " << fmt(it->unused)
             << " s unused: the table was full)";
          break;
      }
      break;
    }
    return os.str();
  }

  // Freed ids remembered for unknown()'s explanation (the oldest are forgotten first).
  static constexpr size_t kRemembered = 1024;

 private:
  struct Entry {
    T value;
    SessionClock::time_point last_used;
  };
  struct Freed {
    uint32_t id;
    SessionEnd why;
    double unused;  // [s]
    SessionClock::time_point when;
  };

  static double seconds(SessionClock::duration d) { return std::chrono::duration<double>(d).count(); }
  static std::string fmt(double s) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1) << s;
    return os.str();
  }
  typename std::map<uint32_t, Entry>::iterator drop(typename std::map<uint32_t, Entry>::iterator it, SessionEnd why,
                                                    SessionClock::time_point now) {
    freed_.push_back(Freed{it->first, why, seconds(now - it->second.last_used), now});
    if (freed_.size() > kRemembered) freed_.pop_front();
    switch (why) {
      case SessionEnd::closed: ++counts_.closed; break;
      case SessionEnd::expired: ++counts_.expired; break;
      case SessionEnd::reclaimed: ++counts_.reclaimed; break;
      case SessionEnd::failed: ++counts_.failed; break;
    }
    return open_.erase(it);
  }

  SessionLimits limits_;
  uint32_t next_id_ = 1;
  std::map<uint32_t, Entry> open_;
  std::deque<Freed> freed_;
  SessionCounts counts_;
};

}  // namespace pgmorl_sim
