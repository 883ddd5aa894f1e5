// One control step of a policy as evaluation computes it (policy_controller.h).
#include "pgmorl_sim/policy_controller.h"

#include <algorithm>
#include <stdexcept>

namespace pgmorl_sim {

PolicyController::PolicyController(const ProblemInfo& info)
    : info_(info), nobs_(info.obs_dim), mean_(info.act_dim) {}

void PolicyController::check(const ProblemInfo& info, const pgmorl::ActorPolicy& p) {
  const pgmorl::NetShape& s = p.shape;
  if (s.obs_dim != info.obs_dim || s.act_dim != info.act_dim || s.obj_dim != info.obj_dim)
    throw std::invalid_argument("policy dims (obs " + std::to_string(s.obs_dim) + ", act " + std::to_string(s.act_dim) +
                                ", obj " + std::to_string(s.obj_dim) + ") do not fit " + info.name + " (obs " +
                                std::to_string(info.obs_dim) + ", act " + std::to_string(info.act_dim) + ", obj " +
                                std::to_string(info.obj_dim) + ")");
  if (p.actor.size() != pgmorl::GaussianActor::numParams(s) || p.obs_rms.dim() != info.obs_dim)
    throw std::invalid_argument("policy actor parameters or observation normaliser do not fit its shape");
  p.obs_rms.validate();
}

void PolicyController::setPolicy(std::shared_ptr<const pgmorl::ActorPolicy> policy) {
  if (!policy) throw std::invalid_argument("PolicyController::setPolicy: no policy");
  check(info_, *policy);
  std::lock_guard<std::mutex> lock(mu_);
  policy_ = std::move(policy);
}

std::shared_ptr<const pgmorl::ActorPolicy> PolicyController::policy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return policy_;
}

void PolicyController::act(const double* obs, double* action) {
  const std::shared_ptr<const pgmorl::ActorPolicy> p = policy();
  if (!p) throw std::logic_error("PolicyController::act: no policy is active");
  p->obs_rms.normalize(obs, nobs_.data());
  pgmorl::GaussianActor::forwardMean(p->shape, p->actor.data(), nobs_.data(), 1, mean_.data(), cache_);
  for (int d = 0; d < info_.act_dim; ++d)
    action[d] = std::min(std::max(static_cast<double>(mean_[d]), info_.action_low[d]), info_.action_high[d]);
}

}  // namespace pgmorl_sim
