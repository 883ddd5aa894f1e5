#include "pgmorl_sim/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pgmorl_sim {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr float kHalfLog2Pi = 0.91893853320467274178f;

}  // namespace

// ---------------- ThreadPool ----------------
ThreadPool::ThreadPool(int num_threads) {
  if (num_threads < 1)
    throw std::invalid_argument("ThreadPool::ThreadPool: num_threads must be >= 1, got " + std::to_string(num_threads));
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back(&ThreadPool::workerLoop, this, i);
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_start_.notify_all();
  for (auto& t : workers_) t.join();
}

namespace {
// Contiguous chunk [lo, hi) of n items for participant id of k.
void chunk(int n, int k, int id, int& lo, int& hi) {
  lo = static_cast<int>(static_cast<int64_t>(n) * id / k);
  hi = static_cast<int>(static_cast<int64_t>(n) * (id + 1) / k);
}
}  // namespace

void ThreadPool::workerLoop(int id) {
  uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    int n;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_start_.wait(lk, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
      n = job_n_;
    }
    int lo, hi;
    chunk(n, numThreads(), id, lo, hi);
    try {
      for (int i = lo; i < hi; ++i) (*job)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lk(mu_);
      if (!error_) error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (--pending_ == 0) cv_done_.notify_one();
    }
  }
}

void ThreadPool::parallelFor(int n, const std::function<void(int)>& fn) {
  if (workers_.empty() || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lk(mu_);
    job_ = &fn;
    job_n_ = n;
    pending_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++generation_;
  }
  cv_start_.notify_all();
  int lo, hi;
  chunk(n, numThreads(), 0, lo, hi);
  std::exception_ptr mine;
  try {
    for (int i = lo; i < hi; ++i) fn(i);
  } catch (...) {
    mine = std::current_exception();
  }
  std::exception_ptr err;
  {
    std::unique_lock<std::mutex> lk(mu_);
    cv_done_.wait(lk, [&] { return pending_ == 0; });
    err = error_;
    job_ = nullptr;
  }
  if (mine) std::rethrow_exception(mine);
  if (err) std::rethrow_exception(err);
}

// ---------------- RolloutSession ----------------
RolloutSession::RolloutSession(const std::string& problem, int num_envs, uint64_t env_seed, int num_threads,
                               std::shared_ptr<const mjModel> model)
    : info_(problemInfo(problem)), num_envs_(num_envs), env_seed_(env_seed) {
  if (num_envs < 1)
    throw std::invalid_argument("RolloutSession::RolloutSession: num_envs must be >= 1, got " + std::to_string(num_envs));
  if (num_threads < 1)
    throw std::invalid_argument("RolloutSession::RolloutSession: num_threads must be >= 1, got " +
                                std::to_string(num_threads));
  model_ = model ? model : loadModel(info_);
  for (int e = 0; e < num_envs; ++e) envs_.push_back(makeEnv(problem, model_));
  pool_ = std::make_unique<ThreadPool>(std::min(num_threads, num_envs));
  raw_obs_.assign(static_cast<size_t>(num_envs) * info_.obs_dim, 0.0);
  norm_obs_.assign(static_cast<size_t>(num_envs) * info_.obs_dim, 0.0f);
  actions_d_.assign(static_cast<size_t>(num_envs) * info_.act_dim, 0.0);
  mean_.assign(static_cast<size_t>(num_envs) * info_.act_dim, 0.0f);
  ep_sum_.assign(static_cast<size_t>(num_envs) * info_.obj_dim, 0.0);
  ep_len_.assign(num_envs, 0);
  results_.assign(num_envs, StepResult());
}

RolloutSession::~RolloutSession() = default;

void RolloutSession::setThreads(int n) {
  if (n < 1) throw std::invalid_argument("RolloutSession::setThreads: n must be >= 1, got " + std::to_string(n));
  n = std::min(n, num_envs_);
  if (n != pool_->numThreads()) pool_ = std::make_unique<ThreadPool>(n);
}

