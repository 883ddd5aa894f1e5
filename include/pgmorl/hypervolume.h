#pragma once
// Hypervolume and sparsity of a set of objective vectors (implementation_facts §7). Objectives
// are MAXIMISED; the hypervolume is the Lebesgue measure of the union of the boxes [ref, p] over
// the points p that are strictly better than the reference point in EVERY objective (any other
// point contributes nothing). ROS-free, no shared state: thread-safe on distinct arguments.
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

// Sparsity S = 1/(N-1) * sum_k sum_i (P_k(i+1) - P_k(i))^2, where P_k is objective k of the N
// points sorted ascending independently per objective [objective units^2]; 0 if N < 2.
// Throws std::invalid_argument on inconsistent lengths.
double sparsity(const Front& points);

}  // namespace pgmorl
