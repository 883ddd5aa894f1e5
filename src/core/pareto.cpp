// Pareto dominance, non-dominated filtering and the external archive.
#include "pgmorl/pareto.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace pgmorl {

namespace {

// Throws unless every point has m entries; returns m (0 for an empty front).
int checkedDim(const Front& points, const char* where) {
  if (points.empty()) return 0;
  const std::size_t m = points.front().size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != m) {
      throw std::invalid_argument(std::string(where) + ": point " + std::to_string(i) + " has " +
                                  std::to_string(points[i].size()) + " objectives, point 0 has " +
                                  std::to_string(m));
    }
  }
  return static_cast<int>(m);
}

bool hasNegative(const Objectives& p) {
  return std::any_of(p.begin(), p.end(), [](double v) { return v < 0.0; });
}

}  // namespace

bool dominates(const double* a, const double* b, int m) {
  bool strictly = false;
  for (int k = 0; k < m; ++k) {
    if (a[k] < b[k]) return false;
    if (a[k] > b[k]) strictly = true;
  }
  return strictly;
}

bool dominates(const Objectives& a, const Objectives& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("dominates: a has " + std::to_string(a.size()) +
                                " objectives, b has " + std::to_string(b.size()));
  }
  return dominates(a.data(), b.data(), static_cast<int>(a.size()));
}

bool weaklyDominates(const double* a, const double* b, int m) {
  for (int k = 0; k < m; ++k) {
    if (a[k] < b[k]) return false;
  }
  return true;
}

std::vector<std::size_t> nonDominatedIndices(const Front& points) {
  const int m = checkedDim(points, "nonDominatedIndices");
  const std::size_t n = points.size();
  std::vector<std::size_t> keep;
  if (n == 0) return keep;
  if (m == 2) {
    // Sort by objective 1 descending (then objective 2 descending). Within a group of equal
    // objective 1, only the points with the group's largest objective 2 can survive, and they do
    // unless an earlier group (strictly larger objective 1) reaches that objective 2.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (points[a][0] != points[b][0]) return points[a][0] > points[b][0];
      return points[a][1] > points[b][1];
    });
    bool any_prev = false;
    double best_prev = 0.0;  // largest objective 2 among strictly larger objective 1
    std::size_t g = 0;
    while (g < n) {
      std::size_t e = g;
      while (e < n && points[order[e]][0] == points[order[g]][0]) ++e;
      const double top = points[order[g]][1];
      if (!any_prev || best_prev < top) {
        for (std::size_t i = g; i < e && points[order[i]][1] == top; ++i) keep.push_back(order[i]);
      }
      if (!any_prev || top > best_prev) best_prev = top;
      any_prev = true;
      g = e;
    }
    std::sort(keep.begin(), keep.end());
    return keep;
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < n && !dominated; ++j) {
      dominated = j != i && dominates(points[j].data(), points[i].data(), m);
    }
    if (!dominated) keep.push_back(i);
  }
  return keep;
}

Front nonDominated(const Front& points) {
  Front out;
  for (std::size_t i : nonDominatedIndices(points)) out.push_back(points[i]);
  return out;
}

ParetoArchive::ParetoArchive(int obj_dim) : obj_dim_(obj_dim) {
  if (obj_dim < 1) {
    throw std::invalid_argument("ParetoArchive::ParetoArchive: obj_dim must be >= 1, got " +
                                std::to_string(obj_dim));
  }
}

