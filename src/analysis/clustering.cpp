#include "pgmorl/analysis/clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "pgmorl/rng.h"

namespace pgmorl::analysis {

namespace {

double sqDist(const Matrix& a, Eigen::Index i, const Matrix& b, Eigen::Index j) {
  return (a.row(i) - b.row(j)).squaredNorm();
}

// k-means++: the first centre uniformly, every next one with probability proportional to the
// squared distance to the nearest centre chosen so far.
Matrix seedPlusPlus(const Matrix& x, int k, pgmorl::Rng& rng) {
  const Eigen::Index n = x.rows();
  Matrix c(k, x.cols());
  c.row(0) = x.row(static_cast<Eigen::Index>(rng.uniformInt(static_cast<uint64_t>(n))));
  std::vector<double> d2(n);
  for (Eigen::Index i = 0; i < n; ++i) d2[i] = sqDist(x, i, c, 0);
  for (int m = 1; m < k; ++m) {
    double total = 0.0;
    for (double v : d2) total += v;
    Eigen::Index pick = n - 1;
    if (total > 0) {
      double r = rng.uniform() * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        r -= d2[i];
        if (r < 0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<Eigen::Index>(rng.uniformInt(static_cast<uint64_t>(n)));
    }
    c.row(m) = x.row(pick);
    for (Eigen::Index i = 0; i < n; ++i) d2[i] = std::min(d2[i], sqDist(x, i, c, m));
  }
  return c;
}

KMeansResult lloyd(const Matrix& x, Matrix centres, int max_iterations) {
  const Eigen::Index n = x.rows();
  const int k = static_cast<int>(centres.rows());
  KMeansResult r;
  r.labels.assign(n, -1);
  for (int it = 0; it < max_iterations; ++it) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = sqDist(x, i, centres, c);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      if (r.labels[i] != best) {
        r.labels[i] = best;
        changed = true;
      }
    }
    if (!changed && it > 0) break;
    Matrix sum = Matrix::Zero(k, x.cols());
    std::vector<int> count(k, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(r.labels[i]) += x.row(i);
      ++count[r.labels[i]];
    }
    for (int c = 0; c < k; ++c) {
      if (count[c] > 0) {
        centres.row(c) = sum.row(c) / count[c];
        continue;
      }
      // empty cluster: restart it at the point worst served by its current centre
      Eigen::Index far = 0;
      double fd = -1.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double d = sqDist(x, i, centres, r.labels[i]);
        if (d > fd) {
          fd = d;
          far = i;
        }
      }
      centres.row(c) = x.row(far);
      r.labels[far] = c;
    }
  }
  r.inertia = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) r.inertia += sqDist(x, i, centres, r.labels[i]);
  r.centres = std::move(centres);
  return r;
}

double choose2(double v) { return v * (v - 1.0) / 2.0; }

}  // namespace

KMeansResult kmeans(const Matrix& x, int k, int restarts, uint64_t seed, int max_iterations) {
  const Eigen::Index n = x.rows();
  if (k < 1) throw std::invalid_argument("kmeans: k must be >= 1, got " + std::to_string(k));
  if (k > n)
    throw std::invalid_argument("kmeans: k = " + std::to_string(k) + " is larger than the " + std::to_string(n) +
                                " samples");
  if (restarts < 1) throw std::invalid_argument("kmeans: restarts must be >= 1, got " + std::to_string(restarts));
  if (!x.allFinite()) throw std::invalid_argument("kmeans: the data has non-finite entries");
  pgmorl::Rng rng(seed);
  KMeansResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  for (int r = 0; r < restarts; ++r) {
    KMeansResult cur = lloyd(x, seedPlusPlus(x, k, rng), std::max(1, max_iterations));
    if (cur.inertia < best.inertia) best = std::move(cur);
  }
  return best;
}

double silhouette(const Matrix& x, const std::vector<int>& labels) {
  const Eigen::Index n = x.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n)
    throw std::invalid_argument("silhouette: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) +
                                " samples");
  std::map<int, int> index;
  for (int l : labels) index.emplace(l, 0);
  const int k = static_cast<int>(index.size());
  if (k < 2 || k > n - 1)
    throw std::invalid_argument("silhouette: needs 2 .. n-1 clusters, got " + std::to_string(k));
  int next = 0;
  for (auto& kv : index) kv.second = next++;
  std::vector<int> lab(n), size(k, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    lab[i] = index[labels[i]];
    ++size[lab[i]];
  }
  double total = 0.0;
  std::vector<double> sum(k);
  for (Eigen::Index i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) sum[lab[j]] += std::sqrt(sqDist(x, i, x, j));
    if (size[lab[i]] == 1) continue;  // s = 0 by convention
    const double a = sum[lab[i]] / (size[lab[i]] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c)
      if (c != lab[i]) b = std::min(b, sum[c] / size[c]);
    const double den = std::max(a, b);
    total += den > 0 ? (b - a) / den : 0.0;
  }
  return total / static_cast<double>(n);
}

double adjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("adjustedRandIndex: labelings of " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " samples");
  std::map<std::pair<int, int>, double> cells;
  std::map<int, double> ra, rb;
  for (size_t i = 0; i < a.size(); ++i) {
    cells[{a[i], b[i]}] += 1;
    ra[a[i]] += 1;
    rb[b[i]] += 1;
  }
  double idx = 0, sa = 0, sb = 0;
  for (const auto& kv : cells) idx += choose2(kv.second);
  for (const auto& kv : ra) sa += choose2(kv.second);
  for (const auto& kv : rb) sb += choose2(kv.second);
  const double all = choose2(static_cast<double>(a.size()));
  const double expected = all > 0 ? sa * sb / all : 0.0;
  const double maximum = 0.5 * (sa + sb);
  // both partitions trivial (all one cluster, or all singletons): identical partitions score 1
  if (maximum == expected) return 1.0;
  return (idx - expected) / (maximum - expected);
}

ChooseKResult chooseK(const Matrix& x, int k_max, int restarts, uint64_t seed) {
  const int n = static_cast<int>(x.rows());
  if (n < 3) throw std::invalid_argument("chooseK: needs at least 3 samples, got " + std::to_string(n));
  const int top = std::min(std::max(k_max, 2), n - 1);
  ChooseKResult out;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 2; k <= top; ++k) {
    KMeansResult r = kmeans(x, k, restarts, seed);
    std::vector<int> distinct = r.labels;
    std::sort(distinct.begin(), distinct.end());
    const bool usable = std::unique(distinct.begin(), distinct.end()) - distinct.begin() >= 2;
    const double s = usable ? silhouette(x, r.labels) : -1.0;
    out.silhouettes.push_back(s);
    if (s > best) {
      best = s;
      out.k = k;
      out.best = std::move(r);
    }
  }
  return out;
}

}  // namespace pgmorl::analysis
