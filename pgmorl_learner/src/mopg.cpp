#include "pgmorl_learner/mopg.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "pgmorl/limits.h"

namespace pgmorl_learner {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kHalfLog2Pi = 0.91893853320467274178;

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}
}  // namespace

// ---------------- MopgConfig ----------------
void MopgConfig::validate() const {
  const std::string w = "MopgConfig::validate";
  // each setting against its declared range; where the maximum is a node's max_* default the node
  // checks it against its own parameter, so that a learner started with more accepts more
  auto check = [&w](const pgmorl::Limit& l, double value) {
    if (pgmorl::withinLimit(l, value)) return;
    if (!l.node_max)
      bad(w, std::string(l.name) + " must be in " + pgmorl::formatRange(l) + ", got " + pgmorl::formatNumber(value));
    if (!(value >= l.min))
      bad(w,
          std::string(l.name) + " must be >= " + pgmorl::formatNumber(l.min) + ", got " + pgmorl::formatNumber(value));
  };
#define PGMORL_MOPG_CHECK(name, ...) check(pgmorl::limits::name, name);
  PGMORL_LEARNER_SETTINGS(PGMORL_MOPG_CHECK)
#undef PGMORL_MOPG_CHECK
  check(pgmorl::limits::total_iterations, total_iterations);
  const int64_t batch = static_cast<int64_t>(steps_per_env) * num_envs;
  if (batch > kMaxBatchSteps)
    bad(w, "batch steps_per_env * num_envs = " + std::to_string(batch) + " is more than " +
               std::to_string(kMaxBatchSteps));
  if (batch < minibatches)
    bad(w, "batch " + std::to_string(batch) + " smaller than minibatches " + std::to_string(minibatches));
}

uint64_t batchBytesPerStep(const pgmorl::NetShape& shape, int minibatches) {
  const uint64_t o = static_cast<uint64_t>(shape.obs_dim), a = static_cast<uint64_t>(shape.act_dim),
                 m = static_cast<uint64_t>(shape.obj_dim), h = static_cast<uint64_t>(shape.hidden);
  // Trajectory: float observations, actions and log-probability, double rewards, three flags
  const uint64_t trajectory = 4 * o + 4 * a + 4 + 8 * m + 3;
  // update: norm_rewards_, values_, returns_, gae_adv_ (double, m each), vals_f_, ret_f_ (float, m
  // each), scalar_adv_ (double), adv_f_ (float), perm_ (int)
  const uint64_t update = 4 * 8 * m + 2 * 4 * m + 8 + 4 + 4;
  // VectorCritic::forward over all N rows: MlpCache x, h1, h2, output (float), and Eigen's packed
  // copy of a product's right-hand side (at most its k x N floats, k <= max(obs_dim, hidden))
  const uint64_t forward = 4 * o + 2 * 4 * h + 4 * m + 4 * std::max(o, h);
  // through a sim_node the reply arrives serialised and is deserialised while the previous
  // Trajectory still exists: two more Trajectories
  const uint64_t reply = 2 * trajectory;
  // per minibatch row: both caches (x, h1, h2, d1, d2, output) and the mb_* buffers
  const uint64_t mb_row = 2 * (4 * o + 4 * 4 * h) + 4 * a + 4 * m + (4 * o + 4 * a + 4 + 4 + 8 * m);
  const uint64_t mb = static_cast<uint64_t>(std::max(1, minibatches));
  return trajectory + update + std::max(forward, reply) + (mb_row + mb - 1) / mb;
}

// ---------------- Adam ----------------
void adamStep(float* p, const float* g, float* m, float* v, size_t n, uint64_t step, double lr, double beta1,
              double beta2, double eps) {
  if (step < 1) bad("adamStep", "step must be >= 1");
  const double bc1 = 1.0 - std::pow(beta1, static_cast<double>(step));
  const double bc2 = 1.0 - std::pow(beta2, static_cast<double>(step));
  const float step_size = static_cast<float>(lr / bc1);
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bc2));
  const float b1 = static_cast<float>(beta1), b2 = static_cast<float>(beta2);
  const float c1 = static_cast<float>(1.0 - beta1), c2 = static_cast<float>(1.0 - beta2);  // as torch: 1-beta in double
  const float e = static_cast<float>(eps);
  for (size_t i = 0; i < n; ++i) {
    m[i] = b1 * m[i] + c1 * g[i];
    v[i] = b2 * v[i] + c2 * g[i] * g[i];
    const float denom = std::sqrt(v[i]) * inv_sqrt_bc2 + e;
    p[i] -= step_size * m[i] / denom;
  }
}

