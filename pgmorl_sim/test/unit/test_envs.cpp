// The seven problems: sizes, observation layouts, every reward component recomputed by hand
// from the MuJoCo state before and after a step, termination and truncation, determinism,
// bit-exact state save/restore, unstable physics, bad input.
#include "pgmorl_sim/env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

using namespace pgmorl_sim;

namespace {

// The seven built-ins: the registry also holds the problems that other packages on the ROS package
// path declare (the examples, a user's).
std::vector<ProblemInfo> builtins() {
  std::vector<ProblemInfo> v;
  for (const auto& p : registry())
    if (p.package == "pgmorl_sim") v.push_back(p);
  return v;
}

struct Expected { const char* name; int obs, act, obj, frame_skip; double dt; int horizon; };
// sizes of docs/PROBLEMS.md, written independently of the registry
const Expected kExpected[] = {
    {"MO-HalfCheetah-v2", 17, 6, 2, 5, 0.05, 500}, {"MO-Hopper-v2", 11, 3, 2, 5, 0.01, 500},
    {"MO-Hopper-v3", 11, 3, 3, 5, 0.01, 500},      {"MO-Swimmer-v2", 8, 2, 2, 4, 0.04, 500},
    {"MO-Ant-v2", 27, 8, 2, 5, 0.05, 500},         {"MO-Walker2d-v2", 17, 6, 2, 4, 0.008, 500},
    {"MO-Humanoid-v2", 376, 17, 2, 5, 0.015, 1000}};

// The quantity whose change gives the speed objective(s), read from the data as the reference
// does (qpos[0]; Ant: torso frame origin xpos; Humanoid: mass-weighted mean of body COMs xipos).
void progress(const std::string& n, const mjModel* m, const mjData* d, double* p) {
  p[0] = d->qpos[0];
  p[1] = 0.0;
  if (n == "MO-Ant-v2") {
    p[0] = d->xpos[3];
    p[1] = d->xpos[4];
  } else if (n == "MO-Humanoid-v2") {
    double mx = 0, ms = 0;
    for (int b = 0; b < m->nbody; ++b) {
      mx += m->body_mass[b] * d->xipos[3 * b];
      ms += m->body_mass[b];
    }
    p[0] = mx / ms;
  }
}

// Rewards of docs/PROBLEMS.md from the state after the step and the applied action.
std::vector<double> handReward(const std::string& n, const mjData* d, const double* a, int na, const double* b,
                               const double* e, double dt) {
  double sq = 0;
  for (int i = 0; i < na; ++i) sq += a[i] * a[i];
  const double v = (e[0] - b[0]) / dt;
  if (n == "MO-HalfCheetah-v2") return {std::min(4.0, v) + 1.0, 4.0 - sq + 1.0};
  if (n == "MO-Hopper-v2") {
    const double common = 1.0 - 2e-4 * sq;
    return {1.5 * v + common, 12.0 * (d->qpos[1] - 1.25) + common};
  }
  if (n == "MO-Hopper-v3") return {1.5 * v + 1.0, 12.0 * (d->qpos[1] - 1.25) + 1.0, 4.0 - sq + 1.0};
  if (n == "MO-Swimmer-v2") return {v, 0.3 - 0.15 * sq};
  if (n == "MO-Ant-v2") return {v - 0.5 * sq + 1.0, (e[1] - b[1]) / dt - 0.5 * sq + 1.0};
  if (n == "MO-Walker2d-v2") return {v + 1.0, 4.0 - sq + 1.0};
  // Humanoid: the energy term sees the control clamped to ctrlrange ±0.4, as MuJoCo 2.0 left it in data.ctrl
  double sqc = 0;
  for (int i = 0; i < na; ++i) sqc += std::pow(std::min(0.4, std::max(-0.4, a[i])), 2);
  return {1.25 * v + 3.0, 3.0 - 4.0 * sqc + 3.0};
}

bool handTerminated(const std::string& n, const mjData* d) {
  const double* q = d->qpos;
  if (n == "MO-HalfCheetah-v2") return std::fabs(q[2]) >= 50.0 * M_PI / 180.0;
  if (n == "MO-Hopper-v2" || n == "MO-Hopper-v3") {
    bool ok = q[1] > 0.4;
    for (int i = 2; i <= 5; ++i) ok = ok && std::fabs(q[i]) < M_PI / 2;
    return !ok;
  }
  if (n == "MO-Walker2d-v2") return !(q[1] > 0.8 && q[1] < 2.0 && q[2] > -1.0 && q[2] < 1.0);
  if (n == "MO-Humanoid-v2") return q[2] < 1.0 || q[2] > 2.0;
  return false;  // Swimmer, Ant (Ant: only non-finite states, reported as unstable)
}

// Observation layout of docs/PROBLEMS.md rebuilt from the data.
std::vector<double> handObs(const std::string& n, const mjModel* m, const mjData* d) {
  std::vector<double> o;
  const int from = (n == "MO-Swimmer-v2" || n == "MO-Ant-v2" || n == "MO-Humanoid-v2") ? 2 : 1;
  const bool clip = n == "MO-Hopper-v2" || n == "MO-Hopper-v3" || n == "MO-Walker2d-v2";
  for (int i = from; i < m->nq; ++i) o.push_back(d->qpos[i]);
  for (int i = 0; i < m->nv; ++i) o.push_back(clip ? std::max(-10.0, std::min(10.0, d->qvel[i])) : d->qvel[i]);
  if (n == "MO-Humanoid-v2") {
    for (int i = 0; i < 10 * m->nbody; ++i) o.push_back(d->cinert[i]);
    for (int i = 0; i < 6 * m->nbody; ++i) o.push_back(d->cvel[i]);
    for (int i = 0; i < m->nv; ++i) o.push_back(d->qfrc_actuator[i]);
    for (int i = 0; i < 6 * m->nbody; ++i) o.push_back(0.0);  // cfrc_ext: never computed by mj_step
  }
  return o;
}

// uniform actions in 1.5 x the action box (so clipping is exercised)
void randomAction(std::mt19937_64& g, const ProblemInfo& p, double* a) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < p.act_dim; ++i) a[i] = u(g) * p.action_high[i];
}