int RolloutSession::threads() const { return pool_->numThreads(); }

void RolloutSession::checkShape(const pgmorl::NetShape& s, const pgmorl::RunningMeanStd& rms) const {
  s.validate();
  if (s.obs_dim != info_.obs_dim)
    throw std::invalid_argument("RolloutSession::collect: policy obs_dim " + std::to_string(s.obs_dim) + " but " +
                                info_.name + " has " + std::to_string(info_.obs_dim));
  if (s.act_dim != info_.act_dim)
    throw std::invalid_argument("RolloutSession::collect: policy act_dim " + std::to_string(s.act_dim) + " but " +
                                info_.name + " has " + std::to_string(info_.act_dim));
  if (s.obj_dim != info_.obj_dim)
    throw std::invalid_argument("RolloutSession::collect: policy obj_dim " + std::to_string(s.obj_dim) + " but " +
                                info_.name + " has " + std::to_string(info_.obj_dim));
  if (rms.dim() != info_.obs_dim)
    throw std::invalid_argument("RolloutSession::collect: obs statistics have " + std::to_string(rms.dim()) +
                                " entries but " + info_.name + " has obs_dim " + std::to_string(info_.obs_dim));
}

void RolloutSession::collect(pgmorl::PolicyState& policy, int steps_per_env, uint64_t noise_seed, Trajectory& out) {
  if (policy.actor.size() != pgmorl::GaussianActor::numParams(policy.shape))
    throw std::invalid_argument("RolloutSession::collect: actor has " + std::to_string(policy.actor.size()) +
                                " parameters, shape needs " +
                                std::to_string(pgmorl::GaussianActor::numParams(policy.shape)));
  collect(policy.shape, policy.actor.data(), policy.obs_rms, steps_per_env, noise_seed, out);
}

