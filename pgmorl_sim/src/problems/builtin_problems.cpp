// The seven PGMORL problems: registry entries and observation / reward / termination rules
// (docs/PROBLEMS.md). All quantities are read directly after the last mj_step of an env step,
// without an extra mj_forward (as the reference does).
// Built as the library pgmorl_builtin_problems, which the registry loads like any other problem
// library (pgmorl_sim/problems.yaml names it; problem_plugin.h is the interface).
#include "pgmorl_sim/problem_plugin.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pgmorl_sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Humanoid energy term. The reference reads data.ctrl after mj_step; MuJoCo 2.0 clamped ctrl to
// ctrlrange (±0.4) in place, 2.2.2 no longer does (the 2.2.1 changelog). We reproduce the
// reference's runtime, so the term uses the clamped control (true). false would use the raw policy
// output, which is what the reference's code says when read without the engine's side effect
// (docs/PROBLEMS.md, MO-Humanoid-v2).
constexpr bool kHumanoidEnergyFromClampedCtrl = true;

double sumSq(const double* a, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * a[i];
  return s;
}

double clip10(double v) { return std::min(std::max(v, -10.0), 10.0); }

// qpos[from:] then qvel, optionally clipped to [-10, 10]
void qposQvelObs(const mjModel* m, const mjData* d, int from, bool clip_vel, double* obs) {
  int k = 0;
  for (int i = from; i < m->nq; ++i) obs[k++] = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) obs[k++] = clip_vel ? clip10(d->qvel[i]) : d->qvel[i];
}

std::vector<double> fill(int n, double v) { return std::vector<double>(n, v); }

// ------------------------------------------------------------------ problems

// MO-HalfCheetah-v2: f = (min(4, v) + 1, 4 - |a|^2 + 1); ends when |pitch| >= 50 deg.
class HalfCheetah : public Env {
 public:
  HalfCheetah(const ProblemInfo& i, std::shared_ptr<const mjModel> m) : Env(i, std::move(m)) {}
 protected:
  void writeObs(double* obs) const override { qposQvelObs(m_, d_, 1, false, obs); }
  void readProgress(double* p) const override { p[0] = d_->qpos[0]; p[1] = 0.0; }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    const double v = (e[0] - b[0]) / info_.dt;
    r[0] = std::min(4.0, v) + 1.0;
    r[1] = 4.0 - sumSq(a, info_.act_dim) + 1.0;
  }
  bool isTerminated() const override { return !(std::abs(d_->qpos[2]) < 50.0 * kPi / 180.0); }
};

// MO-Hopper-v2 (2 objectives, with 2e-4 control cost) and MO-Hopper-v3 (3 objectives).
class Hopper : public Env {
 public:
  Hopper(const ProblemInfo& info, std::shared_ptr<const mjModel> m, bool v3)
      : Env(info, std::move(m)), v3_(v3) {}
 protected:
  void writeObs(double* obs) const override { qposQvelObs(m_, d_, 1, true, obs); }
  void readProgress(double* p) const override { p[0] = d_->qpos[0]; p[1] = 0.0; }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    const double v = (e[0] - b[0]) / info_.dt;
    const double h = d_->qpos[1];
    const double sq = sumSq(a, info_.act_dim);
    if (v3_) {
      r[0] = 1.5 * v + 1.0;
      r[1] = 12.0 * (h - 1.25) + 1.0;
      r[2] = 4.0 - sq + 1.0;
    } else {
      const double common = 1.0 - 2e-4 * sq;
      r[0] = 1.5 * v + common;
      r[1] = 12.0 * (h - 1.25) + common;
    }
  }
  bool isTerminated() const override {
    const double* q = d_->qpos;
    const double lim = 90.0 * kPi / 180.0;
    return !(q[1] > 0.4 && std::abs(q[2]) < lim && std::abs(q[3]) < lim && std::abs(q[4]) < lim &&
             std::abs(q[5]) < lim);
  }
 private:
  bool v3_;
};

// MO-Swimmer-v2: f = (v, 0.3 - 0.15 |a|^2); never ends.
class Swimmer : public Env {
 public:
  Swimmer(const ProblemInfo& i, std::shared_ptr<const mjModel> m) : Env(i, std::move(m)) {}
 protected:
  void writeObs(double* obs) const override { qposQvelObs(m_, d_, 2, false, obs); }
  void readProgress(double* p) const override { p[0] = d_->qpos[0]; p[1] = 0.0; }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    r[0] = (e[0] - b[0]) / info_.dt;
    r[1] = 0.3 - 0.15 * sumSq(a, info_.act_dim);
  }
  bool isTerminated() const override { return false; }
};

