// rostest client of all_launch_files.test: every shipped per-problem launch file runs the whole
// graph (sim_nodes, learners, evolution_node) to the end on a tiny budget, each baseline runs at node
// level on MO-Swimmer-v2, and the pgmorl_pick binary answers from a finished run's folder alone
// (checked against a brute-force argmax over its manifest).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "pgmorl/test_support/run_command.h"
#include "pgmorl_evolution/experiment.h"

namespace
{
std::string g_repo, g_script, g_pick, g_tmp;

std::string slurp(const std::string& path)
{
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// run_summary.txt as the experiment runner reads it; empty when the run did not finish
std::map<std::string, std::string> summary(const std::string& dir)
{
  try
  {
    return pgmorl_evolution::readRunSummary(dir);
  }
  catch (const std::exception&)
  {
    return {};
  }
}

// problem's shipped config plus a tiny profile: warm-up 2 + 2 generations of 2 iterations, 128 x 2 steps
std::string tinyConfig(const std::string& problem)
{
  const std::string cfg = g_tmp + "/" + problem + "_tiny.yaml";
  std::ofstream(cfg) << slurp(g_repo + "/config/" + problem + ".yaml")
                     << "\nprofile_tiny: {env_steps_per_task: 1536, warmup_iterations: 2, update_iterations: 2, "
                        "steps_per_env: 128, num_envs: 2}\n";
  return cfg;
}

// Runs <problem>.launch (or run.launch problem:=<problem> when `generic`) through launch_checked.sh;
// returns the run folder after checking the run.
std::string runLaunch(const std::string& problem, const std::string& algorithm, const std::string& registry_name,
                      const std::string& tag = "", bool generic = false)
{
  const std::string out = g_tmp + "/" + problem + "_" + algorithm + tag;
  const std::string file = generic ? "run.launch problem:=" + problem : problem + ".launch";
  const auto r = pgmorl::test_support::runCommand(g_script + " pgmorl_evolution " + file +
                                                  " profile:=tiny algorithm:=" + algorithm +
                                                  " config:=" + tinyConfig(problem) + " output_dir:=" + out +
                                                  " markers:=false record:=false");
  EXPECT_EQ(r.status, 0) << problem << " " << algorithm << ":\n" << r.output;
  const auto kv = summary(out);
  EXPECT_FALSE(kv.empty()) << problem << " " << algorithm << ":\n" << r.output;
  if (kv.empty())
    return out;
  EXPECT_EQ(kv.at("problem"), registry_name);
  EXPECT_EQ(kv.at("algorithm"), algorithm);
  // every selected task ran to its end; the selection may hand out fewer than num_tasks tasks when
  // candidates run out (as the reference does), so the budget is an upper bound. A run with gap filling
  // (the shipped swimmer config's pgmorl_plus) adds its blends' evaluations, within what the tasks left.
  const bool gap_fill = kv.count("gap_fill_env_steps") != 0;
  const unsigned long long gap_steps = gap_fill ? std::stoull(kv.at("gap_fill_env_steps")) : 0;
  EXPECT_EQ(std::stoull(kv.at("env_steps")), std::stoull(kv.at("selected_env_steps")) + gap_steps) << problem;
  EXPECT_LE(std::stoull(kv.at("env_steps")), std::stoull(kv.at("budget_env_steps"))) << problem;
  if (gap_fill)
  {
    EXPECT_GT(std::stoi(kv.at("gap_fill_candidates")), 0) << problem << " " << algorithm;
    EXPECT_GT(gap_steps, 0u);
  }
  EXPECT_EQ(kv.at("failed_tasks"), "0");
  // Humanoid's and Ant's objectives can be negative for a fresh policy (energy; a velocity term larger
  // than the alive bonus): whether anything is in the first quadrant after this tiny warm-up depends on
  // the last bits of the arithmetic. With an empty archive the population is empty and the run ends
  // after the warm-up; otherwise it runs its 2 generations. The other problems' objectives are
  // positive by construction, so their archive is never empty.
  const int archived = std::atoi(kv.at("archive_size").c_str());
  if (problem != "humanoid_v2" && problem != "ant_v2")
  {
    EXPECT_GT(archived, 0) << problem;
  }
  // the tiny profile's 6 iterations: warm-up 2 and 2 generations of 2; the shipped swimmer config's gap
  // filling (4 iterations) leaves the warm-up alone, and its archive in the folder at iteration 6
  EXPECT_EQ(std::stoi(kv.at("stages")), archived > 0 && !gap_fill ? 3 : 1) << problem << " (archive " << archived << ")";
  if (gap_fill)
  {
    EXPECT_TRUE(std::ifstream(out + "/6/ep/objs.txt").good()) << out;
    EXPECT_TRUE(std::ifstream(out + "/6/gap_fill/blends.txt").good()) << out;
  }
  return out;
}
}  // namespace

TEST(AllLaunchFiles, EveryProblemRunsToItsBudget)
{
  const std::vector<std::pair<std::string, std::string>> problems = {
    { "half_cheetah_v2", "MO-HalfCheetah-v2" }, { "hopper_v2", "MO-Hopper-v2" }, { "hopper_v3", "MO-Hopper-v3" },
    { "swimmer_v2", "MO-Swimmer-v2" },          { "ant_v2", "MO-Ant-v2" },       { "walker2d_v2", "MO-Walker2d-v2" },
    { "humanoid_v2", "MO-Humanoid-v2" },
  };
  for (const auto& p : problems)
    runLaunch(p.first, "pgmorl", p.second);
}

TEST(AllLaunchFiles, TheRunLaunchFileTakesTheProblem)
{
  // the one run file the per-problem files include; the problem's name reaches the nodes from its config
  runLaunch("hopper_v2", "pgmorl", "MO-Hopper-v2", "_generic", true);
}

TEST(AllLaunchFiles, EveryOtherAlgorithmRunsAtNodeLevel)
{
  // the baselines, and pgmorl_plus with the shipped swimmer config's pgmorl_plus section (its discount
  // and its gap filling, whose blends the learner_nodes evaluate)
  for (const char* a : { "ra", "pfa", "moead", "random", "pgmorl_plus" })
    runLaunch("swimmer_v2", a, "MO-Swimmer-v2");
  // its run folder keeps the config whose pgmorl_plus section its tasks were trained with
  const std::string cfg = g_tmp + "/swimmer_v2_pgmorl_plus/config.yaml";
  EXPECT_NE(slurp(cfg).find("pgmorl_plus:"), std::string::npos) << cfg;
}

TEST(PickBinary, AnswersFromTheOutputFolderAlone)
{
  const std::string out = runLaunch("swimmer_v2", "pgmorl", "MO-Swimmer-v2", "_pick");
  // brute force over the manifest: the policy maximising 0.3 g1 + 0.7 g2 of the min-max normalised
  // objectives g (what --weight means)
  std::ifstream mf(out + "/policies/manifest.csv");
  std::string line;
  std::getline(mf, line);
  std::vector<std::string> ids;
  std::vector<std::array<double, 2>> fs;
  while (std::getline(mf, line))
  {
    std::stringstream ss(line);
    std::string id, f1, f2;
    std::getline(ss, id, ',');
    std::getline(ss, f1, ',');
    std::getline(ss, f2, ',');
    ids.push_back(id);
    fs.push_back({ std::stod(f1), std::stod(f2) });
  }
  std::array<double, 2> lo{ 1e300, 1e300 }, hi{ -1e300, -1e300 };
  for (const auto& f : fs)
    for (int k = 0; k < 2; ++k)
      lo[k] = std::min(lo[k], f[k]), hi[k] = std::max(hi[k], f[k]);
  std::string best_id;
  double best = -1e300;
  for (std::size_t i = 0; i < fs.size(); ++i)
  {
    double u = 0.0;
    for (int k = 0; k < 2; ++k)
      u += (k ? 0.7 : 0.3) * (fs[i][k] - lo[k]) / (hi[k] > lo[k] ? hi[k] - lo[k] : 1.0);
    if (u > best)
      best = u, best_id = ids[i];
  }
  ASSERT_FALSE(best_id.empty());
  const auto r = pgmorl::test_support::runCommand(g_pick + " " + out + " --weight 0.3,0.7");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(best_id + ".policy"), std::string::npos) << "expected policy " << best_id << ":\n" << r.output;
  // bad input: a message and exit status 2, never a crash
  for (const std::string& bad : { std::string(" --weight 0.3"), std::string(" --weight a,b"), std::string(""),
                                  std::string(" /nonexistent --weight 0.5,0.5") })
  {
    const auto b = pgmorl::test_support::runCommand(g_pick + (bad.rfind(" /", 0) == 0 ? "" : " " + out) + bad);
    EXPECT_EQ(b.status, 2) << bad << ":\n" << b.output;
    EXPECT_FALSE(b.output.empty()) << bad;
  }
}

