#pragma once
// The numerical pieces of the META baseline (MAML with a TRPO outer update), ROS-free and in double
// precision: the Gaussian policy's log-probabilities, the REINFORCE inner loss with its gradient
// and exact Hessian-vector product (Pearlmutter's R-operator through the tanh MLP), the outer
// importance-weighted surrogate, the mean KL divergence with its exact Hessian-vector product, the
// MAML meta-gradient through K inner steps (second order, or first order), the linear feature
// baseline, GAE, conjugate gradient and the backtracking line search.
//
// Parameters use GaussianActor's flat layout (pgmorl/network.h) in double:
//   W1[h x obs], b1[h], W2[h x h], b2[h], W_mean[act x h], b_mean[act], log_std[act]
// so a vector converts to a PolicyState actor by rounding each entry to float. The float network
// of the PPO learner has a gradient but no second derivatives, and float round-off would swamp
// the finite-difference checks of the Hessian products; hence this separate double path.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "pgmorl/network.h"

namespace pgmorl_learner {
namespace meta {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;  // column-major; batches are features x n (one column per sample)

// One batch of samples of one task: what the losses need.
struct Samples {
  Mat obs;  // obs_dim x n, the (normalised) observations the policy saw [-]
  Mat act;  // act_dim x n, the sampled actions [action units]
  Vec adv;  // n advantages (already normalised) [-]
  int size() const { return static_cast<int>(obs.cols()); }
};

// The policy's distribution on a batch, kept fixed as the "old" policy of the surrogate and KL.
struct OldPolicy {
  Mat mean;     // act_dim x n action means
  Vec log_std;  // act_dim log standard deviations
  Vec log_prob; // n log-probabilities of Samples::act [nats]
};

// Number of parameters (= GaussianActor::numParams) [-].
size_t numParams(const pgmorl::NetShape& shape);
// Parameters of a PolicyState actor (floats) as doubles, and back (rounded to float).
Vec fromFloat(const std::vector<float>& p);
std::vector<float> toFloat(const Vec& p);

// Action means (act_dim x n) of the policy on obs (obs_dim x n).
Mat policyMean(const pgmorl::NetShape& shape, const Vec& theta, const Mat& obs);
// log N(act | mean(obs), exp(log_std)^2) per sample, summed over action dimensions [nats].
Vec logProbs(const pgmorl::NetShape& shape, const Vec& theta, const Mat& obs, const Mat& act);
OldPolicy snapshot(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s);

// REINFORCE loss L(theta) = -(1/n) sum_i adv_i log pi_theta(a_i | s_i); *grad (if given) = dL/dtheta.
double reinforceLoss(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, Vec* grad = nullptr);
// Exact Hessian of reinforceLoss at theta times v.
Vec reinforceHvp(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const Vec& v);

// Surrogate L(theta) = -(1/n) sum_i exp(log pi_theta(a_i|s_i) - old.log_prob_i) adv_i; *grad = dL/dtheta.
double surrogateLoss(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old,
                     Vec* grad = nullptr);
// Mean over samples of KL(pi_theta(.|s_i) || old(.|s_i)) [nats]; *grad = its gradient.
double meanKl(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old,
              Vec* grad = nullptr);
// Exact Hessian of meanKl at theta times v (at theta = the old policy this is the Fisher product).
Vec klHvp(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old, const Vec& v);

// ---- MAML through K inner steps ----
// theta_{k+1} = theta_k - fast_lr * grad reinforceLoss(theta_k; inner[k]); returns theta_0..theta_K.
std::vector<Vec> adaptPath(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
                           double fast_lr);
// J^T g and J v for J = d theta_K / d theta along a path (J = prod_k (I - fast_lr H_k(theta_k)), each
// factor symmetric). first_order: J = I.
Vec adaptJacobianT(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
                   double fast_lr, bool first_order, const Vec& g);
Vec adaptJacobian(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
                  double fast_lr, bool first_order, const Vec& v);
// Post-adaptation surrogate as a function of the meta-parameters: L(theta_K(theta)) on `outer`
// against `old`; *grad = its meta-gradient J^T dL/dtheta_K (second order unless first_order).
double metaSurrogate(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
                     const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order,
                     Vec* grad = nullptr, double* kl = nullptr);
// Gradient of the post-adaptation mean KL with respect to the meta-parameters: J^T dKL/dtheta_K.
Vec metaKlGrad(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
               const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order);
// Hessian of the post-adaptation mean KL with respect to the meta-parameters times v, as
// J^T F J v with F = the KL Hessian at theta_K. Exact where dKL/dtheta_K = 0, i.e. at the old
// policy, which is where TRPO uses it.
Vec metaKlHvp(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
              const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order, const Vec& v);

// ---- linear feature baseline ----
// Features per sample: [obs, obs^2, t/100, (t/100)^2, (t/100)^3, 1] with t the step within its
// episode; (2 obs_dim + 4) x n.
Mat baselineFeatures(const Mat& obs, const std::vector<int>& time_step);
struct LinearBaseline {
  Vec coef;           // 2 obs_dim + 4 coefficients
  double reg = 0.0;   // ridge coefficient used by the last fit
  // Solves (X X^T + reg I) c = X y for features X (F x n) and targets y (n), starting at reg0 and
  // multiplying reg by 10 (up to 5 tries) while the solution is not finite. Throws
  // std::runtime_error if no try gives a finite solution, std::invalid_argument on size mismatch.
  void fit(const Mat& features, const Vec& returns, double reg0 = 1e-5);
  Vec predict(const Mat& features) const;
};

// ---- returns and advantages on E parallel streams of T steps (index t * E + e) ----
// done[i] = 1: the episode ended after step i (terminated or truncated). Each stream's last step
// ends its (possibly partial) episode as well: nothing is bootstrapped past the batch.
std::vector<int> episodeTimeSteps(const std::vector<uint8_t>& done, int E, int T);
Vec discountedReturns(const Vec& rewards, const std::vector<uint8_t>& done, int E, int T, double gamma);
// GAE: delta_i = r_i + gamma V_next - V_i (V_next = 0 after an episode end), A_i = delta_i + gamma
// lambda A_next (reset after an episode end).
Vec gae(const Vec& rewards, const Vec& values, const std::vector<uint8_t>& done, int E, int T, double gamma,
        double lambda);
// (x - mean) / (std + 1e-8), population std.
Vec normalizeAdvantages(const Vec& x);

// ---- TRPO pieces ----
// Solves A x = b for symmetric positive definite A given by its product, starting from 0; at most
// iters iterations, stopping early once r.r < residual_tol.
Vec conjugateGradient(const std::function<Vec(const Vec&)>& Av, const Vec& b, int iters, double residual_tol = 1e-10);

struct LineSearchResult {
  bool accepted = false;   // a step passed both checks; otherwise theta is unchanged
  int tries = 0;           // candidate steps evaluated [-]
  double fraction = 0.0;   // accepted step size as a fraction of the full step [-]
  double loss = 0.0, kl = 0.0;  // loss and KL at the accepted (or last tried) point
};
// Tries theta0 - f * step for f = 1, ratio, ratio^2, ... (max_steps tries) and accepts the first
// with loss < loss0 and kl < max_kl, where (loss, kl) = eval(candidate). *theta_out = accepted
// point, else theta0.
LineSearchResult backtrackingLineSearch(const std::function<std::pair<double, double>(const Vec&)>& eval,
                                        const Vec& theta0, const Vec& step, double loss0, double max_kl,
                                        int max_steps, double ratio, Vec* theta_out);

// A preference drawn uniformly on the m-simplex (normalised exponentials) from `u` uniforms in [0,1).
std::vector<double> uniformSimplex(int m, const std::function<double()>& uniform);

}  // namespace meta
}  // namespace pgmorl_learner
