#include "pgmorl/analysis/continuous_front.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "pgmorl/network.h"
#include "pgmorl/rng.h"

namespace pgmorl::analysis {

namespace {

constexpr double kCoefTol = 1e-9;

double dist(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

// Delaunay triangles (index triples) of 2-D points by qhull; empty when qhull refuses the input
// (fewer than 3 points, all collinear).
std::vector<std::array<int, 3>> delaunay2(const std::vector<std::vector<double>>& pts) {
  std::vector<std::array<int, 3>> tris;
  if (pts.size() < 3) return tris;
  std::vector<coordT> coords;
  coords.reserve(pts.size() * 2);
  for (const auto& p : pts) {
    coords.push_back(p[0]);
    coords.push_back(p[1]);
  }
  qhT qh_storage;
  qhT* qh = &qh_storage;
  FILE* devnull = std::fopen("/dev/null", "w");
  qh_zero(qh, devnull);
  char flags[] = "qhull d Qt Qbb Qc Qz";
  const int rc = qh_new_qhull(qh, 2, static_cast<int>(pts.size()), coords.data(), False, flags, nullptr, devnull);
  if (rc == 0) {
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      std::array<int, 3> t{};
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) t[k] = qh_pointid(qh, vertex->point);
        ++k;
      }
      if (k == 3) tris.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (devnull) std::fclose(devnull);
  for (auto& t : tris) std::sort(t.begin(), t.end());
  std::sort(tris.begin(), tris.end());
  return tris;
}

// Barycentric coefficients of p in the projected element (1-D segment or 2-D triangle); empty when
// the element is degenerate.
std::vector<double> barycentric(const std::vector<std::vector<double>>& proj, const FrontElement& e,
                                const std::vector<double>& p) {
  if (e.vertices.size() == 2) {
    const double a = proj[e.vertices[0]][0], b = proj[e.vertices[1]][0];
    if (b == a) return {};
    const double t = (p[0] - a) / (b - a);
    return {1.0 - t, t};
  }
  const auto& a = proj[e.vertices[0]];
  const auto& b = proj[e.vertices[1]];
  const auto& c = proj[e.vertices[2]];
  const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  if (std::fabs(det) < 1e-300) return {};
  const double l1 = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / det;
  const double l2 = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
  return {1.0 - l1 - l2, l1, l2};
}

void checkCoefficients(std::vector<double>& c) {
  for (double& x : c) {
    if (!std::isfinite(x) || x < -kCoefTol) return c.clear();
    x = std::max(x, 0.0);
  }
  const double s = std::accumulate(c.begin(), c.end(), 0.0);
  if (!(s > 0)) return c.clear();
  for (double& x : c) x /= s;
}

}  // namespace

ContinuousFront::ContinuousFront(std::vector<std::vector<double>> objectives, std::vector<int> family,
                                 const FrontOptions& opt)
    : f_(std::move(objectives)), family_(std::move(family)) {
  const size_t n = f_.size();
  if (n < 2) throw std::invalid_argument("ContinuousFront: needs at least 2 policies, got " + std::to_string(n));
  if (family_.size() != n)
    throw std::invalid_argument("ContinuousFront: " + std::to_string(family_.size()) + " family labels for " +
                                std::to_string(n) + " policies");
  m_ = static_cast<int>(f_[0].size());
  if (m_ != 2 && m_ != 3)
    throw std::invalid_argument("ContinuousFront: 2 or 3 objectives are supported, got " + std::to_string(m_));
  lo_.assign(m_, std::numeric_limits<double>::infinity());
  std::vector<double> hi(m_, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < n; ++i) {
    if (static_cast<int>(f_[i].size()) != m_)
      throw std::invalid_argument("ContinuousFront: policy " + std::to_string(i) + " has " +
                                  std::to_string(f_[i].size()) + " objectives, expected " + std::to_string(m_));
    if (family_[i] < 0) throw std::invalid_argument("ContinuousFront: negative family label");
    for (int k = 0; k < m_; ++k) {
      if (!std::isfinite(f_[i][k])) throw std::invalid_argument("ContinuousFront: non-finite objective");
      lo_[k] = std::min(lo_[k], f_[i][k]);
      hi[k] = std::max(hi[k], f_[i][k]);
    }
  }
  span_.resize(m_);
  for (int k = 0; k < m_; ++k) span_[k] = hi[k] > lo_[k] ? hi[k] - lo_[k] : 1.0;
  proj_.reserve(n);
  for (const auto& f : f_) proj_.push_back(project(normalise(f)));
  if (m_ == 2)
    buildSegments();
  else
    buildTriangles(opt);
}

std::vector<double> ContinuousFront::normalise(const std::vector<double>& f) const {
  if (static_cast<int>(f.size()) != m_)
    throw std::invalid_argument("target has " + std::to_string(f.size()) + " objectives, the front has " +
                                std::to_string(m_));
  std::vector<double> g(m_);
  for (int k = 0; k < m_; ++k) g[k] = (f[k] - lo_[k]) / span_[k];
  return g;
}

std::vector<double> ContinuousFront::project(const std::vector<double>& g) const {
  if (m_ == 2) return {(g[0] - g[1]) / std::sqrt(2.0)};
  return {(g[0] - g[1]) / std::sqrt(2.0), (g[0] + g[1] - 2.0 * g[2]) / std::sqrt(6.0)};
}

void ContinuousFront::buildSegments() {
  std::vector<int> order(f_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return f_[a][0] < f_[b][0] || (f_[a][0] == f_[b][0] && f_[a][1] > f_[b][1]);
  });
  auto add = [&](std::vector<FrontElement>& to, int a, int b, int fam) {
    FrontElement e;
    e.vertices = {a, b};
    e.family = fam;
    e.measure = std::fabs(proj_[a][0] - proj_[b][0]);
    to.push_back(e);
  };
  const int families = *std::max_element(family_.begin(), family_.end()) + 1;
  for (int fam = 0; fam < families; ++fam) {
    int prev = -1;
    for (int i : order)
      if (family_[i] == fam) {
        if (prev >= 0) add(intra_, prev, i, fam);
        prev = i;
      }
  }
  for (size_t k = 1; k < order.size(); ++k)
    if (family_[order[k - 1]] != family_[order[k]]) add(inter_, order[k - 1], order[k], -1);
}

