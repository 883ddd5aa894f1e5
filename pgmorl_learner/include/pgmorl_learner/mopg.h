#pragma once
// MOPG: the vector-value PPO learner of PGMORL (supplement A.1), ROS-free and simulator-free: it
// is given its rollout and evaluation functions (pgmorl_sim::inProcessSim for MuJoCo in process,
// the sim_node client in learner_node). The caller owns the loop: MopgLearner::iterate() runs one PPO iteration (rollout,
// per-objective reward scaling, GAE per objective, scalarised normalised advantages, 10 epochs of
// clipped-surrogate + clipped vector value loss with Adam) and evaluates the new policy.
// Networks float32 (pgmorl/network.h), returns and advantages in double.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"
#include "pgmorl/running_stats.h"
#include "pgmorl/settings.h"
#include "pgmorl_sim/trajectory.h"

namespace pgmorl_learner {

// Hyper-parameters of one learner. A run fills every field but total_iterations from the
// `learner:` section of its config/<problem>.yaml and sends them with each task. The fields, their
// defaults (the reference's common values, for tests and tools), ranges and meanings are declared
// once, in PGMORL_LEARNER_SETTINGS (pgmorl/settings.h): the key names are the field names.
struct MopgConfig {
#define PGMORL_MOPG_FIELD(name, type, def, ...) type name = def;
  PGMORL_LEARNER_SETTINGS(PGMORL_MOPG_FIELD)
#undef PGMORL_MOPG_FIELD
  // T_total of the linear lr decay (global iterations of the whole run), which the run's schedule
  // gives and the goal carries; its range is pgmorl::limits::total_iterations [-]
  int total_iterations = 976;
  // Throws std::invalid_argument("MopgConfig::validate: <field> must be ...") on a value outside
  // its declared range (only the minimum where the maximum is a node's, pgmorl::Bounds::kNodeMax),
  // on a batch steps_per_env * num_envs above kMaxBatchSteps or below minibatches.
  void validate() const;
  // Largest steps_per_env * num_envs of one iteration: the update indexes the batch with int [steps].
  static constexpr int64_t kMaxBatchSteps = 2147483647;
};

// Peak bytes per env step of a batch that a learner with networks of `shape` holds at once
// (times steps_per_env * num_envs, plus a size-independent part, it bounds a task's memory):
// the Trajectory, the update's per-step buffers, and the larger of the critic's forward pass
// over the whole batch (inputs, both hidden layers, the product's packing buffer) and, through a
// sim_node, the serialised and the deserialised reply next to the previous Trajectory; plus both
// networks' minibatch caches spread over the batch [bytes].
uint64_t batchBytesPerStep(const pgmorl::NetShape& shape, int minibatches);

// What one iterate() did.
struct IterationReport {
  uint32_t global_iteration = 0;        // j used for the lr schedule and the random streams [-]
  double learning_rate = 0.0;           // lr of this iteration [-]
  double policy_loss = 0.0;             // mean clipped-surrogate loss over the last epoch [-]
  double value_loss = 0.0;              // mean clipped value loss (0.5 * mean max(...)) over the last epoch [-]
  double approx_kl = 0.0;               // mean of (ratio - 1) - log ratio over the last epoch [nats]
  double clip_fraction = 0.0;           // fraction of |ratio - 1| > clip over the last epoch [-]
  double grad_norm = 0.0;               // mean pre-clip global gradient norm over the last epoch [-]
  uint64_t env_steps = 0;               // rollout steps of this iteration [steps]
  double env_steps_per_sec = 0.0;       // env_steps / (rollout + update + eval wall time) [steps/s]
  double rollout_seconds = 0.0, update_seconds = 0.0, eval_seconds = 0.0;  // wall time [s]
  // the simulator's own time, as its rollout and evaluation said (the rest of rollout_seconds and
  // eval_seconds is transport) [s]
  double sim_rollout_seconds = 0.0, physics_seconds = 0.0, policy_seconds = 0.0, sim_eval_seconds = 0.0;
  uint64_t eval_steps = 0;              // env steps of the evaluation episodes [steps]
  int rollout_threads = 1;              // threads that stepped the rollout [-]
  std::vector<double> objectives;       // evaluated mean objective vector (raw, undiscounted) [objective units]
  std::vector<uint32_t> eval_lengths;   // evaluation episode lengths [steps]
  std::vector<double> train_episode_objectives;  // sums of training episodes completed in the rollout, K*obj_dim
};

// The learner's simulator: rollouts and deterministic evaluations (pgmorl_sim/trajectory.h).
using RolloutFn = pgmorl_sim::RolloutFn;
using EvalFn = pgmorl_sim::EvalFn;

// ---------------- building blocks (public for tests) ----------------

// One Adam step (torch semantics) on n parameters: m,v updated in place, `step` is the new step
// count (>= 1); p -= lr / (1 - b1^step) * m / (sqrt(v) / sqrt(1 - b2^step) + eps).
void adamStep(float* p, const float* g, float* m, float* v, size_t n, uint64_t step, double lr, double beta1,
              double beta2, double eps);

// Per-objective reward scaling of the reference's VecNormalize, applied post hoc in step order:
// for each step t: G_e <- gamma * G_e + r_te; obj_rms.update(G over envs); out_te = clip(r_te /
// sqrt(var + 1e-8), +-clip); G_e <- 0 where the step ended the episode. G persists across calls.
class RewardScaler {
 public:
  RewardScaler(int num_envs, int obj_dim, double gamma, double clip);
  // rewards / done flags of a Trajectory (T*E*obj_dim, T*E); writes T*E*obj_dim scaled rewards.
  void scale(const pgmorl_sim::Trajectory& traj, pgmorl::RunningMeanStd& obj_rms, std::vector<double>& out);
  const std::vector<double>& returns() const { return g_; }  // current G, E x obj_dim
 private:
  int num_envs_, obj_dim_;
  double gamma_, clip_;
  std::vector<double> g_;
};

// GAE per objective (time-major arrays, index t*E+e; obj_dim m values each). values: V(s_t)
// (T*E*m), last_values: V(final obs) (E*m). done_t = terminated|truncated|unstable ends the episode
// (no bootstrap across it); at a truncated step the accumulator is zeroed so returns = values there
// (ikostrikov proper time limits). Writes returns (T*E*m) and advantages = returns - values.
void computeGae(int T, int E, int m, const double* rewards, const double* values, const double* last_values,
                const uint8_t* terminated, const uint8_t* truncated, const uint8_t* unstable, double gamma,
                double lambda, double* returns, double* advantages);

// Minibatch statistics of the actor loss.
struct ActorStats {
  double policy_loss = 0, approx_kl = 0, clip_fraction = 0, entropy = 0;
};
// Clipped-surrogate loss  -mean(min(r A, clip(r, 1-c, 1+c) A)) - entropy_coef * mean entropy  of the
// Gaussian actor on a minibatch of B rows (obs B x obs_dim, actions B x act_dim, old_logp B, adv B);
// returns it and, if grad != nullptr, ADDS its gradient (numParams(shape) floats) to grad.
double actorLoss(const pgmorl::NetShape& shape, const float* actor, const float* obs, const float* actions,
                 const float* old_logp, const float* adv, int B, double clip, double entropy_coef,
                 pgmorl::MlpCache& cache, std::vector<float>& scratch, float* grad, ActorStats* stats);
// value_coef * 0.5 * mean over B rows and m objectives of max((V - R)^2, (V_old + clip(V - V_old, +-c) - R)^2)
// (returns R and V_old B x m, normalised units); returns it and, if grad != nullptr, ADDS its gradient.
// *value_loss (if given) receives the unscaled 0.5 * mean max(...).
double criticLoss(const pgmorl::NetShape& shape, const float* critic, const float* obs, const float* returns,
                  const float* old_values, int B, double clip, double value_coef, pgmorl::MlpCache& cache,
                  std::vector<float>& scratch, float* grad, double* value_loss);

// ---------------- the learner ----------------
class MopgLearner {
 public:
  // A task: `state` (inherited whole, validated), scalarisation `weight` (state.shape.obj_dim
  // entries), env seed of the task (the evaluation's seed), and the simulator: `rollout` must
  // return cfg.num_envs x steps_per_env batches of the state's sizes (checked every iteration),
  // `eval` evaluates. Throws std::invalid_argument naming both numbers when the weight length does
  // not fit, or when a function is missing.
  MopgLearner(const MopgConfig& cfg, pgmorl::PolicyState state, std::vector<double> weight, uint64_t env_seed,
              RolloutFn rollout, EvalFn eval);
  ~MopgLearner();
  // One PPO iteration with global iteration index j (lr schedule; noise and minibatch streams
  // seeded with j, as the reference reseeds torch with j), then the evaluation. Learner thread only.
  IterationReport iterate(uint32_t global_iteration);
  // The evaluation that ends every iteration, of the state as it is (no training): what a task of
  // 0 iterations returns, e.g. for the warm-up roots. Learner thread only.
  pgmorl_sim::EvalResult evaluate();
  // iterate() in parts, for a caller that applies the gradients itself (the hypernetwork learner,
  // hyper.h): collect(j) takes the rollout with the state's actor and prepares the update (reward
  // scaling, the critic's values, GAE, the scalarised advantages; the rollout fields of the report);
  // each epoch then starts with beginEpoch() (the minibatch order) and minibatchGradient(b, grad)
  // writes into grad (actor then critic, the state's sizes) the norm-clipped gradient of minibatch b
  // at the state's current parameters, returning the norm before clipping. Learner thread only.
  IterationReport collect(uint32_t global_iteration);
  void beginEpoch();
  double minibatchGradient(int b, float* grad, ActorStats* stats = nullptr, double* value_loss = nullptr);
  // The state as it is, for a caller that sets its parameters between minibatches.
  pgmorl::PolicyState& mutableState() { return state_; }
  const pgmorl::PolicyState& state() const { return state_; }
  const std::vector<double>& weight() const { return weight_; }
  const MopgConfig& config() const { return cfg_; }
  // The last rollout (for tests and tools).
  const pgmorl_sim::Trajectory& lastTrajectory() const { return traj_; }
  // The normalised per-objective returns / scalar advantages of the last update (for tests).
  const std::vector<double>& lastReturns() const { return returns_; }
  const std::vector<double>& lastAdvantages() const { return scalar_adv_; }

 private:
  void prepare(uint32_t j);
  void update(IterationReport& rep);
  MopgConfig cfg_;
  pgmorl::PolicyState state_;
  std::vector<double> weight_;
  uint64_t env_seed_;
  RolloutFn rollout_;
  EvalFn eval_;
  RewardScaler scaler_;
  pgmorl::Rng rng_;
  pgmorl_sim::Trajectory traj_;
  // update buffers (sized once)
  std::vector<double> norm_rewards_, values_, last_values_, returns_, gae_adv_, scalar_adv_;
  std::vector<float> vals_f_, last_vals_f_;
  std::vector<float> ret_f_, vold_f_, adv_f_;
  std::vector<int> perm_;
  std::vector<float> mb_obs_, mb_act_, mb_logp_, mb_adv_, mb_ret_, mb_vold_;
  std::vector<float> grad_, scratch_a_, scratch_c_;
  pgmorl::MlpCache cache_a_, cache_c_;
};

}  // namespace pgmorl_learner
