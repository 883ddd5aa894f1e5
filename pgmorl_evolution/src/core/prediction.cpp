// Prediction model fit with NLopt.
#include "pgmorl_evolution/prediction.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pgmorl_evolution {

double HyperbolicParams::operator()(double x) const { return A * std::tanh(a * (x - b) / 2.0) + c; }

FitBounds referenceBounds(const std::vector<double>& ys) {
  FitBounds b;
  if (!ys.empty()) {
    const auto mm = std::minmax_element(ys.begin(), ys.end());
    b.hi[0] = std::clamp(*mm.second - *mm.first, 1.0, 500.0);
  }
  return b;
}

bool sameFitMinimum(const FitResult& fit, double other_cost, const HyperbolicParams& other,
                    const std::vector<double>& ys) {
  const FitBounds bd = referenceBounds(ys);
  const double q[4] = {fit.params.A, fit.params.a, fit.params.b, fit.params.c};
  const double o[4] = {other.A, other.a, other.b, other.c};
  bool close = std::fabs(fit.cost - other_cost) <= 1e-4 * (1 + other_cost);
  for (int k = 0; k < 4; ++k) close = close && std::fabs(q[k] - o[k]) <= 1e-3 * (bd.hi[k] - bd.lo[k]);
  return close;
}

double softL1Cost(const HyperbolicParams& p, const std::vector<double>& xs,
                  const std::vector<double>& ys, const std::vector<double>& ss, double f_scale,
                  double* grad) {
  const double c2 = f_scale * f_scale;
  double cost = 0.0;
  if (grad) std::fill(grad, grad + 4, 0.0);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double u = p.a * (xs[i] - p.b) / 2.0;
    const double t = std::tanh(u);
    const double r = ss[i] * (p.A * t + p.c - ys[i]);
    const double z = r * r / c2;
    const double root = std::sqrt(1.0 + z);
    cost += c2 * (root - 1.0);
    if (grad) {
      // d cost / d r = r / sqrt(1 + z); d r / d theta = s * d f / d theta
      const double g = r / root * ss[i];
      const double sech2 = 1.0 - t * t;
      grad[0] += g * t;
      grad[1] += g * p.A * sech2 * (xs[i] - p.b) / 2.0;
      grad[2] += g * -p.A * sech2 * p.a / 2.0;
      grad[3] += g;
    }
  }
  return cost;
}

namespace {

struct FitData {
  const std::vector<double>* xs;
  const std::vector<double>* ys;
  const std::vector<double>* ss;
  double f_scale;
  int evaluations = 0;
};

double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* d = static_cast<FitData*>(data);
  ++d->evaluations;
  const HyperbolicParams p{x[0], x[1], x[2], x[3]};
  return softL1Cost(p, *d->xs, *d->ys, *d->ss, d->f_scale, grad.empty() ? nullptr : grad.data());
}

}  // namespace

void checkFitInput(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& ss,
                   double f_scale, const char* who) {
  if (xs.size() != ys.size() || xs.size() != ss.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(xs.size()) + " x, " +
                                std::to_string(ys.size()) + " y and " + std::to_string(ss.size()) +
                                " importance values");
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]) || !std::isfinite(ss[i]))
      throw std::invalid_argument(std::string(who) + ": sample " + std::to_string(i) + " is not finite");
  if (!(f_scale > 0.0)) throw std::invalid_argument(std::string(who) + ": f_scale must be > 0");
}