// MO-Ant-v2: torso frame origin (xpos) speed in x and y, each + 1 - 0.5 |a|^2; ends only
// on a non-finite state (handled as unstable by Env::step).
class Ant : public Env {
 public:
  Ant(const ProblemInfo& i, std::shared_ptr<const mjModel> m) : Env(i, std::move(m)) {}
 protected:
  void writeObs(double* obs) const override { qposQvelObs(m_, d_, 2, false, obs); }
  void readProgress(double* p) const override { p[0] = d_->xpos[3 * 1 + 0]; p[1] = d_->xpos[3 * 1 + 1]; }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    const double other = -0.5 * sumSq(a, info_.act_dim) + 1.0;
    r[0] = (e[0] - b[0]) / info_.dt + other;
    r[1] = (e[1] - b[1]) / info_.dt + other;
  }
  bool isTerminated() const override { return false; }
};

// MO-Walker2d-v2: f = (v + 1, 4 - |a|^2 + 1); Gym's height/pitch rule.
class Walker2d : public Env {
 public:
  Walker2d(const ProblemInfo& i, std::shared_ptr<const mjModel> m) : Env(i, std::move(m)) {}
 protected:
  void writeObs(double* obs) const override { qposQvelObs(m_, d_, 1, true, obs); }
  void readProgress(double* p) const override { p[0] = d_->qpos[0]; p[1] = 0.0; }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    r[0] = (e[0] - b[0]) / info_.dt + 1.0;
    r[1] = 4.0 - sumSq(a, info_.act_dim) + 1.0;
  }
  bool isTerminated() const override {
    const double h = d_->qpos[1], ang = d_->qpos[2];
    return !(h > 0.8 && h < 2.0 && ang > -1.0 && ang < 1.0);
  }
};

// MO-Humanoid-v2: whole-body COM speed f0 = 1.25 v + 3; f1 = 3 - 4 |ctrl|^2 + 3 with the raw
// (unclipped) action; obs 376 = qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext (the last
// stays 0: mj_step does not run mj_rnePostConstraint, as in the reference); reset noise ±0.01.
class Humanoid : public Env {
 public:
  Humanoid(const ProblemInfo& i, std::shared_ptr<const mjModel> m) : Env(i, std::move(m)) {}
 protected:
  void writeObs(double* obs) const override {
    int k = 0;
    for (int i = 2; i < m_->nq; ++i) obs[k++] = d_->qpos[i];
    for (int i = 0; i < m_->nv; ++i) obs[k++] = d_->qvel[i];
    for (int i = 0; i < 10 * m_->nbody; ++i) obs[k++] = d_->cinert[i];
    for (int i = 0; i < 6 * m_->nbody; ++i) obs[k++] = d_->cvel[i];
    for (int i = 0; i < m_->nv; ++i) obs[k++] = d_->qfrc_actuator[i];
    for (int i = 0; i < 6 * m_->nbody; ++i) obs[k++] = d_->cfrc_ext[i];
  }
  void readProgress(double* p) const override {
    double mx = 0.0, ms = 0.0;
    for (int b = 0; b < m_->nbody; ++b) {
      mx += m_->body_mass[b] * d_->xipos[3 * b];
      ms += m_->body_mass[b];
    }
    p[0] = mx / ms;
    p[1] = 0.0;
  }
  void computeReward(const double* a, const double* b, const double* e, double* r) const override {
    r[0] = 1.25 * (e[0] - b[0]) / info_.dt + 3.0;
    double sq = 0.0;
    for (int i = 0; i < info_.act_dim; ++i) {
      const double c = kHumanoidEnergyFromClampedCtrl
                           ? std::min(std::max(a[i], info_.action_low[i]), info_.action_high[i]) : a[i];
      sq += c * c;
    }
    r[1] = 3.0 - 4.0 * sq + 3.0;
  }
  bool isTerminated() const override { return d_->qpos[2] < 1.0 || d_->qpos[2] > 2.0; }
  bool envClipsAction() const override { return false; }
  bool resetNoise() const override { return true; }
};


