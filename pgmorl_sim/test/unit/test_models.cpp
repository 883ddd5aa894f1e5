// Every model compiles and matches the check table (check_table.h): sizes, qpos0, body masses,
// COMs and inertias (MuJoCo 2.0 capsule rule, explicit inertials), joint ranges, gears and
// ctrlranges; the collision geoms reproduce the table's MuJoCo-2.2.2 inertia-from-geoms column.
#include "check_table.h"
#include "contact_table.h"
#include "pgmorl_sim/env.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using pgmorl_sim::loadModel;
using pgmorl_sim::problemInfo;

namespace {

// The seven built-ins: the registry also holds the problems that other packages on the ROS package
// path declare (the examples, a user's).
std::vector<pgmorl_sim::ProblemInfo> builtins() {
  std::vector<pgmorl_sim::ProblemInfo> v;
  for (const auto& p : pgmorl_sim::registry())
    if (p.package == "pgmorl_sim") v.push_back(p);
  return v;
}

std::array<double, 3> sorted3(const double* v) {
  std::array<double, 3> a = {v[0], v[1], v[2]};
  std::sort(a.begin(), a.end());
  return a;
}

int bodyId(const mjModel* m, const char* name, int index) {
  // unnamed bodies in the table are written "(unnamed id N)"; fall back to the tree index
  int id = mj_name2id(m, mjOBJ_BODY, name);
  return id >= 0 ? id : index;
}

// Loads the model file with inertia from geoms switched on (MuJoCo 2.2.2 exact capsule rule).
mjModel* loadWithGeomInertia(const std::string& file) {
  std::ifstream in(pgmorl_sim::modelDir() + "/" + file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string off = "inertiafromgeom=\"false\"";
  size_t p = xml.find(off);
  if (p == std::string::npos) return nullptr;
  xml.replace(p, off.size(), "inertiafromgeom=\"true\"");
  const std::string path = "/tmp/pgmorl_sim_geominertia_" + std::to_string(getpid()) + "_" + file;
  std::ofstream(path) << xml;
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  std::remove(path.c_str());
  EXPECT_NE(m, nullptr) << err;
  return m;
}

}  // namespace

TEST(Models, SizesAndQpos0MatchCheckTable) {
  for (const auto& t : check_table::models()) {
    SCOPED_TRACE(t.problem);
    auto m = loadModel(problemInfo(t.problem));
    EXPECT_EQ(m->nq, t.nq);
    EXPECT_EQ(m->nv, t.nv);
    EXPECT_EQ(m->nu, t.nu);
    EXPECT_EQ(m->nbody, t.nbody);
    EXPECT_EQ(m->ngeom, t.ngeom);
    EXPECT_EQ(m->njnt, t.njnt);
    EXPECT_EQ(m->ntendon, t.ntendon);
    EXPECT_DOUBLE_EQ(m->opt.timestep, t.timestep);
    ASSERT_EQ(static_cast<int>(t.qpos0.size()), m->nq);
    for (int i = 0; i < m->nq; ++i) EXPECT_NEAR(m->qpos0[i], t.qpos0[i], 1e-12) << "qpos0[" << i << "]";
  }
}

// The registry entry is the only place that holds a problem's sizes: they must be the compiled
// model's, and the check table (written from the reference's files, independently of the registry)
// must agree with both.
TEST(Models, RegistrySizesMatchTheCompiledModelsAndTheCheckTable) {
  ASSERT_EQ(builtins().size(), 7u);
  for (const auto& info : builtins()) {
    SCOPED_TRACE(info.name);
    auto m = loadModel(info);
    EXPECT_EQ(info.nq, m->nq);
    EXPECT_EQ(info.nv, m->nv);
    EXPECT_EQ(info.nu, m->nu);
    EXPECT_EQ(info.nbody, m->nbody);
    EXPECT_EQ(info.act_dim, m->nu);
    EXPECT_DOUBLE_EQ(info.dt, m->opt.timestep * info.frame_skip);
    // the table lists each model file once (both Hopper problems share hopper.xml)
    const auto t = std::find_if(check_table::models().begin(), check_table::models().end(), [&](const check_table::Model& x) {
      return problemInfo(x.problem).model_file == info.model_file;
    });
    ASSERT_NE(t, check_table::models().end());
    EXPECT_EQ(info.nq, t->nq);
    EXPECT_EQ(info.nv, t->nv);
    EXPECT_EQ(info.nu, t->nu);
    EXPECT_EQ(info.nbody, t->nbody);
    // observation sizes from the model's sizes by each problem's rule (docs/PROBLEMS.md)
    const int skip = (info.name == "MO-Swimmer-v2" || info.name == "MO-Ant-v2" || info.name == "MO-Humanoid-v2") ? 2 : 1;
    int obs = m->nq - skip + m->nv;
    if (info.name == "MO-Humanoid-v2") obs += 10 * m->nbody + 6 * m->nbody + m->nv + 6 * m->nbody;
    EXPECT_EQ(info.obs_dim, obs);
    // a model with the wrong sizes is refused by the entry's check, naming the size
    if (info.name == "MO-Hopper-v3") {
      auto walker = loadModel(pgmorl_sim::problemInfo("MO-Walker2d-v2"));
      try {
        pgmorl_sim::makeEnv(info.name, walker);
        ADD_FAILURE() << "a Walker2d model was accepted for Hopper";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("nq = 9, expected 6"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(Models, BodyInertialsFollowMujoco20Rule) {
  for (const auto& t : check_table::models()) {
    SCOPED_TRACE(t.problem);
    auto m = loadModel(problemInfo(t.problem));
    ASSERT_EQ(static_cast<int>(t.bodies.size()), m->nbody - 1);
    double total = 0.0;
    for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
    EXPECT_NEAR(total, t.total20, 1e-10 * t.total20);
    for (size_t k = 0; k < t.bodies.size(); ++k) {
      const auto& tb = t.bodies[k];
      SCOPED_TRACE(tb.name);
      const int b = bodyId(m.get(), tb.name, static_cast<int>(k) + 1);
      EXPECT_NEAR(m->body_mass[b], tb.mass20, 1e-10 * tb.mass20);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_ipos[3 * b + i], tb.com20[i], 1e-9);
      const auto got = sorted3(m->body_inertia + 3 * b), want = sorted3(tb.inertia20);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 1e-9 * want[2]);
      // full inertia in body axes = R diag(I) R^T with R from body_iquat
      double R[9];
      mju_quat2Mat(R, m->body_iquat + 4 * b);
      double full[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          full[r][c] = 0.0;
          for (int j = 0; j < 3; ++j) full[r][c] += R[3 * r + j] * m->body_inertia[3 * b + j] * R[3 * c + j];
        }
      const double want_full[6] = {tb.full20[0], tb.full20[1], tb.full20[2], tb.full20[3], tb.full20[4], tb.full20[5]};
      const double got_full[6] = {full[0][0], full[1][1], full[2][2], full[0][1], full[0][2], full[1][2]};
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(got_full[i], want_full[i], 1e-9 * want[2]) << "full inertia " << i;
    }
  }
}

TEST(Models, HopperMassesEqualHandComputedMujoco20CapsuleRule) {
  // capsule radius r, half-length h -> cylinder of length L = 2h + r: m = rho pi r^2 L,
  // Ixx = Iyy = m (3 r^2 + L^2) / 12, Izz = m r^2 / 2 (about the capsule axis)
  auto m = loadModel(problemInfo("MO-Hopper-v2"));
  const double r[4] = {0.05, 0.05, 0.04, 0.06}, h[4] = {0.2, 0.225, 0.25, 0.195};
  for (int k = 0; k < 4; ++k) {
    const double L = 2 * h[k] + r[k];
    const double mass = 1000.0 * M_PI * r[k] * r[k] * L;
    const double ia = mass * r[k] * r[k] / 2, it = mass * (3 * r[k] * r[k] + L * L) / 12;
    EXPECT_NEAR(m->body_mass[k + 1], mass, 1e-10 * mass) << "body " << k + 1;
    const auto got = sorted3(m->body_inertia + 3 * (k + 1));
    EXPECT_NEAR(got[0], ia, 1e-9 * it);
    EXPECT_NEAR(got[1], it, 1e-9 * it);
    EXPECT_NEAR(got[2], it, 1e-9 * it);
  }
}

TEST(Models, ExplicitInertialsEqualMujoco20RuleRecomputedFromTheGeoms) {
  // Second method for the 2.0-rule columns: rebuild every body's mass, COM and full inertia from
  // its compiled collision geoms (sizes and poses in the body frame) with the pre-2.1.1 rule
  // (capsule = cylinder of length 2h + r; sphere exact) and compare with the explicit inertials
  // (written at full double precision, so the tolerances are round-off level).
  struct Density { const char* problem; double rho; };
  const Density dens[] = {{"MO-HalfCheetah-v2", 1000}, {"MO-Hopper-v2", 1000}, {"MO-Swimmer-v2", 1000},
                          {"MO-Ant-v2", 5},            {"MO-Walker2d-v2", 1500}, {"MO-Humanoid-v2", 1000}};
  for (const auto& dn : dens) {
    SCOPED_TRACE(dn.problem);
    auto m = loadModel(problemInfo(dn.problem));
    std::vector<double> mass(m->nbody, 0.0), com(3 * m->nbody, 0.0), inertia(9 * m->nbody, 0.0);
    // pass 1: masses and COMs
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b == 0) continue;
      const double r = m->geom_size[3 * g], h = m->geom_size[3 * g + 1];
      double mg = 0.0;
      if (m->geom_type[g] == mjGEOM_CAPSULE) mg = dn.rho * M_PI * r * r * (2 * h + r);
      else if (m->geom_type[g] == mjGEOM_SPHERE) mg = dn.rho * 4.0 / 3.0 * M_PI * r * r * r;
      else FAIL() << "unexpected geom type " << m->geom_type[g];
      mass[b] += mg;
      for (int i = 0; i < 3; ++i) com[3 * b + i] += mg * m->geom_pos[3 * g + i];
    }
    for (int b = 1; b < m->nbody; ++b)
      for (int i = 0; i < 3; ++i) com[3 * b + i] /= mass[b];
    // pass 2: inertia about the body COM in body axes (rotated geom inertia + parallel axis)
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b == 0) continue;
      const double r = m->geom_size[3 * g], h = m->geom_size[3 * g + 1];
      double mg, I[3];
      if (m->geom_type[g] == mjGEOM_CAPSULE) {
        const double L = 2 * h + r;
        mg = dn.rho * M_PI * r * r * L;
        I[0] = I[1] = mg * (3 * r * r + L * L) / 12.0;
        I[2] = mg * r * r / 2.0;
      } else {
        mg = dn.rho * 4.0 / 3.0 * M_PI * r * r * r;
        I[0] = I[1] = I[2] = 0.4 * mg * r * r;
      }
      double R[9];
      mju_quat2Mat(R, m->geom_quat + 4 * g);
      double dv[3];
      for (int i = 0; i < 3; ++i) dv[i] = m->geom_pos[3 * g + i] - com[3 * b + i];
      const double d2 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double v = 0.0;
          for (int k = 0; k < 3; ++k) v += R[3 * i + k] * I[k] * R[3 * j + k];
          v += mg * ((i == j ? d2 : 0.0) - dv[i] * dv[j]);
          inertia[9 * b + 3 * i + j] += v;
        }
    }
    double total = 0.0;
    for (int b = 1; b < m->nbody; ++b) total += mass[b];
    const double scale = std::string(dn.problem) == "MO-HalfCheetah-v2" ? 14.0 / total : 1.0;  // settotalmass
    for (int b = 1; b < m->nbody; ++b) {
      SCOPED_TRACE(b);
      EXPECT_NEAR(m->body_mass[b], scale * mass[b], 1e-14 * m->body_mass[b]);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_ipos[3 * b + i], com[3 * b + i], 1e-14);
      double R[9];
      mju_quat2Mat(R, m->body_iquat + 4 * b);
      const double imax = std::max({m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]});
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double v = 0.0;
          for (int k = 0; k < 3; ++k) v += R[3 * i + k] * m->body_inertia[3 * b + k] * R[3 * j + k];
          EXPECT_NEAR(v, scale * inertia[9 * b + 3 * i + j], 1e-12 * imax) << "I(" << i << "," << j << ")";
        }
    }
  }
}

