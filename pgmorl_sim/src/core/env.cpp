// Env base class (reset/step/state) and the MuJoCo handlers. Model loading, the registry and the
// factory are in registry.cpp.
#include "pgmorl_sim/env.h"

#include <cctype>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <random>
#include <stdexcept>
#include <type_traits>

#include <mujoco/mjxmacro.h>

namespace pgmorl_sim {

namespace {

// Thrown by the MuJoCo error handler; caught by Env::step (unstable step).
struct MujocoError : std::runtime_error {
  explicit MujocoError(const std::string& m) : std::runtime_error(m) {}
};

thread_local int t_warnings = 0;           // MuJoCo warnings seen by this thread
std::atomic<int> g_printed{0};             // warnings printed to stderr (first few only)

void onMujocoError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void onMujocoWarning(const char* msg) {
  ++t_warnings;
  if (g_printed.fetch_add(1) < 5) std::fprintf(stderr, "[pgmorl_sim] MuJoCo warning: %s\n", msg);
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onMujocoError;
    mju_user_warning = onMujocoWarning;
  });
}

// ---------------------------------------------------------------- Env

Env::Env(const ProblemInfo& info, std::shared_ptr<const mjModel> model, int n_tracked)
    : info_(info), model_(std::move(model)), m_(model_.get()), d_(nullptr), n_tracked_(n_tracked) {
  installMujocoHandlers();
  if (n_tracked < 0 || n_tracked > kMaxTracked)
    throw std::invalid_argument("Env::Env: " + info_.name + ": " + std::to_string(n_tracked) +
                                " tracked positions (at most " + std::to_string(kMaxTracked) + ")");
  d_ = mj_makeData(m_);
  if (!d_) throw std::runtime_error("Env::Env: mj_makeData failed for " + info_.name);
  action_.assign(info_.act_dim, 0.0);
}

Env::~Env() { mj_deleteData(d_); }

const ProblemInfo& Env::info() const { return info_; }
int Env::episodeStep() const { return episode_step_; }
const mjModel* Env::model() const { return m_; }
const mjData* Env::data() const { return d_; }

void Env::reset(uint64_t seed, double* obs) {
  mj_resetData(m_, d_);  // qpos0, zero qvel/ctrl/warmstart, time 0 (as gym's sim.reset())
  if (resetNoise()) {
    // uniform [-w, w) on every qpos then every qvel entry; 53-bit doubles from mt19937_64. One
    // draw per entry even where w is 0, so the entries after it see the same numbers. For w = 0.01,
    // w + w is exactly 0.02: the Humanoid's noise is the same double as -0.01 + 0.02 * x.
    std::mt19937_64 gen(seed);
    auto u = [&gen](double w) { return -w + (w + w) * (static_cast<double>(gen() >> 11) * 0x1.0p-53); };
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] += u(resetNoiseHalfWidth(false, i));
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] += u(resetNoiseHalfWidth(true, i));
  }
  try {
    mj_forward(m_, d_);
  } catch (const MujocoError& e) {
    mj_resetData(m_, d_);  // release the MuJoCo stack the interrupted call held
    started_ = false;
    throw std::runtime_error("Env::reset: " + info_.name + ": " + e.what());
  }
  readProgress(progress_);
  episode_step_ = 0;
  started_ = true;
  ended_ = false;
  writeObs(obs);
}

bool Env::stateFinite() const {
  for (int i = 0; i < m_->nq; ++i) if (!std::isfinite(d_->qpos[i])) return false;
  for (int i = 0; i < m_->nv; ++i) if (!std::isfinite(d_->qvel[i])) return false;
  for (int i = 0; i < m_->nv; ++i) if (!std::isfinite(d_->qacc[i])) return false;
  return true;
}

void Env::sanitize(double* obs, double* reward) const {
  for (int i = 0; i < info_.obs_dim; ++i) if (!std::isfinite(obs[i])) obs[i] = 0.0;
  for (int i = 0; i < info_.obj_dim; ++i) reward[i] = 0.0;
}

StepResult Env::step(const double* action, double* obs, double* reward) {
  if (!started_) throw std::logic_error("Env::step: " + info_.name + ": call reset() before the first step");
  if (ended_)
    throw std::logic_error("Env::step: " + info_.name + ": episode ended (terminated/truncated); call reset()");
  const bool clip = envClipsAction();
  const double* scale = ctrlScale();
  for (int i = 0; i < info_.act_dim; ++i) {
    double a = action[i];
    if (!std::isfinite(a))
      throw std::invalid_argument("Env::step: " + info_.name + ": action[" + std::to_string(i) + "] is not finite");
    if (clip) a = std::min(std::max(a, info_.action_low[i]), info_.action_high[i]);
    action_[i] = a;
    d_->ctrl[i] = scale ? scale[i] * a : a;
  }
  double before[kMaxTracked];
  std::copy(progress_, progress_ + n_tracked_, before);
  StepResult r;
  for (int w = 0; w < mjNWARNING; ++w) d_->warning[w].number = 0;
  t_warnings = 0;
  try {
    for (int k = 0; k < info_.frame_skip; ++k) {
      mj_step(m_, d_);
      if (t_warnings) { r.unstable = true; break; }
    }
  } catch (const MujocoError&) {
    r.unstable = true;
  }
  if (!r.unstable) {
    for (int w = 0; w < mjNWARNING; ++w) if (d_->warning[w].number) r.unstable = true;
    if (!stateFinite()) r.unstable = true;
  }
  ++episode_step_;
  if (r.unstable) {
    writeObs(obs);
    sanitize(obs, reward);
    mj_resetData(m_, d_);  // leave the data usable (also releases the MuJoCo stack after an error)
    r.terminated = true;
    ended_ = true;
    return r;
  }
  double after[kMaxTracked];
  std::fill(after, after + n_tracked_, 0.0);
  readProgress(after);
  computeReward(action_.data(), before, after, reward);
  std::copy(after, after + n_tracked_, progress_);
  writeObs(obs);
  r.terminated = isTerminated();
  r.truncated = !r.terminated && episode_step_ >= info_.horizon;
  ended_ = r.terminated || r.truncated;
  return r;
}

