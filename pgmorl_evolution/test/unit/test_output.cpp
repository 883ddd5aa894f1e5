// The reference's per-stage text layout written from a real Evolution state and read
// back with the front parser; the output folder's creation, its lock (held against a second
// holder, released with its owner) and the fresh-or-resume check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "pgmorl/front_io.h"
#include "pgmorl_evolution/output.h"

using namespace pgmorl_evolution;

namespace {
pgmorl::Front readFront(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  return pgmorl::parseFront(in, p.string());
}
void expectNear(const pgmorl::Front& a, const pgmorl::Front& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t k = 0; k < a[i].size(); ++k) EXPECT_NEAR(a[i][k], b[i][k], 5e-7);
  }
}
}  // namespace

TEST(Output, StageFilesMatchTheState) {
  EvolutionConfig cfg;
  cfg.schedule = makeSchedule(8 * 2048, 2048, 1, 4, 2);
  Evolution evo(cfg);
  std::vector<int64_t> roots;
  pgmorl::Front rf;
  for (int k = 0; k < 6; ++k) {
    roots.push_back(k);
    rf.push_back({1.0 + k, 6.0 - k});
  }
  const auto tasks = evo.start(roots, rf);
  std::vector<std::vector<Snapshot>> res;
  int64_t id = 100;
  for (const Task& t : tasks) {
    std::vector<Snapshot> s;
    for (int i = 0; i < t.iterations; ++i) {
      s.push_back({id++, {1.0 + t.weight[0] * (i + 2), 1.0 + t.weight[1] * (i + 2) + 0.1234567}});
    }
    res.push_back(s);
  }
  evo.finishStage(res);
  const auto root = std::filesystem::path(::testing::TempDir()) / "pgmorl_output_test";
  std::filesystem::remove_all(root);
  const std::string dir = writeStageFiles(root.string(), evo);
  EXPECT_EQ(std::filesystem::path(dir), root / "4");
  expectNear(readFront(root / "4" / "ep" / "objs.txt"), evo.archive().objectives());
  pgmorl::Front pop;
  for (const Member& m : evo.population()) pop.push_back(m.objectives);
  expectNear(readFront(root / "4" / "population" / "objs.txt"), pop);
  expectNear(readFront(root / "4" / "elites" / "offsprings.txt"), evo.lastSnapshots());
  EXPECT_EQ(evo.lastSnapshots().size(), 24u);  // 6 tasks x 4 iterations
  const auto w = readFront(root / "4" / "elites" / "weights.txt");
  ASSERT_EQ(w.size(), evo.tasks().size());
  EXPECT_EQ(readFront(root / "4" / "elites" / "predictions.txt").size(), evo.tasks().size());
  // optgraph: count, one "w;f;parent" line per node, member count, member node ids
  std::ifstream g(root / "4" / "population" / "optgraph.txt");
  int n = 0;
  g >> n;
  EXPECT_EQ(n, evo.graph().size());
  std::string line;
  std::getline(g, line);
  for (int i = 0; i < n; ++i) {
    std::getline(g, line);
    const auto a = line.find(';'), b = line.rfind(';');
    ASSERT_NE(a, b) << line;
    expectNear(pgmorl::parseFrontString(line.substr(0, a)), {evo.graph().node(i).weight});
    expectNear(pgmorl::parseFrontString(line.substr(a + 1, b - a - 1)), {evo.graph().node(i).objectives});
    EXPECT_EQ(std::stoi(line.substr(b + 1)), evo.graph().node(i).parent);
  }
  std::size_t members = 0;
  g >> members;
  ASSERT_EQ(members, evo.population().size());
  for (const Member& m : evo.population()) {
    int node = -2;
    g >> node;
    EXPECT_EQ(node, m.node);
  }
  std::filesystem::remove_all(root);
}

TEST(Output, UnwritableFolderIsAClearError) {
  EvolutionConfig cfg;
  cfg.schedule = makeSchedule(8 * 2048, 2048, 1, 4, 2);
  Evolution evo(cfg);
  try {
    writeStageFiles("/proc/pgmorl_cannot_write_here", evo);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/pgmorl_cannot_write_here"), std::string::npos) << e.what();
  }
}

TEST(Output, FolderLockAndRunDirCheck) {
  const std::string root = testing::TempDir() + "pgmorl_outdir_" + std::to_string(getpid());
  std::filesystem::remove_all(root);
  const std::string dir = root + "/a/b/c";
  makeDirs(dir);
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  makeDirs(dir);  // existing: fine
  EXPECT_THROW(makeDirs("/proc/pgmorl_no/such"), std::runtime_error);
  {
    std::ofstream(root + "/file") << "x";
    try {
      makeDirs(root + "/file/sub");
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(root + "/file/sub"), std::string::npos) << e.what();
    }
  }
  {
    OutputDirLock lock(dir);
    std::ifstream in(dir + "/.lock");
    long pid = 0;
    in >> pid;
    EXPECT_EQ(pid, static_cast<long>(getpid()));
    // a second holder (another open file description: as another process would be) is refused
    try {
      OutputDirLock again(dir);
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(dir + " is in use by another run (pid " + std::to_string(getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(OutputDirLock{dir});  // released with its owner

  // fresh start: an empty folder is fine; a checkpoint or a finished run needs overwrite
  EXPECT_FALSE(openRunDir(dir, false, false).has_value());
  try {
    openRunDir(dir, true, false);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("resume:=true but there is no checkpoint " + dir + "/checkpoint.bin"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(runSummaryPath(dir)) << "problem x\n";
  try {
    openRunDir(dir, false, false);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a finished run"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(openRunDir(dir, false, true).has_value());
  std::filesystem::remove(runSummaryPath(dir));
  std::ofstream(checkpointPath(dir)) << "not a checkpoint";
  try {
    openRunDir(dir, false, false);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already holds the checkpoint of a run"), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(openRunDir(dir, true, false));  // a corrupt checkpoint is loadCheckpoint's error
  std::filesystem::remove_all(root);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
