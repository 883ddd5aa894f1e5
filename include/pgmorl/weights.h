#pragma once
// Evenly spaced weight grids on the probability simplex. ROS-free,
// pure functions.
#include <cstddef>
#include <string>
#include <vector>

namespace pgmorl {

// Tolerance on the sum of a preference weight's entries (learner goals, selected tasks).
constexpr double kWeightSumTolerance = 1e-6;

// Why `w` is not a preference weight for m objectives: m entries, each finite and >= 0 (exactly:
// no round-off below zero), summing to 1 within kWeightSumTolerance. Empty when it is one. The
// learner refuses goals whose weight fails this, and every task the selection hands out passes it,
// so both sides apply one rule.
std::string preferenceWeightError(const std::vector<double>& w, std::size_t m);

// Depth-first enumeration of the reference's weight grid: every component but the last runs
// min_weight, min_weight + delta, ... by repeated floating-point addition while
// w < max_weight + delta/2 and (sum of earlier components) + w < 1 + delta/2; the last component
// is 1 - (sum of the others), unchecked. Lexicographic order, exact reference doubles, e.g.
// m = 2, delta = 0.2 -> 6 weights; m = 3, delta = 0.25 -> 15; m = 3, delta = 1/19 -> 210.
// Throws std::invalid_argument if m < 1, delta <= 0 or non-finite, or min_weight > max_weight.
std::vector<std::vector<double>> simplexWeightGrid(int m, double delta, double min_weight = 0.0,
                                                   double max_weight = 1.0);

}  // namespace pgmorl
