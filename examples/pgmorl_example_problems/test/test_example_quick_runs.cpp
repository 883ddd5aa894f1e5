// rostest client of example_quick_runs.test: each example problem's quick profile through
// run.launch as a user runs it, then checks of the archive against truths that do not come from the
// run: the objectives' bounds worked out by hand from each problem's rules, and, for the
// deterministic swimmer-radial-v0, a re-evaluation of archived policies by run_policy.
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include <mutex>

#include "pgmorl_msgs/ActivePolicy.h"

#include "pgmorl/test_support/run_command.h"

namespace
{
std::string g_script, g_tmp;

struct Row
{
  std::string file;
  std::vector<double> obj;
};

// policies/manifest.csv: policy_id, obj_..., w..., generation, file
std::vector<Row> readManifest(const std::string& path, int m)
{
  std::vector<Row> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
  {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ','))
      f.push_back(c);
    if (f.size() < static_cast<size_t>(m + 2))
      continue;
    Row r;
    for (int j = 0; j < m; ++j)
      r.obj.push_back(std::stod(f[1 + j]));
    r.file = f.back();
    rows.push_back(r);
  }
  return rows;
}

pgmorl::test_support::CommandResult runQuick(const std::string& problem, const std::string& out, const std::string& extra)
{
  return pgmorl::test_support::runCommand(g_script + " pgmorl_evolution run.launch problem:=" + problem +
                                          " profile:=quick record:=false markers:=false output_dir:=" + out + " " +
                                          extra);
}
}  // namespace

TEST(ExampleProblems, DeclaredHalfCheetahV5QuickRun)
{
  const std::string out = g_tmp + "/mo_halfcheetah_v5";
  const auto o = runQuick("mo_halfcheetah_v5", out, "in_process:=true");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("evolution_node: finished in"), std::string::npos) << o.output;
  // the config came from this package, not from pgmorl's config/
  EXPECT_NE(o.output.find("mo-halfcheetah-v5"), std::string::npos) << o.output;
  const auto rows = readManifest(out + "/policies/manifest.csv", 2);
  ASSERT_GE(rows.size(), 2u) << o.output;
  for (const Row& r : rows)
  {
    // 1000 steps without termination (one evaluation episode): energy = sum_t (6 - |a_t|^2) with
    // the 6 actions clipped to [-1, 1], so it lies in [0, 6000]; the speed objective is
    // sum_t (v_t + 1) = (x_end - x_0) / 0.05 + 1000, above 0 for an archived policy
    EXPECT_GE(r.obj[1], 0.0) << r.file;
    EXPECT_LE(r.obj[1], 6000.0) << r.file;
    EXPECT_GT(r.obj[0], 0.0) << r.file;
  }
}

TEST(ExampleProblems, CppSwimmerRadialQuickRunThroughSimNodes)
{
  const std::string out = g_tmp + "/swimmer_radial_v0";
  const auto o = runQuick("swimmer_radial_v0", out, "");  // learners simulate through their sim_nodes
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("evolution_node: finished in"), std::string::npos) << o.output;
  const auto rows = readManifest(out + "/policies/manifest.csv", 2);
  ASSERT_GE(rows.size(), 1u) << o.output;
  for (const Row& r : rows)
  {
    // 500 steps of 0.3 - 0.15 |a|^2 with |a|^2 in [0, 2]: [0, 150]
    EXPECT_GE(r.obj[1], 0.0) << r.file;
    EXPECT_LE(r.obj[1], 150.0) << r.file;
    // radial speed summed over the episode = (|p_end| - |p_0|) / dt with |p_0| = 0
    EXPECT_GE(r.obj[0], -1e-9) << r.file;
  }
  // swimmer-radial-v0 has no reset noise: a policy's evaluation does not depend on the seed, so
  // run_policy (a separate program, in process) must give the archived objectives
  for (size_t i = 0; i < rows.size() && i < 3; ++i)
  {
    const auto e = pgmorl::test_support::runCommand(
        "rosrun pgmorl_sim run_policy _problem:=swimmer-radial-v0 _in_process:=true _episodes:=1 _policy:=" + out +
        "/policies/" + rows[i].file);
    ASSERT_EQ(e.status, 0) << e.output;
    const auto at = e.output.find("mean: Radial Speed=");
    ASSERT_NE(at, std::string::npos) << e.output;
    const double speed = std::strtod(e.output.c_str() + at + std::string("mean: Radial Speed=").size(), nullptr);
    EXPECT_EQ(speed, rows[i].obj[0]) << e.output;  // both printed with 17 digits: exact
  }
}

