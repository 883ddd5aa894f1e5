#pragma once
// Generation schedule of PGMORL (implementation_facts §4, §11.3): warm-up, then generations of
// update_iter PPO iterations until the per-task budget T_total is spent (last one truncated).
// ROS-free, pure functions.
#include <string>
#include <vector>

namespace pgmorl_evolution {

// Per-problem settings of the reference's launchers (§4 table, §11.3).
struct ProblemSettings {
  std::string name;          // registry name, e.g. "MO-Hopper-v3"
  int obj_dim = 2;           // m
  double num_env_steps = 0;  // per-task budget [env steps]
  int num_steps = 2048;      // PPO rollout length per env process [steps]
  int num_processes = 4;     // env processes per task
  int warmup_iter = 0;       // m_w [PPO iterations]
  int update_iter = 0;       // m_t [PPO iterations]
  int num_tasks = 6;         // n
  double delta_weight = 0.2; // warm-up grid step
  int pbuffer_num = 100;     // P_num
  int pbuffer_size = 2;      // P_size
  int num_weight_candidates = 7;  // K
  double sparsity_alpha = 1.0;    // alpha of HV - alpha * S
  int eval_num = 1;               // evaluation episodes
  double gamma = 0.995;           // PPO discount
  int seed_base = 2000;           // launcher's Python random seed for run seeds
};

// The seven problems, in registry order (HalfCheetah, Hopper-v2, Hopper-v3, Swimmer, Ant,
// Walker2d, Humanoid).
const std::vector<ProblemSettings>& problemSettings();
// Settings of one problem; throws std::invalid_argument naming an unknown problem.
const ProblemSettings& problemSettings(const std::string& name);

struct Schedule {
  int total_iters = 0;    // T_total = floor(floor(num_env_steps / num_steps) / num_processes)
  int warmup_iters = 0;   // length of the warm-up stage [iterations] (= m_w, capped at T_total)
  int update_iter = 0;    // m_t
  std::vector<int> generation_lengths;  // evolutionary generations, in order [iterations]

  int numGenerations() const { return static_cast<int>(generation_lengths.size()); }
  // Iteration counter at the end of stage s (s = 0 warm-up, s = g + 1 generation g): the
  // reference's output folder names (e.g. 80, 100, ..., 610).
  std::vector<int> stageEnds() const;
};

// Builds the schedule; throws std::invalid_argument on non-positive sizes or a budget that does
// not cover one iteration.
Schedule makeSchedule(double num_env_steps, int num_steps, int num_processes, int warmup_iter,
                      int update_iter);
Schedule makeSchedule(const ProblemSettings& p);

// 1-based iterations (counted within a stage of `length` iterations) whose snapshot is an
// offspring entering the graph and population: update_iter, 2 update_iter, ... <= length.
std::vector<int> offspringIterations(int length, int update_iter);

}  // namespace pgmorl_evolution