bool bitsEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Registry, ListsAllSevenProblemsWithTheirSizes) {
  ASSERT_EQ(builtins().size(), 7u);
  for (const auto& e : kExpected) {
    SCOPED_TRACE(e.name);
    const ProblemInfo& p = problemInfo(e.name);
    EXPECT_EQ(p.obs_dim, e.obs);
    EXPECT_EQ(p.act_dim, e.act);
    EXPECT_EQ(p.obj_dim, e.obj);
    EXPECT_EQ(p.frame_skip, e.frame_skip);
    EXPECT_NEAR(p.dt, e.dt, 1e-15);
    EXPECT_EQ(p.horizon, e.horizon);
    EXPECT_EQ(static_cast<int>(p.objective_names.size()), e.obj);
    EXPECT_EQ(static_cast<int>(p.action_low.size()), e.act);
    EXPECT_NE(p.create, nullptr);
  }
  try {
    problemInfo("MO-Nope-v0");
    ADD_FAILURE();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("MO-Nope-v0"), std::string::npos);
  }
}

TEST(Registry, SmokeEveryProblemRunsAnEpisodeWithFiniteValues) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto env = makeEnv(p.name);
    EXPECT_EQ(env->info().name, p.name);
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim);
    std::mt19937_64 g(1);
    env->reset(0, obs.data());
    for (int t = 0; t < 100; ++t) {
      randomAction(g, p, a.data());
      StepResult s = env->step(a.data(), obs.data(), r.data());
      EXPECT_FALSE(s.unstable);
      for (double x : obs) ASSERT_TRUE(std::isfinite(x));
      for (double x : r) ASSERT_TRUE(std::isfinite(x));
      EXPECT_EQ(env->episodeStep(), t + 1);
      if (s.terminated || s.truncated) break;
    }
  }
}

