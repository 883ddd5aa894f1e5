// GCC 12 reports false -Wmaybe-uninitialized positives inside Eigen's vectorised kernels.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "pgmorl_learner/meta_math.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pgmorl_learner {
namespace meta {

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CMapRow = Eigen::Map<const RowMat>;
using MapRow = Eigen::Map<RowMat>;
using CMapVec = Eigen::Map<const Vec>;
using MapVec = Eigen::Map<Vec>;

constexpr double kLog2Pi = 1.8378770664093454836;

// Read-only views of one parameter (or direction) vector in the actor layout.
struct Views {
  CMapRow W1, W2, W3;
  CMapVec b1, b2, b3, ls;
  Views(const pgmorl::NetShape& s, const Vec& p)
      : W1(p.data(), s.hidden, s.obs_dim),
        W2(W1.data() + W1.size() + s.hidden, s.hidden, s.hidden),
        W3(W2.data() + W2.size() + s.hidden, s.act_dim, s.hidden),
        b1(W1.data() + W1.size(), s.hidden),
        b2(W2.data() + W2.size(), s.hidden),
        b3(W3.data() + W3.size(), s.act_dim),
        ls(W3.data() + W3.size() + s.act_dim, s.act_dim) {
    if (static_cast<size_t>(p.size()) != numParams(s))
      throw std::invalid_argument("meta: parameter vector has " + std::to_string(p.size()) + " entries, the shape needs " +
                                  std::to_string(numParams(s)));
  }
};

// Writable views of a gradient vector in the same layout.
struct GradViews {
  MapRow W1, W2, W3;
  MapVec b1, b2, b3, ls;
  GradViews(const pgmorl::NetShape& s, Vec& g)
      : W1(g.data(), s.hidden, s.obs_dim),
        W2(W1.data() + W1.size() + s.hidden, s.hidden, s.hidden),
        W3(W2.data() + W2.size() + s.hidden, s.act_dim, s.hidden),
        b1(W1.data() + W1.size(), s.hidden),
        b2(W2.data() + W2.size(), s.hidden),
        b3(W3.data() + W3.size(), s.act_dim),
        ls(W3.data() + W3.size() + s.act_dim, s.act_dim) {}
};

struct Forward {
  Mat h1, h2, mean;
};

void checkBatch(const pgmorl::NetShape& s, const Mat& obs, const Mat* act) {
  if (obs.rows() != s.obs_dim)
    throw std::invalid_argument("meta: observations have " + std::to_string(obs.rows()) + " rows, obs_dim is " +
                                std::to_string(s.obs_dim));
  if (act && (act->rows() != s.act_dim || act->cols() != obs.cols()))
    throw std::invalid_argument("meta: actions are " + std::to_string(act->rows()) + " x " +
                                std::to_string(act->cols()) + ", expected " + std::to_string(s.act_dim) + " x " +
                                std::to_string(obs.cols()));
}

void forward(const pgmorl::NetShape& s, const Views& w, const Mat& x, Forward& f) {
  f.h1.noalias() = w.W1 * x;
  f.h1.colwise() += w.b1;
  f.h1 = f.h1.array().tanh().matrix();
  f.h2.noalias() = w.W2 * f.h1;
  f.h2.colwise() += w.b2;
  f.h2 = f.h2.array().tanh().matrix();
  f.mean.noalias() = w.W3 * f.h2;
  f.mean.colwise() += w.b3;
  (void)s;
}

// grad = d loss / d theta from the head's gradients gmu (act x n, d loss / d mean) and gls
// (act, d loss / d log_std).
void backward(const pgmorl::NetShape& s, const Views& w, const Mat& x, const Forward& f, const Mat& gmu,
              const Vec& gls, Vec& grad) {
  grad.setZero(static_cast<Eigen::Index>(numParams(s)));
  GradViews g(s, grad);
  g.W3.noalias() = gmu * f.h2.transpose();
  g.b3 = gmu.rowwise().sum();
  const Mat e2 = ((w.W3.transpose() * gmu).array() * (1.0 - f.h2.array().square())).matrix();
  g.W2.noalias() = e2 * f.h1.transpose();
  g.b2 = e2.rowwise().sum();
  const Mat e1 = ((w.W2.transpose() * e2).array() * (1.0 - f.h1.array().square())).matrix();
  g.W1.noalias() = e1 * x.transpose();
  g.b1 = e1.rowwise().sum();
  g.ls = gls;
}

struct RForward {
  Mat rh1, rh2, rmean;  // directional derivatives of h1, h2, mean along v
};

void rForward(const Views& w, const Views& v, const Mat& x, const Forward& f, RForward& r) {
  Mat rz1 = v.W1 * x;
  rz1.colwise() += v.b1;
  r.rh1 = (rz1.array() * (1.0 - f.h1.array().square())).matrix();
  Mat rz2 = v.W2 * f.h1 + w.W2 * r.rh1;
  rz2.colwise() += v.b2;
  r.rh2 = (rz2.array() * (1.0 - f.h2.array().square())).matrix();
  r.rmean = v.W3 * f.h2 + w.W3 * r.rh2;
  r.rmean.colwise() += v.b3;
}

// Hessian-vector product: the directional derivative along v of backward()'s gradient, given
// the head's gradients (gmu, gls) and their directional derivatives (rgmu, rgls).
void rBackward(const pgmorl::NetShape& s, const Views& w, const Views& v, const Mat& x, const Forward& f,
               const RForward& r, const Mat& gmu, const Mat& rgmu, const Vec& rgls, Vec& hv) {
  hv.setZero(static_cast<Eigen::Index>(numParams(s)));
  GradViews g(s, hv);
  g.W3.noalias() = rgmu * f.h2.transpose() + gmu * r.rh2.transpose();
  g.b3 = rgmu.rowwise().sum();
  const Mat d2 = w.W3.transpose() * gmu;
  const Mat rd2 = v.W3.transpose() * gmu + w.W3.transpose() * rgmu;
  const Mat e2 = (d2.array() * (1.0 - f.h2.array().square())).matrix();
  const Mat re2 =
      (rd2.array() * (1.0 - f.h2.array().square()) - 2.0 * f.h2.array() * r.rh2.array() * d2.array()).matrix();
  g.W2.noalias() = re2 * f.h1.transpose() + e2 * r.rh1.transpose();
  g.b2 = re2.rowwise().sum();
  const Mat d1 = w.W2.transpose() * e2;
  const Mat rd1 = v.W2.transpose() * e2 + w.W2.transpose() * re2;
  const Mat re1 =
      (rd1.array() * (1.0 - f.h1.array().square()) - 2.0 * f.h1.array() * r.rh1.array() * d1.array()).matrix();
  g.W1.noalias() = re1 * x.transpose();
  g.b1 = re1.rowwise().sum();
  g.ls = rgls;
}

Vec logProbsOf(const Mat& mean, const Vec& ls, const Mat& act) {
  const Eigen::ArrayXd inv_std = (-ls.array()).exp();
  const Mat z = ((act - mean).array().colwise() * inv_std).matrix();
  const double c = -ls.sum() - 0.5 * kLog2Pi * static_cast<double>(ls.size());
  return (-0.5 * z.array().square().colwise().sum() + c).matrix().transpose();
}

// REINFORCE head: loss, gmu, gls at (mean, ls).
double reinforceHead(const Mat& mean, const Vec& ls, const Samples& s, Mat* gmu, Vec* gls) {
  const double n = static_cast<double>(s.size());
  const Vec lp = logProbsOf(mean, ls, s.act);
  const double loss = -lp.dot(s.adv) / n;
  if (gmu) {
    const Eigen::ArrayXd inv_var = (-2.0 * ls.array()).exp();
    const Mat diff = s.act - mean;
    *gmu = (diff.array().colwise() * inv_var).matrix();
    gmu->array().rowwise() *= (-s.adv.array() / n).transpose();
    const Mat z2 = (diff.array().square().colwise() * inv_var).matrix();
    *gls = -((z2.array() - 1.0).matrix() * s.adv) / n;
  }
  return loss;
}

}  // namespace