void ContinuousFront::buildTriangles(const FrontOptions& opt) {
  // triangles of one triangulation (indices into `members`), long-edge filter applied
  auto mesh = [&](const std::vector<int>& members, std::vector<FrontElement>& to, bool inter) {
    std::vector<std::vector<double>> pts;
    for (int i : members) pts.push_back(proj_[i]);
    const auto tris = delaunay2(pts);
    std::vector<double> edges;
    for (const auto& t : tris)
      for (int a = 0; a < 3; ++a) edges.push_back(dist(pts[t[a]], pts[t[(a + 1) % 3]]));
    double limit = std::numeric_limits<double>::infinity();
    if (opt.edge_factor > 0 && !edges.empty()) {
      std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
      limit = opt.edge_factor * edges[edges.size() / 2];
    }
    for (const auto& t : tris) {
      FrontElement e;
      double longest = 0;
      for (int a = 0; a < 3; ++a) {
        e.vertices.push_back(members[t[a]]);
        longest = std::max(longest, dist(pts[t[a]], pts[t[(a + 1) % 3]]));
      }
      if (longest > limit) continue;
      const int f0 = family_[e.vertices[0]];
      const bool mixed = f0 != family_[e.vertices[1]] || f0 != family_[e.vertices[2]];
      if (inter != mixed) continue;
      e.family = inter ? -1 : f0;
      const auto& a = pts[t[0]];
      const auto& b = pts[t[1]];
      const auto& c = pts[t[2]];
      e.measure = 0.5 * std::fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
      if (e.measure > 0) to.push_back(e);
    }
  };
  const int families = *std::max_element(family_.begin(), family_.end()) + 1;
  for (int fam = 0; fam < families; ++fam) {
    std::vector<int> members;
    for (size_t i = 0; i < f_.size(); ++i)
      if (family_[i] == fam) members.push_back(static_cast<int>(i));
    mesh(members, intra_, false);
  }
  std::vector<int> all(f_.size());
  std::iota(all.begin(), all.end(), 0);
  mesh(all, inter_, true);
}

