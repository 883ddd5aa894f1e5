// Simplex weight grid of the warm-up stage.
#include "pgmorl/weights.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pgmorl {

namespace {

// Depth-first: component `k` of `w` runs over its values, `sum` = sum of components 0..k-1.
void enumerate(int k, int m, double sum, double delta, double min_weight, double max_weight,
               std::vector<double>& w, std::vector<std::vector<double>>& out) {
  if (k == m - 1) {
    w[k] = 1.0 - sum;
    out.push_back(w);
    return;
  }
  for (double v = min_weight; v < max_weight + delta / 2.0 && sum + v < 1.0 + delta / 2.0;
       v += delta) {
    // a step below the spacing of doubles near v would never end the loop
    if (v + delta == v) throw std::invalid_argument("simplexWeightGrid: delta is too small to step from " + std::to_string(v));
    if (out.size() > 10000000) throw std::invalid_argument("simplexWeightGrid: more than 10^7 weights; delta is too small");
    w[k] = v;
    enumerate(k + 1, m, sum + v, delta, min_weight, max_weight, w, out);
  }
}

}  // namespace

std::vector<std::vector<double>> simplexWeightGrid(int m, double delta, double min_weight,
                                                   double max_weight) {
  if (m < 1) throw std::invalid_argument("simplexWeightGrid: m must be >= 1, got " + std::to_string(m));
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw std::invalid_argument("simplexWeightGrid: delta must be finite and > 0, got " +
                                std::to_string(delta));
  }
  if (!std::isfinite(min_weight) || !std::isfinite(max_weight) || min_weight > max_weight) {
    throw std::invalid_argument("simplexWeightGrid: need finite min_weight <= max_weight, got " +
                                std::to_string(min_weight) + " > " + std::to_string(max_weight));
  }
  std::vector<std::vector<double>> out;
  std::vector<double> w(m, 0.0);
  enumerate(0, m, 0.0, delta, min_weight, max_weight, w, out);
  return out;
}

std::string preferenceWeightError(const std::vector<double>& w, std::size_t m) {
  if (w.size() != m) {
    return "weight has " + std::to_string(w.size()) + " entries, expected " + std::to_string(m);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(w[i]) || w[i] < 0.0) {
      std::ostringstream os;
      os.precision(17);
      os << "weight[" << i << "] is " << w[i] << ", expected a finite value >= 0";
      return os.str();
    }
    sum += w[i];
  }
  if (std::fabs(sum - 1.0) > kWeightSumTolerance) {
    std::ostringstream os;
    os.precision(17);
    os << "weight sums to " << sum << ", expected 1";
    return os.str();
  }
  return {};
}

}  // namespace pgmorl
