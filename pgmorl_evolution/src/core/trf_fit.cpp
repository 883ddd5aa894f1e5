// Single-start trust-region-reflective fit of the hyperbolic prediction model (Branch, Coleman
// and Li 1999, the bounded least-squares method behind scipy's least_squares(method='trf')), with
// the soft-l1 robust loss handled by rescaling residuals and Jacobian (Triggs et al.'s
// first-order correction, as in the same solver). The point of this solver is not the best fit
// (fitHyperbolic's multi-start search finds lower minima) but the SAME local minimum the PGMORL
// authors' selection used: their fit is one trf solve from (1, 1, 1, 1), and where the cost has
// several basins its predictions, and so the tasks it selects, follow that basin. Written from the
// algorithm's description: Coleman-Li scaling, the exact trust-region subproblem by SVD and
// Moré's iteration on the Levenberg-Marquardt parameter, and a choice between the reflected step,
// the step shortened to stay strictly inside, and the scaled gradient step.
//
// Two choices make the arithmetic the authors' and not only the algorithm:
// - The model and its derivatives are evaluated in their form, (e^z - 1) / (e^z + 1) and
//   2 e^z / (e^z + 1)^2 with z = a (x - b), not through tanh. Where z is large (a steep tanh far
//   from its centre) tanh saturates to exactly 1 and the a and b derivatives become exactly 0,
//   while the exponential form leaves them tiny but non-zero. Coleman-Li scaling turns a tiny
//   non-zero gradient component into a step to that bound, so the two forms take different steps
//   from the same point.
// - The subproblem's SVD is LAPACK's dgesdd with the optimal workspace, the routine and the call
//   scipy.linalg.svd makes (Debian's scipy links the same liblapack). In the same degenerate
//   steps the singular vectors of the tiny singular values carry rounding of the size of the
//   values themselves, so another SVD (Eigen's Jacobi) rounds them differently and steps
//   elsewhere.
// docs/RESULTS.md ("The fit's arithmetic") has the measurements.
// GCC 12 reports maybe-uninitialized lanes inside the AVX-512 intrinsics that Eigen's small matrix
// products inline at -march=native; they are the intrinsics' masked-off lanes, not a defect here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl_evolution/prediction.h"

extern "C" void dgesdd_(const char* jobz, const int* m, const int* n, double* a, const int* lda, double* s, double* u,
                        const int* ldu, double* vt, const int* ldvt, double* work, const int* lwork, int* iwork,
                        int* info);