TEST(Models, CollisionGeomsReproduceMujoco222GeomInertiaColumn) {
  for (const auto& t : check_table::models()) {
    SCOPED_TRACE(t.problem);
    mjModel* m = loadWithGeomInertia(problemInfo(t.problem).model_file);
    ASSERT_NE(m, nullptr);
    double total = 0.0;
    for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
    // the reference HalfCheetah rescales its total mass to 14 kg (settotalmass)
    const double scale = std::string(t.problem) == "MO-HalfCheetah-v2" ? 14.0 / total : 1.0;
    EXPECT_NEAR(total * scale, t.total222, 1e-10 * t.total222);
    for (size_t k = 0; k < t.bodies.size(); ++k) {
      const auto& tb = t.bodies[k];
      SCOPED_TRACE(tb.name);
      const int b = bodyId(m, tb.name, static_cast<int>(k) + 1);
      EXPECT_NEAR(m->body_mass[b] * scale, tb.mass222, 1e-10 * tb.mass222);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_ipos[3 * b + i], tb.com222[i], 1e-9);
    }
    mj_deleteModel(m);
  }
}

TEST(Models, JointRangesGearsAndCtrlRanges) {
  for (const auto& t : check_table::models()) {
    SCOPED_TRACE(t.problem);
    auto m = loadModel(problemInfo(t.problem));
    ASSERT_EQ(static_cast<int>(t.joints.size()), m->njnt);
    for (size_t k = 0; k < t.joints.size(); ++k) {
      const auto& tj = t.joints[k];
      SCOPED_TRACE(tj.name);
      const int j = mj_name2id(m.get(), mjOBJ_JOINT, tj.name);
      ASSERT_EQ(j, static_cast<int>(k));  // qpos order
      EXPECT_EQ(m->jnt_limited[j], tj.limited);
      if (tj.limited) {
        EXPECT_NEAR(m->jnt_range[2 * j], tj.lo, 1e-10);
        EXPECT_NEAR(m->jnt_range[2 * j + 1], tj.hi, 1e-10);
      }
    }
    ASSERT_EQ(static_cast<int>(t.actuators.size()), m->nu);
    for (int a = 0; a < m->nu; ++a) {
      const auto& ta = t.actuators[a];
      SCOPED_TRACE(ta.joint);
      EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT);
      EXPECT_EQ(m->actuator_trnid[2 * a], mj_name2id(m.get(), mjOBJ_JOINT, ta.joint));
      EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], ta.gear);
      EXPECT_EQ(m->actuator_ctrllimited[a], 1);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], ta.lo);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], ta.hi);
      // the problem's action bounds are the ctrlrange
      const auto& info = problemInfo(t.problem);
      EXPECT_DOUBLE_EQ(info.action_low[a], ta.lo);
      EXPECT_DOUBLE_EQ(info.action_high[a], ta.hi);
    }
  }
}