size_t numParams(const pgmorl::NetShape& shape) { return pgmorl::GaussianActor::numParams(shape); }

Vec fromFloat(const std::vector<float>& p) {
  Vec v(static_cast<Eigen::Index>(p.size()));
  for (size_t i = 0; i < p.size(); ++i) v[static_cast<Eigen::Index>(i)] = p[i];
  return v;
}

std::vector<float> toFloat(const Vec& p) {
  std::vector<float> v(static_cast<size_t>(p.size()));
  for (Eigen::Index i = 0; i < p.size(); ++i) v[static_cast<size_t>(i)] = static_cast<float>(p[i]);
  return v;
}

Mat policyMean(const pgmorl::NetShape& shape, const Vec& theta, const Mat& obs) {
  const Views w(shape, theta);
  checkBatch(shape, obs, nullptr);
  Forward f;
  forward(shape, w, obs, f);
  return f.mean;
}

Vec logProbs(const pgmorl::NetShape& shape, const Vec& theta, const Mat& obs, const Mat& act) {
  const Views w(shape, theta);
  checkBatch(shape, obs, &act);
  Forward f;
  forward(shape, w, obs, f);
  return logProbsOf(f.mean, w.ls, act);
}

OldPolicy snapshot(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s) {
  const Views w(shape, theta);
  checkBatch(shape, s.obs, &s.act);
  Forward f;
  forward(shape, w, s.obs, f);
  OldPolicy o;
  o.log_std = w.ls;
  o.log_prob = logProbsOf(f.mean, w.ls, s.act);
  o.mean = std::move(f.mean);
  return o;
}

