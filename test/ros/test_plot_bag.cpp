// gtest: runs scripts/pgmorl_plot_bag.py (std::system) on bags written here with the C++ rosbag
// API and checks its CSV files against the messages written, its pictures, the recovery of an
// unindexed bag (the bytes of a closed bag without its index, as a killed `rosbag record` leaves
// them) and exit status 2 with a message for bad input.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <std_msgs/String.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl_msgs/ParetoFront.h"

#ifndef PGMORL_PLOT_BAG
#error "PGMORL_PLOT_BAG (path of scripts/pgmorl_plot_bag.py) must be defined"
#endif

namespace fs = std::filesystem;

namespace {

struct ScriptRun {
  int rc;
  std::string out;  // stdout + stderr
};

ScriptRun runScript(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string("/usr/bin/python3 ") + PGMORL_PLOT_BAG + " " + args + " > " + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// Three generations of a 3-objective front with distinct, non-round values.
std::vector<pgmorl_msgs::ParetoFront> makeFronts() {
  std::vector<pgmorl_msgs::ParetoFront> fronts;
  uint64_t id = 7;
  for (uint32_t g = 0; g < 3; ++g) {
    pgmorl_msgs::ParetoFront f;
    f.header.stamp = ros::Time(100.0 + g);
    f.generation = g;
    f.num_generations = 2;
    f.total_env_steps = 1000 * (g + 1);
    f.budget_env_steps = 3000;
    f.problem = "MO-Hopper-v3";
    f.algorithm = "pgmorl";
    f.objective_names = {"running speed", "jumping height", "energy efficiency"};
    for (uint32_t k = 0; k < 4 + g; ++k) {
      pgmorl_msgs::ObjectiveVector p;
      p.policy_id = id++;
      const double t = (k + 0.5) / (4.0 + g);
      p.objectives = {1000.0 * t + 0.125 * g, 3000.0 * (1.0 - t) + 1.0 / 3.0, 50.0 + 10.0 * g + k * 0.1};
      p.weight = {t, 1.0 - t - 0.1 * t, 0.1 * t};
      p.generation = k % (g + 1);
      f.points.push_back(p);
    }
    f.hypervolume = 1e9 * (g + 1) + 0.5;
    f.sparsity = 1e4 / (g + 1);
    f.reference_point = {0.0, 0.0, 0.0};
    fronts.push_back(f);
  }
  return fronts;
}

void writeBag(const fs::path& p, const std::vector<pgmorl_msgs::ParetoFront>& fronts) {
  rosbag::Bag bag;
  bag.open(p.string(), rosbag::bagmode::Write);
  bag.setChunkThreshold(512);  // several chunks, so the unindexed copy holds several
  std_msgs::String other;
  other.data = "not a front";
  bag.write("/other", ros::Time(99.0), other);
  for (const auto& f : fronts) bag.write("/pgmorl/pareto_front", f.header.stamp, f);
  bag.close();
}

// Copies a closed bag as an unindexed one: bytes up to index_pos, with index_pos / conn_count /
// chunk_count of the file header zeroed (the state of a recording that never got to close()).
void stripIndex(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string magic = "#ROSBAG V2.0\n";
  ASSERT_EQ(std::string(b.data(), magic.size()), magic);
  size_t pos = magic.size();
  uint32_t header_len;
  std::memcpy(&header_len, &b[pos], 4);
  pos += 4;
  const size_t end = pos + header_len;
  uint64_t index_pos = 0;
  while (pos < end) {
    uint32_t len;
    std::memcpy(&len, &b[pos], 4);
    pos += 4;
    const std::string field(&b[pos], len);
    const size_t eq = field.find('=');
    const std::string name = field.substr(0, eq);
    char* value = &b[pos + eq + 1];
    if (name == "index_pos") {
      std::memcpy(&index_pos, value, 8);
      std::memset(value, 0, 8);
    } else if (name == "conn_count" || name == "chunk_count") {
      std::memset(value, 0, 4);
    }
    pos += len;
  }
  ASSERT_GT(index_pos, 4096u);
  ASSERT_LT(index_pos, b.size());
  std::ofstream out(to, std::ios::binary);
  out.write(b.data(), static_cast<std::streamsize>(index_pos));
}

// Checks points.csv and generations.csv of `dir` against the fronts written.
void checkCsv(const fs::path& dir, const std::vector<pgmorl_msgs::ParetoFront>& fronts) {
  const auto pts = readCsv(dir / "points.csv");
  ASSERT_FALSE(pts.empty());
  const std::vector<std::string> head = {"generation", "policy_id", "produced_in", "running_speed", "jumping_height",
                                         "energy_efficiency", "weight_running_speed", "weight_jumping_height",
                                         "weight_energy_efficiency"};
  EXPECT_EQ(pts[0], head);
  size_t r = 1;
  for (const auto& f : fronts) {
    for (const auto& p : f.points) {
      ASSERT_LT(r, pts.size()) << "points.csv has too few rows";
      const auto& row = pts[r++];
      ASSERT_EQ(row.size(), 9u);
      EXPECT_EQ(std::stoul(row[0]), f.generation);
      EXPECT_EQ(std::stoull(row[1]), p.policy_id);
      EXPECT_EQ(std::stoul(row[2]), p.generation);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(std::stod(row[3 + i]), p.objectives[i]) << "row " << r - 1;  // repr round trip: exact
        EXPECT_EQ(std::stod(row[6 + i]), p.weight[i]) << "row " << r - 1;
      }
    }
  }
  EXPECT_EQ(r, pts.size()) << "points.csv has extra rows";
  const auto gens = readCsv(dir / "generations.csv");
  ASSERT_EQ(gens.size(), fronts.size() + 1);
  for (size_t g = 0; g < fronts.size(); ++g) {
    ASSERT_EQ(gens[g + 1].size(), 5u);
    EXPECT_EQ(std::stoul(gens[g + 1][0]), fronts[g].generation);
    EXPECT_EQ(std::stoull(gens[g + 1][1]), fronts[g].total_env_steps);
    EXPECT_EQ(std::stoul(gens[g + 1][2]), fronts[g].points.size());
    EXPECT_EQ(std::stod(gens[g + 1][3]), fronts[g].hypervolume);
    EXPECT_EQ(std::stod(gens[g + 1][4]), fronts[g].sparsity);
  }
}

void checkPng(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  std::ifstream in(p, std::ios::binary);
  char sig[8];
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_GT(fs::file_size(p), 5000u) << p;  // a drawn figure, not an empty canvas header
}

class PlotBag : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    char tmpl[] = "/tmp/pgmorl_plot_bag_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PlotBag, CsvAndPicturesMatchTheBag) {
  const auto fronts = makeFronts();
  writeBag(dir_ / "run.bag", fronts);
  const ScriptRun r = runScript((dir_ / "run.bag").string() + " -o " + (dir_ / "out").string(), dir_ / "log");
  ASSERT_EQ(r.rc, 0) << r.out;
  checkCsv(dir_ / "out", fronts);
  checkPng(dir_ / "out" / "front.png");
  checkPng(dir_ / "out" / "front_ternary.png");
  checkPng(dir_ / "out" / "hv_sparsity.png");
}