std::unique_ptr<Env> createHopperV2(const ProblemInfo& info, std::shared_ptr<const mjModel> model) {
  return std::unique_ptr<Env>(new Hopper(info, std::move(model), false));
}
std::unique_ptr<Env> createHopperV3(const ProblemInfo& info, std::shared_ptr<const mjModel> model) {
  return std::unique_ptr<Env>(new Hopper(info, std::move(model), true));
}

// Everything the simulator knows about a problem, in one place.
struct Entry {
  const char* name;
  const char* model_file;
  int obs_dim, act_dim;
  std::vector<std::string> objectives;
  std::vector<double> action_low, action_high;
  int horizon, frame_skip;
  double timestep;               // the model's opt.timestep [s]
  int nq, nv, nu, nbody;         // the compiled model's sizes
  EnvFactory create;
};

ProblemInfo toInfo(const Entry& e) {
  ProblemInfo p;
  p.name = e.name;
  p.model_file = e.model_file;
  p.obs_dim = e.obs_dim;
  p.act_dim = e.act_dim;
  p.obj_dim = static_cast<int>(e.objectives.size());
  p.objective_names = e.objectives;
  p.action_low = e.action_low;
  p.action_high = e.action_high;
  p.horizon = e.horizon;
  p.frame_skip = e.frame_skip;
  p.dt = e.timestep * e.frame_skip;
  p.nq = e.nq;
  p.nv = e.nv;
  p.nu = e.nu;
  p.nbody = e.nbody;
  p.create = e.create;
  p.kind = "c++";
  return p;
}

}  // namespace

// The seven entries, in the order of the paper's tables.
static std::vector<ProblemInfo> builtinRegistry() {
  {
    const std::vector<std::string> speed_energy = {"Forward Speed", "Energy Efficiency"};
    // name, model, obs, act, objectives, action bounds, horizon, frame_skip, timestep, nq nv nu nbody, Env
    const Entry entries[] = {
        {"MO-HalfCheetah-v2", "half_cheetah.xml", 17, 6, speed_energy, fill(6, -1), fill(6, 1), 500, 5, 0.01,
         9, 9, 6, 8, &createEnvOf<HalfCheetah>},
        {"MO-Hopper-v2", "hopper.xml", 11, 3, {"Running Speed", "Jumping Height"}, {-2, -2, -4}, {2, 2, 4}, 500, 5,
         0.002, 6, 6, 3, 5, &createHopperV2},
        {"MO-Hopper-v3", "hopper.xml", 11, 3, {"Running Speed", "Jumping Height", "Energy Efficiency"},
         {-2, -2, -4}, {2, 2, 4}, 500, 5, 0.002, 6, 6, 3, 5, &createHopperV3},
        {"MO-Swimmer-v2", "swimmer.xml", 8, 2, speed_energy, fill(2, -1), fill(2, 1), 500, 4, 0.01,
         5, 5, 2, 4, &createEnvOf<Swimmer>},
        {"MO-Ant-v2", "ant.xml", 27, 8, {"X-Axis Speed", "Y-Axis Speed"}, fill(8, -1), fill(8, 1), 500, 5, 0.01,
         15, 14, 8, 14, &createEnvOf<Ant>},
        {"MO-Walker2d-v2", "walker2d.xml", 17, 6, speed_energy, fill(6, -1), fill(6, 1), 500, 4, 0.002,
         9, 9, 6, 8, &createEnvOf<Walker2d>},
        // Humanoid: the bounds are the model's ctrlrange, applied by MuJoCo only
        {"MO-Humanoid-v2", "humanoid.xml", 376, 17, speed_energy, fill(17, -0.4), fill(17, 0.4), 1000, 5, 0.003,
         24, 23, 17, 14, &createEnvOf<Humanoid>},
    };
    std::vector<ProblemInfo> v;
    for (const Entry& e : entries) v.push_back(toInfo(e));
    // what a robot's stack must send beside joint states and odometry (writeObs reads them)
    for (auto& p : v)
      if (p.name == "MO-Humanoid-v2") p.extra_obs_fields = {"cinert", "cvel", "qfrc_actuator", "cfrc_ext"};
    return v;
  }
}

}  // namespace pgmorl_sim

namespace {
void builtinProblems(pgmorl_sim::ProblemList& out) {
  for (const auto& p : pgmorl_sim::builtinRegistry()) out.push_back(p);
}
}  // namespace

PGMORL_SIM_EXPORT_PROBLEMS(builtinProblems)