double reinforceLoss(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, Vec* grad) {
  const Views w(shape, theta);
  checkBatch(shape, s.obs, &s.act);
  if (s.adv.size() != s.obs.cols()) throw std::invalid_argument("meta: advantages do not match the batch size");
  Forward f;
  forward(shape, w, s.obs, f);
  if (!grad) return reinforceHead(f.mean, w.ls, s, nullptr, nullptr);
  Mat gmu;
  Vec gls;
  const double loss = reinforceHead(f.mean, w.ls, s, &gmu, &gls);
  backward(shape, w, s.obs, f, gmu, gls, *grad);
  return loss;
}

Vec reinforceHvp(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const Vec& v) {
  const Views w(shape, theta), dv(shape, v);
  checkBatch(shape, s.obs, &s.act);
  const double n = static_cast<double>(s.size());
  Forward f;
  forward(shape, w, s.obs, f);
  RForward r;
  rForward(w, dv, s.obs, f, r);
  Mat gmu;
  Vec gls;
  reinforceHead(f.mean, w.ls, s, &gmu, &gls);
  // Directional derivatives of the head's gradients (see the loss in the header):
  //   d gmu  = (adv/n) / var * d mean + 2 (adv/n) (a - mean) / var * d log_std
  //   d gls  = sum_i 2 (adv_i/n) (a - mean) / var * d mean + sum_i 2 (adv_i/n) z^2 * d log_std
  const Eigen::ArrayXd inv_var = (-2.0 * w.ls.array()).exp();
  const Eigen::ArrayXd a_n = s.adv.array() / n;  // n
  const Eigen::ArrayXXd diff_iv = (s.act - f.mean).array().colwise() * inv_var;  // (a - mean) / var
  Eigen::ArrayXXd rgmu = r.rmean.array().colwise() * inv_var + 2.0 * (diff_iv.colwise() * dv.ls.array());
  rgmu.rowwise() *= a_n.transpose();
  const Eigen::ArrayXXd z2 = (s.act - f.mean).array().square().colwise() * inv_var;
  Vec rgls = 2.0 * ((diff_iv * r.rmean.array()).matrix() * a_n.matrix());
  rgls.array() += 2.0 * (z2.matrix() * a_n.matrix()).array() * dv.ls.array();
  Vec hv;
  rBackward(shape, w, dv, s.obs, f, r, gmu, rgmu.matrix(), rgls, hv);
  return hv;
}

double surrogateLoss(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old,
                     Vec* grad) {
  const Views w(shape, theta);
  checkBatch(shape, s.obs, &s.act);
  if (old.log_prob.size() != s.obs.cols() || s.adv.size() != s.obs.cols())
    throw std::invalid_argument("meta: old policy or advantages do not match the batch size");
  const double n = static_cast<double>(s.size());
  Forward f;
  forward(shape, w, s.obs, f);
  const Vec lp = logProbsOf(f.mean, w.ls, s.act);
  const Eigen::ArrayXd ratio = (lp - old.log_prob).array().exp();
  const double loss = -(ratio * s.adv.array()).sum() / n;
  if (grad) {
    const Eigen::ArrayXd coef = ratio * s.adv.array() / n;  // d loss / d log pi_i = -coef_i
    const Eigen::ArrayXd inv_var = (-2.0 * w.ls.array()).exp();
    const Mat diff = s.act - f.mean;
    Mat gmu = (diff.array().colwise() * inv_var).matrix();
    gmu.array().rowwise() *= -coef.transpose();
    const Mat z2 = (diff.array().square().colwise() * inv_var).matrix();
    const Vec gls = -((z2.array() - 1.0).matrix() * coef.matrix());
    backward(shape, w, s.obs, f, gmu, gls, *grad);
  }
  return loss;
}

