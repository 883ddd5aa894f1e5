#pragma once
// What acting needs of a policy: the network shape, the actor's parameters and the observation
// normaliser (the Gaussian mean and its noise come from the actor, its inputs are normalised with
// obs_rms). Rollouts and evaluations take this view, in process and through sim_node alike, so the
// critic, the Adam moments and the objective normaliser, which only the learner's update reads,
// never travel to a simulator. Mirrors pgmorl_msgs/ActorPolicy.
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/running_stats.h"

namespace pgmorl {

struct ActorPolicy {
  NetShape shape;            // obj_dim: the objectives of the problem the policy is for
  std::vector<float> actor;  // GaussianActor::numParams(shape) floats, layout of network.h
  RunningMeanStd obs_rms;    // obs_dim entries [observation units]

  ActorPolicy() = default;
  // The actor part of a full state (copied). Implicit, so that whatever acts with an ActorPolicy
  // also takes the PolicyState it belongs to.
  ActorPolicy(const PolicyState& s);  // NOLINT(google-explicit-constructor)
  // Bit-exact equality of every field.
  bool operator==(const ActorPolicy& o) const;
};

}  // namespace pgmorl