FrontLocation ContinuousFront::makeLocation(const FrontElement& e, const std::vector<double>& c,
                                            const std::vector<double>* target) const {
  FrontLocation loc;
  loc.found = true;
  loc.element = &e;
  loc.coefficients = c;
  loc.on_front.assign(m_, 0.0);
  for (size_t k = 0; k < c.size(); ++k)
    for (int d = 0; d < m_; ++d) loc.on_front[d] += c[k] * f_[e.vertices[k]][d];
  if (target) loc.offset = dist(normalise(*target), normalise(loc.on_front));
  return loc;
}

FrontLocation ContinuousFront::locate(const std::vector<double>& target) const {
  for (double x : target)
    if (!std::isfinite(x)) throw std::invalid_argument("locate: the target has a non-finite entry");
  const std::vector<double> p = project(normalise(target));
  for (const auto* set : {&intra_, &inter_}) {
    FrontLocation best;
    for (const FrontElement& e : *set) {
      std::vector<double> c = barycentric(proj_, e, p);
      checkCoefficients(c);
      if (c.empty()) continue;
      FrontLocation loc = makeLocation(e, c, &target);
      if (!best.found || loc.offset < best.offset) best = std::move(loc);
    }
    if (best.found) return best;
  }
  return FrontLocation();
}

FrontLocation ContinuousFront::locatePreference(const std::vector<double>& w) const {
  if (static_cast<int>(w.size()) != m_)
    throw std::invalid_argument("preference has " + std::to_string(w.size()) + " entries, the front has " +
                                std::to_string(m_) + " objectives");
  double s = 0;
  for (double x : w) {
    if (!std::isfinite(x) || x < 0) throw std::invalid_argument("preference entries must be finite and >= 0");
    s += x;
  }
  if (!(s > 0)) throw std::invalid_argument("preference entries must not all be 0");
  FrontLocation best;
  double best_lambda = -1;
  for (const auto* set : {&intra_, &inter_}) {
    for (const FrontElement& e : *set) {
      // sum_k c_k g_k - lambda w = 0, sum_k c_k = 1: (m + 1) equations in (vertices + 1) unknowns
      const int v = static_cast<int>(e.vertices.size());
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m_ + 1, v + 1);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(m_ + 1);
      for (int k = 0; k < v; ++k) {
        const std::vector<double> g = normalise(f_[e.vertices[k]]);
        for (int d = 0; d < m_; ++d) a(d, k) = g[d];
        a(m_, k) = 1.0;
      }
      for (int d = 0; d < m_; ++d) a(d, v) = -w[d] / s;
      b(m_) = 1.0;
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> lu(a);
      if (lu.rank() < v + 1) continue;
      const Eigen::VectorXd x = lu.solve(b);
      std::vector<double> c(x.data(), x.data() + v);
      checkCoefficients(c);
      if (c.empty() || !(x(v) > 0)) continue;
      if (x(v) > best_lambda) {
        best_lambda = x(v);
        best = makeLocation(e, c, nullptr);
      }
    }
    if (best.found) return best;
  }
  return best;
}

std::vector<FrontLocation> ContinuousFront::sample(const std::vector<FrontElement>& elements, int count,
                                                   uint64_t seed) const {
  std::vector<FrontLocation> out;
  double total = 0;
  for (const auto& e : elements) total += e.measure;
  if (count <= 0 || !(total > 0)) return out;
  pgmorl::Rng rng(seed);
  std::vector<double> cum;
  double acc = 0;
  for (const auto& e : elements) cum.push_back(acc += e.measure);
  for (int s = 0; s < count; ++s) {
    const double r = rng.uniform() * total;
    size_t k = std::upper_bound(cum.begin(), cum.end(), r) - cum.begin();
    k = std::min(k, elements.size() - 1);
    const FrontElement& e = elements[k];
    std::vector<double> c;
    if (e.vertices.size() == 2) {
      const double t = rng.uniform();
      c = {1.0 - t, t};
    } else {
      const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
      c = {1.0 - r1, r1 * (1.0 - r2), r1 * r2};
    }
    out.push_back(makeLocation(e, c, nullptr));
  }
  return out;
}