TEST(Envs, ObservationRewardAndTerminationRecomputedByHand) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto env = makeEnv(p.name);
    const mjModel* m = env->model();
    const mjData* d = env->data();
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim), applied(p.act_dim);
    std::mt19937_64 g(7);
    env->reset(5, obs.data());
    EXPECT_EQ(obs, handObs(p.name, m, d));
    int steps = 0, terminations = 0;
    while (steps < 400) {
      randomAction(g, p, a.data());
      double before[2];
      progress(p.name, m, d, before);
      const StepResult s = env->step(a.data(), obs.data(), r.data());
      ++steps;
      ASSERT_FALSE(s.unstable);
      const bool clip = p.name != "MO-Humanoid-v2";
      for (int i = 0; i < p.act_dim; ++i) {
        applied[i] = clip ? std::min(std::max(a[i], p.action_low[i]), p.action_high[i]) : a[i];
        ASSERT_EQ(d->ctrl[i], applied[i]);  // the env writes the (clipped) action to ctrl
      }
      double after[2];
      progress(p.name, m, d, after);
      const auto want = handReward(p.name, d, applied.data(), p.act_dim, before, after, p.dt);
      for (int k = 0; k < p.obj_dim; ++k) ASSERT_NEAR(r[k], want[k], 1e-9 * (1 + std::fabs(want[k]))) << "obj " << k;
      ASSERT_EQ(obs, handObs(p.name, m, d));
      ASSERT_EQ(s.terminated, handTerminated(p.name, d));
      ASSERT_FALSE(s.truncated && s.terminated);
      if (s.terminated || s.truncated) {
        terminations += s.terminated;
        env->reset(steps, obs.data());
      }
    }
    if (p.name == "MO-Swimmer-v2" || p.name == "MO-Ant-v2") {
      EXPECT_EQ(terminations, 0);
    }
  }
}

TEST(Envs, ActionClippingEntersEnergyTerms) {
  {  // Hopper-v3: (5, -5, 10) is clipped to (2, -2, 4): energy 4 - 24 + 1
    auto env = makeEnv("MO-Hopper-v3");
    double obs[11], r[3], a[3] = {5, -5, 10};
    env->reset(0, obs);
    env->step(a, obs, r);
    EXPECT_DOUBLE_EQ(r[2], 4.0 - 24.0 + 1.0);
    EXPECT_EQ(env->data()->ctrl[2], 4.0);
  }
  {  // Humanoid: no env clipping (ctrl keeps the raw action); the energy term uses the ±0.4 clamp
    auto env = makeEnv("MO-Humanoid-v2");
    std::vector<double> obs(376), a(17, 1.0);
    double r[2];
    env->reset(0, obs.data());
    env->step(a.data(), obs.data(), r);
    EXPECT_DOUBLE_EQ(r[1], 3.0 - 4.0 * 17.0 * 0.4 * 0.4 + 3.0);
    EXPECT_EQ(env->data()->ctrl[0], 1.0);
    // the motor force (gain 1, before the gear) uses MuJoCo's internally clamped ctrl 0.4
    EXPECT_NEAR(env->data()->actuator_force[0], 0.4, 1e-12);
  }
}

TEST(Envs, ResetIsDeterministicExceptHumanoidNoise) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto env = makeEnv(p.name);
    std::vector<double> o1(p.obs_dim), o2(p.obs_dim), o3(p.obs_dim);
    env->reset(1, o1.data());
    env->reset(1, o2.data());
    env->reset(2, o3.data());
    EXPECT_TRUE(bitsEqual(o1, o2));
    const mjModel* m = env->model();
    const mjData* d = env->data();
    if (p.name != "MO-Humanoid-v2") {
      EXPECT_TRUE(bitsEqual(o1, o3));
      for (int i = 0; i < m->nq; ++i) EXPECT_EQ(d->qpos[i], m->qpos0[i]);
      for (int i = 0; i < m->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0);
    } else {
      EXPECT_FALSE(bitsEqual(o1, o3));
      double maxdev = 0;
      for (int i = 0; i < m->nq; ++i) {
        EXPECT_LE(std::fabs(d->qpos[i] - m->qpos0[i]), 0.01 + 1e-15);
        maxdev = std::max(maxdev, std::fabs(d->qpos[i] - m->qpos0[i]));
      }
      for (int i = 0; i < m->nv; ++i) EXPECT_LE(std::fabs(d->qvel[i]), 0.01);
      EXPECT_GT(maxdev, 0.005);
    }
  }
}

TEST(Envs, HumanoidContactForcesInObservationStayZero) {
  auto env = makeEnv("MO-Humanoid-v2");
  std::vector<double> obs(376), a(17, 0.0);
  double r[2];
  env->reset(3, obs.data());
  int max_contacts = 0;
  for (int t = 0; t < 40; ++t) {
    StepResult s = env->step(a.data(), obs.data(), r);
    max_contacts = std::max(max_contacts, env->data()->ncon);
    for (int i = 376 - 84; i < 376; ++i) ASSERT_EQ(obs[i], 0.0);
    if (s.terminated) break;
  }
  EXPECT_GT(max_contacts, 0);
}