// A plugin problem's policy as a controller: control.launch (robot_sim + policy_node on the standard
// robot topics, lockstep) drives swimmer-radial-v0 with the archive's fastest policy; the episode's
// objectives equal run_policy's evaluation of the policy that ~active names, to the last bit.
TEST(ExampleProblems, PluginPolicyDrivesTheRobotLikeEvaluation)
{
  const std::string run = g_tmp + "/swimmer_radial_v0";  // the archive of the quick-run test above
  ASSERT_TRUE(std::ifstream(run + "/policies/manifest.csv").good()) << "needs CppSwimmerRadialQuickRunThroughSimNodes";
  ros::NodeHandle nh;
  std::mutex mu;
  std::vector<double> episode;
  pgmorl_msgs::ActivePolicy active;
  bool have_active = false;
  ros::Subscriber ep = nh.subscribe<std_msgs::Float64MultiArray>(
      "/robot/episode_objectives", 10, [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        if (episode.empty())
          episode = m->data;
      });
  ros::Subscriber act = nh.subscribe<pgmorl_msgs::ActivePolicy>(
      "/policy_node/active", 1, [&](const pgmorl_msgs::ActivePolicy::ConstPtr& m) {
        std::lock_guard<std::mutex> l(mu);
        active = *m;
        have_active = true;
      });
  // robot_sim stops stepping after one episode (and keeps its latched topics served): the launch
  // runs in the background until the episode has arrived
  const std::string log = g_tmp + "/control_launch.log";
  const auto started = pgmorl::test_support::runCommand(
      "roslaunch pgmorl control.launch problem:=swimmer_radial_v0 run:=" + run +
      " weight:=1,0 lockstep:=true episodes:=1 wait_subscribers:=1 > " + log + " 2>&1 & echo $!");
  const std::string pid = started.output.substr(0, started.output.find('\n'));
  // a bound on a hang only: the loop ends as soon as the episode and ~active have arrived
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(180.0);
  while (ros::WallTime::now() < end)
  {
    {
      std::lock_guard<std::mutex> l(mu);
      if (!episode.empty() && have_active)
        break;
    }
    ros::WallDuration(0.02).sleep();
  }
  pgmorl::test_support::runCommand("kill -INT " + pid + "; while kill -0 " + pid + " 2>/dev/null; do sleep 0.1; done");
  std::ifstream lf(log);
  std::stringstream o;
  o << lf.rdbuf();
  std::lock_guard<std::mutex> l(mu);
  ASSERT_TRUE(have_active) << o.str();
  ASSERT_EQ(episode.size(), 4u) << o.str();  // 2 objective sums, length, seed
  EXPECT_EQ(active.problem, "swimmer-radial-v0");
  EXPECT_EQ(episode[2], 500.0);
  EXPECT_EQ(episode[3], 0.0);
  const auto e = pgmorl::test_support::runCommand(
      "rosrun pgmorl_sim run_policy _problem:=swimmer-radial-v0 _in_process:=true _episodes:=1 _seed:=0 _policy:=" + run +
      "/policies/" + std::to_string(active.policy_id) + ".policy");
  ASSERT_EQ(e.status, 0) << e.output;
  const std::string key0 = "episode 0 seed 0 length 500: Radial Speed=", key1 = " Energy Efficiency=";
  const auto a0 = e.output.find(key0);
  ASSERT_NE(a0, std::string::npos) << e.output;
  const auto a1 = e.output.find(key1, a0);
  ASSERT_NE(a1, std::string::npos) << e.output;
  EXPECT_EQ(std::strtod(e.output.c_str() + a0 + key0.size(), nullptr), episode[0]) << e.output;
  EXPECT_EQ(std::strtod(e.output.c_str() + a1 + key1.size(), nullptr), episode[1]) << e.output;
}