double meanKl(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old, Vec* grad) {
  const Views w(shape, theta);
  checkBatch(shape, s.obs, nullptr);
  if (old.mean.cols() != s.obs.cols() || old.mean.rows() != shape.act_dim || old.log_std.size() != shape.act_dim)
    throw std::invalid_argument("meta: old policy does not match the batch");
  const double n = static_cast<double>(s.size());
  Forward f;
  forward(shape, w, s.obs, f);
  // KL(new || old) per dimension: lso - ls + (var + (mean - mo)^2) / (2 var_o) - 1/2
  const Eigen::ArrayXd inv_var_o = (-2.0 * old.log_std.array()).exp();
  const Eigen::ArrayXd var_ratio = (2.0 * w.ls.array()).exp() * inv_var_o;
  const Mat diff = f.mean - old.mean;
  const double per_sample_const = (old.log_std.array() - w.ls.array() + 0.5 * var_ratio - 0.5).sum();
  const double kl = per_sample_const + 0.5 * (diff.array().square().colwise() * inv_var_o).sum() / n;
  if (grad) {
    const Mat gmu = ((diff.array().colwise() * inv_var_o) / n).matrix();
    const Vec gls = (var_ratio - 1.0).matrix();
    backward(shape, w, s.obs, f, gmu, gls, *grad);
  }
  return kl;
}

Vec klHvp(const pgmorl::NetShape& shape, const Vec& theta, const Samples& s, const OldPolicy& old, const Vec& v) {
  const Views w(shape, theta), dv(shape, v);
  checkBatch(shape, s.obs, nullptr);
  if (old.mean.cols() != s.obs.cols() || old.mean.rows() != shape.act_dim || old.log_std.size() != shape.act_dim)
    throw std::invalid_argument("meta: old policy does not match the batch");
  const double n = static_cast<double>(s.size());
  Forward f;
  forward(shape, w, s.obs, f);
  RForward r;
  rForward(w, dv, s.obs, f, r);
  const Eigen::ArrayXd inv_var_o = (-2.0 * old.log_std.array()).exp();
  const Eigen::ArrayXd var_ratio = (2.0 * w.ls.array()).exp() * inv_var_o;
  const Mat gmu = (((f.mean - old.mean).array().colwise() * inv_var_o) / n).matrix();
  const Mat rgmu = ((r.rmean.array().colwise() * inv_var_o) / n).matrix();
  const Vec rgls = (2.0 * var_ratio * dv.ls.array()).matrix();
  Vec hv;
  rBackward(shape, w, dv, s.obs, f, r, gmu, rgmu, rgls, hv);
  return hv;
}

// ---------------- MAML ----------------

std::vector<Vec> adaptPath(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
                           double fast_lr) {
  std::vector<Vec> path;
  path.reserve(inner.size() + 1);
  path.push_back(theta);
  Vec g;
  for (const Samples& s : inner) {
    reinforceLoss(shape, path.back(), s, &g);
    path.push_back(path.back() - fast_lr * g);
  }
  return path;
}

Vec adaptJacobianT(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
                   double fast_lr, bool first_order, const Vec& g) {
  if (path.size() != inner.size() + 1) throw std::invalid_argument("meta: adaptation path and batches disagree");
  Vec out = g;
  if (first_order) return out;
  for (size_t k = inner.size(); k-- > 0;) out -= fast_lr * reinforceHvp(shape, path[k], inner[k], out);
  return out;
}

Vec adaptJacobian(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
                  double fast_lr, bool first_order, const Vec& v) {
  if (path.size() != inner.size() + 1) throw std::invalid_argument("meta: adaptation path and batches disagree");
  Vec out = v;
  if (first_order) return out;
  for (size_t k = 0; k < inner.size(); ++k) out -= fast_lr * reinforceHvp(shape, path[k], inner[k], out);
  return out;
}