pgmorl::PolicyState blendPolicies(const std::vector<const pgmorl::PolicyState*>& corners,
                                  const std::vector<double>& coefficients, BlendMode mode) {
  if (corners.empty()) throw std::invalid_argument("blendPolicies: no policies");
  if (corners.size() != coefficients.size())
    throw std::invalid_argument("blendPolicies: " + std::to_string(corners.size()) + " policies but " +
                                std::to_string(coefficients.size()) + " coefficients");
  std::vector<double> c = coefficients;
  checkCoefficients(c);
  if (c.empty()) throw std::invalid_argument("blendPolicies: coefficients must be finite, >= 0 and not all 0");
  const pgmorl::NetShape& sh = corners[0]->shape;
  for (const auto* p : corners) {
    if (!p) throw std::invalid_argument("blendPolicies: null policy");
    if (!(p->shape == sh)) throw std::invalid_argument("blendPolicies: policies of different network shapes");
    p->validate();
  }
  const int obs = sh.obs_dim, h = sh.hidden;
  const bool plain = mode == BlendMode::kPlain;
  auto mix = [&](auto get) {  // moment mixture (plain: linear) of one RunningMeanStd per corner
    const pgmorl::RunningMeanStd& r0 = get(*corners[0]);
    pgmorl::RunningMeanStd out(r0.dim());
    out.count = 0;
    for (int j = 0; j < r0.dim(); ++j) {
      double mean = 0, second = 0;
      for (size_t k = 0; k < corners.size(); ++k) {
        const pgmorl::RunningMeanStd& r = get(*corners[k]);
        mean += c[k] * r.mean[j];
        second += c[k] * (r.var[j] + r.mean[j] * r.mean[j]);
      }
      out.mean[j] = mean;
      out.var[j] = std::max(second - mean * mean, 0.0);
      if (plain) {
        out.var[j] = 0;
        for (size_t k = 0; k < corners.size(); ++k) out.var[j] += c[k] * get(*corners[k]).var[j];
      }
    }
    for (size_t k = 0; k < corners.size(); ++k) out.count += c[k] * get(*corners[k]).count;
    return out;
  };
  pgmorl::PolicyState out;
  out.shape = sh;
  out.obs_rms = mix([](const pgmorl::PolicyState& p) -> const pgmorl::RunningMeanStd& { return p.obs_rms; });
  out.obj_rms = mix([](const pgmorl::PolicyState& p) -> const pgmorl::RunningMeanStd& { return p.obj_rms; });
  std::vector<double> s_out(obs);
  for (int j = 0; j < obs; ++j) s_out[j] = std::sqrt(out.obs_rms.var[j] + 1e-8);
  // one network (actor or critic): the first layer through the raw-observation fold, the rest linear
  auto blendNet = [&](auto get) {
    const size_t total = get(*corners[0]).size();
    if (plain) {
      std::vector<float> res(total);
      for (size_t i = 0; i < total; ++i) {
        double v = 0;
        for (size_t k = 0; k < corners.size(); ++k) v += c[k] * get(*corners[k])[i];
        res[i] = static_cast<float>(v);
      }
      return res;
    }
    std::vector<double> acc(total, 0.0);
    for (size_t k = 0; k < corners.size(); ++k) {
      const std::vector<float>& p = get(*corners[k]);
      const pgmorl::RunningMeanStd& r = corners[k]->obs_rms;
      for (int row = 0; row < h; ++row) {
        double bias = p[static_cast<size_t>(h) * obs + row];
        for (int j = 0; j < obs; ++j) {
          const double weff = p[static_cast<size_t>(row) * obs + j] / std::sqrt(r.var[j] + 1e-8);
          acc[static_cast<size_t>(row) * obs + j] += c[k] * weff;
          bias -= weff * r.mean[j];
        }
        acc[static_cast<size_t>(h) * obs + row] += c[k] * bias;
      }
      for (size_t i = static_cast<size_t>(h) * obs + h; i < total; ++i) acc[i] += c[k] * p[i];
    }
    std::vector<float> res(total);
    for (int row = 0; row < h; ++row) {
      double bias = acc[static_cast<size_t>(h) * obs + row];
      for (int j = 0; j < obs; ++j) {
        const double weff = acc[static_cast<size_t>(row) * obs + j];
        res[static_cast<size_t>(row) * obs + j] = static_cast<float>(weff * s_out[j]);
        bias += weff * out.obs_rms.mean[j];
      }
      res[static_cast<size_t>(h) * obs + row] = static_cast<float>(bias);
    }
    for (size_t i = static_cast<size_t>(h) * obs + h; i < total; ++i) res[i] = static_cast<float>(acc[i]);
    return res;
  };
  out.actor = blendNet([](const pgmorl::PolicyState& p) -> const std::vector<float>& { return p.actor; });
  out.critic = blendNet([](const pgmorl::PolicyState& p) -> const std::vector<float>& { return p.critic; });
  out.adam_m.assign(out.actor.size() + out.critic.size(), 0.0f);
  out.adam_v.assign(out.actor.size() + out.critic.size(), 0.0f);
  out.adam_step = 0;
  out.learning_rate = 0;
  for (size_t k = 0; k < corners.size(); ++k) out.learning_rate += c[k] * corners[k]->learning_rate;
  out.validate();
  return out;
}