void RolloutSession::collect(const pgmorl::NetShape& shape, const float* actor, pgmorl::RunningMeanStd& obs_rms,
                             int T, uint64_t noise_seed, Trajectory& out) {
  const auto t_call = Clock::now();
  const RolloutTiming before = timing_;
  checkShape(shape, obs_rms);
  if (T < 1) throw std::invalid_argument("RolloutSession::collect: steps_per_env must be >= 1, got " + std::to_string(T));
  const int E = num_envs_, od = info_.obs_dim, ad = info_.act_dim, md = info_.obj_dim;
  out.resize(E, T, od, ad, md);
  rng_.seed(noise_seed);
  const float* log_std = actor + pgmorl::mlpNumParams(od, shape.hidden, ad);
  float stdv[64], lsum = 0.0f;
  std::vector<float> std_big;
  float* sd = stdv;
  if (ad > 64) {
    std_big.resize(ad);
    sd = std_big.data();
  }
  for (int d = 0; d < ad; ++d) {
    sd[d] = std::exp(log_std[d]);
    lsum += log_std[d];
  }

  if (!started_) {  // first call: reset all envs; the reset batch updates the statistics
    for (int e = 0; e < E; ++e) {
      envs_[e]->reset(env_seed_ + static_cast<uint64_t>(e), &raw_obs_[static_cast<size_t>(e) * od]);
      ep_len_[e] = 0;
    }
    std::fill(ep_sum_.begin(), ep_sum_.end(), 0.0);
    obs_rms.update(raw_obs_.data(), E);
    for (int e = 0; e < E; ++e) obs_rms.normalize(&raw_obs_[static_cast<size_t>(e) * od], &norm_obs_[static_cast<size_t>(e) * od]);
    started_ = true;
    episodes_done_.assign(E, 0);
  }

  // per-env step job: step, accumulate, detect the episode end, auto-reset (writes the reset obs)
  std::vector<double>& fin = finished_sum_;
  fin.resize(static_cast<size_t>(E) * md);
  finished_len_.resize(E);
  int t_cur = 0;
  const std::function<void(int)> job = [&](int e) {
    const size_t idx = static_cast<size_t>(t_cur) * E + e;
    double* rew = &out.rewards[idx * md];
    double* obs = &raw_obs_[static_cast<size_t>(e) * od];
    const StepResult r = envs_[e]->step(&actions_d_[static_cast<size_t>(e) * ad], obs, rew);
    ++ep_len_[e];
    for (int k = 0; k < md; ++k) ep_sum_[static_cast<size_t>(e) * md + k] += rew[k];
    const bool limit = r.truncated || envs_[e]->episodeStep() >= info_.horizon;
    const bool term = r.terminated || r.unstable;
    out.terminated[idx] = term ? 1 : 0;
    out.truncated[idx] = limit ? 1 : 0;
    out.unstable[idx] = r.unstable ? 1 : 0;
    finished_len_[e] = 0;
    if (term || limit) {
      for (int k = 0; k < md; ++k) fin[static_cast<size_t>(e) * md + k] = ep_sum_[static_cast<size_t>(e) * md + k];
      finished_len_[e] = ep_len_[e];
      std::fill(ep_sum_.begin() + static_cast<size_t>(e) * md, ep_sum_.begin() + static_cast<size_t>(e + 1) * md, 0.0);
      ep_len_[e] = 0;
      ++episodes_done_[e];
      // distinct reset seed per (env, episode): env_seed + e + E * k
      envs_[e]->reset(env_seed_ + static_cast<uint64_t>(e) + static_cast<uint64_t>(E) * episodes_done_[e], obs);
    }
  };

  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
    const size_t row = static_cast<size_t>(t) * E;
    std::copy(norm_obs_.begin(), norm_obs_.end(), out.observations.begin() + row * od);
    pgmorl::GaussianActor::forwardMean(shape, actor, norm_obs_.data(), E, mean_.data(), cache_);
    for (int e = 0; e < E; ++e) {
      float lp = 0.0f;
      float* a = &out.actions[(row + e) * ad];
      for (int d = 0; d < ad; ++d) {
        const float mu = mean_[static_cast<size_t>(e) * ad + d];
        const float x = mu + sd[d] * static_cast<float>(rng_.normal());
        a[d] = x;
        actions_d_[static_cast<size_t>(e) * ad + d] = x;
        const float z = (x - mu) / sd[d];
        lp += -0.5f * z * z;
      }
      out.log_probs[row + e] = lp - lsum - static_cast<float>(ad) * kHalfLog2Pi;
    }
    timing_.policy += secondsSince(t0);
    t0 = Clock::now();
    t_cur = t;
    pool_->parallelFor(E, job);
    timing_.physics += secondsSince(t0);
    t0 = Clock::now();
    for (int e = 0; e < E; ++e)
      if (finished_len_[e] > 0) {
        out.episode_lengths.push_back(finished_len_[e]);
        out.episode_objectives.insert(out.episode_objectives.end(), fin.begin() + static_cast<size_t>(e) * md,
                                      fin.begin() + static_cast<size_t>(e + 1) * md);
      }
    obs_rms.update(raw_obs_.data(), E);
    for (int e = 0; e < E; ++e)
      obs_rms.normalize(&raw_obs_[static_cast<size_t>(e) * od], &norm_obs_[static_cast<size_t>(e) * od]);
    timing_.policy += secondsSince(t0);
  }
  std::copy(norm_obs_.begin(), norm_obs_.end(), out.final_observations.begin());
  out.obs_stats = obs_rms;
  timing_.env_steps += static_cast<int64_t>(T) * E;
  out.physics_seconds = timing_.physics - before.physics;
  out.policy_seconds = timing_.policy - before.policy;
  out.sim_seconds = secondsSince(t_call);
  out.threads = pool_->numThreads();
}