double metaSurrogate(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
                     const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order, Vec* grad,
                     double* kl) {
  const std::vector<Vec> path = adaptPath(shape, theta, inner, fast_lr);
  Vec g;
  const double loss = surrogateLoss(shape, path.back(), outer, old, grad ? &g : nullptr);
  if (grad) *grad = adaptJacobianT(shape, path, inner, fast_lr, first_order, g);
  if (kl) *kl = meanKl(shape, path.back(), outer, old);
  return loss;
}

Vec metaKlGrad(const pgmorl::NetShape& shape, const Vec& theta, const std::vector<Samples>& inner,
               const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order) {
  const std::vector<Vec> path = adaptPath(shape, theta, inner, fast_lr);
  Vec g;
  meanKl(shape, path.back(), outer, old, &g);
  return adaptJacobianT(shape, path, inner, fast_lr, first_order, g);
}

Vec metaKlHvp(const pgmorl::NetShape& shape, const std::vector<Vec>& path, const std::vector<Samples>& inner,
              const Samples& outer, const OldPolicy& old, double fast_lr, bool first_order, const Vec& v) {
  const Vec jv = adaptJacobian(shape, path, inner, fast_lr, first_order, v);
  const Vec fjv = klHvp(shape, path.back(), outer, old, jv);
  return adaptJacobianT(shape, path, inner, fast_lr, first_order, fjv);
}

// ---------------- baseline ----------------

Mat baselineFeatures(const Mat& obs, const std::vector<int>& time_step) {
  const Eigen::Index d = obs.rows(), n = obs.cols();
  if (static_cast<Eigen::Index>(time_step.size()) != n)
    throw std::invalid_argument("baselineFeatures: " + std::to_string(time_step.size()) + " time steps for " +
                                std::to_string(n) + " samples");
  Mat x(2 * d + 4, n);
  x.topRows(d) = obs;
  x.middleRows(d, d) = obs.array().square().matrix();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = time_step[static_cast<size_t>(i)] / 100.0;
    x(2 * d, i) = t;
    x(2 * d + 1, i) = t * t;
    x(2 * d + 2, i) = t * t * t;
    x(2 * d + 3, i) = 1.0;
  }
  return x;
}

void LinearBaseline::fit(const Mat& features, const Vec& returns, double reg0) {
  if (features.cols() != returns.size())
    throw std::invalid_argument("LinearBaseline::fit: " + std::to_string(features.cols()) + " feature columns, " +
                                std::to_string(returns.size()) + " returns");
  const Mat xxt = features * features.transpose();
  const Vec xy = features * returns;
  const Mat eye = Mat::Identity(xxt.rows(), xxt.cols());
  double r = reg0;
  for (int attempt = 0; attempt < 5; ++attempt, r *= 10.0) {
    const Vec c = (xxt + r * eye).colPivHouseholderQr().solve(xy);
    if (c.allFinite()) {
      coef = c;
      reg = r;
      return;
    }
  }
  throw std::runtime_error("LinearBaseline::fit: no finite solution of the normal equations up to ridge " +
                           std::to_string(r / 10.0));
}

Vec LinearBaseline::predict(const Mat& features) const {
  if (features.rows() != coef.size())
    throw std::invalid_argument("LinearBaseline::predict: " + std::to_string(features.rows()) +
                                " features, the fit has " + std::to_string(coef.size()));
  return features.transpose() * coef;
}

// ---------------- returns / GAE ----------------

namespace {
void checkStreams(const char* where, size_t n_done, Eigen::Index n_values, int E, int T) {
  const size_t n = static_cast<size_t>(E) * static_cast<size_t>(T);
  if (E < 1 || T < 1 || n_done != n || static_cast<size_t>(n_values) != n)
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(n_done) + " flags and " +
                                std::to_string(n_values) + " values do not fit " + std::to_string(E) + " streams x " +
                                std::to_string(T) + " steps");
}
}  // namespace