namespace pgmorl_evolution {

namespace {

using Vec = Eigen::Matrix<double, 4, 1>;
using Mat = Eigen::MatrixXd;
constexpr int kN = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Problem {
  const std::vector<double>* xs;
  const std::vector<double>* ys;
  const std::vector<double>* ss;
  double C;  // soft-l1 scale
  int m() const { return static_cast<int>(xs->size()); }

  Eigen::VectorXd residuals(const Vec& p) const {
    Eigen::VectorXd f(m());
    for (int i = 0; i < m(); ++i) {
      const double e = std::exp(p[1] * ((*xs)[i] - p[2]));
      f[i] = (*ss)[i] * (p[0] * (e - 1.0) / (e + 1.0) + p[3] - (*ys)[i]);
    }
    return f;
  }
  Mat jacobian(const Vec& p) const {
    Mat J(m(), kN);
    for (int i = 0; i < m(); ++i) {
      const double u = (*xs)[i] - p[2], e = std::exp(p[1] * u), s = (*ss)[i];
      const double dt = 2.0 * e / ((e + 1.0) * (e + 1.0));  // d/dz of (e^z - 1) / (e^z + 1)
      J(i, 0) = s * (e - 1.0) / (e + 1.0);
      J(i, 1) = s * p[0] * u * dt;
      J(i, 2) = -s * p[0] * p[1] * dt;
      J(i, 3) = s;
    }
    return J;
  }
  // 0.5 sum rho(f_i^2) with rho(z) = 2 C^2 (sqrt(1 + z / C^2) - 1)
  double cost(const Eigen::VectorXd& f) const {
    double c = 0.0;
    for (int i = 0; i < f.size(); ++i) c += std::sqrt(1.0 + (f[i] / C) * (f[i] / C)) - 1.0;
    return C * C * c;
  }
  // Rescales J and f in place so that the Gauss-Newton model of the scaled problem has the robust
  // cost's gradient and a positive-definite curvature approximation.
  void robustScale(Mat& J, Eigen::VectorXd& f) const {
    for (int i = 0; i < f.size(); ++i) {
      const double t = 1.0 + (f[i] / C) * (f[i] / C);
      const double rho1 = 1.0 / std::sqrt(t), rho2 = -0.5 / (t * std::sqrt(t)) / (C * C);
      double js = rho1 + 2.0 * rho2 * f[i] * f[i];
      if (js < kEps) js = kEps;
      js = std::sqrt(js);
      f[i] *= rho1 / js;
      J.row(i) *= js;
    }
  }
};

// Coleman-Li scaling: distance to the bound the negative gradient points at (1 where unbounded
// in that direction), and its derivative sign.
void clScaling(const Vec& x, const Vec& g, const Vec& lb, const Vec& ub, Vec& v, Vec& dv) {
  for (int k = 0; k < kN; ++k) {
    v[k] = 1.0;
    dv[k] = 0.0;
    if (g[k] < 0.0 && std::isfinite(ub[k])) {
      v[k] = ub[k] - x[k];
      dv[k] = -1.0;
    } else if (g[k] > 0.0 && std::isfinite(lb[k])) {
      v[k] = x[k] - lb[k];
      dv[k] = 1.0;
    }
  }
}

// Moves points on or outside a bound strictly inside: by rstep relative (rstep > 0) or to the next
// representable number (rstep = 0).
Vec strictlyFeasible(const Vec& x, const Vec& lb, const Vec& ub, double rstep) {
  Vec out = x;
  for (int k = 0; k < kN; ++k) {
    int active = 0;
    if (rstep == 0.0) {
      if (x[k] <= lb[k]) active = -1;
      if (x[k] >= ub[k]) active = 1;
    } else {
      const double ld = x[k] - lb[k], ud = ub[k] - x[k];
      if (ld <= std::min(ud, rstep * std::max(1.0, std::fabs(lb[k])))) active = -1;
      if (ud <= std::min(ld, rstep * std::max(1.0, std::fabs(ub[k])))) active = 1;
    }
    if (active == -1)
      out[k] = rstep == 0.0 ? std::nextafter(lb[k], ub[k]) : lb[k] + rstep * std::max(1.0, std::fabs(lb[k]));
    if (active == 1)
      out[k] = rstep == 0.0 ? std::nextafter(ub[k], lb[k]) : ub[k] - rstep * std::max(1.0, std::fabs(ub[k]));
    if (out[k] < lb[k] || out[k] > ub[k]) out[k] = 0.5 * (lb[k] + ub[k]);
  }
  return out;
}

// Largest t >= 0 with x + t s inside the box, and which components hit (sign of s there).
double stepToBound(const Vec& x, const Vec& s, const Vec& lb, const Vec& ub, Vec* hits) {
  Vec steps = Vec::Constant(kInf);
  for (int k = 0; k < kN; ++k)
    if (s[k] != 0.0) steps[k] = std::max((lb[k] - x[k]) / s[k], (ub[k] - x[k]) / s[k]);
  const double t = steps.minCoeff();
  if (hits)
    for (int k = 0; k < kN; ++k) (*hits)[k] = steps[k] == t ? (s[k] > 0 ? 1.0 : (s[k] < 0 ? -1.0 : 0.0)) : 0.0;
  return t;
}

// 0.5 |J s|^2 + 0.5 s' diag(h) s + g' s
double quadratic(const Mat& J, const Vec& g, const Vec& s, const Vec& diag) {
  const Eigen::VectorXd Js = J * s;
  return 0.5 * (Js.squaredNorm() + s.cwiseProduct(diag).dot(s)) + g.dot(s);
}

// Coefficients of the 1-D model along s from s0: a t^2 + b t + c.
void quadratic1d(const Mat& J, const Vec& g, const Vec& s, const Vec& diag, const Vec* s0, double& a, double& b,
                 double& c) {
  const Eigen::VectorXd v = J * s;
  a = 0.5 * (v.squaredNorm() + s.cwiseProduct(diag).dot(s));
  b = g.dot(s);
  c = 0.0;
  if (s0) {
    const Eigen::VectorXd u = J * (*s0);
    b += u.dot(v) + s0->cwiseProduct(diag).dot(s);
    c = 0.5 * u.squaredNorm() + g.dot(*s0) + 0.5 * s0->cwiseProduct(diag).dot(*s0);
  }
}

// Minimiser of a t^2 + b t + c over [lo, hi] (end points and the interior extremum compared).
double minimize1d(double a, double b, double c, double lo, double hi, double& value) {
  double ts[3] = {lo, hi, 0.0};
  int n = 2;
  if (a != 0.0) {
    const double e = -0.5 * b / a;
    if (lo < e && e < hi) ts[n++] = e;
  }
  int best = 0;
  double bv = kInf;
  for (int i = 0; i < n; ++i) {
    const double y = ts[i] * (a * ts[i] + b) + c;
    if (i == 0 || y < bv) {
      bv = y;
      best = i;
    }
  }
  value = bv;
  return ts[best];
}

// Thin SVD A = U diag(s) V' of the (rows) x 4 augmented matrix by LAPACK's dgesdd (jobz 'S', the
// workspace size from its own query), as scipy.linalg.svd computes it. The workspace depends only
// on the shape, so it is queried once per fit.
class ThinSvd {
 public:
  explicit ThinSvd(int rows) : M_(rows), U_(rows, kN), VT_(kN, kN) {
    double query = 0.0;
    int lwork = -1, info = 0;
    Mat probe(M_, kN);
    call(probe, &query, lwork, info);
    ok_ = info == 0;
    work_.resize(static_cast<std::size_t>(std::max(1, static_cast<int>(query))));
  }
  // Decomposes A, which dgesdd overwrites (Eigen's column-major storage is LAPACK's). False if
  // LAPACK fails.
  bool compute(Mat& A, Vec& s, Mat& V) {
    int info = 0;
    if (ok_) call(A, work_.data(), static_cast<int>(work_.size()), info, s.data());
    if (!ok_ || info != 0) return false;
    V = VT_.transpose();
    return true;
  }
  const Mat& U() const { return U_; }

