// Hypervolume (2-D sweep, 3-D dimension sweep, WFG for m >= 4, grid-counting reference) and
// sparsity. Internally points are shifted by the reference point and
// stored flat (n x m row-major); only points strictly above the reference in every objective
// are kept, so every algorithm below works on strictly positive coordinates.
#include "pgmorl/hypervolume.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace pgmorl {

namespace {

// Validates points/ref, returns the shifted, strictly positive points flat; sets m.
std::vector<double> shiftedPositive(const Front& points, const Objectives& ref, const char* where,
                                    int& m) {
  m = points.empty() ? static_cast<int>(ref.size()) : static_cast<int>(points.front().size());
  if (!ref.empty() && static_cast<int>(ref.size()) != m) {
    throw std::invalid_argument(std::string(where) + ": reference point has " +
                                std::to_string(ref.size()) + " objectives, the points have " +
                                std::to_string(m));
  }
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (!std::isfinite(ref[k])) {
      throw std::invalid_argument(std::string(where) + ": reference point entry " +
                                  std::to_string(k) + " is not finite");
    }
  }
  std::vector<double> flat;
  flat.reserve(points.size() * static_cast<std::size_t>(m));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Objectives& p = points[i];
    if (static_cast<int>(p.size()) != m) {
      throw std::invalid_argument(std::string(where) + ": point " + std::to_string(i) + " has " +
                                  std::to_string(p.size()) + " objectives, point 0 has " +
                                  std::to_string(m));
    }
    bool above = true;
    for (int k = 0; k < m; ++k) {
      if (!std::isfinite(p[k])) {
        throw std::invalid_argument(std::string(where) + ": point " + std::to_string(i) +
                                    " objective " + std::to_string(k) + " is not finite");
      }
      above = above && p[k] - (ref.empty() ? 0.0 : ref[k]) > 0.0;
    }
    if (!above) continue;
    for (int k = 0; k < m; ++k) flat.push_back(p[k] - (ref.empty() ? 0.0 : ref[k]));
  }
  return flat;
}

// 2-D: union of [0,x]x[0,y]; sweep in decreasing x, each point raising the running max y adds
// the slab [0,x]x[ymax,y]. Points given flat with a stride (the first two entries of each row).
double sweep2d(const double* pts, std::size_t n, int stride) {
  std::vector<std::pair<double, double>> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {pts[i * stride], pts[i * stride + 1]};
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double area = 0.0, ymax = 0.0;
  for (const auto& p : v) {
    if (p.second > ymax) {
      area += p.first * (p.second - ymax);
      ymax = p.second;
    }
  }
  return area;
}

// 2-D staircase of mutually non-dominated points (x ascending => y strictly descending) with the
// area of the union of their boxes [0,x]x[0,y], maintained under insertion in O(log n) amortised.
class Staircase {
 public:
  // Inserts (x,y); returns the area it adds (0 if a stored point weakly dominates it).
  double insert(double x, double y) {
    auto it = pts_.upper_bound({x, std::numeric_limits<double>::infinity()});  // first q.x > x
    if (it != pts_.end() && it->second >= y) return 0.0;
    if (it != pts_.begin()) {
      auto pv = std::prev(it);
      if (pv->first == x && pv->second >= y) return 0.0;
    }
    double h = it != pts_.end() ? it->second : 0.0;  // current height just left of it
    double right = x;
    double added = 0.0;
    while (it != pts_.begin()) {
      auto q = std::prev(it);  // q.x <= x
      added += (right - q->first) * (y - h);
      if (q->second > y) {  // q stays; left of q.x the height exceeds y
        right = q->first;
        h = y;  // nothing more to add
        break;
      }
      right = q->first;
      h = q->second;
      it = pts_.erase(q);
    }
    if (h < y) added += right * (y - h);  // from 0 to the leftmost remaining boundary
    pts_.emplace(x, y);
    area_ += added;
    return added;
  }
  double area() const { return area_; }

 private:
  std::set<std::pair<double, double>> pts_;
  double area_ = 0.0;
};

// 3-D: sweep objective 3 downwards; the 2-D area of the points seen so far, times the gap to the
// next objective-3 level, is one slice of the volume. Uses the first three entries of each row.
double sweep3d(const double* pts, std::size_t n, int stride) {
  struct P3 {
    double x, y, z;
  };
  std::vector<P3> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {pts[i * stride], pts[i * stride + 1], pts[i * stride + 2]};
  std::sort(v.begin(), v.end(), [](const P3& a, const P3& b) { return a.z > b.z; });
  Staircase st;
  double volume = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    st.insert(v[r].x, v[r].y);
    const double z_next = r + 1 < n ? v[r + 1].z : 0.0;
    volume += st.area() * (v[r].z - z_next);
  }
  return volume;
}