std::vector<int> episodeTimeSteps(const std::vector<uint8_t>& done, int E, int T) {
  checkStreams("episodeTimeSteps", done.size(), static_cast<Eigen::Index>(done.size()), E, T);
  std::vector<int> t_of(done.size());
  for (int e = 0; e < E; ++e) {
    int t_ep = 0;
    for (int t = 0; t < T; ++t) {
      const size_t i = static_cast<size_t>(t) * E + e;
      t_of[i] = t_ep;
      t_ep = done[i] ? 0 : t_ep + 1;
    }
  }
  return t_of;
}

Vec discountedReturns(const Vec& rewards, const std::vector<uint8_t>& done, int E, int T, double gamma) {
  checkStreams("discountedReturns", done.size(), rewards.size(), E, T);
  Vec ret(rewards.size());
  for (int e = 0; e < E; ++e) {
    double next = 0.0;
    for (int t = T - 1; t >= 0; --t) {
      const size_t i = static_cast<size_t>(t) * E + e;
      if (done[i]) next = 0.0;
      next = rewards[static_cast<Eigen::Index>(i)] + gamma * next;
      ret[static_cast<Eigen::Index>(i)] = next;
    }
  }
  return ret;
}

Vec gae(const Vec& rewards, const Vec& values, const std::vector<uint8_t>& done, int E, int T, double gamma,
        double lambda) {
  checkStreams("gae", done.size(), rewards.size(), E, T);
  if (values.size() != rewards.size()) throw std::invalid_argument("gae: values and rewards differ in size");
  Vec adv(rewards.size());
  for (int e = 0; e < E; ++e) {
    double next_value = 0.0, next_adv = 0.0;
    for (int t = T - 1; t >= 0; --t) {
      const Eigen::Index i = static_cast<Eigen::Index>(static_cast<size_t>(t) * E + e);
      if (done[static_cast<size_t>(i)]) next_value = next_adv = 0.0;
      const double delta = rewards[i] + gamma * next_value - values[i];
      next_adv = delta + gamma * lambda * next_adv;
      adv[i] = next_adv;
      next_value = values[i];
    }
  }
  return adv;
}

Vec normalizeAdvantages(const Vec& x) {
  if (x.size() == 0) return x;
  const double mean = x.mean();
  const double stdev = std::sqrt((x.array() - mean).square().mean());
  return ((x.array() - mean) / (stdev + 1e-8)).matrix();
}

// ---------------- TRPO ----------------

Vec conjugateGradient(const std::function<Vec(const Vec&)>& Av, const Vec& b, int iters, double residual_tol) {
  Vec x = Vec::Zero(b.size()), r = b, p = b;
  double rr = r.dot(r);
  for (int k = 0; k < iters && rr >= residual_tol; ++k) {
    const Vec z = Av(p);
    const double alpha = rr / p.dot(z);
    x += alpha * p;
    r -= alpha * z;
    const double rr_new = r.dot(r);
    p = r + (rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

LineSearchResult backtrackingLineSearch(const std::function<std::pair<double, double>(const Vec&)>& eval,
                                        const Vec& theta0, const Vec& step, double loss0, double max_kl,
                                        int max_steps, double ratio, Vec* theta_out) {
  LineSearchResult res;
  double f = 1.0;
  for (int k = 0; k < max_steps; ++k, f *= ratio) {
    const Vec cand = theta0 - f * step;
    const std::pair<double, double> lk = eval(cand);
    ++res.tries;
    res.loss = lk.first;
    res.kl = lk.second;
    if (lk.first - loss0 < 0.0 && lk.second < max_kl) {
      res.accepted = true;
      res.fraction = f;
      if (theta_out) *theta_out = cand;
      return res;
    }
  }
  if (theta_out) *theta_out = theta0;
  return res;
}

std::vector<double> uniformSimplex(int m, const std::function<double()>& uniform) {
  if (m < 1) throw std::invalid_argument("uniformSimplex: m must be >= 1, got " + std::to_string(m));
  std::vector<double> w(static_cast<size_t>(m));
  double sum = 0.0;
  for (double& x : w) {
    x = -std::log1p(-uniform());  // Exp(1); 1 - u is in (0, 1]
    sum += x;
  }
  if (!(sum > 0.0)) {  // every draw was exactly 0: fall back to the centre
    for (double& x : w) x = 1.0 / m;
    return w;
  }
  for (double& x : w) x /= sum;
  return w;
}

}  // namespace meta
}  // namespace pgmorl_learner
