#pragma once
// Complete state of one MOPG policy: everything a task inherits (both networks, Adam moments
// and step count, learning rate, observation and objective normalisers). Mirrors
// pgmorl_msgs/PolicyState. Layouts of actor/critic: see network.h; adam_m / adam_v hold the
// actor's moments followed by the critic's.
#include <cstdint>
#include <iosfwd>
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
  // Binary, versioned, bit-exact file round trip: "PGMOPST\0", version 1 (uint32), then one
  // record of writePolicyState(). save() writes the file whole and renames it into place
  // (pgmorl::writeFileAtomic: complete or absent). Throw std::runtime_error naming the path on I/O failure and
  // std::invalid_argument("PolicyState::load: <path>: <field> ...") on a malformed or
  // wrong-version file (readPolicyState() has the checks); bytes after the record are refused too.
  void save(const std::string& path) const;
  static PolicyState load(const std::string& path);
  // Largest obs_dim / act_dim / obj_dim / hidden readPolicyState() accepts (the largest problem has 376
  // observations; the bound keeps the length arithmetic far from overflow) [-].
  static constexpr int32_t kMaxFileDim = 1 << 16;
  // Bit-exact equality of every field.
  bool operator==(const PolicyState& o) const;
};

// The one binary record of a policy state, shared by the policy file and the evolution checkpoint
// (host byte order): obs_dim, act_dim, obj_dim, hidden (int32 each); actor, critic, adam_m, adam_v
// (each a uint64 count and its floats); adam_step (uint64); learning_rate (double); obs_rms and
// obj_rms (mean and var as a uint64 count and doubles, then count as a double). Sets out's failbit
// when a write fails; the caller checks the stream.
void writePolicyState(std::ostream& out, const PolicyState& s);
// Reads one record from the stream's current position and validates it (PolicyState::validate),
// so what it returns is a well-formed state. Every dimension (1..PolicyState::kMaxFileDim) and
// array length (exactly the shape's) is checked, and every read against the bytes the stream still
// holds (for a seekable stream), before anything is allocated: a corrupt or truncated record costs
// no more memory than its own size. Throws std::invalid_argument("<where>: <field> ...") on a
// malformed record and std::runtime_error("<where>: ...") when the stream fails. Offsets in the
// messages count from the stream's start.
PolicyState readPolicyState(std::istream& in, const std::string& where);

}  // namespace pgmorl