// ---------------- RewardScaler ----------------
RewardScaler::RewardScaler(int num_envs, int obj_dim, double gamma, double clip)
    : num_envs_(num_envs), obj_dim_(obj_dim), gamma_(gamma), clip_(clip) {
  if (num_envs < 1 || obj_dim < 1) bad("RewardScaler::RewardScaler", "num_envs and obj_dim must be >= 1");
  g_.assign(static_cast<size_t>(num_envs) * obj_dim, 0.0);
}

void RewardScaler::scale(const pgmorl_sim::Trajectory& tr, pgmorl::RunningMeanStd& rms, std::vector<double>& out) {
  if (tr.num_envs != num_envs_ || tr.obj_dim != obj_dim_)
    bad("RewardScaler::scale", "trajectory has E " + std::to_string(tr.num_envs) + " / obj_dim " +
                                   std::to_string(tr.obj_dim) + ", scaler has " + std::to_string(num_envs_) + " / " +
                                   std::to_string(obj_dim_));
  if (rms.dim() != obj_dim_)
    bad("RewardScaler::scale", "obj_rms has " + std::to_string(rms.dim()) + " entries, obj_dim is " +
                                   std::to_string(obj_dim_));
  const int E = num_envs_, m = obj_dim_, T = tr.steps_per_env;
  out.resize(static_cast<size_t>(T) * E * m);
  for (int t = 0; t < T; ++t) {
    const size_t row = static_cast<size_t>(t) * E;
    for (int e = 0; e < E; ++e)
      for (int k = 0; k < m; ++k) g_[e * m + k] = gamma_ * g_[e * m + k] + tr.rewards[(row + e) * m + k];
    rms.update(g_.data(), E);
    for (int k = 0; k < m; ++k) {
      const double s = std::sqrt(rms.var[k] + 1e-8);
      for (int e = 0; e < E; ++e) {
        const double r = tr.rewards[(row + e) * m + k] / s;
        out[(row + e) * m + k] = std::min(clip_, std::max(-clip_, r));
      }
    }
    for (int e = 0; e < E; ++e)
      if (tr.terminated[row + e] || tr.truncated[row + e] || tr.unstable[row + e])
        std::fill(g_.begin() + e * m, g_.begin() + (e + 1) * m, 0.0);
  }
}

// ---------------- GAE ----------------
void computeGae(int T, int E, int m, const double* rew, const double* val, const double* last_val,
                const uint8_t* term, const uint8_t* trunc, const uint8_t* unst, double gamma, double lambda,
                double* ret, double* adv) {
  for (int e = 0; e < E; ++e)
    for (int k = 0; k < m; ++k) {
      double gae = 0.0;
      double next_v = last_val[e * m + k];
      for (int t = T - 1; t >= 0; --t) {
        const size_t i = static_cast<size_t>(t) * E + e;
        const bool done = term[i] || trunc[i] || unst[i];
        const double mask = done ? 0.0 : 1.0;  // masks[t+1]
        const double v = val[i * m + k];
        const double delta = rew[i * m + k] + gamma * next_v * mask - v;
        gae = delta + gamma * lambda * mask * gae;
        if (trunc[i]) gae = 0.0;  // bad_masks[t+1] = 0: return of a time-limit step = its own value
        ret[i * m + k] = gae + v;
        adv[i * m + k] = gae;
        next_v = v;
      }
    }
}