 private:
  void call(Mat& A, double* work, int lwork, int& info, double* s = nullptr) {
    const char jobz = 'S';
    const int N = kN, lda = M_, ldu = M_, ldvt = kN;
    double s_query[kN];
    dgesdd_(&jobz, &M_, &N, A.data(), &lda, s ? s : s_query, U_.data(), &ldu, VT_.data(), &ldvt, work, &lwork,
            iwork_, &info);
  }
  int M_;
  Mat U_, VT_;
  std::vector<double> work_;
  int iwork_[8 * kN];
  bool ok_ = false;
};

// Step of length <= Delta minimising |J p + f|^2 from the SVD of the augmented matrix (Moré's
// iteration on the Levenberg-Marquardt parameter alpha, started from the previous alpha).
Vec trustRegionStep(int m_residuals, const Eigen::VectorXd& uf, const Vec& s, const Mat& V, double Delta,
                    double& alpha) {
  const Vec suf = s.cwiseProduct(uf.head<kN>());
  bool full_rank = false;
  if (m_residuals >= kN) full_rank = s[kN - 1] > kEps * m_residuals * s[0];
  if (full_rank) {
    const Vec p = -V * uf.head<kN>().cwiseQuotient(s);
    if (p.norm() <= Delta) {
      alpha = 0.0;
      return p;
    }
  }
  auto phi = [&](double al, double& dphi) {
    const Vec denom = s.cwiseProduct(s).array() + al;
    const double pn = suf.cwiseQuotient(denom).norm();
    dphi = -(suf.array().square() / denom.array().cube()).sum() / pn;
    return pn - Delta;
  };
  double upper = suf.norm() / Delta, lower = 0.0;
  if (full_rank) {
    double d0;
    const double p0 = phi(0.0, d0);
    lower = -p0 / d0;
  }
  if (!full_rank && alpha == 0.0) alpha = std::max(0.001 * upper, std::sqrt(lower * upper));
  for (int it = 0; it < 10; ++it) {
    if (alpha < lower || alpha > upper) alpha = std::max(0.001 * upper, std::sqrt(lower * upper));
    double dphi;
    const double ph = phi(alpha, dphi);
    if (ph < 0.0) upper = alpha;
    const double ratio = ph / dphi;
    lower = std::max(lower, alpha - ratio);
    alpha -= (ph + Delta) * ratio / Delta;
    if (std::fabs(ph) < 0.01 * Delta) break;
  }
  const Vec denom = s.cwiseProduct(s).array() + alpha;
  Vec p = -V * suf.cwiseQuotient(denom);
  p *= Delta / p.norm();
  return p;
}

}  // namespace

FitResult fitHyperbolicTrf(const std::vector<double>& xs, const std::vector<double>& ys,
                           const std::vector<double>& ss, double f_scale) {
  checkFitInput(xs, ys, ss, f_scale, "fitHyperbolicTrf");
  FitResult res;
  if (xs.empty()) {
    res.message = "no samples";
    return res;
  }
  const Problem prob{&xs, &ys, &ss, f_scale};
  const int m = prob.m();
  const FitBounds fb = referenceBounds(ys);
  Vec lb, ub;
  for (int k = 0; k < kN; ++k) lb[k] = fb.lo[k], ub[k] = fb.hi[k];
  const double ftol = 1e-8, xtol = 1e-8, gtol = 1e-8;
  const int max_nfev = 100 * kN;

  Vec x = strictlyFeasible(Vec::Ones(), lb, ub, 1e-10);
  Eigen::VectorXd f = prob.residuals(x);
  int nfev = 1;
  Mat J = prob.jacobian(x);
  double cost = prob.cost(f);
  prob.robustScale(J, f);
  Vec g = J.transpose() * f;
  Vec v, dv;
  clScaling(x, g, lb, ub, v, dv);
  double Delta = x.cwiseQuotient(v.cwiseSqrt()).norm();
  if (Delta == 0.0) Delta = 1.0;
  double alpha = 0.0;
  int status = 0;  // 0 running, 1 gtol, 2 ftol, 3 xtol, 4 ftol+xtol, -1 evaluation limit, -2 SVD failed
  std::string why;
  Eigen::VectorXd f_aug = Eigen::VectorXd::Zero(m + kN);
  Mat J_aug(m + kN, kN);
  ThinSvd svd(m + kN);
  while (true) {
    clScaling(x, g, lb, ub, v, dv);
    const double g_norm = g.cwiseProduct(v).cwiseAbs().maxCoeff();
    if (g_norm < gtol) status = 1;
    if (status != 0) break;
    if (nfev >= max_nfev) {
      status = -1;
      break;
    }
    const Vec d = v.cwiseSqrt();
    const Vec diag_h = g.cwiseProduct(dv);
    const Vec g_h = d.cwiseProduct(g);
    f_aug.head(m) = f;
    J_aug.topRows(m) = J * d.asDiagonal();
    J_aug.bottomRows(kN) = diag_h.cwiseSqrt().asDiagonal();
    const Mat J_h = J_aug.topRows(m);
    Vec sv;
    Mat V;
    if (!svd.compute(J_aug, sv, V)) {  // J_aug is rebuilt before its next use
      status = -2;
      break;
    }
    const Eigen::VectorXd uf = svd.U().transpose() * f_aug;
    const double theta = std::max(0.995, 1.0 - g_norm);
    double actual = -1.0;
    Vec x_new = x;
    Eigen::VectorXd f_new;
    double cost_new = cost;
    while (actual <= 0.0 && nfev < max_nfev) {
      Vec p_h = trustRegionStep(m, uf, sv, V, Delta, alpha);
      Vec p = d.cwiseProduct(p_h);
      // choose among the reflected, the shortened and the scaled-gradient step
      Vec step, step_h;
      double predicted;
      if (((x + p).array() >= lb.array()).all() && ((x + p).array() <= ub.array()).all()) {
        step = p, step_h = p_h, predicted = -quadratic(J_h, g_h, p_h, diag_h);
      } else {
        Vec hits;
        const double p_stride = stepToBound(x, p, lb, ub, &hits);
        Vec r_h = p_h;
        for (int k = 0; k < kN; ++k)
          if (hits[k] != 0.0) r_h[k] = -r_h[k];
        Vec r = d.cwiseProduct(r_h);
        p *= p_stride;
        p_h *= p_stride;
        const Vec x_on = x + p;
        // where p_h + t r_h leaves the trust region
        double to_tr;
        {
          const double a = r_h.dot(r_h), b = p_h.dot(r_h), c = p_h.dot(p_h) - Delta * Delta;
          const double disc = std::sqrt(std::max(0.0, b * b - a * c));
          const double q = -(b + std::copysign(disc, b));
          const double t1 = q / a, t2 = c / q;
          to_tr = std::max(t1, t2);
        }
        const double to_bound = stepToBound(x_on, r, lb, ub, nullptr);
        double r_stride = std::min(to_bound, to_tr), r_lo, r_hi;
        if (r_stride > 0.0) {
          r_lo = (1.0 - theta) * p_stride / r_stride;
          r_hi = r_stride == to_bound ? theta * to_bound : to_tr;
        } else {
          r_lo = 0.0, r_hi = -1.0;
        }
        double r_value = kInf;
        if (r_lo <= r_hi) {
          double a, b, c;
          quadratic1d(J_h, g_h, r_h, diag_h, &p_h, a, b, c);
          r_stride = minimize1d(a, b, c, r_lo, r_hi, r_value);
          r_h = r_h * r_stride + p_h;
          r = r_h.cwiseProduct(d);
        }
        p *= theta;
        p_h *= theta;
        const double p_value = quadratic(J_h, g_h, p_h, diag_h);
        Vec ag_h = -g_h;
        Vec ag = d.cwiseProduct(ag_h);
        const double tr2 = Delta / ag_h.norm();
        const double tb2 = stepToBound(x, ag, lb, ub, nullptr);
        double ag_stride = tb2 < tr2 ? theta * tb2 : tr2;
        double a, b, c0;
        quadratic1d(J_h, g_h, ag_h, diag_h, nullptr, a, b, c0);
        double ag_value;
        ag_stride = minimize1d(a, b, 0.0, 0.0, ag_stride, ag_value);
        ag_h *= ag_stride;
        ag *= ag_stride;
        if (p_value < r_value && p_value < ag_value) {
          step = p, step_h = p_h, predicted = -p_value;
        } else if (r_value < p_value && r_value < ag_value) {
          step = r, step_h = r_h, predicted = -r_value;
        } else {
          step = ag, step_h = ag_h, predicted = -ag_value;
        }
      }
      x_new = strictlyFeasible(x + step, lb, ub, 0.0);
      f_new = prob.residuals(x_new);
      ++nfev;
      const double step_h_norm = step_h.norm();
      if (!f_new.allFinite()) {
        Delta = 0.25 * step_h_norm;
        continue;
      }
      cost_new = prob.cost(f_new);
      actual = cost - cost_new;
      // trust-region radius update
      double ratio;
      if (predicted > 0.0) ratio = actual / predicted;
      else if (predicted == 0.0 && actual == 0.0) ratio = 1.0;
      else ratio = 0.0;
      double Delta_new = Delta;
      if (ratio < 0.25) Delta_new = 0.25 * step_h_norm;
      else if (ratio > 0.75 && step_h_norm > 0.95 * Delta) Delta_new = 2.0 * Delta;
      const double step_norm = step.norm();
      const bool f_ok = actual < ftol * cost && ratio > 0.25;
      const bool x_ok = step_norm < xtol * (xtol + x.norm());
      if (f_ok || x_ok) {
        status = f_ok && x_ok ? 4 : (f_ok ? 2 : 3);
        break;
      }
      alpha *= Delta / Delta_new;
      Delta = Delta_new;
    }
    if (actual > 0.0) {
      x = x_new;
      f = f_new;
      cost = cost_new;
      J = prob.jacobian(x);
      prob.robustScale(J, f);
      g = J.transpose() * f;
    }
    if (status == 0 && nfev >= max_nfev) {
      status = -1;
      break;
    }
  }
  static const char* kWhy[] = {"LAPACK dgesdd failed", "evaluation limit", "",
                               "gradient tolerance",   "cost tolerance",   "step tolerance",
                               "cost and step tolerances"};
  res.params = {x[0], x[1], x[2], x[3]};
  res.cost = softL1Cost(res.params, xs, ys, ss, f_scale);
  res.evaluations = nfev;
  // the reference uses the end point whatever the stop reason, so the evaluation limit counts too
  res.ok = std::isfinite(res.cost) && status != 0 && status != -2;
  res.message = std::string("trf: ") + kWhy[status + 2] + " after " + std::to_string(nfev) + " evaluations";
  return res;
}

}  // namespace pgmorl_evolution
