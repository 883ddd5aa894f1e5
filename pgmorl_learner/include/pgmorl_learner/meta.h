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
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"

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

// Runs META. out_dir (may be empty: no files) receives meta_checkpoint/ after every iteration
// (resumed from when `resume` and it exists with the same identity, else std::invalid_argument;
// without `resume` a folder that already holds a checkpoint or manifest is refused the same way),
// meta_log.csv, adapted.csv (all N adapted policies), policies/<id>.policy + policies/manifest.csv
// (the front), front.txt. `progress` (may be null) gets one line per iteration and phase.
MetaResult runMeta(const MetaConfig& cfg, const std::string& out_dir, bool resume,
                   const std::function<void(const std::string&)>& progress = nullptr);

}  // namespace pgmorl_learner
