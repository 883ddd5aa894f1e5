#pragma once
// What a learner exchanges with a simulator, without the simulator: a rollout batch, an evaluation
// result and the two function types a learner is given (MuJoCo-free; the in-process MuJoCo
// implementations are pgmorl_sim::inProcessSim in rollout.h, the sim_node ones in learner_node).
// Header only, so that a learner links no simulator library.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/actor_policy.h"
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
  // The simulator's own time on this rollout, as it measured it (timing only: no result depends on it)
  double sim_seconds = 0.0;               // all of it [s]
  double physics_seconds = 0.0;           // env stepping (mj_step and env bookkeeping) [s]
  double policy_seconds = 0.0;            // actor forward, sampling, observation normalisation [s]
  int threads = 1;                        // threads that stepped it [-]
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
  double sim_seconds = 0.0;                // the simulator's own time on it (timing only) [s]
};

inline void Trajectory::resize(int E, int T, int obs, int act, int obj) {
  num_envs = E;
  steps_per_env = T;
  obs_dim = obs;
  act_dim = act;
  obj_dim = obj;
  const size_t n = static_cast<size_t>(E) * T;
  observations.resize(n * obs);
  actions.resize(n * act);
  log_probs.resize(n);
  rewards.resize(n * obj);
  terminated.resize(n);
  truncated.resize(n);
  unstable.resize(n);
  final_observations.resize(static_cast<size_t>(E) * obs);
  episode_objectives.clear();
  episode_lengths.clear();
}

inline void Trajectory::validate() const {
  auto check = [](const char* name, size_t got, size_t want) {
    if (got != want)
      throw std::invalid_argument(std::string("Trajectory::validate: ") + name + " has " + std::to_string(got) +
                                  " entries, expected " + std::to_string(want));
  };
  if (num_envs < 1 || steps_per_env < 1 || obs_dim < 1 || act_dim < 1 || obj_dim < 1)
    throw std::invalid_argument("Trajectory::validate: non-positive size (E " + std::to_string(num_envs) + ", T " +
                                std::to_string(steps_per_env) + ")");
  const size_t n = static_cast<size_t>(num_envs) * steps_per_env;
  check("observations", observations.size(), n * obs_dim);
  check("actions", actions.size(), n * act_dim);
  check("log_probs", log_probs.size(), n);
  check("rewards", rewards.size(), n * obj_dim);
  check("terminated", terminated.size(), n);
  check("truncated", truncated.size(), n);
  check("unstable", unstable.size(), n);
  check("final_observations", final_observations.size(), static_cast<size_t>(num_envs) * obs_dim);
  check("episode_objectives", episode_objectives.size(), episode_lengths.size() * obj_dim);
  if (obs_stats.dim() != obs_dim)
    throw std::invalid_argument("Trajectory::validate: obs_stats has " + std::to_string(obs_stats.dim()) +
                                " entries, expected " + std::to_string(obs_dim));
}

// Collects steps_per_env steps per env with the policy's actor, normalising observations with its
// obs_rms (updated with every batch, in a copy); must fill out completely, including out.obs_stats
// (the updated observation statistics). Episodes continue across calls.
using RolloutFn = std::function<void(const pgmorl::ActorPolicy& policy, int steps_per_env, uint64_t noise_seed,
                                     Trajectory& out)>;
// Deterministic evaluation of policy over `episodes` episodes, episode k reset with seed + k.
using EvalFn = std::function<EvalResult(const pgmorl::ActorPolicy& policy, int episodes, uint64_t seed)>;

}  // namespace pgmorl_sim