// ---------------- losses ----------------
double actorLoss(const pgmorl::NetShape& s, const float* actor, const float* obs, const float* actions,
                 const float* old_logp, const float* adv, int B, double clip, double entropy_coef,
                 pgmorl::MlpCache& cache, std::vector<float>& scratch, float* grad, ActorStats* stats) {
  const int ad = s.act_dim;
  const size_t trunk = pgmorl::mlpNumParams(s.obs_dim, s.hidden, ad);
  const float* log_std = actor + trunk;
  scratch.resize(static_cast<size_t>(2) * B * ad);
  float* mean = scratch.data();
  float* dmean = mean + static_cast<size_t>(B) * ad;
  pgmorl::mlpForward(actor, s.obs_dim, s.hidden, ad, obs, B, cache, mean);
  double lsum = 0.0, inv_sd[64];
  std::vector<double> inv_big;
  double* isd = inv_sd;
  if (ad > 64) {
    inv_big.resize(ad);
    isd = inv_big.data();
  }
  for (int d = 0; d < ad; ++d) {
    lsum += log_std[d];
    isd[d] = std::exp(-static_cast<double>(log_std[d]));
  }
  double gls[64] = {0};
  std::vector<double> gls_big;
  double* gl = gls;
  if (ad > 64) {
    gls_big.assign(ad, 0.0);
    gl = gls_big.data();
  }
  double loss = 0.0, kl = 0.0, clipped = 0.0;
  const double inv_b = 1.0 / B;
  for (int i = 0; i < B; ++i) {
    const float* a = actions + static_cast<size_t>(i) * ad;
    const float* mu = mean + static_cast<size_t>(i) * ad;
    double lp = -lsum - ad * kHalfLog2Pi;
    for (int d = 0; d < ad; ++d) {
      const double z = (static_cast<double>(a[d]) - mu[d]) * isd[d];
      lp -= 0.5 * z * z;
    }
    const double logratio = lp - old_logp[i];
    const double ratio = std::exp(logratio);
    const double A = adv[i];
    const double s1 = ratio * A;
    const double rc = std::min(1.0 + clip, std::max(1.0 - clip, ratio));
    const double s2 = rc * A;
    loss -= std::min(s1, s2) * inv_b;
    kl += ((ratio - 1.0) - logratio) * inv_b;
    if (std::abs(ratio - 1.0) > clip) clipped += inv_b;
    // d loss / d logp_i: the surrogate that min() picked; the clipped branch is flat outside the range
    const double c = (s1 <= s2 || rc == ratio) ? -ratio * A * inv_b : 0.0;
    float* dm = dmean + static_cast<size_t>(i) * ad;
    for (int d = 0; d < ad; ++d) {
      const double z = (static_cast<double>(a[d]) - mu[d]) * isd[d];
      dm[d] = static_cast<float>(c * z * isd[d]);  // dlogp/dmu = z / sd
      gl[d] += c * (z * z - 1.0);                   // dlogp/dlog_std = z^2 - 1
    }
  }
  const double entropy = lsum + ad * (0.5 + kHalfLog2Pi);
  loss -= entropy_coef * entropy;
  if (grad) {
    pgmorl::mlpBackward(actor, s.obs_dim, s.hidden, ad, obs, B, cache, dmean, grad);
    for (int d = 0; d < ad; ++d) grad[trunk + d] += static_cast<float>(gl[d] - entropy_coef);
  }
  if (stats) {
    stats->policy_loss = loss + entropy_coef * entropy;
    stats->approx_kl = kl;
    stats->clip_fraction = clipped;
    stats->entropy = entropy;
  }
  return loss;
}

double criticLoss(const pgmorl::NetShape& s, const float* critic, const float* obs, const float* returns,
                  const float* old_values, int B, double clip, double value_coef, pgmorl::MlpCache& cache,
                  std::vector<float>& scratch, float* grad, double* value_loss) {
  const int m = s.obj_dim;
  const size_t n = static_cast<size_t>(B) * m;
  scratch.resize(2 * n);
  float* v = scratch.data();
  float* dv = v + n;
  pgmorl::mlpForward(critic, s.obs_dim, s.hidden, m, obs, B, cache, v);
  double sum = 0.0;
  const double scale = value_coef * 0.5 / static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double V = v[i], R = returns[i], Vo = old_values[i];
    const double dvo = V - Vo;
    const double dvc = std::min(clip, std::max(-clip, dvo));
    const double d1 = V - R, d2 = Vo + dvc - R;
    const double l1 = d1 * d1, l2 = d2 * d2;
    double g;
    if (l1 >= l2) {
      sum += l1;
      g = 2.0 * d1;
    } else {
      sum += l2;
      g = (dvc == dvo) ? 2.0 * d2 : 0.0;  // the clipped prediction is flat outside the clip range
    }
    dv[i] = static_cast<float>(scale * g);
  }
  const double vl = 0.5 * sum / static_cast<double>(n);
  if (value_loss) *value_loss = vl;
  if (grad) pgmorl::mlpBackward(critic, s.obs_dim, s.hidden, m, obs, B, cache, dv, grad);
  return value_coef * vl;
}