TEST_F(PlotBag, UnindexedBagIsRecovered) {
  const auto fronts = makeFronts();
  writeBag(dir_ / "closed.bag", fronts);
  stripIndex(dir_ / "closed.bag", dir_ / "crashed.bag.active");
  // independent check that the copy really is unindexed: the C++ reader refuses it
  {
    rosbag::Bag bag;
    EXPECT_THROW(bag.open((dir_ / "crashed.bag.active").string(), rosbag::bagmode::Read),
                 rosbag::BagUnindexedException);
  }
  const auto size_before = fs::file_size(dir_ / "crashed.bag.active");
  // named without .active, as the user asked for the run's bag
  const ScriptRun r = runScript((dir_ / "crashed.bag").string() + " -o " + (dir_ / "out").string(), dir_ / "log");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("unindexed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reindex"), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(dir_ / "crashed.bag.active"), size_before) << "the original must stay untouched";
  checkCsv(dir_ / "out", fronts);
  checkPng(dir_ / "out" / "front.png");
  // the reindexed copy is a normal bag for the C++ reader too
  rosbag::Bag bag;
  EXPECT_NO_THROW(bag.open((dir_ / "out" / "crashed.reindexed.bag").string(), rosbag::bagmode::Read));
}

TEST_F(PlotBag, BadInputExitsWithStatus2) {
  ScriptRun r = runScript((dir_ / "missing.bag").string(), dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;

  {
    rosbag::Bag bag;
    bag.open((dir_ / "nofront.bag").string(), rosbag::bagmode::Write);
    std_msgs::String s;
    s.data = "x";
    bag.write("/other", ros::Time(1.0), s);
    bag.close();
  }
  r = runScript((dir_ / "nofront.bag").string() + " -o " + (dir_ / "o2").string(), dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("has no topic /pgmorl/pareto_front"), std::string::npos) << r.out;

  { std::ofstream(dir_ / "junk.bag") << "this is not a bag\n"; }
  r = runScript((dir_ / "junk.bag").string() + " -o " + (dir_ / "o3").string(), dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("not a readable bag"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Traceback"), std::string::npos) << r.out;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
