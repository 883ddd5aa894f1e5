// swimmer-radial-v0: the Swimmer robot rewarded for getting away from where it started, in any
// direction, against its energy. The first objective is the rate of change of the head's distance
// from the start, (|p_after| - |p_before|) / dt with p the (x, y) root slide joints: a norm of two
// tracked positions, which the declared vocabulary (sums of weighted terms) cannot express, so it is
// written in C++ against the Env hooks (pgmorl_sim/env.h) and exported with problem_plugin.h.
#include <cmath>

#include "pgmorl_sim/problem_plugin.h"

namespace {

class SwimmerRadial : public pgmorl_sim::Env {
 public:
  SwimmerRadial(const pgmorl_sim::ProblemInfo& info, std::shared_ptr<const mjModel> model)
      : Env(info, std::move(model)) {}

 protected:
  // all of qpos (the policy must know where it is to move away) and qvel: 5 + 5 values
  void writeObs(double* obs) const override {
    int k = 0;
    for (int i = 0; i < m_->nq; ++i) obs[k++] = d_->qpos[i];
    for (int i = 0; i < m_->nv; ++i) obs[k++] = d_->qvel[i];
  }
  void readProgress(double* p) const override {
    p[0] = d_->qpos[0];  // slider x
    p[1] = d_->qpos[1];  // slider y
  }
  void computeReward(const double* a, const double* before, const double* after, double* r) const override {
    const double r0 = std::hypot(before[0], before[1]), r1 = std::hypot(after[0], after[1]);
    r[0] = (r1 - r0) / info_.dt;
    double sq = 0.0;
    for (int i = 0; i < info_.act_dim; ++i) sq += a[i] * a[i];
    r[1] = 0.3 - 0.15 * sq;
  }
  bool isTerminated() const override { return false; }
};

void exampleProblems(pgmorl_sim::ProblemList& out) {
  pgmorl_sim::ProblemInfo p;
  p.name = "swimmer-radial-v0";
  p.model_file = "swimmer.xml";  // found in problems.yaml's model_dir
  p.obs_dim = 10;
  p.act_dim = 2;
  p.obj_dim = 2;
  p.objective_names = {"Radial Speed", "Energy Efficiency"};
  p.action_low = {-1.0, -1.0};
  p.action_high = {1.0, 1.0};
  p.horizon = 500;
  p.frame_skip = 4;
  p.dt = 0.01 * 4;  // the model's timestep x frame_skip
  p.nq = 5;
  p.nv = 5;
  p.nu = 2;
  p.nbody = 4;
  p.create = &pgmorl_sim::createEnvOf<SwimmerRadial>;
  out.push_back(p);
}

}  // namespace

PGMORL_SIM_EXPORT_PROBLEMS(exampleProblems)
