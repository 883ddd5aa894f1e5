// The explicit contact pairs of models/*.xml (collision="predefined", written by
// pgmorl_sim_contact_pairs so that MuJoCo skips its broad phase) against MuJoCo's own dynamic
// collision detection: each shipped model and the same file with the generated block removed are
// stepped in lockstep from perturbed initial states with identical random controls, and every
// mj_step must give the same contacts (geom pairs, in order) and bit-identical qpos, qvel and qacc.
// Also: the shipped files are what the tool writes today (regenerating changes nothing).
#include "../../tools/predefined_contacts.h"
#include "pgmorl_sim/env.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

mjModel* compileText(const std::string& xml, const std::string& tag) {
  const std::string path = "/tmp/pgmorl_contact_pairs_" + std::to_string(getpid()) + "_" + tag + ".xml";
  std::ofstream(path) << xml;
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  std::remove(path.c_str());
  EXPECT_NE(m, nullptr) << err;
  return m;
}

struct Case { const char* problem; int mj_steps_per_episode; int episodes; };
// every model with collisions (Swimmer has none: collision="predefined" with no pairs, as written)
const Case kCases[] = {{"MO-Hopper-v2", 500, 16}, {"MO-Walker2d-v2", 500, 16}, {"MO-HalfCheetah-v2", 500, 16},
                       {"MO-Ant-v2", 400, 10},    {"MO-Humanoid-v2", 300, 10}};

}  // namespace

TEST(ContactPairs, PredefinedPairsReproduceDynamicCollisionBitForBit) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.problem);
    const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(c.problem);
    const std::string text = readFile(pgmorl_sim::modelPath(info));
    ASSERT_NE(text.find(pgmorl_sim_tools::kPairsBegin), std::string::npos) << "no generated contact pairs";
    auto shipped = pgmorl_sim::loadModel(info);  // the file as the envs load it
    mjModel* dyn = compileText(pgmorl_sim_tools::withDynamicCollision(text), "dyn");
    ASSERT_NE(dyn, nullptr);
    const mjModel* pre = shipped.get();
    EXPECT_EQ(pre->opt.collision, mjCOL_PAIR);
    EXPECT_GT(pre->npair, 0);
    EXPECT_EQ(dyn->opt.collision, mjCOL_ALL);
    EXPECT_EQ(dyn->npair, 0);
    ASSERT_EQ(dyn->nq, pre->nq);
    ASSERT_EQ(dyn->nu, pre->nu);
    mjData* a = mj_makeData(dyn);
    mjData* b = mj_makeData(pre);
    std::mt19937_64 gen(12345);
    std::normal_distribution<double> nd(0.0, 1.0);
    std::set<std::pair<int, int>> seen;  // geom pairs that touched, for the coverage message
    long contacts = 0, multi = 0;
    const int free_root = dyn->njnt > 0 && dyn->jnt_type[0] == mjJNT_FREE ? 7 : 0;
    bool ok = true;
    for (int ep = 0; ep < c.episodes && ok; ++ep) {
      mj_resetData(dyn, a);
      mj_resetData(pre, b);
      // perturbed start: every non-root joint by N(0, 0.3^2) rad, so limbs also meet each other
      for (int i = free_root; i < dyn->nq; ++i) {
        const double x = 0.3 * nd(gen);
        a->qpos[i] += x;
        b->qpos[i] += x;
      }
      mj_forward(dyn, a);
      mj_forward(pre, b);
      for (int s = 0; s < c.mj_steps_per_episode && ok; ++s) {
        if (s % 5 == 0)
          for (int k = 0; k < dyn->nu; ++k) {
            const double lo = dyn->actuator_ctrlrange[2 * k], hi = dyn->actuator_ctrlrange[2 * k + 1];
            const double x = std::min(hi, std::max(lo, 0.5 * (hi - lo) * nd(gen)));
            a->ctrl[k] = x;
            b->ctrl[k] = x;
          }
        mj_step(dyn, a);
        mj_step(pre, b);
        if (a->ncon != b->ncon) {
          ADD_FAILURE() << "episode " << ep << " mj_step " << s << ": " << a->ncon << " dynamic contacts vs " << b->ncon;
          ok = false;
          break;
        }
        for (int i = 0; i < a->ncon; ++i) {
          const int g1 = a->contact[i].geom1, g2 = a->contact[i].geom2;
          if (g1 != b->contact[i].geom1 || g2 != b->contact[i].geom2) {
            ADD_FAILURE() << "episode " << ep << " mj_step " << s << ": contact " << i << " is geoms " << g1 << "/" << g2
                          << " dynamically but " << b->contact[i].geom1 << "/" << b->contact[i].geom2 << " predefined";
            ok = false;
          }
          seen.insert({std::min(g1, g2), std::max(g1, g2)});
        }
        contacts += a->ncon;
        multi += a->ncon > 1;
        if (std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * dyn->nq) || std::memcmp(a->qvel, b->qvel, sizeof(mjtNum) * dyn->nv) ||
            std::memcmp(a->qacc, b->qacc, sizeof(mjtNum) * dyn->nv)) {
          ADD_FAILURE() << "episode " << ep << " mj_step " << s << ": state differs bitwise";
          ok = false;
        }
      }
    }
    std::printf("%-18s %3d pairs; %ld contacts in %d mj_steps (%ld steps with several), %zu distinct geom pairs touched\n",
                c.problem, pre->npair, contacts, c.episodes * c.mj_steps_per_episode, multi, seen.size());
    EXPECT_GT(contacts, 0) << "the trajectories never touched anything: the comparison proves nothing";
    EXPECT_GT(multi, 0) << "never two contacts at once: the contact order was not exercised";
    mj_deleteData(a);
    mj_deleteData(b);
    mj_deleteModel(dyn);
  }
}