// ---------------- MopgLearner ----------------
MopgLearner::MopgLearner(const MopgConfig& cfg, pgmorl::PolicyState state, std::vector<double> weight,
                         uint64_t env_seed, RolloutFn rollout, EvalFn eval)
    : cfg_(cfg),
      state_(std::move(state)),
      weight_(std::move(weight)),
      env_seed_(env_seed),
      rollout_(std::move(rollout)),
      eval_(std::move(eval)),
      scaler_(cfg.num_envs, std::max(1, state_.shape.obj_dim), cfg.gamma, cfg.reward_clip) {
  const std::string w = "MopgLearner::MopgLearner";
  cfg_.validate();
  if (!rollout_ || !eval_) bad(w, "a rollout and an evaluation function are required");
  const int obj_dim = state_.shape.obj_dim;
  if (static_cast<int>(weight_.size()) != obj_dim)
    bad(w, "weight has " + std::to_string(weight_.size()) + " entries but the policy has " + std::to_string(obj_dim) +
               " objectives");
  for (double x : weight_)
    if (!std::isfinite(x)) bad(w, "weight entries must be finite");
  state_.validate();
  const size_t N = static_cast<size_t>(cfg_.steps_per_env) * cfg_.num_envs;
  const int m = state_.shape.obj_dim;
  const int mb = static_cast<int>(N) / cfg_.minibatches;
  values_.resize(N * m);
  returns_.resize(N * m);
  gae_adv_.resize(N * m);
  scalar_adv_.resize(N);
  vals_f_.resize(N * m);
  last_vals_f_.resize(static_cast<size_t>(cfg_.num_envs) * m);
  last_values_.resize(static_cast<size_t>(cfg_.num_envs) * m);
  ret_f_.resize(N * m);
  adv_f_.resize(N);
  perm_.resize(N);
  mb_obs_.resize(static_cast<size_t>(mb) * state_.shape.obs_dim);
  mb_act_.resize(static_cast<size_t>(mb) * state_.shape.act_dim);
  mb_logp_.resize(mb);
  mb_adv_.resize(mb);
  mb_ret_.resize(static_cast<size_t>(mb) * m);
  mb_vold_.resize(static_cast<size_t>(mb) * m);
  grad_.resize(state_.actor.size() + state_.critic.size());
}

MopgLearner::~MopgLearner() = default;

IterationReport MopgLearner::iterate(uint32_t j) {
  IterationReport rep = collect(j);
  auto t0 = Clock::now();
  update(rep);
  rep.update_seconds += secondsSince(t0);

  t0 = Clock::now();
  pgmorl_sim::EvalResult ev = evaluate();
  rep.objectives = ev.mean_objectives;
  rep.eval_lengths = ev.episode_lengths;
  rep.eval_seconds = secondsSince(t0);
  rep.sim_eval_seconds = ev.sim_seconds;
  for (uint32_t len : ev.episode_lengths) rep.eval_steps += len;
  const double total = rep.rollout_seconds + rep.update_seconds + rep.eval_seconds;
  rep.env_steps_per_sec = total > 0 ? rep.env_steps / total : 0.0;
  return rep;
}