TEST(Envs, TruncationAtHorizonIsReportedApartFromTermination) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto env = makeEnv(p.name);
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim, 0.0), s;
    env->reset(0, obs.data());
    env->getState(s);
    const size_t kStep = s.size() - 3;  // episode_step entry of the state layout
    s[kStep] = p.horizon - 2;
    env->setState(s);
    StepResult r1 = env->step(a.data(), obs.data(), r.data());
    EXPECT_FALSE(r1.truncated);
    EXPECT_FALSE(r1.terminated);
    EXPECT_EQ(env->episodeStep(), p.horizon - 1);
    StepResult r2 = env->step(a.data(), obs.data(), r.data());
    EXPECT_TRUE(r2.truncated);
    EXPECT_FALSE(r2.terminated);
    EXPECT_FALSE(r2.unstable);
    EXPECT_THROW(env->step(a.data(), obs.data(), r.data()), std::logic_error);
  }
}

TEST(Envs, NeverTerminatingProblemsTruncateAtStep500) {
  for (const char* name : {"MO-Swimmer-v2", "MO-Ant-v2"}) {
    SCOPED_TRACE(name);
    auto env = makeEnv(name);
    const auto& p = env->info();
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim);
    std::mt19937_64 g(11);
    env->reset(0, obs.data());
    StepResult s;
    int t = 0;
    do {
      randomAction(g, p, a.data());
      s = env->step(a.data(), obs.data(), r.data());
      ++t;
    } while (!s.terminated && !s.truncated);
    EXPECT_EQ(t, 500);
    EXPECT_TRUE(s.truncated);
    EXPECT_FALSE(s.terminated);
  }
}

TEST(Envs, TerminationConditions) {
  struct Case { const char* name; int qpos_index; double value; };
  const Case cases[] = {
      {"MO-HalfCheetah-v2", 2, 1.0},  // pitch 57 deg >= 50 deg
      {"MO-Hopper-v2", 3, 2.0},       // thigh angle > 90 deg
      {"MO-Hopper-v3", 5, -2.0},      // foot angle > 90 deg
      {"MO-Hopper-v2", 1, 0.3},       // height <= 0.4
      {"MO-Walker2d-v2", 1, 2.5},     // height >= 2
      {"MO-Walker2d-v2", 2, -1.2},    // pitch <= -1
      {"MO-Humanoid-v2", 2, 2.5},     // torso z > 2
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.name) + " qpos[" + std::to_string(c.qpos_index) + "]");
    auto env = makeEnv(c.name);
    const auto& p = env->info();
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim, 0.0), s;
    env->reset(0, obs.data());
    env->getState(s);
    s[1 + c.qpos_index] = c.value;
    s[s.size() - 3] = p.horizon - 1;  // termination on the last step wins over truncation
    env->setState(s);
    StepResult st = env->step(a.data(), obs.data(), r.data());
    EXPECT_TRUE(st.terminated);
    EXPECT_FALSE(st.truncated);
    EXPECT_FALSE(st.unstable);
    EXPECT_THROW(env->step(a.data(), obs.data(), r.data()), std::logic_error);
    env->reset(0, obs.data());
    EXPECT_NO_THROW(env->step(a.data(), obs.data(), r.data()));
  }
}

TEST(Envs, SameSeedAndActionsGiveBitIdenticalTrajectories) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto e1 = makeEnv(p.name);
    auto e2 = makeEnv(p.name, loadModel(p));  // separately loaded model
    std::vector<double> o1(p.obs_dim), o2(p.obs_dim), r1(p.obj_dim), r2(p.obj_dim), a(p.act_dim);
    std::mt19937_64 g(3);
    e1->reset(42, o1.data());
    e2->reset(42, o2.data());
    ASSERT_TRUE(bitsEqual(o1, o2));
    for (int t = 0; t < 300; ++t) {
      randomAction(g, p, a.data());
      StepResult s1 = e1->step(a.data(), o1.data(), r1.data());
      StepResult s2 = e2->step(a.data(), o2.data(), r2.data());
      ASSERT_TRUE(bitsEqual(o1, o2)) << "step " << t;
      ASSERT_TRUE(bitsEqual(r1, r2)) << "step " << t;
      ASSERT_EQ(s1.terminated, s2.terminated);
      ASSERT_EQ(s1.truncated, s2.truncated);
      if (s1.terminated || s1.truncated) {
        e1->reset(t, o1.data());
        e2->reset(t, o2.data());
      }
    }
  }
}