TEST(Models, GeomContactParametersAndJointDynamicsMatchSpec) {
  for (const auto& t : contact_table::models()) {
    SCOPED_TRACE(t.problem);
    auto m = loadModel(problemInfo(t.problem));
    ASSERT_EQ(static_cast<int>(t.geoms.size()), m->ngeom - 1);
    std::vector<contact_table::Geom> all = {t.floor};
    all.insert(all.end(), t.geoms.begin(), t.geoms.end());
    for (const auto& tg : all) {
      const int g = tg.index;  // geom id: floor 0, then the robot's geoms in body order
      SCOPED_TRACE("geom " + std::to_string(g));
      EXPECT_EQ(m->geom_bodyid[g] == 0, g == 0);
      for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(m->geom_friction[3 * g + i], tg.friction[i]);
      EXPECT_EQ(m->geom_condim[g], tg.condim);
      EXPECT_EQ(m->geom_contype[g], tg.contype);
      EXPECT_EQ(m->geom_conaffinity[g], tg.conaffinity);
      EXPECT_DOUBLE_EQ(m->geom_margin[g], tg.margin);
      EXPECT_DOUBLE_EQ(m->geom_gap[g], 0.0);
      for (int i = 0; i < 2; ++i) EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g + i], tg.solref[i]);
      for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g + i], tg.solimp[i]);
      if (g > 0) {
        for (int i = 0; i < 2; ++i) EXPECT_NEAR(m->geom_size[3 * g + i], tg.size[i], 5e-9);
      }
    }
    for (const auto& tj : t.joints) {
      SCOPED_TRACE(tj.name);
      const int j = mj_name2id(m.get(), mjOBJ_JOINT, tj.name);
      ASSERT_GE(j, 0);
      EXPECT_DOUBLE_EQ(m->jnt_stiffness[j], tj.stiffness);
      const int ndof = m->jnt_type[j] == mjJNT_FREE ? 6 : 1;
      for (int k = 0; k < ndof; ++k) {
        EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[j] + k], tj.damping);
        EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[j] + k], tj.armature);
      }
    }
  }
}

