#pragma once
// Seeded pseudo-random generator of the core (xoshiro256** seeded by splitmix64): the same
// sequence on every platform for the same seed. Not thread-safe: one Rng per thread.
#include <cstdint>
#include <vector>

namespace pgmorl {

class Rng {
 public:
  // Seeds the four state words from `seed` with splitmix64.
  explicit Rng(uint64_t seed = 0);
  // Re-seeds in place (drops any cached normal deviate).
  void seed(uint64_t seed);
  // Next raw 64-bit output.
  uint64_t next();
  // Uniform double in [0, 1) with 53 random bits.
  double uniform();
  // Standard normal deviate (Box-Muller on two uniforms; the second deviate is cached).
  double normal();
  // Uniform integer in [0, n), unbiased (rejection); n must be > 0.
  uint64_t uniformInt(uint64_t n);
  // Fisher-Yates shuffle of `v` in place.
  void shuffle(std::vector<int>& v);

 private:
  uint64_t s_[4];
  bool has_cached_ = false;
  double cached_ = 0.0;
};

}  // namespace pgmorl
