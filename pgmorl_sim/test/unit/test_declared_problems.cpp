// Declared problems (declared_problem.h): each declared built-in in problems/declared/ steps side
// by side with its C++ class on the same random actions, through resets, and must give the same
// observations, rewards and episode flags bit for bit; state save/restore on a declared env; bad
// problem files are refused with a message naming the file and the key.
#include "pgmorl_sim/declared_problem.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace pgmorl_sim;

namespace {

const std::string kDeclaredDir = PGMORL_SIM_DECLARED_DIR;
const std::string kModelsDir = PGMORL_SIM_MODELS_DIR;

struct Pair {
  const char* cpp;
  const char* file;
};
const Pair kPairs[] = {
    {"MO-HalfCheetah-v2", "half_cheetah_v2.yaml"},
    {"MO-Hopper-v2", "hopper_v2.yaml"},
    {"MO-Hopper-v3", "hopper_v3.yaml"},
    {"MO-Swimmer-v2", "swimmer_v2.yaml"},
    {"MO-Ant-v2", "ant_v2.yaml"},
    {"MO-Walker2d-v2", "walker2d_v2.yaml"},
    {"MO-Humanoid-v2", "humanoid_v2.yaml"},
};

std::string hex(double x) {
  uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g (0x%016" PRIx64 ")", x, u);
  return buf;
}

// Empty string when equal bit for bit, else the first differing index with both values.
std::string firstDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size());
  if (std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0) return "";
  for (size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
      return "index " + std::to_string(i) + ": C++ " + hex(a[i]) + ", declared " + hex(b[i]);
  return "?";
}

class DeclaredBuiltIn : public ::testing::TestWithParam<Pair> {};

TEST_P(DeclaredBuiltIn, EntryMatchesTheBuiltIn) {
  const Pair p = GetParam();
  const ProblemInfo& c = problemInfo(p.cpp);
  const std::string path = kDeclaredDir + "/" + p.file;
  const ProblemInfo d = loadDeclaredProblem(path, "pgmorl_sim");
  EXPECT_EQ(d.name, std::string(p.cpp) + "-declared");
  EXPECT_EQ(d.kind, "yaml");
  EXPECT_EQ(d.package, "pgmorl_sim");
  EXPECT_EQ(d.declared_in, path);
  EXPECT_EQ(d.model_path, kModelsDir + "/" + c.model_file);
  EXPECT_EQ(d.obs_dim, c.obs_dim);
  EXPECT_EQ(d.act_dim, c.act_dim);
  EXPECT_EQ(d.obj_dim, c.obj_dim);
  EXPECT_EQ(d.objective_names, c.objective_names);
  EXPECT_EQ(d.action_low, c.action_low);
  EXPECT_EQ(d.action_high, c.action_high);
  EXPECT_EQ(d.horizon, c.horizon);
  EXPECT_EQ(d.frame_skip, c.frame_skip);
  EXPECT_EQ(std::memcmp(&d.dt, &c.dt, sizeof(double)), 0) << hex(d.dt) << " vs " << hex(c.dt);
  EXPECT_EQ(d.nq, c.nq);
  EXPECT_EQ(d.nv, c.nv);
  EXPECT_EQ(d.nu, c.nu);
  EXPECT_EQ(d.nbody, c.nbody);
  const std::vector<std::string> extra = std::string(p.cpp) == "MO-Humanoid-v2"
                                             ? std::vector<std::string>{"cinert", "cvel", "qfrc_actuator", "cfrc_ext"}
                                             : std::vector<std::string>{};
  EXPECT_EQ(d.extra_obs_fields, extra);
}

