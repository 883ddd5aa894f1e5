#pragma once
// One control step of a policy, exactly as evaluation computes it (rollout.h, evaluate): the
// policy's own observation normaliser (frozen, clip 10, rounded to float), the actor's Gaussian
// mean, then the problem's action bounds. The env clips the same way again (Humanoid: MuJoCo clamps
// ctrl to the same ctrlrange), and clipping twice changes nothing, so the robot receives the action
// that evaluation applies. The active policy can be replaced from another thread at any time; a
// step uses the policy it found when it began, so a switch falls between two steps. ROS-free.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pgmorl/actor_policy.h"
#include "pgmorl/network.h"
#include "pgmorl_sim/env.h"

namespace pgmorl_sim {

class PolicyController {
 public:
  explicit PolicyController(const ProblemInfo& info);
  const ProblemInfo& info() const { return info_; }
  // Throws std::invalid_argument naming both when the policy does not fit the problem (the
  // previous policy stays active).
  void setPolicy(std::shared_ptr<const pgmorl::ActorPolicy> policy);
  std::shared_ptr<const pgmorl::ActorPolicy> policy() const;
  // action[act_dim] for obs[obs_dim]; std::logic_error when no policy was set. One thread at a time.
  void act(const double* obs, double* action);
  // Checks that `p` fits `info` (dims, parameter count, normaliser); throws std::invalid_argument.
  static void check(const ProblemInfo& info, const pgmorl::ActorPolicy& p);

 private:
  const ProblemInfo& info_;
  mutable std::mutex mu_;  // guards policy_ (the pointer only)
  std::shared_ptr<const pgmorl::ActorPolicy> policy_;
  std::vector<float> nobs_, mean_;
  pgmorl::MlpCache cache_;
};

}  // namespace pgmorl_sim
