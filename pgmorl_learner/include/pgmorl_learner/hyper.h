#pragma once
// A preference-conditioned policy made by a hypernetwork: a small MLP maps a preference (a point of
// the objective simplex) to every parameter of a MOPG actor and critic (pgmorl/network.h), so one
// network stands for a whole front. ROS-free and simulator-free apart from the in-process MuJoCo sims
// that runHyper() steps.
//
// How it learns (runHyper, docs/BEYOND.md "A hypernetwork over preferences"): a warm-up of PPO for a share
// of the budget (HyperConfig::warmup); the hypernetwork then starts as the warm-up's policies. Each iteration draws K preferences (stratified over the simplex with two objectives),
// generates their policies, takes a rollout of each and learns from them with PPO's losses (HyperConfig::fit
// says how), then evaluates the K policies it generates for them and offers them to the Pareto archive.
// Every env step, those of the evaluations included, counts against the budget.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/running_stats.h"
#include "pgmorl_learner/mopg.h"

namespace pgmorl_learner {

// The hypernetwork: pref (pref_dim) -> hidden ReLU -> hidden ReLU -> embed (linear) -> out (linear).
// Flat parameter layout (each W out x in, row-major): W1 b1 W2 b2 W3 b3 Wout bout.
class HyperNet {
 public:
  HyperNet() = default;
  // Uniform +-1/sqrt(fan_in) for the three MLP layers (seeded), Wout uniform +-out_init,
  // bout = `bias` (its size is the output size). Throws std::invalid_argument on a size below 1.
  HyperNet(int pref_dim, int hidden, int embed, const std::vector<float>& bias, double out_init, uint64_t seed);
  // Activations of one forward pass.
  struct Cache {
    std::vector<double> pref, h1, h2, e;
  };
  size_t numParams() const { return params_.size(); }
  size_t outDim() const { return out_; }
  int prefDim() const { return pref_dim_; }
  const std::vector<float>& params() const { return params_; }
  std::vector<float>& params() { return params_; }
  // theta (outDim floats) = H(pref); `cache` keeps what backward needs.
  void forward(const double* pref, float* theta, Cache& cache) const;
  // grad (numParams floats) += d(g . theta)/dparams at the cache's forward pass; g is outDim floats.
  void backward(const Cache& cache, const float* g, float* grad) const;

 private:
  int pref_dim_ = 0, hidden_ = 0, embed_ = 0;
  size_t out_ = 0;
  std::vector<float> params_;
};

// Settings of one hypernetwork run.
struct HyperConfig {
  std::string problem;          // registry name, e.g. MO-Swimmer-v2
  uint64_t env_steps = 0;       // the budget: every env step of the run [steps]
  uint64_t seed = 0;            // network init, preference draws, env seeds
  int num_threads = 2;          // threads stepping the K tasks of an iteration [-]
  MopgConfig learner;           // PPO settings of every iteration (lr schedule over the whole run)
  int tasks = 6;                // K: preferences per iteration [-]
  // The warm-up: "single", one PPO policy at equal weights; "grid", one per preference of an even grid of
  // K (more than two objectives: K draws), all from one initial network, to which the hypernetwork is
  // then fitted (init_fit_steps Adam steps at fit_lr). Either way it takes warmup_fraction of the budget.
  std::string warmup = "single";
  double warmup_fraction = 0.15;  // share of the budget for the warm-up [-]
  int init_fit_steps = 2000;    // Adam steps of the fit to the grid's policies [-]
  int hidden = 128;             // width of the hypernetwork's two ReLU layers [-]
  int embed = 10;               // size of its preference embedding [-]
  double out_init = 1e-3;       // half-range of Wout's uniform init [-]
  // How the hypernetwork learns from the PPO iterations: "gradient", every PPO minibatch gradient of
  // the K generated policies goes back through the hypernetwork (one Adam step of it per minibatch,
  // lr hyper_lr with the learner's linear decay); "distill", each generated policy takes a whole PPO
  // iteration of its own and the hypernetwork is fitted to the K results (fit_steps Adam steps at fit_lr).
  std::string fit = "gradient";
  double hyper_lr = 3e-4;       // Adam learning rate of the hypernetwork in "gradient" [-]
  double fit_lr = 1e-3;         // Adam learning rate of the fit to the improved policies in "distill" [-]
  int fit_steps = 50;           // Adam steps of that fit per iteration in "distill" [-]
  int final_prefs = 51;         // preferences evaluated with the last hypernetwork (2 objectives: a grid) [-]
  // Throws std::invalid_argument("HyperConfig::validate: <field> ...") on a value out of range.
  void validate() const;
};

// One evaluated policy of the run.
struct HyperPolicy {
  int64_t id = -1;
  int iteration = 0;                 // iteration that produced it (0: the warm-up) [-]
  std::vector<double> preference;    // the preference it was generated for
  std::vector<double> objectives;    // its deterministic evaluation [objective units]
  pgmorl::PolicyState state;         // only kept for the archive's members
};

struct HyperResult {
  std::vector<HyperPolicy> front;    // the archive at the end, objective 1 ascending
  uint64_t env_steps = 0;            // every env step taken [steps]
  uint64_t eval_steps = 0;           // of which evaluation episodes [steps]
  int warmup_iterations = 0, iterations = 0;  // PPO iterations of the warm-up; hypernetwork iterations
  double hypervolume = 0, sparsity = 0;
};

// Runs the method on cfg.problem in process. With a non-empty out_dir it writes provenance.txt and
// config.yaml there before it computes anything, and at the end policies/manifest.csv and
// policies/<id>.policy (the front), front.txt, log.csv (one row per iteration), run_summary.txt and
// hyper.net (the last hypernetwork's floats). Settings and budgets it refuses write nothing.
// `progress` receives one line per report.
HyperResult runHyper(const HyperConfig& cfg, const std::string& out_dir,
                     const std::function<void(const std::string&)>& progress = {});

// The K preferences of one iteration: with 2 objectives w1 = (k + u_k)/K for k = 0..K-1 (u_k uniform),
// otherwise flat Dirichlet draws. Each sums to 1.
std::vector<std::vector<double>> drawPreferences(int obj_dim, int k, pgmorl::Rng& rng);

// `base` merged with what each of `after` added to it (each one started as `base`, then merged one
// batch): the parallel rollouts' observation statistics combined as if they had run one after another.
pgmorl::RunningMeanStd mergeIncrements(const pgmorl::RunningMeanStd& base,
                                       const std::vector<pgmorl::RunningMeanStd>& after);

}  // namespace pgmorl_learner