// 1000 steps for each of 3 seeds; both envs reset (with the same seed) when either ends.
TEST_P(DeclaredBuiltIn, StepsBitForBitLikeTheCppClass) {
  const Pair p = GetParam();
  const ProblemInfo d = loadDeclaredProblem(kDeclaredDir + "/" + p.file);
  auto cpp = makeEnv(p.cpp);
  auto decl = d.create(d, nullptr);
  const ProblemInfo& info = cpp->info();
  std::vector<double> oc(info.obs_dim), od(d.obs_dim), rc(info.obj_dim), rd(d.obj_dim), a(info.act_dim);
  for (uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 g(seed);
    // actions 1.3 x the bounds, so the env clipping (or MuJoCo's ctrlrange) is exercised
    std::uniform_real_distribution<double> u(-1.3, 1.3);
    uint64_t reset_seed = seed * 1000;
    cpp->reset(reset_seed, oc.data());
    decl->reset(reset_seed, od.data());
    ASSERT_EQ(firstDifference(oc, od), "") << "reset observation";
    int episodes = 1, ended = 0;
    for (int t = 0; t < 1000; ++t) {
      for (int i = 0; i < info.act_dim; ++i) a[i] = u(g) * info.action_high[i];
      const StepResult sc = cpp->step(a.data(), oc.data(), rc.data());
      const StepResult sd = decl->step(a.data(), od.data(), rd.data());
      ASSERT_EQ(firstDifference(oc, od), "") << "observation, step " << t;
      ASSERT_EQ(firstDifference(rc, rd), "") << "reward, step " << t;
      ASSERT_EQ(sc.terminated, sd.terminated) << "step " << t;
      ASSERT_EQ(sc.truncated, sd.truncated) << "step " << t;
      ASSERT_EQ(sc.unstable, sd.unstable) << "step " << t;
      ASSERT_EQ(cpp->episodeStep(), decl->episodeStep());
      if (sc.terminated || sc.truncated) {
        ended += sc.terminated ? 1 : 0;
        ++episodes;
        ++reset_seed;
        cpp->reset(reset_seed, oc.data());
        decl->reset(reset_seed, od.data());
        ASSERT_EQ(firstDifference(oc, od), "") << "reset observation after step " << t;
      }
    }
    // the problems with a termination rule end early on random actions, so resets are exercised
    const std::string n = p.cpp;
    if (n != "MO-Swimmer-v2" && n != "MO-Ant-v2") {
      EXPECT_GT(ended, 0);
    }
    EXPECT_GE(episodes, 2);
  }
}

INSTANTIATE_TEST_SUITE_P(All, DeclaredBuiltIn, ::testing::ValuesIn(kPairs),
                         [](const ::testing::TestParamInfo<Pair>& i) {
                           std::string s = i.param.file;
                           s = s.substr(0, s.find('.'));
                           for (char& c : s)
                             if (c == '_') c = 'x';
                           return s;
                         });

// Save in mid-episode, step on, restore into a second env: the next steps agree bit for bit.
TEST(DeclaredEnv, StateRoundTripIsBitExact) {
  for (const char* file : {"humanoid_v2.yaml", "ant_v2.yaml"}) {
    SCOPED_TRACE(file);
    const ProblemInfo d = loadDeclaredProblem(kDeclaredDir + "/" + file);
    auto e1 = d.create(d, nullptr);
    auto e2 = d.create(d, nullptr);
    std::vector<double> o1(d.obs_dim), o2(d.obs_dim), r1(d.obj_dim), r2(d.obj_dim), a(d.act_dim), s;
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    e1->reset(7, o1.data());
    e2->reset(8, o2.data());
    for (int t = 0; t < 10; ++t) {
      for (double& x : a) x = u(g) * 0.4;
      e1->step(a.data(), o1.data(), r1.data());
    }
    e1->getState(s);
    // layout: time, qpos, qvel, act, ctrl, qacc_warmstart, tracked positions, step, started, ended
    const mjModel* m = e1->model();
    const size_t tracked = std::string(file) == "ant_v2.yaml" ? 2 : 1;
    EXPECT_EQ(s.size(), 1 + m->nq + m->nv + m->na + m->nu + m->nv + tracked + 3);
    e2->setState(s);
    EXPECT_EQ(e2->episodeStep(), 10);
    for (int t = 0; t < 20; ++t) {
      for (double& x : a) x = u(g) * 0.4;
      const StepResult s1 = e1->step(a.data(), o1.data(), r1.data());
      const StepResult s2 = e2->step(a.data(), o2.data(), r2.data());
      ASSERT_EQ(firstDifference(o1, o2), "") << "step " << t;
      ASSERT_EQ(firstDifference(r1, r2), "") << "step " << t;
      ASSERT_EQ(s1.terminated, s2.terminated);
      if (s1.terminated || s1.truncated) break;
    }
    std::vector<double> bad(s.size() + 1, 0.0);
    EXPECT_THROW(e2->setState(bad), std::invalid_argument);
  }
}

