#pragma once
// Generation schedule of PGMORL: warm-up, then generations of update_iter PPO iterations until the
// per-task budget T_total is spent (last one truncated). The budgets themselves are in
// config/<problem>.yaml (pgmorl_evolution/config.h). ROS-free, pure functions.
#include <string>
#include <vector>

namespace pgmorl_evolution {

struct Schedule {
  int total_iters = 0;    // T_total = floor(floor(num_env_steps / num_steps) / num_processes)
  int warmup_iters = 0;   // length of the warm-up stage [iterations] (= m_w, capped at T_total)
  int update_iter = 0;    // m_t
  // fresh policies trained per warm-up weight (1: PGMORL's one). The warm-up's tasks cost
  // warmup_starts x warmup_iters iterations of the per-task budget, so the generations get the rest.
  int warmup_starts = 1;
  // iterations per task left out at the end of the generations: their env steps evaluate blended
  // policies after the last generation instead (Run::gapFillTasks). 0: PGMORL's schedule. The
  // learning rate keeps the schedule of the run without gap filling (lineageIters), so that every
  // stage up to the last is that run's stage.
  int gap_fill_iters = 0;
  std::vector<int> generation_lengths;  // evolutionary generations, in order [iterations]

  int numGenerations() const { return static_cast<int>(generation_lengths.size()); }
  // Iteration counter at the end of stage s (s = 0 warm-up, s = g + 1 generation g): the
  // reference's output folder names (e.g. 80, 100, ..., 610).
  std::vector<int> stageEnds() const;
  // Iterations of a task's lineage from a root to the last stage's end (stageEnds().back()) plus
  // gap_fill_iters: the learning-rate schedule's T_total. total_iters when warmup_starts is 1.
  int lineageIters() const;
};

// Builds the schedule; throws std::invalid_argument on non-positive sizes or a budget that does
// not cover one iteration, or (warmup_starts > 1 or gap_fill_iters > 0) one that does not cover the
// whole warm-up and the gap filling's iterations; gap_fill_iters < 0 is refused too.
Schedule makeSchedule(double num_env_steps, int num_steps, int num_processes, int warmup_iter,
                      int update_iter, int warmup_starts = 1, int gap_fill_iters = 0);

// 1-based iterations (counted within a stage of `length` iterations) whose snapshot is an
// offspring entering the graph and population: update_iter, 2 update_iter, ... <= length.
std::vector<int> offspringIterations(int length, int update_iter);

}  // namespace pgmorl_evolution