FitResult fitHyperbolic(const std::vector<double>& xs, const std::vector<double>& ys,
                        const std::vector<double>& ss, double f_scale) {
  checkFitInput(xs, ys, ss, f_scale, "fitHyperbolic");
  FitResult res;
  if (xs.empty()) {
    res.message = "no samples";
    return res;
  }
  const FitBounds bounds = referenceBounds(ys);
  std::vector<double> lo(bounds.lo, bounds.lo + 4), hi(bounds.hi, bounds.hi + 4);
  std::vector<double> x = {1.0, 1.0, 1.0, 1.0};
  for (int k = 0; k < 4; ++k) {  // strictly inside, as scipy's trf does (rstep 1e-10)
    if (x[k] >= hi[k]) x[k] = hi[k] - 1e-10 * std::max(1.0, std::fabs(hi[k]));
    if (x[k] <= lo[k]) x[k] = lo[k] + 1e-10 * std::max(1.0, std::fabs(lo[k]));
  }
  FitData data{&xs, &ys, &ss, f_scale};
  // Largest violation of the bound-constrained first-order optimality conditions at p.
  auto kktResidual = [&](const std::vector<double>& p) {
    double g[4];
    softL1Cost({p[0], p[1], p[2], p[3]}, xs, ys, ss, f_scale, g);
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double eps = 1e-8 * std::max(1.0, std::fabs(lo[k]) + std::fabs(hi[k]));
      double v = std::fabs(g[k]);
      if (p[k] - lo[k] <= eps) v = std::max(0.0, -g[k]);       // at the lower bound
      else if (hi[k] - p[k] <= eps) v = std::max(0.0, g[k]);  // at the upper bound
      worst = std::max(worst, v);
    }
    return worst;
  };
  // gradient scale of the problem: d cost / d c with every residual at its data value
  double scale = 1.0;
  for (std::size_t i = 0; i < xs.size(); ++i) scale += std::fabs(ss[i]) * (1.0 + std::fabs(ys[i]));
  const double kkt_tol = 1e-6 * scale;
  auto finite = [](const std::vector<double>& p) {
    return std::all_of(p.begin(), p.end(), [](double v) { return std::isfinite(v); });
  };
  // One local solve: L-BFGS first; if it stops with an error or at the evaluation limit without
  // satisfying the optimality conditions, SLSQP from where it ended. Accepted: a solver's own
  // convergence (success / ftol / xtol) or a KKT residual within tolerance, at a finite point.
  struct Local {
    std::vector<double> x;
    bool converged = false;
    std::string stops;
    double cost = INFINITY;
  };
  auto localSolve = [&](std::vector<double> x) {
    Local out;
    // ftol/xtol stops come early in the flat valleys where a saturated tanh trades A against c;
    // so the solvers alternate until the optimality conditions hold (or four solves are spent)
    for (nlopt::algorithm alg : {nlopt::LD_LBFGS, nlopt::LD_SLSQP, nlopt::LD_LBFGS, nlopt::LD_SLSQP}) {
      nlopt::opt opt(alg, 4);
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_min_objective(objective, &data);
      opt.set_xtol_rel(1e-10);
      opt.set_ftol_rel(1e-12);
      opt.set_maxeval(2000);
      std::vector<double> trial = x;
      double f = 0.0;
      const char* name = alg == nlopt::LD_LBFGS ? "LBFGS" : "SLSQP";
      try {
        const nlopt::result r = opt.optimize(trial, f);
        out.stops += std::string(out.stops.empty() ? "" : ", ") + name + " result " + std::to_string(int(r));
        out.converged = r == nlopt::SUCCESS || r == nlopt::STOPVAL_REACHED || r == nlopt::FTOL_REACHED ||
                        r == nlopt::XTOL_REACHED;
      } catch (const std::exception& e) {
        out.stops += std::string(out.stops.empty() ? "" : ", ") + name + " stopped: " + e.what();
      }
      for (int k = 0; k < 4 && finite(trial); ++k) trial[k] = std::clamp(trial[k], lo[k], hi[k]);
      if (finite(trial)) {
        x = trial;
      } else {
        out.converged = false;
      }
      if (finite(x) && kktResidual(x) <= kkt_tol) break;
    }
    out.x = x;
    if (finite(x)) out.cost = softL1Cost({x[0], x[1], x[2], x[3]}, xs, ys, ss, f_scale);
    return out;
  };
  // The cost is convex in (A, c) for fixed (a, b) but has several basins in (a, b): a local solve
  // from the reference's start alone can end far above the best fit (and above what scipy's trf
  // finds from the same start). So: the reference's start, plus the best few points of a coarse
  // (a, b) grid, each with (A, c) from the importance-weighted linear least squares clipped to the
  // bounds; the lowest local minimum wins (ties: the reference's start).
  std::vector<std::vector<double>> starts = {x};
  {
    static const double kGridA[] = {0.3, 1.0, 2.5, 5.0, 9.0, 14.0, 19.5};
    static const double kGridB[] = {-4.0, -1.5, -0.5, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 4.0};
    std::vector<std::pair<double, std::vector<double>>> scored;
    for (double a : kGridA) {
      for (double b : kGridB) {
        // weighted LS of y ~ A t + c with weights s^2
        double sw = 0, st = 0, sy = 0, stt = 0, sty = 0;
        for (std::size_t i = 0; i < xs.size(); ++i) {
          const double w = ss[i] * ss[i], t = std::tanh(a * (xs[i] - b) / 2.0);
          sw += w, st += w * t, sy += w * ys[i], stt += w * t * t, sty += w * t * ys[i];
        }
        double A = 0.0, c = sw > 0 ? sy / sw : 0.0;
        const double det = sw * stt - st * st;
        if (det > 1e-12 * (1.0 + sw * stt)) {
          A = (sw * sty - st * sy) / det;
          c = (sy - A * st) / sw;
        }
        std::vector<double> p = {std::clamp(A, lo[0], hi[0]), a, b, 0.0};
        if (p[0] != A && sw > 0) c = (sy - p[0] * st) / sw;  // best c for the clipped A
        p[3] = std::clamp(c, lo[3], hi[3]);
        for (int k = 0; k < 4; ++k) p[k] = std::clamp(p[k], lo[k], hi[k]);
        scored.emplace_back(softL1Cost({p[0], p[1], p[2], p[3]}, xs, ys, ss, f_scale), p);
      }
    }
    // the 4 best, plus the 2 best with a positive amplitude: at A = 0 the gradient in (a, b) is
    // exactly zero, so a start whose best linear amplitude clips to 0 cannot leave that plateau
    std::stable_sort(scored.begin(), scored.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    int taken = 0, positive = 0;
    for (const auto& sc : scored) {
      const bool pos = sc.second[0] > lo[0];
      if (taken < 4 || (pos && positive < 2)) {
        starts.push_back(sc.second);
        ++taken;
        if (pos) ++positive;
      }
      if (taken >= 4 && positive >= 2) break;
    }
  }
  Local best;
  bool have = false;
  std::string stops;
  bool converged = false;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    Local l = localSolve(starts[i]);
    const bool good = finite(l.x) && (l.converged || kktResidual(l.x) <= kkt_tol);
    const bool best_good = have && finite(best.x) && (best.converged || kktResidual(best.x) <= kkt_tol);
    // a good (converged) solve beats a bad one; among equals the lower cost
    if (!have || (good && !best_good) || (good == best_good && l.cost < best.cost * (1 - 1e-12))) {
      best = std::move(l);
      have = true;
    }
  }
  x = best.x;
  stops = best.stops;
  converged = best.converged;
  res.evaluations = data.evaluations;
  res.params = {x[0], x[1], x[2], x[3]};
  res.cost = softL1Cost(res.params, xs, ys, ss, f_scale);
  const double kkt = finite(x) ? kktResidual(x) : INFINITY;
  res.ok = std::isfinite(res.cost) && std::isfinite(kkt) && (converged || kkt <= kkt_tol);
  res.message = (res.ok ? "converged (" : "not converged (") + stops +
                "; KKT residual " + std::to_string(kkt) + ", tolerance " + std::to_string(kkt_tol) + ")";
  return res;
}