double relativeError(const std::vector<double>& evaluated, const std::vector<double>& target) {
  if (evaluated.size() != target.size())
    throw std::invalid_argument("relativeError: " + std::to_string(evaluated.size()) + " vs " +
                                std::to_string(target.size()) + " objectives");
  double num = 0, den = 0;
  for (size_t i = 0; i < target.size(); ++i) {
    num += (evaluated[i] - target[i]) * (evaluated[i] - target[i]);
    den += target[i] * target[i];
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-12);
}

AccuracyReport measureAccuracy(const ContinuousFront& front, const std::vector<pgmorl::PolicyState>& policies,
                               int intra_count, int inter_count, uint64_t seed, const EvaluateFn& evaluate,
                               int threads, BlendMode mode) {
  if (policies.size() != front.size())
    throw std::invalid_argument("measureAccuracy: " + std::to_string(policies.size()) + " policies for a front of " +
                                std::to_string(front.size()));
  if (threads < 1) throw std::invalid_argument("measureAccuracy: threads must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  AccuracyReport rep;
  auto add = [&](const std::vector<FrontLocation>& locs, bool inter) {
    for (const auto& l : locs) {
      AccuracySample s;
      s.inter = inter;
      s.family = l.element->family;
      s.vertices = l.element->vertices;
      s.coefficients = l.coefficients;
      s.target = l.on_front;
      rep.samples.push_back(std::move(s));
    }
  };
  add(front.sample(front.intraElements(), intra_count, seed), false);
  add(front.sample(front.interElements(), inter_count, seed + 1), true);
  std::atomic<size_t> next{0};
  std::exception_ptr err;
  std::mutex mu;
  auto work = [&]() {
    for (size_t i; (i = next++) < rep.samples.size();) {
      try {
        AccuracySample& s = rep.samples[i];
        std::vector<const pgmorl::PolicyState*> corners;
        for (int v : s.vertices) corners.push_back(&policies[v]);
        s.evaluated = evaluate(blendPolicies(corners, s.coefficients, mode));
        s.error = relativeError(s.evaluated, s.target);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        if (!err) err = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (err) std::rethrow_exception(err);
  double si = 0, se = 0;
  for (const auto& s : rep.samples) {
    (s.inter ? se : si) += s.error;
    ++(s.inter ? rep.count_inter : rep.count_intra);
  }
  rep.mean_intra = rep.count_intra ? si / rep.count_intra : std::numeric_limits<double>::quiet_NaN();
  rep.mean_inter = rep.count_inter ? se / rep.count_inter : std::numeric_limits<double>::quiet_NaN();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace pgmorl::analysis
