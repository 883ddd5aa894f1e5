#include "pgmorl/running_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pgmorl {

RunningMeanStd::RunningMeanStd(int dim) : count(1e-4) {
  if (dim < 0) throw std::invalid_argument("RunningMeanStd::RunningMeanStd: negative dim " + std::to_string(dim));
  mean.assign(dim, 0.0);
  var.assign(dim, 1.0);
}

int RunningMeanStd::dim() const { return static_cast<int>(mean.size()); }

void RunningMeanStd::update(const double* batch, int rows) {
  if (rows <= 0) return;
  const int d = dim();
  const double n = static_cast<double>(rows);
  const double tot = count + n;
  for (int j = 0; j < d; ++j) {
    // two-pass batch mean and population variance of component j
    double bm = 0.0;
    for (int r = 0; r < rows; ++r) bm += batch[r * d + j];
    bm /= n;
    double bv = 0.0;
    for (int r = 0; r < rows; ++r) {
      const double c = batch[r * d + j] - bm;
      bv += c * c;
    }
    bv /= n;
    const double delta = bm - mean[j];
    const double m2 = var[j] * count + bv * n + delta * delta * count * n / tot;
    mean[j] = mean[j] + delta * n / tot;
    var[j] = m2 / tot;
  }
  count = tot;
}

void RunningMeanStd::normalize(const double* x, float* out, double clip) const {
  const int d = dim();
  for (int j = 0; j < d; ++j) {
    const double z = (x[j] - mean[j]) / std::sqrt(var[j] + 1e-8);
    out[j] = static_cast<float>(std::min(clip, std::max(-clip, z)));
  }
}

void RunningMeanStd::normalize(const double* x, double* out, double clip) const {
  const int d = dim();
  for (int j = 0; j < d; ++j) {
    const double z = (x[j] - mean[j]) / std::sqrt(var[j] + 1e-8);
    out[j] = std::min(clip, std::max(-clip, z));
  }
}

void RunningMeanStd::validate() const {
  if (var.size() != mean.size())
    throw std::invalid_argument("RunningMeanStd::validate: var has " + std::to_string(var.size()) +
                                " entries but mean has " + std::to_string(mean.size()));
  if (!(count > 0.0) || !std::isfinite(count))
    throw std::invalid_argument("RunningMeanStd::validate: count must be finite and > 0, got " + std::to_string(count));
  for (size_t j = 0; j < mean.size(); ++j) {
    if (!std::isfinite(mean[j]) || !std::isfinite(var[j]) || var[j] < 0.0)
      throw std::invalid_argument("RunningMeanStd::validate: entry " + std::to_string(j) +
                                  " not finite or negative variance");
  }
}

bool RunningMeanStd::operator==(const RunningMeanStd& o) const {
  return mean == o.mean && var == o.var && count == o.count;
}

}  // namespace pgmorl