TEST(Envs, StateSaveRestoreIsBitExactAndTheNextStepsAreIdentical) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto a_env = makeEnv(p.name);
    auto b_env = makeEnv(p.name);
    std::vector<double> oa(p.obs_dim), ob(p.obs_dim), ra(p.obj_dim), rb(p.obj_dim), act(p.act_dim);
    std::mt19937_64 g(5);
    a_env->reset(8, oa.data());
    b_env->reset(9, ob.data());
    for (int t = 0; t < 40; ++t) {  // move away from the initial state
      randomAction(g, p, act.data());
      StepResult s = a_env->step(act.data(), oa.data(), ra.data());
      if (s.terminated || s.truncated) a_env->reset(t, oa.data());
    }
    std::vector<double> saved, copy;
    a_env->getState(saved);
    b_env->setState(saved);
    b_env->getState(copy);
    ASSERT_TRUE(bitsEqual(saved, copy));
    EXPECT_EQ(b_env->episodeStep(), a_env->episodeStep());
    // continue both, then rewind a_env to the saved state and replay: all bit-identical
    std::vector<std::vector<double>> actions, obs_a;
    for (int t = 0; t < 40; ++t) {
      randomAction(g, p, act.data());
      actions.push_back(act);
      StepResult sa = a_env->step(act.data(), oa.data(), ra.data());
      StepResult sb = b_env->step(act.data(), ob.data(), rb.data());
      ASSERT_TRUE(bitsEqual(oa, ob)) << "step " << t;
      ASSERT_TRUE(bitsEqual(ra, rb)) << "step " << t;
      ASSERT_EQ(sa.terminated, sb.terminated);
      obs_a.push_back(oa);
      if (sa.terminated || sa.truncated) break;
    }
    a_env->setState(saved);
    for (size_t t = 0; t < actions.size(); ++t) {
      a_env->step(actions[t].data(), oa.data(), ra.data());
      ASSERT_TRUE(bitsEqual(oa, obs_a[t])) << "replay step " << t;
    }
    std::vector<double> bad(saved.size() + 1);
    EXPECT_THROW(a_env->setState(bad), std::invalid_argument);
  }
}

TEST(Envs, EnvsSharingOneModelStepConcurrentlyLikeSequentially) {
  // one read-only mjModel, one mjData per env: two threads give the sequential results bit for bit
  for (const char* name : {"MO-Hopper-v2", "MO-Humanoid-v2"}) {
    SCOPED_TRACE(name);
    const ProblemInfo& p = problemInfo(name);
    auto model = loadModel(p);
    auto run = [&](Env& env, uint64_t seed, std::vector<double>& trace) {
      std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim);
      std::mt19937_64 g(seed);
      env.reset(seed, obs.data());
      for (int t = 0; t < 150; ++t) {
        randomAction(g, p, a.data());
        StepResult s = env.step(a.data(), obs.data(), r.data());
        trace.insert(trace.end(), obs.begin(), obs.end());
        trace.insert(trace.end(), r.begin(), r.end());
        if (s.terminated || s.truncated) env.reset(seed + t, obs.data());
      }
    };
    auto e1 = makeEnv(name, model), e2 = makeEnv(name, model);
    std::vector<double> seq1, seq2, par1, par2;
    run(*e1, 1, seq1);
    run(*e2, 2, seq2);
    std::thread t1([&] { run(*e1, 1, par1); });
    std::thread t2([&] { run(*e2, 2, par2); });
    t1.join();
    t2.join();
    EXPECT_TRUE(bitsEqual(seq1, par1));
    EXPECT_TRUE(bitsEqual(seq2, par2));
    EXPECT_FALSE(bitsEqual(seq1, seq2));
  }
}

