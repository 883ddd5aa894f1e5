#pragma once
// META baseline (a meta-policy over preferences, MAML with a TRPO outer update), ROS-free, on
// pgmorl_sim's in-process rollouts. A task is a preference w drawn uniformly on the simplex with
// scalar reward w . r. Meta-training: per task, K inner REINFORCE steps (linear feature baseline,
// GAE, normalised advantages, fast learning rate) from the meta-parameters, then a batch with the
// adapted policy; the outer TRPO step (conjugate gradient on the meta-KL Hessian, backtracking
// line search under a KL limit) differentiates through the inner steps. Adaptation: the
// meta-policy adapted to N uniformly drawn preferences; META's front is the non-dominated subset
// of the adapted policies' deterministic evaluations. Hyper-parameter defaults and the budget
// split: docs/META.md.
// The rollout work comes in MetaTaskSpecs (one meta-training task, or the adaptation to one
// preference) that runMetaTask carries out on any simulator; runMeta hands every meta-batch and
// the adaptation to a MetaDispatchFn (in process: a thread pool; in the ROS graph: the learners)
// and does the outer TRPO update itself, so both ways give the same numbers.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/trajectory.h"

namespace pgmorl_sim {
struct ProblemInfo;  // pgmorl_sim/env.h
}

namespace pgmorl_learner {

struct MetaConfig {
  std::string problem;          // pgmorl_sim registry name
  uint64_t env_steps = 0;       // total env-step budget (meta-training + adaptation) [steps]
  uint64_t seed = 0;            // every random stream derives from it [-]
  int hidden = 64;              // tanh hidden width (both layers) [-]
  double gamma = 0.99;          // discount [-]
  double gae_lambda = 1.0;      // GAE lambda [-]
  int fast_batch = 20;          // trajectories (parallel envs of horizon steps) per batch [-]
  int inner_steps = 1;          // inner gradient steps in meta-training [-]
  double fast_lr = 0.1;         // inner step size [-]
  bool first_order = false;     // first-order MAML (no differentiation through the inner steps)
  int meta_batch = 40;          // tasks per meta-batch [-]
  double max_kl = 1e-2;         // TRPO KL limit [nats]
  int cg_iters = 10;            // conjugate-gradient iterations [-]
  double cg_damping = 1e-5;     // added to the KL Hessian [-]
  int ls_max_steps = 15;        // line-search tries [-]
  double ls_backtrack = 0.8;    // line-search step ratio [-]
  double adapt_fraction = 0.25; // share of the budget for adaptation (when adapt_weights = 0) [-]
  int adapt_weights = 0;        // N preferences adapted to (0: from adapt_fraction) [-]
  int adapt_steps = 2;          // inner steps per adapted preference (fresh batch each) [-]
  int eval_episodes = 0;        // deterministic evaluation episodes (0: 1; Humanoid's config uses 6) [-]
  int num_threads = 1;          // threads for env stepping and per-task math [-]
  int rollout_steps = 0;        // steps per trajectory (0: the problem's horizon) [steps]
  // Throws std::invalid_argument("MetaConfig: <field> ...") naming the first bad field.
  void validate() const;
  // One line "key=value ..." of every field; a checkpoint only resumes under the same line.
  std::string identity() const;
  // The same fields as YAML, a map under `meta:` ("meta:\n  key: value\n..."), whose values read
  // back with their types: what a META run folder's config.yaml records of the run's settings.
  std::string settingsYaml() const;
};

// How the budget is spent (all exact: each batch is fast_batch x rollout_steps env steps).
struct MetaPlan {
  int rollout_steps = 0;          // steps per trajectory [steps]
  uint64_t batch_steps = 0;       // env steps of one batch [steps]
  uint64_t iteration_steps = 0;   // meta_batch x (inner_steps + 1) batches [steps]
  int meta_iterations = 0;        // meta-training iterations [-]
  int adapt_weights = 0;          // N [-]
  uint64_t meta_steps = 0, adapt_steps = 0;  // env steps of each phase [steps]
  int eval_episodes = 0;          // per adapted policy [-]
};
// Throws std::invalid_argument naming what does not fit (e.g. a budget below one meta-iteration
// plus the adaptation, with the minimum needed).
MetaPlan planMeta(const MetaConfig& cfg);

// The batch sizes above are pytorch-maml-rl's; a small budget (the quick profiles) does not hold
// enough meta-iterations of them to learn anything (on MO-Swimmer-v2's quick budget not even one).
// fitMetaToBudget keeps every setting when the plan holds at least kMetaMinIterations
// meta-iterations (so the paper budgets' runs are unchanged); otherwise it halves meta_batch and
// fast_batch in turn (meta_batch first; each not below kMetaMinBatch, and only those the user did
// not fix) until the plan does, and stops at the floors (planMeta then says what does not fit).
// The adaptation count follows from adapt_fraction as before, so it grows as fast_batch shrinks.
constexpr int kMetaMinIterations = 10;  // [-]
constexpr int kMetaMinBatch = 5;        // floor of a fitted meta_batch or fast_batch [-]
struct MetaFixed {
  bool meta_batch = false, fast_batch = false;  // given by the user: never changed
};
// The fitted settings (cfg itself when nothing needs to change); `note` (may be null) gets "" or
// one line saying what was changed and why.
MetaConfig fitMetaToBudget(const MetaConfig& cfg, const MetaFixed& fixed, std::string* note = nullptr);

// Per-iteration record of meta-training.
struct MetaIterationLog {
  int iteration = 0;
  uint64_t env_steps = 0;             // cumulative [steps]
  double pre_return = 0.0;            // mean scalarised return per trajectory before adaptation
  double post_return = 0.0;           // after adaptation [reward units]
  double loss_before = 0.0, loss_after = 0.0, kl_after = 0.0;
  int ls_tries = 0;
  bool accepted = false;
  double seconds = 0.0;               // wall time of the iteration [s]
  double rollout_seconds = 0.0;       // of which collecting batches (and the inner steps) [s]
};

struct AdaptedPolicy {
  int64_t id = 0;
  std::vector<double> weight;       // the preference it was adapted to
  std::vector<double> objectives;   // deterministic evaluation (raw, undiscounted)
  pgmorl::PolicyState state;
  bool on_front = false;            // in the non-dominated, non-negative subset
};

struct MetaResult {
  MetaPlan plan;
  std::vector<MetaIterationLog> log;
  pgmorl::PolicyState meta_policy;
  std::vector<AdaptedPolicy> adapted;   // all N, in draw order
  uint64_t env_steps = 0;               // meta-training + adaptation [steps]
  int resumed_iterations = 0;           // iterations restored from a checkpoint
};

// One unit of rollout work. kTrain: from the meta-policy, `steps` inner steps, each on a batch
// collected with the current parameters, then one more batch (the outer one) with the adapted
// parameters; all steps + 1 batches come back. kAdapt: `steps` inner steps on fresh batches, then
// the deterministic evaluation of the adapted policy; the adapted actor and its objectives come
// back. Each batch is a fresh vector session of fast_batch envs x rollout_steps steps.
struct MetaTaskSpec {
  enum class Kind : uint8_t { kTrain = 1, kAdapt = 2 };
  Kind kind = Kind::kTrain;
  std::string problem;               // registry name
  int iteration = 0;                 // meta-iteration (1-based) of a train task; 0 for adaptation [-]
  int index = 0;                     // task in the meta-batch, or the adapted preference's id [-]
  std::vector<double> weight;        // the task's preference (reward w . r) [-]
  pgmorl::PolicyState policy;        // the meta-policy: actor and observation normaliser are used
  int fast_batch = 20;               // envs per batch [-]
  int rollout_steps = 0;             // steps per env per batch [steps]
  int steps = 1;                     // inner steps [-]
  double fast_lr = 0.1, gamma = 0.99, gae_lambda = 1.0;
  std::vector<uint64_t> noise_seeds; // one per batch: steps + 1 (train) or steps (adapt)
  std::vector<uint64_t> env_seeds;   // one per batch, likewise
  int eval_episodes = 1;             // adapt only [-]
  uint64_t eval_seed = 0;            // adapt only
  // "" when it can be run on `info`'s problem, else why not (names the field and the numbers).
  std::string check(const pgmorl_sim::ProblemInfo& info) const;
  uint64_t envSteps() const;         // env steps it consumes [steps]
};

// One batch as the outer update needs it (time-major, index t * fast_batch + e).
struct MetaBatchData {
  std::vector<float> observations;   // normalised observations the policy saw, n x obs_dim [-]
  std::vector<float> actions;        // sampled actions, n x act_dim [action units]
  std::vector<double> advantages;    // normalised GAE advantages of w . r, n [-]
  double mean_return = 0.0;          // scalarised reward of the batch per trajectory
};

struct MetaTaskOutcome {
  std::vector<MetaBatchData> batches;  // kTrain: the steps inner batches, then the outer one
  pgmorl::RunningMeanStd obs_rms;      // the normaliser after the task's rollouts
  std::vector<float> actor;            // kAdapt: the adapted actor
  std::vector<double> objectives;      // kAdapt: its deterministic evaluation
  uint64_t env_steps = 0;              // [steps]
  // "" when it is a complete outcome of `spec` (sizes, finite values), else why not.
  std::string check(const MetaTaskSpec& spec) const;
};

// One batch: a fresh session of num_envs envs (env e reset with env_seed + e), `steps` steps with
// the Gaussian policy (its actor and, as the start, its normaliser), noise from noise_seed;
// out.obs_stats is the normaliser after the batch.
using MetaBatchFn = std::function<void(const pgmorl::PolicyState& policy, int num_envs, int steps, uint64_t env_seed,
                                       uint64_t noise_seed, pgmorl_sim::Trajectory& out)>;
// Carries out one spec (checked first: std::invalid_argument naming the problem).
MetaTaskOutcome runMetaTask(const MetaTaskSpec& spec, const MetaBatchFn& batch, const pgmorl_sim::EvalFn& eval);
// The in-process simulator as MetaBatchFn / EvalFn (model loaded from the registry when null).
MetaBatchFn inProcessMetaBatch(const std::string& problem, int threads = 1);
pgmorl_sim::EvalFn inProcessMetaEval(const std::string& problem);

// Runs a list of specs, anywhere and in any order; returns their outcomes in list order, or
// throws std::runtime_error when one cannot be had.
using MetaDispatchFn = std::function<std::vector<MetaTaskOutcome>(const std::vector<MetaTaskSpec>&)>;
// In process: the specs in parallel on `threads` threads (one session thread each).
MetaDispatchFn inProcessDispatch(const std::string& problem, int threads);

// Runs META. out_dir (may be empty: no files) receives meta_checkpoint/ after every iteration
// (resumed from when `resume` and it exists with the same identity, else std::invalid_argument;
// without `resume` a folder that already holds a checkpoint or manifest is refused the same way),
// meta_log.csv, adapted.csv (all N adapted policies), policies/<id>.policy + policies/manifest.csv
// (the front), front.txt. `progress` (may be null) gets one line per iteration and phase.
// The rollout work goes to `dispatch` (null: inProcessDispatch(cfg.problem, cfg.num_threads)).
MetaResult runMeta(const MetaConfig& cfg, const std::string& out_dir, bool resume,
                   const std::function<void(const std::string&)>& progress = nullptr,
                   const MetaDispatchFn& dispatch = nullptr);
// runMeta's refusal of a folder, before anything is written there: without `resume`, one that already
// holds a META run (checkpoint or manifest) throws std::invalid_argument naming it.
void checkMetaFolder(const std::string& out_dir, bool resume);

}  // namespace pgmorl_learner