// ---------------- evaluate ----------------
EvalResult evaluate(const pgmorl::ActorPolicy& policy, const std::string& problem, int episodes, uint64_t seed,
                    std::shared_ptr<const mjModel> model) {
  const ProblemInfo& info = problemInfo(problem);
  if (episodes < 1) throw std::invalid_argument("evaluate: episodes must be >= 1, got " + std::to_string(episodes));
  const pgmorl::NetShape& s = policy.shape;
  if (s.obs_dim != info.obs_dim || s.act_dim != info.act_dim || s.obj_dim != info.obj_dim)
    throw std::invalid_argument("evaluate: policy dims (obs " + std::to_string(s.obs_dim) + ", act " +
                                std::to_string(s.act_dim) + ", obj " + std::to_string(s.obj_dim) + ") do not fit " +
                                problem + " (obs " + std::to_string(info.obs_dim) + ", act " +
                                std::to_string(info.act_dim) + ", obj " + std::to_string(info.obj_dim) + ")");
  if (policy.actor.size() != pgmorl::GaussianActor::numParams(s) || policy.obs_rms.dim() != info.obs_dim)
    throw std::invalid_argument("evaluate: actor parameters or obs statistics do not fit the policy shape");
  const auto t_call = Clock::now();
  if (!model) model = loadModel(info);
  const int od = info.obs_dim, ad = info.act_dim, md = info.obj_dim;
  EvalResult res;
  res.mean_objectives.assign(md, 0.0);
  std::vector<double> obs(od), rew(md), act(ad);
  std::vector<float> nobs(od), mean(ad);
  pgmorl::MlpCache cache;
  for (int k = 0; k < episodes; ++k) {
    std::unique_ptr<Env> env = makeEnv(problem, model);  // fresh env per episode
    env->reset(seed + static_cast<uint64_t>(k), obs.data());
    std::vector<double> sum(md, 0.0);
    uint32_t len = 0;
    for (;;) {
      policy.obs_rms.normalize(obs.data(), nobs.data());
      pgmorl::GaussianActor::forwardMean(s, policy.actor.data(), nobs.data(), 1, mean.data(), cache);
      for (int d = 0; d < ad; ++d) act[d] = mean[d];
      const StepResult r = env->step(act.data(), obs.data(), rew.data());
      ++len;
      for (int j = 0; j < md; ++j) sum[j] += rew[j];
      if (r.terminated || r.truncated || r.unstable || env->episodeStep() >= info.horizon) break;
    }
    res.episode_objectives.insert(res.episode_objectives.end(), sum.begin(), sum.end());
    res.episode_lengths.push_back(len);
    for (int j = 0; j < md; ++j) res.mean_objectives[j] += sum[j];
  }
  for (int j = 0; j < md; ++j) res.mean_objectives[j] /= episodes;
  res.sim_seconds = secondsSince(t_call);
  return res;
}

// ---------------- in-process functions for a learner ----------------
InProcessSim inProcessSim(const std::string& problem, int num_envs, uint64_t env_seed, int num_threads,
                          std::shared_ptr<const mjModel> model) {
  const ProblemInfo& info = problemInfo(problem);
  if (!model) model = loadModel(info);
  InProcessSim sim;
  sim.session = std::make_shared<RolloutSession>(problem, num_envs, env_seed, num_threads, model);
  std::shared_ptr<RolloutSession> sess = sim.session;
  sim.rollout = [sess](const pgmorl::ActorPolicy& p, int T, uint64_t seed, Trajectory& out) {
    pgmorl::RunningMeanStd rms = p.obs_rms;
    sess->collect(p.shape, p.actor.data(), rms, T, seed, out);
  };
  const std::string name = info.name;
  sim.evaluate = [name, model](const pgmorl::ActorPolicy& p, int episodes, uint64_t seed) {
    return evaluate(p, name, episodes, seed, model);
  };
  return sim;
}

}  // namespace pgmorl_sim
