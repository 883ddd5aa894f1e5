// META's settings and task messages as data (meta.h): their checks and the env steps they cost.
// Simulator-free, so that the evolution's library, which hands META's tasks to the learners and
// checks what comes back, needs no physics (the training itself is meta.cpp).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "pgmorl_learner/meta.h"

namespace pgmorl_learner {

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("MetaConfig: " + what); }

}  // namespace

uint64_t MetaTaskSpec::envSteps() const {
  const int batches = kind == Kind::kTrain ? steps + 1 : steps;
  return static_cast<uint64_t>(batches) * static_cast<uint64_t>(fast_batch) * static_cast<uint64_t>(rollout_steps);
}

std::string MetaTaskOutcome::check(const MetaTaskSpec& spec) const {
  const auto n = [](auto v) { return std::to_string(v); };
  const pgmorl::NetShape& sh = spec.policy.shape;
  if (obs_rms.dim() != sh.obs_dim) return "obs_rms has " + n(obs_rms.dim()) + " components, expected " + n(sh.obs_dim);
  try {
    obs_rms.validate();
  } catch (const std::exception& e) {
    return e.what();
  }
  if (env_steps != spec.envSteps()) return "env_steps is " + n(env_steps) + ", expected " + n(spec.envSteps());
  if (spec.kind == MetaTaskSpec::Kind::kTrain) {
    if (batches.size() != static_cast<size_t>(spec.steps + 1))
      return "it has " + n(batches.size()) + " batches, expected " + n(spec.steps + 1);
    const size_t rows = static_cast<size_t>(spec.fast_batch) * static_cast<size_t>(spec.rollout_steps);
    for (size_t k = 0; k < batches.size(); ++k) {
      const MetaBatchData& b = batches[k];
      if (b.observations.size() != rows * sh.obs_dim || b.actions.size() != rows * sh.act_dim ||
          b.advantages.size() != rows)
        return "batch " + n(k) + " has " + n(b.observations.size()) + " / " + n(b.actions.size()) + " / " +
               n(b.advantages.size()) + " observation / action / advantage values, expected " + n(rows * sh.obs_dim) +
               " / " + n(rows * sh.act_dim) + " / " + n(rows);
      for (float v : b.observations)
        if (!std::isfinite(v)) return "batch " + n(k) + " has a non-finite observation";
      for (float v : b.actions)
        if (!std::isfinite(v)) return "batch " + n(k) + " has a non-finite action";
      for (double v : b.advantages)
        if (!std::isfinite(v)) return "batch " + n(k) + " has a non-finite advantage";
      if (!std::isfinite(b.mean_return)) return "batch " + n(k) + " has a non-finite mean return";
    }
  } else {
    if (actor.size() != spec.policy.actor.size())
      return "the adapted actor has " + n(actor.size()) + " parameters, expected " + n(spec.policy.actor.size());
    for (float v : actor)
      if (!std::isfinite(v)) return "the adapted actor has a non-finite parameter";
    if (objectives.size() != static_cast<size_t>(sh.obj_dim))
      return "objectives has " + n(objectives.size()) + " entries, expected " + n(sh.obj_dim);
    for (double v : objectives)
      if (!std::isfinite(v)) return "objectives has a non-finite entry";
  }
  return "";
}

void MetaConfig::validate() const {
  if (problem.empty()) bad("problem is empty");
  if (env_steps == 0) bad("env_steps must be > 0");
  if (hidden < 1 || hidden > 4096) bad("hidden must be in [1, 4096], got " + std::to_string(hidden));
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma must be in [0, 1]");
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) bad("gae_lambda must be in [0, 1]");
  if (fast_batch < 1) bad("fast_batch must be >= 1, got " + std::to_string(fast_batch));
  if (inner_steps < 1) bad("inner_steps must be >= 1, got " + std::to_string(inner_steps));
  if (!(fast_lr > 0) || !std::isfinite(fast_lr)) bad("fast_lr must be finite and > 0");
  if (meta_batch < 1) bad("meta_batch must be >= 1, got " + std::to_string(meta_batch));
  if (!(max_kl > 0) || !std::isfinite(max_kl)) bad("max_kl must be finite and > 0");
  if (cg_iters < 1) bad("cg_iters must be >= 1, got " + std::to_string(cg_iters));
  if (!(cg_damping >= 0) || !std::isfinite(cg_damping)) bad("cg_damping must be finite and >= 0");
  if (ls_max_steps < 1) bad("ls_max_steps must be >= 1, got " + std::to_string(ls_max_steps));
  if (!(ls_backtrack > 0 && ls_backtrack < 1)) bad("ls_backtrack must be in (0, 1)");
  if (!(adapt_fraction > 0 && adapt_fraction < 1)) bad("adapt_fraction must be in (0, 1)");
  if (adapt_weights < 0) bad("adapt_weights must be >= 0, got " + std::to_string(adapt_weights));
  if (adapt_steps < 1) bad("adapt_steps must be >= 1, got " + std::to_string(adapt_steps));
  if (eval_episodes < 0) bad("eval_episodes must be >= 0, got " + std::to_string(eval_episodes));
  if (num_threads < 1 || num_threads > 256) bad("num_threads must be in [1, 256], got " + std::to_string(num_threads));
  if (rollout_steps < 0) bad("rollout_steps must be >= 0, got " + std::to_string(rollout_steps));
}

std::string MetaConfig::identity() const {
  std::ostringstream o;
  o.precision(17);
  o << "problem=" << problem << " env_steps=" << env_steps << " seed=" << seed << " hidden=" << hidden
    << " gamma=" << gamma << " gae_lambda=" << gae_lambda << " fast_batch=" << fast_batch
    << " inner_steps=" << inner_steps << " fast_lr=" << fast_lr << " first_order=" << first_order
    << " meta_batch=" << meta_batch << " max_kl=" << max_kl << " cg_iters=" << cg_iters
    << " cg_damping=" << cg_damping << " ls_max_steps=" << ls_max_steps << " ls_backtrack=" << ls_backtrack
    << " adapt_fraction=" << adapt_fraction << " adapt_weights=" << adapt_weights << " adapt_steps=" << adapt_steps
    << " eval_episodes=" << eval_episodes << " rollout_steps=" << rollout_steps;
  return o.str();  // num_threads is left out: results do not depend on it
}

std::string MetaConfig::settingsYaml() const {
  // identity()'s "key=value" pairs, one per line; a value is a name or a number, so it reads back typed
  std::istringstream pairs(identity());
  std::string text = "meta:\n", pair;
  while (pairs >> pair) {
    const auto eq = pair.find('=');
    if (eq == std::string::npos) throw std::logic_error("MetaConfig::settingsYaml: '" + pair + "' is not key=value");
    text += "  " + pair.substr(0, eq) + ": " + pair.substr(eq + 1) + "\n";
  }
  return text;
}

}  // namespace pgmorl_learner