std::size_t ParetoArchive::update(const Front& points, const std::vector<int64_t>& ids) {
  if (!ids.empty() && ids.size() != points.size()) {
    throw std::invalid_argument("ParetoArchive::update: " + std::to_string(ids.size()) +
                                " ids for " + std::to_string(points.size()) + " points");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (static_cast<int>(points[i].size()) != obj_dim_) {
      throw std::invalid_argument("ParetoArchive::update: point " + std::to_string(i) + " has " +
                                  std::to_string(points[i].size()) +
                                  " objectives, the archive has " + std::to_string(obj_dim_));
    }
    for (double v : points[i]) {
      if (!std::isfinite(v)) {
        throw std::invalid_argument("ParetoArchive::update: point " + std::to_string(i) +
                                    " has a non-finite objective");
      }
    }
  }
  // candidates: the current archive first, then the new non-negative points in offer order
  std::vector<ArchiveEntry> all = entries_;
  const std::size_t old_count = all.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (hasNegative(points[i])) continue;
    all.push_back({points[i], ids.empty() ? -1 : ids[i]});
  }
  Front objs;
  objs.reserve(all.size());
  for (const auto& e : all) objs.push_back(e.objectives);
  std::vector<ArchiveEntry> kept;
  std::size_t new_kept = 0;
  for (std::size_t i : nonDominatedIndices(objs)) {
    if (i >= old_count) ++new_kept;
    kept.push_back(std::move(all[i]));
  }
  std::stable_sort(kept.begin(), kept.end(), [](const ArchiveEntry& a, const ArchiveEntry& b) {
    return a.objectives[0] < b.objectives[0];
  });
  entries_ = std::move(kept);
  return new_kept;
}

bool ParetoArchive::insert(const Objectives& point, int64_t id) {
  return update(Front{point}, std::vector<int64_t>{id}) == 1;
}

Front ParetoArchive::objectives() const {
  Front out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.objectives);
  return out;
}

std::vector<int64_t> ParetoArchive::ids() const {
  std::vector<int64_t> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.id);
  return out;
}

bool virtualArchiveInsert(Front& front, const Objectives& p, double tol) {
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < front.size(); ++i) {
    if (front[i].size() != m) {
      throw std::invalid_argument("virtualArchiveInsert: point " + std::to_string(i) + " has " +
                                  std::to_string(front[i].size()) + " objectives, p has " +
                                  std::to_string(m));
    }
  }
  if (hasNegative(p)) return false;
  // rejection test against the archive before removals (tolerant dominance)
  bool rejected = false;
  for (const auto& q : front) {
    bool all_ge = true, some_gt = false;
    for (std::size_t k = 0; k < m && all_ge; ++k) {
      all_ge = q[k] >= p[k] - tol;
      some_gt = some_gt || q[k] > p[k] + tol;
    }
    if (all_ge && some_gt) {
      rejected = true;
      break;
    }
  }
  // remove every existing point that p weakly dominates (even if p is rejected)
  front.erase(std::remove_if(front.begin(), front.end(),
                             [&](const Objectives& q) {
                               return weaklyDominates(p.data(), q.data(), static_cast<int>(m));
                             }),
              front.end());
  if (rejected) return false;
  auto pos = std::find_if(front.begin(), front.end(),
                          [&](const Objectives& q) { return m > 0 && q[0] > p[0]; });
  front.insert(pos, p);
  return true;
}

bool archiveInsert(Front& front, const Objectives& p) {
  Front all = front;
  all.push_back(p);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].size() != p.size()) {
      throw std::invalid_argument("archiveInsert: point " + std::to_string(i) + " has " +
                                  std::to_string(all[i].size()) + " objectives, p has " +
                                  std::to_string(p.size()));
    }
  }
  Front nonneg;
  std::vector<bool> is_p;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (hasNegative(all[i])) continue;
    nonneg.push_back(all[i]);
    is_p.push_back(i + 1 == all.size());
  }
  Front kept;
  bool p_in = false;
  for (std::size_t i : nonDominatedIndices(nonneg)) {
    kept.push_back(nonneg[i]);
    p_in = p_in || is_p[i];
  }
  sortByFirstObjective(kept);
  front = std::move(kept);
  return p_in;
}

void sortByFirstObjective(Front& front) {
  std::stable_sort(front.begin(), front.end(),
                   [](const Objectives& a, const Objectives& b) {
                     return !a.empty() && !b.empty() && a[0] < b[0];
                   });
}

}  // namespace pgmorl