PredictionSamples collectSamples(const OptGraph& graph, int node, double tau) {
  const GraphNode& c = graph.node(node);
  const int m = graph.objDim();
  PredictionSamples out;
  for (const GraphNode& n : graph.nodes()) {
    bool near = true;
    for (int k = 0; k < m && near; ++k) {
      near = std::fabs(n.objectives[k] - c.objectives[k]) < tau * std::fabs(c.objectives[k]);
    }
    if (!near) continue;
    for (int j : n.children) {
      const GraphNode& child = graph.node(j);
      out.weights.push_back(sumNormalized(child.weight));
      out.deltas.push_back(child.delta);
      out.neighbours.push_back(n.objectives);
    }
  }
  return out;
}

int countDistinctWeights(const std::vector<std::vector<double>>& weights, double tol) {
  int count = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    bool repeat = false;
    for (std::size_t j = 0; j < i && !repeat; ++j) {
      double d2 = 0.0;
      for (std::size_t k = 0; k < weights[i].size(); ++k) {
        d2 += (weights[i][k] - weights[j][k]) * (weights[i][k] - weights[j][k]);
      }
      repeat = std::sqrt(d2) < tol;
    }
    if (!repeat) ++count;
  }
  return count;
}

Predictor Predictor::build(const OptGraph& graph, int node, const PredictionConfig& cfg) {
  Predictor p;
  const GraphNode& c = graph.node(node);
  const int m = graph.objDim();
  p.base_ = c.objectives;
  double tau = cfg.tau0, sigma = cfg.sigma0;
  PredictionSamples s;
  const int max_doublings = m == 2 ? cfg.max_doublings_two_objectives : cfg.max_doublings;
  int all_samples = 0;  // samples of the whole graph: one per child edge
  for (const GraphNode& n : graph.nodes()) all_samples += static_cast<int>(n.children.size());
  for (int attempt = 0;; ++attempt) {
    s = collectSamples(graph, node, tau);
    p.num_distinct_ = countDistinctWeights(s.weights, cfg.distinct_tol);
    if (p.num_distinct_ >= cfg.min_distinct || attempt >= max_doublings) break;
    if (m == 2 && static_cast<int>(s.weights.size()) == all_samples) break;
    tau *= 2.0;
    sigma *= 2.0;
  }
  p.tau_ = tau;
  p.sigma_ = sigma;
  p.num_samples_ = static_cast<int>(s.weights.size());
  if (s.weights.empty()) {
    p.status_ = Status::kFailed;
    p.message_ = "no training samples within tau = " + std::to_string(tau);
    return p;
  }
  // importance of each sample: exp(-0.5 (d / sigma)^2), d = |(F_i - F_c) / |F_c||
  std::vector<double> imp(s.weights.size());
  for (std::size_t i = 0; i < imp.size(); ++i) {
    double d2 = 0.0;
    for (int k = 0; k < m; ++k) {
      const double rel = (s.neighbours[i][k] - c.objectives[k]) / std::fabs(c.objectives[k]);
      d2 += rel * rel;
    }
    imp[i] = std::exp(-0.5 * d2 / (sigma * sigma));
  }
  if (*std::max_element(imp.begin(), imp.end()) <= 0.0) {
    p.status_ = Status::kFailed;
    p.message_ = "all importance weights are zero";
    return p;
  }
  for (int k = 0; k < m; ++k) {
    std::vector<double> xs(imp.size()), ys(imp.size());
    for (std::size_t i = 0; i < imp.size(); ++i) {
      xs[i] = s.weights[i][k];
      ys[i] = s.deltas[i][k];
    }
    p.fits_.push_back(cfg.fit == FitMethod::kReferenceTrf ? fitHyperbolicTrf(xs, ys, imp, cfg.f_scale)
                                                          : fitHyperbolic(xs, ys, imp, cfg.f_scale));
    if (!p.fits_.back().ok) {
      p.status_ = Status::kFailed;
      p.message_ = "fit of objective " + std::to_string(k) + " failed: " + p.fits_.back().message;
      return p;
    }
  }
  if (p.num_distinct_ >= cfg.min_distinct) {
    p.status_ = Status::kOk;
  } else {
    p.status_ = Status::kRelaxed;
    p.message_ = "only " + std::to_string(p.num_distinct_) + " distinct weights at tau = " +
                 std::to_string(tau);
  }
  return p;
}

pgmorl::Objectives Predictor::predict(const std::vector<double>& weight) const {
  if (weight.size() != base_.size()) {
    throw std::invalid_argument("Predictor::predict: weight has " + std::to_string(weight.size()) +
                                " entries, the model " + std::to_string(base_.size()));
  }
  pgmorl::Objectives f = base_;
  if (status_ == Status::kFailed) return f;
  const std::vector<double> w = sumNormalized(weight);
  for (std::size_t k = 0; k < f.size(); ++k) f[k] += fits_[k].params(w[k]);
  return f;
}

}  // namespace pgmorl_evolution