// An env keeps its own copy of the entry: it outlives the ProblemInfo it was made from.
TEST(DeclaredEnv, OutlivesItsEntry) {
  std::unique_ptr<Env> env;
  {
    const ProblemInfo d = loadDeclaredProblem(kDeclaredDir + "/swimmer_v2.yaml");
    env = d.create(d, nullptr);
  }
  EXPECT_EQ(env->info().name, "MO-Swimmer-v2-declared");
  std::vector<double> o(env->info().obs_dim), r(env->info().obj_dim), a(env->info().act_dim, 0.5);
  env->reset(0, o.data());
  env->step(a.data(), o.data(), r.data());
  // energy term 0.3 - 0.15 * (0.25 + 0.25), from the action alone
  EXPECT_EQ(r[1], 0.3 - 0.15 * 0.5);
}

// A model handed to the factory must have the sizes the declaration was compiled for.
TEST(DeclaredEnv, FactoryRefusesAModelOfOtherSizes) {
  const ProblemInfo d = loadDeclaredProblem(kDeclaredDir + "/hopper_v3.yaml");
  char err[512] = "";
  mjModel* m = mj_loadXML((kModelsDir + "/walker2d.xml").c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  std::shared_ptr<const mjModel> other(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
  try {
    d.create(d, other);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hopper_v3.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nq"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- a declaration beyond the built-ins

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/pgmorl_declared_XXXXXX";
    const char* p = mkdtemp(tmpl);
    if (!p) throw std::runtime_error("mkdtemp failed");
    path_ = p;
  }
  ~TempDir() {
    for (const auto& f : files_) std::remove(f.c_str());
    rmdir(path_.c_str());
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string f = path_ + "/" + name;
    std::ofstream(f) << text;
    files_.push_back(f);
    return f;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> files_;
};

// The hopper with the features no built-in uses: alive bonus, named joints, body quantities,
// a control scale, reset noise per entry, degrees on a body tilt. Every value is recomputed here
// from the env's MuJoCo data.
TEST(DeclaredEnv, FeaturesBeyondTheBuiltInsComputeWhatTheDocumentSays) {
  TempDir dir;
  const std::string yaml = dir.write("hopper_more.yaml", "name: hopper-more\nmodel: " + kModelsDir + "/hopper.xml\n" +
                                                             R"(frame_skip: 5
horizon: 50
observation:
  - {field: qpos, joints: [rootz, rooty]}
  - {field: qvel, joints: rootx, clip: [-1, 1]}
  - {field: xpos, bodies: [foot]}
action:
  low: ctrlrange
  high: ctrlrange
  scale: [0.5, 1.0, 2.0]
objectives:
  - name: alive
    terms:
      - {term: alive, value: 2.0}
  - name: foot
    terms:
      - {term: velocity, body: foot, axis: z, weight: 3.0}
      - {term: position, body: torso, axis: z, relative_to: start}
      - {term: displacement, body_com: thigh, axis: x}
  - name: cost
    terms:
      - {term: control_cost, weight: -1.0, clip: [-0.5, null]}
termination:
  healthy:
    - {body_tilt: torso, max: {deg: 30}}
reset_noise:
  qpos: [0, 0, 0.1, 0, 0, 0]
  qvel: 0.0
)");
  const ProblemInfo d = loadDeclaredProblem(yaml);
  ASSERT_EQ(d.obs_dim, 2 + 1 + 3);
  EXPECT_EQ(d.extra_obs_fields, std::vector<std::string>{"xpos"});
  auto env = d.create(d, nullptr);
  const mjModel* m = env->model();
  const mjData* data = env->data();
  std::vector<double> o(d.obs_dim), r(d.obj_dim);
  env->reset(3, o.data());
  // only qpos[2] (rooty) is perturbed
  EXPECT_NE(data->qpos[2], m->qpos0[2]);
  EXPECT_LE(std::abs(data->qpos[2] - m->qpos0[2]), 0.1);
  for (int i : {0, 1, 3, 4, 5}) EXPECT_EQ(data->qpos[i], m->qpos0[i]);
  const int foot = mj_name2id(m, mjOBJ_BODY, "foot"), torso = mj_name2id(m, mjOBJ_BODY, "torso"),
            thigh = mj_name2id(m, mjOBJ_BODY, "thigh");
  const double torso_z0 = data->xpos[3 * torso + 2];  // noise on rooty leaves the torso origin in place
  const double a[3] = {0.9, -0.7, 3.0};
  bool saw_end = false;
  for (int t = 0; t < 50 && !saw_end; ++t) {
    const double foot_z = data->xpos[3 * foot + 2], thigh_x = data->xipos[3 * thigh];
    const StepResult s = env->step(a, o.data(), r.data());
    ASSERT_FALSE(s.unstable);
    // ctrl = scale * clipped action (ctrlrange [-2, 2], [-2, 2], [-4, 4])
    EXPECT_EQ(data->ctrl[0], 0.5 * 0.9);
    EXPECT_EQ(data->ctrl[1], 1.0 * -0.7);
    EXPECT_EQ(data->ctrl[2], 2.0 * 3.0);
    EXPECT_EQ(o[0], data->qpos[1]);
    EXPECT_EQ(o[1], data->qpos[2]);
    EXPECT_EQ(o[2], std::min(std::max(data->qvel[0], -1.0), 1.0));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(o[3 + k], data->xpos[3 * foot + k]);
    const double tilt = std::acos(data->xmat[9 * torso + 8]);
    const bool healthy = tilt < 30.0 * 3.14159265358979323846 / 180.0;
    EXPECT_EQ(s.terminated, !healthy);
    EXPECT_EQ(r[0], healthy ? 2.0 : 0.0);
    // volatile: an unfused product, as the declaration (no fma key) asks; the compiler would
    // otherwise be free to fuse it into the sum below
    const volatile double v = 3.0 * ((data->xpos[3 * foot + 2] - foot_z) / d.dt);
    EXPECT_EQ(r[1], v + (data->xpos[3 * torso + 2] - torso_z0) + (data->xipos[3 * thigh] - thigh_x));
    EXPECT_EQ(r[2], std::max(-0.5, -1.0 * (0.9 * 0.9 + 0.7 * 0.7 + 3.0 * 3.0)));
    saw_end = s.terminated || s.truncated;
  }
}

// `fma: true` adds a term with one rounding, without it the product is rounded first. The
// action's squares sum to 1.8125 exactly, where the two roundings of 0.3 - 0.15 * 1.8125 differ.
TEST(DeclaredEnv, FmaKeyChoosesTheRounding) {
  TempDir dir;
  const std::string yaml = dir.write("fma.yaml", "name: fma\nmodel: " + kModelsDir + "/hopper.xml\n" + R"(frame_skip: 5
horizon: 10
observation:
  - {field: qpos}
action: {low: ctrlrange, high: ctrlrange}
objectives:
  - name: fused
    terms:
      - {term: constant, value: 0.3}
      - {term: control_cost, weight: -0.15, fma: true}
  - name: rounded twice
    terms:
      - {term: constant, value: 0.3}
      - {term: control_cost, weight: -0.15}
)");
  const ProblemInfo d = loadDeclaredProblem(yaml);
  auto env = d.create(d, nullptr);
  std::vector<double> o(d.obs_dim), r(d.obj_dim);
  const double a[3] = {1.0, 0.75, 0.5};
  env->reset(0, o.data());
  env->step(a, o.data(), r.data());
  const volatile double product = -0.15 * 1.8125;  // volatile: rounded on its own
  const double fused = std::fma(-0.15, 1.8125, 0.3), twice = 0.3 + product;
  ASSERT_NE(fused, twice);
  EXPECT_EQ(r[0], fused) << hex(r[0]);
  EXPECT_EQ(r[1], twice) << hex(r[1]);
}

// ---------------------------------------------------------------- bad input

// A valid file, into which each bad case substitutes one piece.
std::string validFile(const std::string& model) {
  return "name: test-problem\nmodel: " + model + R"(
frame_skip: 5
horizon: 100
observation:
  - {field: qpos, from: 1}
  - {field: qvel}
action:
  low: [-2, -2, -4]
  high: [2, 2, 4]
objectives:
  - name: speed
    terms:
      - {term: velocity, joint: rootx}
      - {term: constant, value: 1.0}
termination:
  healthy:
    - {joint: rootz, min: 0.4}
)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks '" + from + "'");
  return s.replace(at, from.size(), to);
}

struct BadCase {
  const char* what;
  std::string text;
  std::vector<std::string> expect;  // substrings the message must hold (besides the file path)
};

TEST(DeclaredProblemBadInput, EachErrorNamesTheFileAndTheKey) {
  TempDir dir;
  const std::string model = kModelsDir + "/hopper.xml";
  const std::string ok = validFile(model);
  // the unchanged file loads
  ASSERT_EQ(loadDeclaredProblem(dir.write("ok.yaml", ok)).obs_dim, 11);
  const std::vector<BadCase> cases = {
      {"unknown top-level key", ok + "horizn: 5\n", {"horizn", "unknown key"}},
      {"unknown term",
       replaced(ok, "term: velocity", "term: velocty"),
       {"objectives[0].terms[0]", "unknown term 'velocty'", "known:"}},
      {"unknown key in a term", replaced(ok, "value: 1.0", "valu: 1.0"), {"objectives[0].terms[1].valu"}},
      {"unknown joint",
       replaced(ok, "joint: rootx", "joint: rootq"),
       {"objectives[0].terms[0].joint", "no joint 'rootq'"}},
      {"unknown body",
       replaced(ok, "joint: rootx", "body: torsoo, axis: x"),
       {"objectives[0].terms[0].body", "no body 'torsoo'"}},
      {"unknown joint in a rule",
       replaced(ok, "{joint: rootz, min: 0.4}", "{joint: [rooty, knee], max: 1}"),
       {"termination.healthy[0].joint[1]", "no joint 'knee'"}},
      {"index out of range",
       replaced(ok, "{field: qpos, from: 1}", "{field: qpos, from: 1, to: 7}"),
       {"observation[0].to", "out of range"}},
      {"qpos index out of range",
       replaced(ok, "{joint: rootz, min: 0.4}", "{qpos: 6, min: 0.4}"),
       {"termination.healthy[0].qpos", "out of range"}},
      {"wrong type", replaced(ok, "horizon: 100", "horizon: long"), {"horizon", "expected an integer", "'long'"}},
      {"wrong type of a weight",
       replaced(ok, "{term: velocity, joint: rootx}", "{term: velocity, joint: rootx, weight: [1]}"),
       {"objectives[0].terms[0].weight", "expected a number"}},
      {"act size not matching nu",
       replaced(ok, "low: [-2, -2, -4]", "low: [-2, -2]"),
       {"action.low", "2 values", "nu = 3"}},
      {"action dim not matching nu", replaced(ok, "action:\n", "action:\n  dim: 4\n"), {"action.dim", "nu = 3"}},
      {"timestep not matching the model", ok + "timestep: 0.01\n", {"timestep", "0.002"}},
      {"unknown observation field",
       replaced(ok, "{field: qvel}", "{field: qvell}"),
       {"observation[1].field", "unknown field 'qvell'"}},
      {"missing required key", replaced(ok, "horizon: 100\n", ""), {"horizon", "missing"}},
      {"duplicate key", ok + "horizon: 5\n", {"horizon", "twice"}},
      {"reset noise of the wrong size", ok + "reset_noise: {qvel: [0.1, 0.1]}\n", {"reset_noise.qvel", "nv = 6"}},
      {"fma on the first term",
       replaced(ok, "{term: velocity, joint: rootx}", "{term: velocity, joint: rootx, fma: true}"),
       {"objectives[0].terms[0].fma", "first term"}},
      {"not YAML", "name: [unclosed\n", {"YAML"}},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const BadCase& c = cases[i];
    SCOPED_TRACE(c.what);
    const std::string path = dir.write("bad" + std::to_string(i) + ".yaml", c.text);
    try {
      loadDeclaredProblem(path);
      ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
      for (const std::string& s : c.expect) EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' in: " << msg;
    }
  }
}

TEST(DeclaredProblemBadInput, MissingModelFileNamesTheResolvedPath) {
  TempDir dir;
  const std::string path = dir.write("p.yaml", validFile("../nowhere/robot.xml"));
  const std::string resolved = dir.path().substr(0, dir.path().rfind('/')) + "/nowhere/robot.xml";
  try {
    loadDeclaredProblem(path);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": model: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(resolved), std::string::npos) << msg;
  }
}

TEST(DeclaredProblemBadInput, MissingYamlFileIsNamed) {
  try {
    loadDeclaredProblem("/nonexistent/problem.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/problem.yaml: ", 0), 0u) << e.what();
  }
}

// A model path relative to the YAML file's folder, and an absolute one, load the same model.
TEST(DeclaredProblemPaths, RelativeAndAbsoluteModelPaths) {
  TempDir dir;
  const ProblemInfo abs = loadDeclaredProblem(dir.write("abs.yaml", validFile(kModelsDir + "/hopper.xml")));
  EXPECT_EQ(abs.model_path, kModelsDir + "/hopper.xml");
  const ProblemInfo rel = loadDeclaredProblem(kDeclaredDir + "/hopper_v3.yaml");
  EXPECT_EQ(rel.model_file, "../../models/hopper.xml");
  EXPECT_EQ(rel.model_path, kModelsDir + "/hopper.xml");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