TEST(OutputFolder, AFolderInUseIsRefused)
{
  // another process holds the folder's lock (as a running evolution_node does): a second run there
  // is refused with the holder's pid and leaves the folder alone
  const std::string out = g_tmp + "/locked";
  ASSERT_EQ(pgmorl::test_support::runCommand("mkdir -p " + out).status, 0);
  const int fd = ::open((out + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string me = std::to_string(::getpid()) + "\n";
  ASSERT_EQ(::write(fd, me.data(), me.size()), static_cast<ssize_t>(me.size()));
  const auto r = pgmorl::test_support::runCommand(g_script + " pgmorl_evolution swimmer_v2.launch profile:=tiny config:=" +
                                                  tinyConfig("swimmer_v2") + " output_dir:=" + out +
                                                  " markers:=false record:=false");
  ::close(fd);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("is in use by another run (pid " + std::to_string(::getpid())), std::string::npos) << r.output;
  EXPECT_NE(pgmorl::test_support::runCommand("ls " + out + "/checkpoint.bin").status, 0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_all_launch_files");
  ros::NodeHandle pnh("~");
  g_pick = PGMORL_PICK_BIN;
  if (!pnh.getParam("repo", g_repo) || !pnh.getParam("script", g_script))
  {
    fprintf(stderr, "test_all_launch_files: ~repo and ~script must be set\n");
    return 1;
  }
  char tmpl[] = "/tmp/pgmorl_all_launch_XXXXXX";
  g_tmp = mkdtemp(tmpl);
  return RUN_ALL_TESTS();
}