TEST(Models, OptionsAsWritten) {
  auto hop = loadModel(problemInfo("MO-Hopper-v2"));
  EXPECT_EQ(hop->opt.integrator, mjINT_RK4);
  auto hc = loadModel(problemInfo("MO-HalfCheetah-v2"));
  EXPECT_EQ(hc->opt.integrator, mjINT_EULER);
  auto sw = loadModel(problemInfo("MO-Swimmer-v2"));
  EXPECT_EQ(sw->opt.collision, mjCOL_PAIR);
  EXPECT_DOUBLE_EQ(sw->opt.density, 4000.0);
  EXPECT_DOUBLE_EQ(sw->opt.viscosity, 0.1);
  auto hu = loadModel(problemInfo("MO-Humanoid-v2"));
  EXPECT_EQ(hu->opt.solver, mjSOL_PGS);
  EXPECT_EQ(hu->opt.iterations, 50);
  EXPECT_EQ(hu->opt.integrator, mjINT_RK4);
}

TEST(Models, MissingModelFileNamesThePath) {
  setenv("PGMORL_MODEL_DIR", "/nonexistent_pgmorl_models", 1);
  try {
    loadModel(problemInfo("MO-Ant-v2"));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_pgmorl_models/ant.xml"), std::string::npos) << e.what();
  }
  unsetenv("PGMORL_MODEL_DIR");
  EXPECT_NO_THROW(loadModel(problemInfo("MO-Ant-v2")));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