// layout: time | qpos nq | qvel nv | act na | ctrl nu | qacc_warmstart nv | progress n_tracked |
//         episode_step | started | ended
static size_t stateSize(const mjModel* m, int n_tracked) {
  return 1 + m->nq + m->nv + m->na + m->nu + m->nv + n_tracked + 3;
}

void Env::getState(std::vector<double>& s) const {
  s.resize(stateSize(m_, n_tracked_));
  double* p = s.data();
  *p++ = d_->time;
  p = std::copy(d_->qpos, d_->qpos + m_->nq, p);
  p = std::copy(d_->qvel, d_->qvel + m_->nv, p);
  p = std::copy(d_->act, d_->act + m_->na, p);
  p = std::copy(d_->ctrl, d_->ctrl + m_->nu, p);
  p = std::copy(d_->qacc_warmstart, d_->qacc_warmstart + m_->nv, p);
  p = std::copy(progress_, progress_ + n_tracked_, p);
  *p++ = episode_step_;
  *p++ = started_ ? 1.0 : 0.0;
  *p++ = ended_ ? 1.0 : 0.0;
}

void Env::setState(const std::vector<double>& s) {
  if (s.size() != stateSize(m_, n_tracked_))
    throw std::invalid_argument("Env::setState: " + info_.name + ": state has " + std::to_string(s.size()) +
                                " values, expected " + std::to_string(stateSize(m_, n_tracked_)));
  const double* p = s.data();
  d_->time = *p++;
  std::copy(p, p + m_->nq, d_->qpos); p += m_->nq;
  std::copy(p, p + m_->nv, d_->qvel); p += m_->nv;
  std::copy(p, p + m_->na, d_->act); p += m_->na;
  std::copy(p, p + m_->nu, d_->ctrl); p += m_->nu;
  std::copy(p, p + m_->nv, d_->qacc_warmstart); p += m_->nv;
  std::copy(p, p + n_tracked_, progress_); p += n_tracked_;
  episode_step_ = static_cast<int>(*p++);
  started_ = *p++ != 0.0;
  ended_ = *p++ != 0.0;
  // derived fields (xpos, cinert, ...) are recomputed by the next mj_step; no mj_forward here
  // because it would overwrite qacc_warmstart (and reset a non-finite state before step sees it)
}

void Env::observeFrom(const double* qpos, const double* qvel, const std::vector<std::vector<double>>& extras,
                      double* obs) {
  const std::vector<std::string>& fields = info_.extra_obs_fields;
  if (extras.size() != fields.size())
    throw std::invalid_argument("Env::observeFrom: " + info_.name + " observes " + std::to_string(fields.size()) +
                                " extra fields, got " + std::to_string(extras.size()));
  for (size_t k = 0; k < fields.size(); ++k) {
    int n = 0;
    double* dst = dataField(m_, d_, fields[k], &n);
    if (static_cast<int>(extras[k].size()) != n)
      throw std::invalid_argument("Env::observeFrom: " + info_.name + ": field " + fields[k] + " has " +
                                  std::to_string(n) + " values, got " + std::to_string(extras[k].size()));
    std::copy(extras[k].begin(), extras[k].end(), dst);
  }
  std::copy(qpos, qpos + m_->nq, d_->qpos);
  std::copy(qvel, qvel + m_->nv, d_->qvel);
  writeObs(obs);
}

double* dataField(const mjModel* m, mjData* d, const std::string& name, int* size) {
  // MuJoCo's own list of mjData's arrays (mjxmacro.h), so that any field a problem reads is reachable
  MJDATA_POINTERS_PREAMBLE(m)
  (void)nv;
  (void)njmax;
#define X(type, field, nr, nc)                                                  \
  if (std::is_same_v<type, mjtNum> && name == #field) {                         \
    *size = static_cast<int>(m->nr) * static_cast<int>(nc);                     \
    return reinterpret_cast<double*>(d->field);                                 \
  }
  MJDATA_POINTERS
#undef X
  throw std::invalid_argument("dataField: '" + name + "' is not an mjtNum array of mjData");
}

}  // namespace pgmorl_sim
