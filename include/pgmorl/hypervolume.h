#pragma once
// Hypervolume and sparsity of a set of objective vectors. Objectives
// are MAXIMISED; the hypervolume is the Lebesgue measure of the union of the boxes [ref, p] over
// the points p that are strictly better than the reference point in EVERY objective (any other
// point contributes nothing). ROS-free, no shared state: thread-safe on distinct arguments.
#include <cstddef>
#include <utility>
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl {

// Exact hypervolume w.r.t. ref (empty ref = the origin; else m entries). Dispatches on m:
// m = 1 max, m = 2 sort + sweep O(N log N), m = 3 dimension sweep over a balanced-tree staircase
// O(N log N), m >= 4 WFG (exclusive contributions with slicing in the last objective down to the
// 3-D sweep). Dominated points and duplicates are allowed. Throws std::invalid_argument on
// inconsistent lengths or a non-finite coordinate.
double hypervolume(const Front& points, const Objectives& ref = {});

// The individual algorithms (same contract; each requires its own m).
double hypervolume2d(const Front& points, const Objectives& ref = {});
double hypervolume3d(const Front& points, const Objectives& ref = {});
double hypervolumeWfg(const Front& points, const Objectives& ref = {});  // any m >= 2

// Reference method: exact counting over the grid of distinct coordinates, O(N^(m+1)); for tests
// and benchmarks on small N only (throws std::invalid_argument if N^m > 1e8).
double hypervolumeBruteForce(const Front& points, const Objectives& ref = {});

// HV(points U {p}) - HV(points) w.r.t. ref (empty ref = the origin) [units^m]: the exclusive
// contribution of p, computed as vol([ref, p]) - HV({min(p, q) : q in points}) and clamped at 0;
// 0 if p is not strictly above ref in every objective. Same checks as hypervolume (p included).
double hypervolumeContribution(const Objectives& p, const Front& points, const Objectives& ref = {});

// Reusable buffers for hypervolume contributions in hot loops (no allocation once grown). Not
// thread-safe: one object per thread.
class ContributionWorkspace {
 public:
  // hypervolumeContribution of p (m entries) w.r.t. the origin on n x m row-major points; inputs
  // unchecked (finite, m >= 1). Its rounding error is at most (3n + 12) * 2^-53 * prod(p) for
  // m = 2 and 3 (sums of non-negative terms only).
  double contribution(const double* p, const double* points, std::size_t n, int m);

 private:
  std::vector<double> limit_;                   // limit set min(p, q), n' x m row-major
  std::vector<std::pair<double, double>> pts_;  // m = 2 / 3 sweep buffers
  std::vector<std::size_t> order_;
  std::vector<std::pair<double, double>> stair_;
};

// Sparsity S = 1/(N-1) * sum_k sum_i (P_k(i+1) - P_k(i))^2, where P_k is objective k of the N
// points sorted ascending independently per objective [objective units^2]; 0 if N < 2.
// Throws std::invalid_argument on inconsistent lengths.
double sparsity(const Front& points);

}  // namespace pgmorl