TEST(Envs, ContactFilteringAsInTheReference) {
  // Swimmer: collision = predefined pairs and no pairs -> never any contact;
  // Ant / Walker2d / HalfCheetah: robot geoms touch only the floor
  for (const char* name : {"MO-Swimmer-v2", "MO-Ant-v2", "MO-Walker2d-v2", "MO-HalfCheetah-v2"}) {
    SCOPED_TRACE(name);
    auto env = makeEnv(name);
    const auto& p = env->info();
    const mjData* d = env->data();
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim);
    std::mt19937_64 g(2);
    env->reset(0, obs.data());
    int contacts = 0;
    for (int t = 0; t < 200; ++t) {
      randomAction(g, p, a.data());
      StepResult s = env->step(a.data(), obs.data(), r.data());
      for (int c = 0; c < d->ncon; ++c) {
        ASSERT_TRUE(d->contact[c].geom1 == 0 || d->contact[c].geom2 == 0) << "robot-robot contact";
      }
      contacts += d->ncon;
      if (s.terminated || s.truncated) env->reset(0, obs.data());
    }
    if (std::string(name) == "MO-Swimmer-v2") {
      EXPECT_EQ(contacts, 0);
    } else {
      EXPECT_GT(contacts, 0);
    }
  }
}

TEST(Envs, NonFiniteStateEndsEpisodeAsUnstableWithoutCrash) {
  for (const auto& p : builtins()) {
    SCOPED_TRACE(p.name);
    auto env = makeEnv(p.name);
    std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim, 0.0), s;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e12}) {
      env->reset(0, obs.data());
      env->getState(s);
      s[1 + env->model()->nq] = bad;  // qvel[0]
      env->setState(s);
      StepResult st = env->step(a.data(), obs.data(), r.data());
      EXPECT_TRUE(st.unstable) << bad;
      EXPECT_TRUE(st.terminated);
      for (double x : obs) EXPECT_TRUE(std::isfinite(x));
      for (double x : r) EXPECT_EQ(x, 0.0);
      EXPECT_THROW(env->step(a.data(), obs.data(), r.data()), std::logic_error);
      env->reset(0, obs.data());
      StepResult ok = env->step(a.data(), obs.data(), r.data());
      EXPECT_FALSE(ok.unstable);
    }
  }
}

TEST(Envs, ExplodingPhysicsIsFlaggedUnstable) {
  // a model copy with absurd gravity drives qacc beyond MuJoCo's limit (mjWARN_BADQACC)
  const ProblemInfo& p = problemInfo("MO-Hopper-v2");
  auto base = loadModel(p);
  mjModel* m = mj_copyModel(nullptr, base.get());
  m->opt.gravity[2] = -1e14;
  std::shared_ptr<const mjModel> shared(m, [](const mjModel* q) { mj_deleteModel(const_cast<mjModel*>(q)); });
  auto env = makeEnv(p.name, shared);
  std::vector<double> obs(p.obs_dim), r(p.obj_dim), a(p.act_dim, 0.0);
  env->reset(0, obs.data());
  StepResult st = env->step(a.data(), obs.data(), r.data());
  EXPECT_TRUE(st.unstable);
  EXPECT_TRUE(st.terminated);
  for (double x : obs) EXPECT_TRUE(std::isfinite(x));
}

TEST(Envs, MujocoErrorBecomesAnExceptionNotAnExit) {
  // a data stack far too small makes MuJoCo call mju_error; the installed handler throws
  const ProblemInfo& p = problemInfo("MO-Humanoid-v2");
  auto base = loadModel(p);
  mjModel* m = mj_copyModel(nullptr, base.get());
  m->nstack = 50;
  std::shared_ptr<const mjModel> shared(m, [](const mjModel* q) { mj_deleteModel(const_cast<mjModel*>(q)); });
  std::vector<double> obs(p.obs_dim);
  try {
    auto env = makeEnv(p.name, shared);
    env->reset(0, obs.data());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo error"), std::string::npos) << e.what();
    std::printf("caught: %s\n", e.what());
  }
  // the process is alive and a normal env still works
  auto env = makeEnv(p.name);
  env->reset(0, obs.data());
  for (double x : obs) EXPECT_TRUE(std::isfinite(x));
}

TEST(Envs, BadInputGivesClearErrors) {
  auto hopper_model = loadModel(problemInfo("MO-Hopper-v2"));
  try {
    makeEnv("MO-Walker2d-v2", hopper_model);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nq"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeEnv("Hopper"), std::invalid_argument);
  auto env = makeEnv("MO-Hopper-v2", hopper_model);
  double obs[11], r[2], a[3] = {0, 0, 0};
  EXPECT_THROW(env->step(a, obs, r), std::logic_error);  // before reset
  env->reset(0, obs);
  a[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    env->step(a, obs, r);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[1]"), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
