// Generation schedule (schedule.h).
#include "pgmorl_evolution/schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pgmorl_evolution {

std::vector<int> Schedule::stageEnds() const {
  std::vector<int> ends = {warmup_iters};
  for (int len : generation_lengths) ends.push_back(ends.back() + len);
  return ends;
}

// gap filling stops the generations early but keeps the learning rate where the run without it has
// it, so that the two runs are the same up to the gap filling
int Schedule::lineageIters() const { return stageEnds().back() + gap_fill_iters; }

Schedule makeSchedule(double num_env_steps, int num_steps, int num_processes, int warmup_iter,
                      int update_iter, int warmup_starts, int gap_fill_iters) {
  if (!(num_env_steps > 0) || num_steps <= 0 || num_processes <= 0 || warmup_iter <= 0 ||
      update_iter <= 0 || warmup_starts <= 0) {
    throw std::invalid_argument(
        "makeSchedule: num_env_steps, num_steps, num_processes, warmup_iter, update_iter and warmup_starts "
        "must all be > 0 (got " +
        std::to_string(num_env_steps) + ", " + std::to_string(num_steps) + ", " +
        std::to_string(num_processes) + ", " + std::to_string(warmup_iter) + ", " +
        std::to_string(update_iter) + ", " + std::to_string(warmup_starts) + ")");
  }
  if (gap_fill_iters < 0)
    throw std::invalid_argument("makeSchedule: gap_fill_iters must be >= 0, got " + std::to_string(gap_fill_iters));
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
  s.warmup_starts = warmup_starts;
  if (warmup_starts > 1 && static_cast<long long>(warmup_starts) * warmup_iter > s.total_iters) {
    throw std::invalid_argument("makeSchedule: a warm-up of " + std::to_string(warmup_starts) + " starts x " +
                                std::to_string(warmup_iter) + " iterations needs more than the budget's " +
                                std::to_string(s.total_iters) + " iterations per task");
  }
  s.warmup_iters = std::min(warmup_iter, s.total_iters);
  if (gap_fill_iters > 0 &&
      static_cast<long long>(warmup_starts) * s.warmup_iters + gap_fill_iters > s.total_iters) {
    throw std::invalid_argument("makeSchedule: a warm-up of " + std::to_string(warmup_starts) + " starts x " +
                                std::to_string(s.warmup_iters) + " iterations and " + std::to_string(gap_fill_iters) +
                                " iterations of gap filling need more than the budget's " +
                                std::to_string(s.total_iters) + " iterations per task");
  }
  s.gap_fill_iters = gap_fill_iters;
  // the budget in iterations per task: the warm-up takes warmup_starts x warmup_iters of it, the gap
  // filling its gap_fill_iters at the end, the generations the rest
  const int train_iters = s.total_iters - gap_fill_iters;
  for (int done = warmup_starts * s.warmup_iters; done < train_iters; done += update_iter) {
    s.generation_lengths.push_back(std::min(update_iter, train_iters - done));
  }
  return s;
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
