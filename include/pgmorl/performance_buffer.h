#pragma once
// Performance buffer of the population update (the paper's supplement B): the
// objective space is split into P_num direction buckets; each bucket keeps the P_size policies
// farthest from the reference point. Not thread-safe.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl {

// One stored policy: caller's id, objectives and distance to the reference.
struct BufferEntry {
  int64_t id = -1;        // caller-defined policy id
  Objectives objectives;  // [objective units], m entries
  double distance = 0.0;  // ||F - ref||_2 [objective units]
};

class PerformanceBuffer {
 public:
  // obj_dim m >= 2; num_buckets P_num >= 1 (m = 2: angle bins; m >= 3: directions = simplex grid
  // with step 1/(P_num - 1), so P_num >= 2, e.g. P_num 20 -> 210 directions for m = 3);
  // bucket_size P_size >= 1; ref empty = origin. Throws std::invalid_argument on bad values.
  PerformanceBuffer(int obj_dim, int num_buckets = 100, int bucket_size = 2, Objectives ref = {});

  // Bucket index of objectives f, or -1 if rejected (some f_k - ref_k < 1e-7, or m = 2 angle
  // outside the P_num bins). m = 2: theta = arccos(clip(f2/|f|)) from the objective-2 axis,
  // bucket floor(theta / (pi / (2 P_num))); m >= 3: direction with the largest dot product
  // (first on ties). Throws std::invalid_argument on a length mismatch or non-finite value.
  int bucketOf(const Objectives& f) const;

  // Offers a policy: placed before the first stored entry of its bucket with a smaller distance
  // (else appended), the bucket truncated to P_size. Returns true if it is stored now.
  bool insert(const Objectives& f, int64_t id);

  // Empties all buckets and inserts the candidates in order (ids: one per candidate).
  void rebuild(const Front& candidates, const std::vector<int64_t>& ids);

  // Population = concatenation of the buckets (bucket order, within a bucket descending distance).
  std::vector<BufferEntry> population() const;
  std::vector<int64_t> populationIds() const;

  void clear();
  int numBuckets() const { return static_cast<int>(buckets_.size()); }
  int bucketSize() const { return bucket_size_; }
  int objDim() const { return obj_dim_; }
  const std::vector<BufferEntry>& bucket(int b) const;  // throws std::out_of_range
  // Unit direction vectors of the buckets for m >= 3 (empty for m = 2).
  const std::vector<std::vector<double>>& directions() const { return directions_; }

 private:
  int obj_dim_;
  int bucket_size_;
  Objectives ref_;
  std::vector<std::vector<double>> directions_;
  std::vector<std::vector<BufferEntry>> buckets_;
};

}  // namespace pgmorl
