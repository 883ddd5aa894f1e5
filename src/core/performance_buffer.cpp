// Performance buffer of the population update (the paper's supplement B).
#include "pgmorl/performance_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pgmorl/weights.h"

namespace pgmorl {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kRejectBelow = 1e-7;  // an objective (minus ref) below this is rejected
}  // namespace

PerformanceBuffer::PerformanceBuffer(int obj_dim, int num_buckets, int bucket_size, Objectives ref)
    : obj_dim_(obj_dim), bucket_size_(bucket_size), ref_(std::move(ref)) {
  if (obj_dim < 2) {
    throw std::invalid_argument("PerformanceBuffer::PerformanceBuffer: obj_dim must be >= 2, got " +
                                std::to_string(obj_dim));
  }
  if (num_buckets < (obj_dim == 2 ? 1 : 2)) {
    throw std::invalid_argument("PerformanceBuffer::PerformanceBuffer: num_buckets must be >= " +
                                std::string(obj_dim == 2 ? "1" : "2") + " for " +
                                std::to_string(obj_dim) + " objectives, got " +
                                std::to_string(num_buckets));
  }
  if (bucket_size < 1) {
    throw std::invalid_argument("PerformanceBuffer::PerformanceBuffer: bucket_size must be >= 1, got " +
                                std::to_string(bucket_size));
  }
  if (ref_.empty()) ref_.assign(obj_dim, 0.0);
  if (static_cast<int>(ref_.size()) != obj_dim) {
    throw std::invalid_argument("PerformanceBuffer::PerformanceBuffer: ref has " +
                                std::to_string(ref_.size()) + " entries, obj_dim is " +
                                std::to_string(obj_dim));
  }
  for (double r : ref_) {
    if (!std::isfinite(r)) {
      throw std::invalid_argument("PerformanceBuffer::PerformanceBuffer: ref is not finite");
    }
  }
  if (obj_dim == 2) {
    buckets_.resize(num_buckets);
  } else {
    directions_ = simplexWeightGrid(obj_dim, 1.0 / (num_buckets - 1));
    for (auto& d : directions_) {
      double norm = 0.0;
      for (double v : d) norm += v * v;
      norm = std::sqrt(norm);
      for (double& v : d) v /= norm;
    }
    buckets_.resize(directions_.size());
  }
}

int PerformanceBuffer::bucketOf(const Objectives& f) const {
  if (static_cast<int>(f.size()) != obj_dim_) {
    throw std::invalid_argument("PerformanceBuffer::bucketOf: objectives have " +
                                std::to_string(f.size()) + " entries, the buffer has " +
                                std::to_string(obj_dim_));
  }
  std::vector<double> g(obj_dim_);
  double norm2 = 0.0;
  for (int k = 0; k < obj_dim_; ++k) {
    if (!std::isfinite(f[k])) {
      throw std::invalid_argument("PerformanceBuffer::bucketOf: objective " + std::to_string(k) +
                                  " is not finite");
    }
    g[k] = f[k] - ref_[k];
    norm2 += g[k] * g[k];
  }
  if (*std::min_element(g.begin(), g.end()) < kRejectBelow) return -1;
  if (obj_dim_ == 2) {
    const double c = std::clamp(g[1] / std::sqrt(norm2), -1.0, 1.0);
    const double theta = std::acos(c);  // from the objective-2 axis, in [0, pi/2]
    const double b = std::floor(theta / (kPi / (2.0 * numBuckets())));
    if (b < 0.0 || b > numBuckets() - 1) return -1;
    return static_cast<int>(b);
  }
  int best = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < directions_.size(); ++i) {
    double dot = 0.0;
    for (int k = 0; k < obj_dim_; ++k) dot += directions_[i][k] * g[k];
    if (dot > best_dot) {
      best_dot = dot;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool PerformanceBuffer::insert(const Objectives& f, int64_t id) {
  const int b = bucketOf(f);
  if (b < 0) return false;
  double d2 = 0.0;
  for (int k = 0; k < obj_dim_; ++k) d2 += (f[k] - ref_[k]) * (f[k] - ref_[k]);
  BufferEntry e{id, f, std::sqrt(d2)};
  auto& bucket = buckets_[b];
  auto pos = std::find_if(bucket.begin(), bucket.end(),
                          [&](const BufferEntry& q) { return q.distance < e.distance; });
  const std::size_t at = static_cast<std::size_t>(pos - bucket.begin());
  if (at >= static_cast<std::size_t>(bucket_size_)) return false;  // full and not farther
  bucket.insert(pos, std::move(e));
  if (bucket.size() > static_cast<std::size_t>(bucket_size_)) bucket.pop_back();
  return true;
}

void PerformanceBuffer::rebuild(const Front& candidates, const std::vector<int64_t>& ids) {
  if (ids.size() != candidates.size()) {
    throw std::invalid_argument("PerformanceBuffer::rebuild: " + std::to_string(ids.size()) +
                                " ids for " + std::to_string(candidates.size()) + " candidates");
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (static_cast<int>(candidates[i].size()) != obj_dim_) {
      throw std::invalid_argument("PerformanceBuffer::rebuild: candidate " + std::to_string(i) +
                                  " has " + std::to_string(candidates[i].size()) +
                                  " objectives, the buffer has " + std::to_string(obj_dim_));
    }
  }
  clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) insert(candidates[i], ids[i]);
}

std::vector<BufferEntry> PerformanceBuffer::population() const {
  std::vector<BufferEntry> out;
  for (const auto& b : buckets_) out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::vector<int64_t> PerformanceBuffer::populationIds() const {
  std::vector<int64_t> out;
  for (const auto& b : buckets_) {
    for (const auto& e : b) out.push_back(e.id);
  }
  return out;
}

void PerformanceBuffer::clear() {
  for (auto& b : buckets_) b.clear();
}

const std::vector<BufferEntry>& PerformanceBuffer::bucket(int b) const {
  if (b < 0 || b >= numBuckets()) {
    throw std::out_of_range("PerformanceBuffer::bucket: index " + std::to_string(b) +
                            " outside [0, " + std::to_string(numBuckets()) + ")");
  }
  return buckets_[b];
}

}  // namespace pgmorl
