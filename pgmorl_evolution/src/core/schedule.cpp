// Generation schedule and per-problem settings (implementation_facts §4, §11.3).
#include "pgmorl_evolution/schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pgmorl_evolution {

namespace {
ProblemSettings make(const std::string& name, int m, double steps, int procs, int warm, int upd,
                     int n, double delta, int pnum, double alpha, int eval_num, double gamma,
                     int seed_base) {
  ProblemSettings p;
  p.name = name;
  p.obj_dim = m;
  p.num_env_steps = steps;
  p.num_processes = procs;
  p.warmup_iter = warm;
  p.update_iter = upd;
  p.num_tasks = n;
  p.delta_weight = delta;
  p.pbuffer_num = pnum;
  p.sparsity_alpha = alpha;
  p.eval_num = eval_num;
  p.gamma = gamma;
  p.seed_base = seed_base;
  return p;
}
}  // namespace

const std::vector<ProblemSettings>& problemSettings() {
  static const std::vector<ProblemSettings> all = {
      make("MO-HalfCheetah-v2", 2, 5e6, 4, 80, 20, 6, 0.2, 100, 1.0, 1, 0.995, 2000),
      make("MO-Hopper-v2", 2, 8e6, 4, 200, 40, 6, 0.2, 100, 1.0, 1, 0.995, 2000),
      make("MO-Hopper-v3", 3, 8e6, 4, 200, 40, 15, 0.25, 20, 1e6, 1, 0.995, 1000),
      make("MO-Swimmer-v2", 2, 2e6, 4, 40, 10, 6, 0.2, 100, 1.0, 1, 0.995, 2000),
      make("MO-Ant-v2", 2, 8e6, 4, 200, 40, 6, 0.2, 100, 1.0, 1, 0.995, 2000),
      make("MO-Walker2d-v2", 2, 5e6, 4, 80, 20, 6, 0.2, 100, 1.0, 1, 0.995, 1000),
      make("MO-Humanoid-v2", 2, 2e7, 8, 200, 40, 6, 0.2, 100, 1.0, 6, 0.99, 1000),
  };
  return all;
}

const ProblemSettings& problemSettings(const std::string& name) {
  for (const auto& p : problemSettings()) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument("problemSettings: unknown problem '" + name + "'");
}

std::vector<int> Schedule::stageEnds() const {
  std::vector<int> ends = {warmup_iters};
  for (int len : generation_lengths) ends.push_back(ends.back() + len);
  return ends;
}

Schedule makeSchedule(double num_env_steps, int num_steps, int num_processes, int warmup_iter,
                      int update_iter) {
  if (!(num_env_steps > 0) || num_steps <= 0 || num_processes <= 0 || warmup_iter <= 0 ||
      update_iter <= 0) {
    throw std::invalid_argument(
        "makeSchedule: num_env_steps, num_steps, num_processes, warmup_iter and update_iter "
        "must all be > 0 (got " +
        std::to_string(num_env_steps) + ", " + std::to_string(num_steps) + ", " +
        std::to_string(num_processes) + ", " + std::to_string(warmup_iter) + ", " +
        std::to_string(update_iter) + ")");
  }
  Schedule s;
  const double per_process = std::floor(num_env_steps / num_steps);
  s.total_iters = static_cast<int>(std::floor(per_process / num_processes));
  if (s.total_iters < 1) {
    throw std::invalid_argument("makeSchedule: a budget of " + std::to_string(num_env_steps) +
                                " env steps is less than one iteration (" +
                                std::to_string(num_steps) + " x " + std::to_string(num_processes) +
                                ")");
  }
  s.update_iter = update_iter;
  s.warmup_iters = std::min(warmup_iter, s.total_iters);
  for (int done = s.warmup_iters; done < s.total_iters; done += update_iter) {
    s.generation_lengths.push_back(std::min(update_iter, s.total_iters - done));
  }
  return s;
}

Schedule makeSchedule(const ProblemSettings& p) {
  return makeSchedule(p.num_env_steps, p.num_steps, p.num_processes, p.warmup_iter, p.update_iter);
}

std::vector<int> offspringIterations(int length, int update_iter) {
  if (update_iter <= 0) {
    throw std::invalid_argument("offspringIterations: update_iter must be > 0, got " +
                                std::to_string(update_iter));
  }
  std::vector<int> out;
  for (int i = update_iter; i <= length; i += update_iter) out.push_back(i);
  return out;
}

}  // namespace pgmorl_evolution
