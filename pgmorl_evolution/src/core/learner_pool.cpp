// Task dispatch and failover over a set of learners (learner_pool.h): the settings' checks, the
// pool's clock and the one instantiation that evolution_node uses.
#include "pgmorl_evolution/learner_pool.h"

#include <cstdio>

namespace pgmorl_evolution {

namespace pool_detail {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace pool_detail

namespace {

void checkSeconds(const char* field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("PoolSettings: ") + field + " must be a finite time > 0 s, got " +
                                pool_detail::seconds(v));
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
    throw std::invalid_argument("PoolSettings: poll_interval must be in [0, 1] s, got " +
                                pool_detail::seconds(poll_interval));
  }
  if (learner_failures < 1) {
    throw std::invalid_argument("PoolSettings: learner_failures must be >= 1, got " + std::to_string(learner_failures));
  }
  if (!(hang_factor >= 1.0) || !std::isfinite(hang_factor)) {
    throw std::invalid_argument("PoolSettings: hang_factor must be finite and >= 1, got " +
                                pool_detail::seconds(hang_factor));
  }
  checkSeconds("hang_floor", hang_floor);
}

template class BasicLearnerPool<Task, TaskResult>;

}  // namespace pgmorl_evolution