// Removes dominated points and duplicates from a flat n x m set (O(n^2 m)).
std::size_t filterFlat(std::vector<double>& pts, std::size_t n, int m) {
  std::vector<char> drop(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n && !drop[i]; ++j) {
      if (j == i || drop[j]) continue;
      const double* a = &pts[j * m];
      const double* b = &pts[i * m];
      if (weaklyDominates(a, b, m)) drop[i] = 1;  // j covers i (drops one of two duplicates)
    }
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (drop[i]) continue;
    if (w != i) std::copy(&pts[i * m], &pts[i * m] + m, &pts[w * m]);
    ++w;
  }
  pts.resize(w * m);
  return w;
}

double hvFlat(std::vector<double>& pts, std::size_t n, int m);

// WFG (While, Bradstreet & Barone 2012): with the points sorted by the last objective ascending,
// the exclusive volume of point k is p_k,last * (prod of its other coordinates - HV_{m-1} of the
// limit set {min(p_k, p_j) : j > k} projected on the first m-1 objectives).
double wfgFlat(std::vector<double>& pts, std::size_t n, int m) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pts[a * m + m - 1] < pts[b * m + m - 1]; });
  std::vector<double> sorted(n * m);
  for (std::size_t r = 0; r < n; ++r) {
    std::copy(&pts[order[r] * m], &pts[order[r] * m] + m, &sorted[r * m]);
  }
  const int md = m - 1;
  double total = 0.0;
  std::vector<double> limit;
  for (std::size_t k = 0; k < n; ++k) {
    const double* p = &sorted[k * m];
    double incl = 1.0;
    for (int d = 0; d < md; ++d) incl *= p[d];
    limit.clear();
    for (std::size_t j = k + 1; j < n; ++j) {
      const double* q = &sorted[j * m];
      for (int d = 0; d < md; ++d) limit.push_back(std::min(p[d], q[d]));
    }
    std::size_t ln = n - k - 1;
    if (md >= 4) ln = filterFlat(limit, ln, md);
    total += p[m - 1] * (incl - hvFlat(limit, ln, md));
  }
  return total;
}

// Dispatch on m for positive shifted points.
double hvFlat(std::vector<double>& pts, std::size_t n, int m) {
  if (n == 0) return 0.0;
  if (m == 1) {
    double best = 0.0;
    for (std::size_t i = 0; i < n; ++i) best = std::max(best, pts[i]);
    return best;
  }
  if (m == 2) return sweep2d(pts.data(), n, 2);
  if (m == 3) return sweep3d(pts.data(), n, 3);
  return wfgFlat(pts, n, m);
}

}  // namespace

double hypervolume(const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolume", m);
  if (m == 0) return 0.0;
  return hvFlat(flat, flat.size() / m, m);
}

double hypervolume2d(const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolume2d", m);
  if (m == 0 && flat.empty()) return 0.0;
  if (m != 2) throw std::invalid_argument("hypervolume2d: needs m = 2, got " + std::to_string(m));
  return sweep2d(flat.data(), flat.size() / 2, 2);
}

double hypervolume3d(const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolume3d", m);
  if (m == 0 && flat.empty()) return 0.0;
  if (m != 3) throw std::invalid_argument("hypervolume3d: needs m = 3, got " + std::to_string(m));
  return sweep3d(flat.data(), flat.size() / 3, 3);
}

double hypervolumeWfg(const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolumeWfg", m);
  if (m == 0 && flat.empty()) return 0.0;
  if (m < 2) throw std::invalid_argument("hypervolumeWfg: needs m >= 2, got " + std::to_string(m));
  if (flat.empty()) return 0.0;
  return wfgFlat(flat, flat.size() / m, m);
}

double hypervolumeBruteForce(const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolumeBruteForce", m);
  if (m == 0 || flat.empty()) return 0.0;
  const std::size_t n = flat.size() / m;
  // grid lines per objective: 0 and every distinct coordinate
  std::vector<std::vector<double>> lines(m);
  double cells = 1.0;
  for (int k = 0; k < m; ++k) {
    lines[k].push_back(0.0);
    for (std::size_t i = 0; i < n; ++i) lines[k].push_back(flat[i * m + k]);
    std::sort(lines[k].begin(), lines[k].end());
    lines[k].erase(std::unique(lines[k].begin(), lines[k].end()), lines[k].end());
    cells *= static_cast<double>(lines[k].size() - 1);
  }
  if (cells > 1e8) {
    throw std::invalid_argument("hypervolumeBruteForce: " + std::to_string(cells) +
                                " grid cells is too many (limit 1e8)");
  }
  // odometer over cells; a cell is covered iff some point weakly dominates its upper corner
  std::vector<std::size_t> idx(m, 0);
  std::vector<double> upper(m);
  double volume = 0.0;
  while (true) {
    double cell = 1.0;
    for (int k = 0; k < m; ++k) {
      upper[k] = lines[k][idx[k] + 1];
      cell *= upper[k] - lines[k][idx[k]];
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (weaklyDominates(&flat[i * m], upper.data(), m)) {
        volume += cell;
        break;
      }
    }
    int k = 0;
    while (k < m && ++idx[k] == lines[k].size() - 1) idx[k++] = 0;
    if (k == m) break;
  }
  return volume;
}