IterationReport MopgLearner::collect(uint32_t j) {
  IterationReport rep;
  rep.global_iteration = j;
  const double lr = cfg_.lr * (1.0 - static_cast<double>(j) * cfg_.lr_decay_ratio / cfg_.total_iterations);
  state_.learning_rate = lr;
  rep.learning_rate = lr;

  auto t0 = Clock::now();
  rollout_(state_, cfg_.steps_per_env, static_cast<uint64_t>(j), traj_);
  traj_.validate();
  const pgmorl::NetShape& shape = state_.shape;
  if (traj_.num_envs != cfg_.num_envs || traj_.steps_per_env != cfg_.steps_per_env ||
      traj_.obs_dim != shape.obs_dim || traj_.act_dim != shape.act_dim || traj_.obj_dim != shape.obj_dim)
    bad("MopgLearner::iterate", "rollout returned E " + std::to_string(traj_.num_envs) + " x T " +
                                    std::to_string(traj_.steps_per_env) + ", expected " +
                                    std::to_string(cfg_.num_envs) + " x " + std::to_string(cfg_.steps_per_env));
  state_.obs_rms = traj_.obs_stats;
  rep.rollout_seconds = secondsSince(t0);
  rep.sim_rollout_seconds = traj_.sim_seconds;
  rep.physics_seconds = traj_.physics_seconds;
  rep.policy_seconds = traj_.policy_seconds;
  rep.rollout_threads = traj_.threads;
  rep.env_steps = static_cast<uint64_t>(traj_.num_envs) * traj_.steps_per_env;
  rep.train_episode_objectives = traj_.episode_objectives;
  t0 = Clock::now();
  prepare(j);
  rep.update_seconds = secondsSince(t0);
  return rep;
}

pgmorl_sim::EvalResult MopgLearner::evaluate() { return eval_(state_, cfg_.eval_episodes, env_seed_); }

