#pragma once
// What a learner exchanges with a simulator, without the simulator: a rollout batch, an evaluation
// result and the two function types a learner is given (MuJoCo-free; the in-process MuJoCo
// implementations are pgmorl_sim::inProcessSim in rollout.h, the sim_node ones in learner_node).
#include <cstdint>
#include <functional>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl/running_stats.h"

namespace pgmorl_sim {

// A rollout of E envs for T steps, time-major (index t * E + e); twin of pgmorl_msgs/TrajectoryBatch.
struct Trajectory {
  int num_envs = 0, steps_per_env = 0, obs_dim = 0, act_dim = 0, obj_dim = 0;
  std::vector<float> observations;        // normalised obs fed to the policy, T*E*obs_dim [-]
  std::vector<float> actions;             // sampled unclipped actions, T*E*act_dim [action units]
  std::vector<float> log_probs;           // log-probability of each action, T*E [nats]
  std::vector<double> rewards;            // raw objective reward vectors, T*E*obj_dim [objective units]
  std::vector<uint8_t> terminated;        // 1: episode ended by the termination rule (or instability), T*E
  std::vector<uint8_t> truncated;         // 1: step reached the time limit (may also be terminated), T*E
  std::vector<uint8_t> unstable;          // 1: physics went non-finite, env was reset, T*E
  std::vector<float> final_observations;  // normalised obs after the last step, E*obs_dim [-]
  std::vector<double> episode_objectives; // sums of episodes completed in this rollout, K*obj_dim
  std::vector<uint32_t> episode_lengths;  // lengths of those K episodes [steps]
  pgmorl::RunningMeanStd obs_stats;       // observation statistics after the rollout's updates
  // Sizes all arrays for (E, T, dims) and clears the episode lists (no allocation when unchanged).
  void resize(int E, int T, int obs, int act, int obj);
  // Throws std::invalid_argument("Trajectory::validate: ...") naming the array and both sizes.
  void validate() const;
};

// Result of evaluate(): mean and per-episode raw undiscounted objective sums.
struct EvalResult {
  std::vector<double> mean_objectives;     // obj_dim [objective units]
  std::vector<double> episode_objectives;  // episodes*obj_dim [objective units]
  std::vector<uint32_t> episode_lengths;   // episodes [steps]
};

// Collects steps_per_env steps per env with policy (actor + obs_rms); must fill out completely,
// including out.obs_stats (the updated observation statistics). Episodes continue across calls.
using RolloutFn = std::function<void(const pgmorl::PolicyState& policy, int steps_per_env, uint64_t noise_seed,
                                     Trajectory& out)>;
// Deterministic evaluation of policy over `episodes` episodes, episode k reset with seed + k.
using EvalFn = std::function<EvalResult(const pgmorl::PolicyState& policy, int episodes, uint64_t seed)>;

}  // namespace pgmorl_sim