double hypervolumeContribution(const Objectives& p, const Front& points, const Objectives& ref) {
  int m = 0;
  std::vector<double> flat = shiftedPositive(points, ref, "hypervolumeContribution", m);
  if (points.empty()) m = static_cast<int>(p.size());
  if (static_cast<int>(p.size()) != m || (!ref.empty() && ref.size() != p.size())) {
    throw std::invalid_argument("hypervolumeContribution: p has " + std::to_string(p.size()) +
                                " objectives, the points (or reference) have " + std::to_string(m));
  }
  std::vector<double> q(m);
  for (int k = 0; k < m; ++k) {
    if (!std::isfinite(p[k])) {
      throw std::invalid_argument("hypervolumeContribution: p objective " + std::to_string(k) +
                                  " is not finite");
    }
    q[k] = p[k] - (ref.empty() ? 0.0 : ref[k]);
  }
  if (m == 0) return 0.0;
  ContributionWorkspace ws;
  return ws.contribution(q.data(), flat.data(), flat.size() / m, m);
}

double ContributionWorkspace::contribution(const double* p, const double* points, std::size_t n,
                                           int m) {
  double vol = 1.0;
  for (int k = 0; k < m; ++k) {
    if (!(p[k] > 0.0)) return 0.0;
    vol *= p[k];
  }
  // limit set: min(p, q) of the points strictly above the origin (others have no volume)
  limit_.clear();
  std::size_t nl = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* q = points + i * m;
    bool positive = true;
    for (int k = 0; k < m && positive; ++k) positive = q[k] > 0.0;
    if (!positive) continue;
    for (int k = 0; k < m; ++k) limit_.push_back(std::min(p[k], q[k]));
    ++nl;
  }
  if (nl == 0) return vol;
  double covered = 0.0;
  if (m == 1) {
    for (std::size_t i = 0; i < nl; ++i) covered = std::max(covered, limit_[i]);
  } else if (m == 2) {
    pts_.resize(nl);
    for (std::size_t i = 0; i < nl; ++i) pts_[i] = {limit_[2 * i], limit_[2 * i + 1]};
    std::sort(pts_.begin(), pts_.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    double ymax = 0.0;
    for (const auto& q : pts_) {
      if (q.second > ymax) {
        covered += q.first * (q.second - ymax);
        ymax = q.second;
      }
    }
  } else if (m == 3) {
    // sweep objective 3 downwards over a 2-D staircase kept in a sorted vector (x ascending,
    // y strictly descending); area = union of [0,x]x[0,y] of the points seen so far
    order_.resize(nl);
    std::iota(order_.begin(), order_.end(), 0);
    const double* l = limit_.data();
    std::sort(order_.begin(), order_.end(),
              [l](std::size_t a, std::size_t b) { return l[3 * a + 2] > l[3 * b + 2]; });
    stair_.clear();
    double area = 0.0;
    for (std::size_t r = 0; r < nl; ++r) {
      const double x = l[3 * order_[r]], y = l[3 * order_[r] + 1];
      auto it = std::upper_bound(stair_.begin(), stair_.end(), x,
                                 [](double v, const std::pair<double, double>& s) { return v < s.first; });
      bool covered_pt = it != stair_.end() && it->second >= y;
      if (!covered_pt && it != stair_.begin()) {
        const auto pv = std::prev(it);
        covered_pt = pv->first == x && pv->second >= y;
      }
      if (!covered_pt) {
        double h = it != stair_.end() ? it->second : 0.0;
        double right = x;
        double added = 0.0;
        auto first = it;  // erased range [first, it)
        while (first != stair_.begin()) {
          const auto q = std::prev(first);  // q.x <= x
          added += (right - q->first) * (y - h);
          if (q->second > y) {  // q stays
            right = q->first;
            h = y;
            break;
          }
          right = q->first;
          h = q->second;
          first = q;
        }
        if (h < y) added += right * (y - h);
        if (first == it) {
          stair_.insert(it, {x, y});
        } else {
          *first = {x, y};
          stair_.erase(first + 1, it);
        }
        area += added;
      }
      const double z_next = r + 1 < nl ? l[3 * order_[r + 1] + 2] : 0.0;
      covered += area * (l[3 * order_[r] + 2] - z_next);
    }
  } else {
    covered = hvFlat(limit_, nl, m);
  }
  return std::max(0.0, vol - covered);
}

double sparsity(const Front& points) {
  const std::size_t n = points.size();
  if (n == 0) return 0.0;
  const std::size_t m = points.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i].size() != m) {
      throw std::invalid_argument("sparsity: point " + std::to_string(i) + " has " +
                                  std::to_string(points[i].size()) + " objectives, point 0 has " +
                                  std::to_string(m));
    }
  }
  if (n < 2) return 0.0;
  double s = 0.0;
  std::vector<double> col(n);
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t i = 0; i < n; ++i) col[i] = points[i][k];
    std::sort(col.begin(), col.end());
    for (std::size_t i = 0; i + 1 < n; ++i) s += (col[i + 1] - col[i]) * (col[i + 1] - col[i]);
  }
  return s / static_cast<double>(n - 1);
}

}  // namespace pgmorl
