#pragma once
// Prediction model of PGMORL: per objective k, the improvement dF_k
// of a policy trained with weight w is modelled as f_k(w_k) = A tanh(a (w_k - b) / 2) + c, fitted
// on the RL history of the policy's neighbourhood with importance-weighted soft-l1 residuals.
// ROS-free; functions are thread-safe on distinct arguments.
#include <string>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl_evolution/opt_graph.h"

namespace pgmorl_evolution {

// Parameters of f(x) = A (e^{a(x-b)} - 1) / (e^{a(x-b)} + 1) + c = A tanh(a (x - b) / 2) + c.
struct HyperbolicParams {
  double A = 1.0, a = 1.0, b = 1.0, c = 1.0;
  double operator()(double x) const;  // f(x)
};

// Box bounds of the fit: A in [0, clip(max y - min y, 1, 500)], a in [0.1, 20],
// b in [-5, 5], c in [-500, 500].
struct FitBounds {
  double lo[4] = {0.0, 0.1, -5.0, -500.0};
  double hi[4] = {1.0, 20.0, 5.0, 500.0};
};
FitBounds referenceBounds(const std::vector<double>& ys);

// Soft-l1 cost of the importance-weighted residuals r_i = s_i (f(x_i) - y_i):
// sum_i C^2 (sqrt(1 + (r_i / C)^2) - 1) (= scipy's 0.5 * sum rho(r^2) with loss soft_l1,
// f_scale C). If grad is non-null it receives d cost / d (A, a, b, c) (4 values).
double softL1Cost(const HyperbolicParams& p, const std::vector<double>& xs,
                  const std::vector<double>& ys, const std::vector<double>& ss, double f_scale,
                  double* grad = nullptr);

struct FitResult {
  HyperbolicParams params;  // solution (start point if !ok)
  double cost = 0.0;        // softL1Cost at params
  int evaluations = 0;      // cost evaluations used by the solver
  bool ok = false;          // true: a solver converged (success/ftol/xtol) or the KKT residual is
                            // within tolerance, at a finite point; false: no data or a failed fit
  std::string message;      // why !ok, or the solver's stop reason
};

// Bounded fit (NLopt LD_LBFGS, then LD_SLSQP from its end point if L-BFGS errs or runs out of
// evaluations short of optimality; analytic gradient) from the start (1, 1, 1, 1) moved strictly
// inside the bounds, f_scale 20 by default. Throws std::invalid_argument on size mismatches or
// non-finite data; reports solver problems in the result instead.
FitResult fitHyperbolic(const std::vector<double>& xs, const std::vector<double>& ys,
                        const std::vector<double>& ss, double f_scale = 20.0);

// Throws std::invalid_argument("<who>: ...") on size mismatches, non-finite samples or f_scale <= 0.
void checkFitInput(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& ss,
                   double f_scale, const char* who);

// The reference's own fit: ONE trust-region-reflective solve (scipy's least_squares method 'trf',
// soft_l1, exact subproblem, tolerances 1e-8, at most 400 evaluations) from (1, 1, 1, 1) moved
// strictly inside the bounds. It often stops in a worse local minimum than fitHyperbolic, and that
// minimum is what the authors' predictions, and hence their selected tasks, were based on
// (docs/RESULTS.md, density). ok is false only for no data or a non-finite end point.
FitResult fitHyperbolicTrf(const std::vector<double>& xs, const std::vector<double>& ys,
                           const std::vector<double>& ss, double f_scale = 20.0);

// Whether a fit ended in the same local minimum as another solve (e.g. scipy's) on data with
// improvements ys: cost within 1e-4 relative and every parameter within 1e-3 of its bound range.
bool sameFitMinimum(const FitResult& fit, double other_cost, const HyperbolicParams& other,
                    const std::vector<double>& ys);

// Which fit the prediction model uses.
enum class FitMethod {
  kMultiStart,    // fitHyperbolic: the lowest cost found from several starts
  kReferenceTrf,  // fitHyperbolicTrf: the authors' single solve, its local minimum included
};

struct PredictionConfig {
  FitMethod fit = FitMethod::kMultiStart;
  double tau0 = 0.1;       // initial relative neighbourhood radius
  double sigma0 = 0.03;    // initial importance width
  int min_distinct = 4;    // distinct sample weights wanted
  int max_doublings = 4;   // m >= 3: tau/sigma doublings at most (0.1 ... 1.6), then fit what there is
  // m = 2: the reference doubles until enough distinct weights turn up, without a cap. Doubling
  // also stops once the neighbourhood already holds every sample of the graph (more cannot turn
  // up); this bound only ends the loop where the reference would never end (an objective of F_c
  // equal to 0 keeps every neighbourhood empty).
  int max_doublings_two_objectives = 64;
  double distinct_tol = 1e-5;  // L2 distance under which two sample weights are the same
  double f_scale = 20.0;   // soft-l1 scale C
};

// Training samples around a policy: for each neighbour i of c (|F_i,k - F_c,k| < tau |F_c,k|
// for every k) and each child j of i: weight of j (sum 1), dF of j, F_i.
struct PredictionSamples {
  std::vector<std::vector<double>> weights;  // sum-normalised
  pgmorl::Front deltas;                      // dF_j
  pgmorl::Front neighbours;                  // F_i
};
PredictionSamples collectSamples(const OptGraph& graph, int node, double tau);
// Number of distinct weights: a weight counts unless within tol (L2) of an earlier sample's.
int countDistinctWeights(const std::vector<std::vector<double>>& weights, double tol);

class Predictor {
 public:
  enum class Status {
    kOk,       // >= min_distinct distinct weights, every objective fitted
    kRelaxed,  // fitted, but fewer distinct weights than wanted after the last doubling
    kFailed    // no samples or a failed fit: predicts no change (F_c)
  };
  // Fits the model for `node` with the relaxation loop; never throws on degenerate data.
  static Predictor build(const OptGraph& graph, int node, const PredictionConfig& cfg = {});
  // F_c + (f_1(w_1), ..., f_m(w_m)) with w sum-normalised; F_c itself if status is kFailed.
  pgmorl::Objectives predict(const std::vector<double>& weight) const;

  Status status() const { return status_; }
  const std::string& message() const { return message_; }  // why kRelaxed/kFailed
  double tau() const { return tau_; }
  double sigma() const { return sigma_; }
  int numSamples() const { return num_samples_; }
  int numDistinct() const { return num_distinct_; }
  const std::vector<FitResult>& fits() const { return fits_; }  // one per objective

 private:
  pgmorl::Objectives base_;
  Status status_ = Status::kFailed;
  std::string message_;
  double tau_ = 0.0, sigma_ = 0.0;
  int num_samples_ = 0, num_distinct_ = 0;
  std::vector<FitResult> fits_;
};

}  // namespace pgmorl_evolution