// The tools beyond run.launch, each on a problem that pgmorl's sources do not know: META, learners
// started apart with learners.launch, an experiment plan, pgmorl_analyze; and a config of another
// problem refused before anything runs.
TEST(ExampleProblems, EveryToolTakesAPluginProblem)
{
  using pgmorl::test_support::runCommand;
  // META through run.launch (its config found in this package), a tiny budget of its own
  const std::string meta = g_tmp + "/meta";
  const auto m = runQuick("swimmer_radial_v0", meta,
                          "in_process:=true num_learners:=1 algorithm:=meta meta_settings:='{env_steps: 1600, "
                          "meta_batch: 3, fast_batch: 2, rollout_steps: 50, adapt_weights: 4, adapt_steps: 1}'");
  EXPECT_EQ(m.status, 0) << m.output;
  EXPECT_NE(m.output.find("meta_node: finished in"), std::string::npos) << m.output;
  EXPECT_TRUE(std::ifstream(meta + "/policies/manifest.csv").good()) << m.output;

  // learners.launch on another launch: a run without learners of its own is served by them
  const std::string joined = g_tmp + "/joined";
  const auto j = runCommand("roslaunch pgmorl_evolution learners.launch problem:=swimmer_radial_v0 count:=1 "
                            "in_process:=true prefix:=example_learners > " + g_tmp + "/learners.log 2>&1 & "
                            "L=$!; " + g_script + " pgmorl_evolution run.launch problem:=swimmer_radial_v0 "
                            "profile:=quick num_learners:=0 num_tasks:=6 record:=false markers:=false output_dir:=" +
                            joined + "; s=$?; kill -INT $L; wait $L; exit $s");
  EXPECT_EQ(j.status, 0) << j.output;
  EXPECT_NE(j.output.find("evolution_node: finished in"), std::string::npos) << j.output;

  // an experiment plan (one RANDOM run) through pgmorl_experiment and run.launch
  const std::string plan = g_tmp + "/plan.yaml";
  std::ofstream(plan) << "output_root: " << g_tmp << "/plan_runs\nprofile: quick\nruns:\n"
                      << "  - problems: [swimmer_radial_v0]\n    algorithms: [random]\n    seeds: [0]\n"
                      << "    launch_args: {in_process: 'true'}\n";
  const auto e = runCommand("PGMORL_LAUNCHER=" + g_script + " rosrun pgmorl_evolution pgmorl_experiment " + plan);
  EXPECT_EQ(e.status, 0) << e.output;
  std::ifstream results(g_tmp + "/plan_runs/results.csv");
  std::string header, row;
  std::getline(results, header);
  std::getline(results, row);
  EXPECT_EQ(row.rfind("swimmer_radial_v0,random,0,quick,", 0), 0u) << e.output << "\nrow: " << row;

  // pgmorl_analyze: families and the continuous front of the plugin problem's archive, evaluated
  // through the registry (Table 4 samples a few interpolated policies)
  const std::string run = g_tmp + "/plan_runs/swimmer_radial_v0_quick/random/0";
  const auto a = runCommand("rosrun pgmorl_sim pgmorl_analyze " + run + " --perplexity 2 --k-max 3 --intra 4 --inter 2");
  EXPECT_EQ(a.status, 0) << a.output;
  EXPECT_TRUE(std::ifstream(run + "/policies/families.csv").good()) << a.output;
  EXPECT_TRUE(std::ifstream(run + "/analysis/summary.txt").good()) << a.output;

  // a config of another problem is refused before anything runs, naming both problems
  const std::string refused = g_tmp + "/refused";
  const auto r = runCommand(g_script + " pgmorl_evolution run.launch problem:=swimmer_radial_v0 in_process:=true "
                            "record:=false markers:=false output_dir:=" + refused + " config:=$(rospack find pgmorl)/config/swimmer_v2.yaml");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("is the config of problem MO-Swimmer-v2, but the run is of problem swimmer-radial-v0"),
            std::string::npos) << r.output;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_example_quick_runs");
  ros::NodeHandle pnh("~");
  pnh.getParam("script", g_script);
  char tmpl[] = "/tmp/pgmorl_examples_XXXXXX";
  g_tmp = mkdtemp(tmpl);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
