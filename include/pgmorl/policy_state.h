#pragma once
// Complete state of one MOPG policy: everything a task inherits (both networks, Adam moments
// and step count, learning rate, observation and objective normalisers). Mirrors
// pgmorl_msgs/PolicyState. Layouts of actor/critic: see network.h; adam_m / adam_v hold the
// actor's moments followed by the critic's.
#include <cstdint>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/running_stats.h"

namespace pgmorl {

struct PolicyState {
  NetShape shape;
  std::vector<float> actor;     // GaussianActor::numParams(shape) floats
  std::vector<float> critic;    // VectorCritic::numParams(shape) floats
  std::vector<float> adam_m;    // actor.size() + critic.size() first moments
  std::vector<float> adam_v;    // same layout, second moments
  uint64_t adam_step = 0;       // Adam steps taken so far [-]
  double learning_rate = 3e-4;  // learning rate of the last update [-]
  RunningMeanStd obs_rms;       // obs_dim entries [observation units]
  RunningMeanStd obj_rms;       // obj_dim entries, discounted-return statistics (var used) [objective units]

  // A new policy: orthogonal init (gain sqrt(2) hidden layers and value head, 1 mean head),
  // zero biases, log_std 0, zero Adam moments, fresh normalisers. Deterministic in `seed`.
  static PolicyState fresh(const NetShape& shape, uint64_t seed);
  // Throws std::invalid_argument("PolicyState::validate: ...") naming the offending field and
  // both sizes when any array does not fit `shape`, or a value is not finite.
  void validate() const;
  // Binary, versioned, bit-exact file round trip. Throw std::runtime_error naming the path on
  // I/O failure and std::invalid_argument("PolicyState::load: <path>: <field> ...") on a
  // malformed or wrong-version file. load() checks every stored dimension (1..kMaxFileDim) and
  // array length (the shape's exact length, and no more bytes than the file still holds) before
  // allocating, so a corrupt or truncated file costs no more memory than its own size; bytes
  // after the last field are refused too.
  void save(const std::string& path) const;
  static PolicyState load(const std::string& path);
  // Largest obs_dim / act_dim / obj_dim / hidden load() accepts (the largest problem has 376
  // observations; the bound keeps the length arithmetic far from overflow) [-].
  static constexpr int32_t kMaxFileDim = 1 << 16;
  // Bit-exact equality of every field.
  bool operator==(const PolicyState& o) const;
};

}  // namespace pgmorl
