#pragma once
// Vectorised rollouts in process: a small thread pool, RolloutSession (E envs of one problem,
// one mjData each sharing one mjModel, batched policy forward, observation normaliser updated
// with each batch then applied, Gaussian action noise from a seeded Rng, auto-reset, episodes
// continuing across collect() calls) and deterministic policy evaluation; inProcessSim() wraps
// both as the learner's RolloutFn / EvalFn.
#include <condition_variable>
#include <exception>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl/actor_policy.h"
#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"
#include "pgmorl/running_stats.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/trajectory.h"

namespace pgmorl_sim {

// Fixed set of worker threads running parallelFor jobs; the calling thread takes part.
// Not re-entrant: one parallelFor at a time, from one thread.
class ThreadPool {
 public:
  // num_threads total threads including the caller (>= 1; 1 = run inline).
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int numThreads() const { return static_cast<int>(workers_.size()) + 1; }
  // Calls fn(i) for i in [0, n), statically split into contiguous chunks; returns when all are
  // done. Exceptions thrown by fn are rethrown here (the first one).
  void parallelFor(int n, const std::function<void(int)>& fn);

 private:
  void workerLoop(int id);
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_start_, cv_done_;
  const std::function<void(int)>* job_ = nullptr;
  int job_n_ = 0;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

// Accumulated wall time of a session's rollout phases [s].
struct RolloutTiming {
  double physics = 0.0;  // parallel env stepping (mj_step + env bookkeeping)
  double policy = 0.0;   // normalisation, batched actor forward, sampling, log-probs
  int64_t env_steps = 0; // env steps collected [steps]
};

class RolloutSession {
 public:
  // E envs of `problem` (registry name); env e is reset with env_seed + e. `model` may be shared
  // (loaded from the registry when null). Throws std::invalid_argument for E < 1 or threads < 1.
  RolloutSession(const std::string& problem, int num_envs, uint64_t env_seed, int num_threads = 1,
                 std::shared_ptr<const mjModel> model = nullptr);
  ~RolloutSession();
  // Collects T steps per env with the Gaussian policy (shape, actor params), noise from
  // Rng(noise_seed). The first call resets every env (the reset batch updates obs_rms). obs_rms
  // is updated with every batch of raw observations before that batch is normalised (clip 10).
  // Throws std::invalid_argument when shape does not fit the problem (naming both numbers).
  void collect(const pgmorl::NetShape& shape, const float* actor_params, pgmorl::RunningMeanStd& obs_rms,
               int steps_per_env, uint64_t noise_seed, Trajectory& out);
  // Convenience: uses policy.actor and updates policy.obs_rms.
  void collect(pgmorl::PolicyState& policy, int steps_per_env, uint64_t noise_seed, Trajectory& out);
  int numEnvs() const { return num_envs_; }
  // Steps the envs on n threads from the next collect on (at most numEnvs(); n >= 1, else
  // std::invalid_argument). The thread count never changes a trajectory.
  void setThreads(int n);
  int threads() const;
  const ProblemInfo& info() const { return info_; }
  bool started() const { return started_; }
  const RolloutTiming& timing() const { return timing_; }
  void resetTiming() { timing_ = RolloutTiming(); }

 private:
  void checkShape(const pgmorl::NetShape& shape, const pgmorl::RunningMeanStd& obs_rms) const;
  ProblemInfo info_;
  int num_envs_;
  uint64_t env_seed_;
  std::shared_ptr<const mjModel> model_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::unique_ptr<ThreadPool> pool_;
  bool started_ = false;
  std::vector<double> raw_obs_;       // E x obs_dim current raw observations
  std::vector<float> norm_obs_;       // E x obs_dim current normalised observations
  std::vector<double> actions_d_;     // E x act_dim actions passed to the envs
  std::vector<float> mean_;           // E x act_dim policy means
  std::vector<double> ep_sum_;        // E x obj_dim running objective sums of current episodes
  std::vector<uint32_t> ep_len_;      // E current episode lengths
  std::vector<StepResult> results_;   // E step results
  std::vector<double> finished_sum_;  // E x obj_dim sums of episodes that ended on the current step
  std::vector<uint32_t> finished_len_;  // E lengths of those episodes (0: none ended)
  std::vector<uint64_t> episodes_done_; // E episodes finished per env (reset seed env_seed + e + E*k)
  pgmorl::MlpCache cache_;
  pgmorl::Rng rng_;
  RolloutTiming timing_;
};

// Deterministic evaluation: for k = 0..episodes-1 a fresh env reset with seed + k,
// Gaussian mean action, frozen policy.obs_rms (clip 10), raw undiscounted objective sums up to
// the time limit. Throws std::invalid_argument on episodes < 1 or a shape mismatch. (A
// PolicyState converts to its ActorPolicy.)
EvalResult evaluate(const pgmorl::ActorPolicy& policy, const std::string& problem, int episodes, uint64_t seed,
                    std::shared_ptr<const mjModel> model = nullptr);

// The MuJoCo-backed rollout and evaluation functions of one learner task: a RolloutSession of
// num_envs envs of `problem` (env e reset with env_seed + e, num_threads stepping threads) and
// evaluate() on the same model (loaded from the registry when null). `session` is the session the
// rollout function uses (for timing and tests); the functions keep it alive.
struct InProcessSim {
  RolloutFn rollout;
  EvalFn evaluate;
  std::shared_ptr<RolloutSession> session;
};
InProcessSim inProcessSim(const std::string& problem, int num_envs, uint64_t env_seed, int num_threads = 1,
                          std::shared_ptr<const mjModel> model = nullptr);

}  // namespace pgmorl_sim