TEST(ContactPairs, EveryPairTheDynamicFilterAdmitsIsListedInItsOrder) {
  // MuJoCo itself enumerates the pairs: with a 1 km margin on every geom, every geom pair its dynamic
  // filter admits is in contact at qpos0, in the order the dynamic path tests them
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.problem);
    const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(c.problem);
    auto shipped = pgmorl_sim::loadModel(info);
    mjModel* dyn = compileText(pgmorl_sim_tools::withDynamicCollision(readFile(pgmorl_sim::modelPath(info))), "all");
    ASSERT_NE(dyn, nullptr);
    for (int g = 0; g < dyn->ngeom; ++g) dyn->geom_margin[g] = 1000.0;
    dyn->nconmax = 20 * dyn->ngeom * dyn->ngeom;  // room for every pair's contacts (buffer size only)
    dyn->njmax = 10;                              // no constraint rows are built here
    mjData* d = mj_makeData(dyn);
    mj_resetData(dyn, d);
    mj_kinematics(dyn, d);
    mj_comPos(dyn, d);
    mj_collision(dyn, d);
    std::vector<std::pair<int, int>> admitted;  // distinct consecutive geom pairs of the contact list
    for (int i = 0; i < d->ncon; ++i) {
      const std::pair<int, int> p(std::min(d->contact[i].geom1, d->contact[i].geom2),
                                  std::max(d->contact[i].geom1, d->contact[i].geom2));
      if (admitted.empty() || admitted.back() != p) admitted.push_back(p);
    }
    std::vector<std::pair<int, int>> listed;
    for (int k = 0; k < shipped->npair; ++k)
      listed.emplace_back(std::min(shipped->pair_geom1[k], shipped->pair_geom2[k]),
                          std::max(shipped->pair_geom1[k], shipped->pair_geom2[k]));
    EXPECT_EQ(d->warning[mjWARN_CONTACTFULL].number, 0);
    EXPECT_EQ(admitted, listed) << admitted.size() << " pairs admitted dynamically, " << listed.size() << " listed";
    mj_deleteData(d);
    mj_deleteModel(dyn);
  }
}

TEST(ContactPairs, ShippedModelsAreWhatTheToolWrites) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.problem);
    const std::string file = pgmorl_sim::modelPath(pgmorl_sim::problemInfo(c.problem));
    const std::string out = "/tmp/pgmorl_contact_pairs_regen_" + std::to_string(getpid()) + ".xml";
    const std::string cmd = std::string(PGMORL_CONTACT_PAIRS_TOOL) + " " + file + " -o " + out + " 2>/dev/null";
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
    EXPECT_EQ(readFile(out), readFile(file)) << "regenerate with: pgmorl_sim_contact_pairs " << file << " -o " << file;
    std::remove(out.c_str());
  }
}

TEST(ContactPairs, ToolRefusesBadInput) {
  const std::string tool = PGMORL_CONTACT_PAIRS_TOOL;
  auto status = [](const std::string& cmd) {
    const int st = std::system((cmd + " > /dev/null 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(status(tool), 2);                                    // usage
  EXPECT_EQ(status(tool + " /nonexistent/model.xml"), 1);        // unreadable
  const std::string bad = "/tmp/pgmorl_contact_pairs_bad_" + std::to_string(getpid()) + ".xml";
  std::ofstream(bad) << "<mujoco><worldbody><geom type=\"sphere\" size=\"-1\"/></worldbody></mujoco>\n";
  EXPECT_EQ(status(tool + " " + bad), 1);                        // does not compile
  std::remove(bad.c_str());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