void MopgLearner::prepare(uint32_t j) {
  const pgmorl::NetShape& s = state_.shape;
  const int E = cfg_.num_envs, T = cfg_.steps_per_env, m = s.obj_dim;
  const int N = E * T;

  // 1. per-objective reward scaling (post hoc, step order; G persists across iterations)
  scaler_.scale(traj_, state_.obj_rms, norm_rewards_);
  // 2. value predictions of the (unchanged) critic on the rollout's observations and the final ones
  pgmorl::VectorCritic::forward(s, state_.critic.data(), traj_.observations.data(), N, vals_f_.data(), cache_c_);
  pgmorl::VectorCritic::forward(s, state_.critic.data(), traj_.final_observations.data(), E, last_vals_f_.data(),
                                cache_c_);
  for (size_t i = 0; i < values_.size(); ++i) values_[i] = vals_f_[i];
  for (size_t i = 0; i < last_values_.size(); ++i) last_values_[i] = last_vals_f_[i];
  // 3. GAE per objective in normalised units
  computeGae(T, E, m, norm_rewards_.data(), values_.data(), last_values_.data(), traj_.terminated.data(),
             traj_.truncated.data(), traj_.unstable.data(), cfg_.gamma, cfg_.gae_lambda, returns_.data(),
             gae_adv_.data());
  // 4. de-normalise, scalarise with the weight, normalise the scalar advantages (unbiased std)
  double wscale[16];
  std::vector<double> wbig;
  double* ws = wscale;
  if (m > 16) {
    wbig.resize(m);
    ws = wbig.data();
  }
  for (int k = 0; k < m; ++k) ws[k] = weight_[k] * std::sqrt(state_.obj_rms.var[k] + 1e-8);
  double mean = 0.0;
  for (int i = 0; i < N; ++i) {
    double a = 0.0;
    for (int k = 0; k < m; ++k) a += ws[k] * (returns_[static_cast<size_t>(i) * m + k] - values_[static_cast<size_t>(i) * m + k]);
    scalar_adv_[i] = a;
    mean += a;
  }
  mean /= N;
  double var = 0.0;
  for (int i = 0; i < N; ++i) var += (scalar_adv_[i] - mean) * (scalar_adv_[i] - mean);
  const double sd = std::sqrt(var / std::max(1, N - 1));
  for (int i = 0; i < N; ++i) {
    scalar_adv_[i] = (scalar_adv_[i] - mean) / (sd + 1e-5);
    adv_f_[i] = static_cast<float>(scalar_adv_[i]);
  }
  for (size_t i = 0; i < returns_.size(); ++i) ret_f_[i] = static_cast<float>(returns_[i]);

  rng_.seed(static_cast<uint64_t>(j) * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
  std::iota(perm_.begin(), perm_.end(), 0);
}

void MopgLearner::beginEpoch() {
  std::iota(perm_.begin(), perm_.end(), 0);
  rng_.shuffle(perm_);
}

double MopgLearner::minibatchGradient(int b, float* grad, ActorStats* stats, double* value_loss) {
  const pgmorl::NetShape& s = state_.shape;
  const int m = s.obj_dim, od = s.obs_dim, ad = s.act_dim;
  const int mb = static_cast<int>(perm_.size()) / cfg_.minibatches;
  const size_t na = state_.actor.size(), nc = state_.critic.size();
  for (int r = 0; r < mb; ++r) {
    const int i = perm_[static_cast<size_t>(b) * mb + r];
    std::copy_n(&traj_.observations[static_cast<size_t>(i) * od], od, &mb_obs_[static_cast<size_t>(r) * od]);
    std::copy_n(&traj_.actions[static_cast<size_t>(i) * ad], ad, &mb_act_[static_cast<size_t>(r) * ad]);
    mb_logp_[r] = traj_.log_probs[i];
    mb_adv_[r] = adv_f_[i];
    std::copy_n(&ret_f_[static_cast<size_t>(i) * m], m, &mb_ret_[static_cast<size_t>(r) * m]);
    std::copy_n(&vals_f_[static_cast<size_t>(i) * m], m, &mb_vold_[static_cast<size_t>(r) * m]);
  }
  std::fill(grad, grad + na + nc, 0.0f);
  actorLoss(s, state_.actor.data(), mb_obs_.data(), mb_act_.data(), mb_logp_.data(), mb_adv_.data(), mb,
            cfg_.clip_coef, cfg_.entropy_coef, cache_a_, scratch_a_, grad, stats);
  criticLoss(s, state_.critic.data(), mb_obs_.data(), mb_ret_.data(), mb_vold_.data(), mb, cfg_.clip_coef,
             cfg_.value_loss_coef, cache_c_, scratch_c_, grad + na, value_loss);
  double sq = 0.0;
  for (size_t k = 0; k < na + nc; ++k) sq += static_cast<double>(grad[k]) * grad[k];
  const double gn = std::sqrt(sq);
  const double coef = cfg_.max_grad_norm / (gn + 1e-6);
  if (coef < 1.0) {
    const float c = static_cast<float>(coef);
    for (size_t k = 0; k < na + nc; ++k) grad[k] *= c;
  }
  return gn;
}

void MopgLearner::update(IterationReport& rep) {
  const size_t na = state_.actor.size(), nc = state_.critic.size();
  double pl = 0, vl = 0, kl = 0, cf = 0, gnsum = 0;
  int count = 0;
  for (int ep = 0; ep < cfg_.epochs; ++ep) {
    beginEpoch();
    const bool last = ep == cfg_.epochs - 1;
    for (int b = 0; b < cfg_.minibatches; ++b) {
      ActorStats st;
      double vloss = 0;
      const double gn = minibatchGradient(b, grad_.data(), &st, &vloss);
      ++state_.adam_step;
      adamStep(state_.actor.data(), grad_.data(), state_.adam_m.data(), state_.adam_v.data(), na, state_.adam_step,
               state_.learning_rate, cfg_.adam_beta1, cfg_.adam_beta2, cfg_.adam_eps);
      adamStep(state_.critic.data(), grad_.data() + na, state_.adam_m.data() + na, state_.adam_v.data() + na, nc,
               state_.adam_step, state_.learning_rate, cfg_.adam_beta1, cfg_.adam_beta2, cfg_.adam_eps);
      if (last) {
        pl += st.policy_loss;
        vl += vloss;
        kl += st.approx_kl;
        cf += st.clip_fraction;
        gnsum += gn;
        ++count;
      }
    }
  }
  rep.policy_loss = pl / count;
  rep.value_loss = vl / count;
  rep.approx_kl = kl / count;
  rep.clip_fraction = cf / count;
  rep.grad_norm = gnsum / count;
}

}  // namespace pgmorl_learner
