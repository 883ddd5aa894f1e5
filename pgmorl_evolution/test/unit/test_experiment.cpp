// Experiment plans (expansion, every refusal before anything runs), run-folder states, the results
// table, and the summary metrics against hand computation.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/hypervolume.h"
#include "pgmorl/test_support/run_command.h"
#include "pgmorl_evolution/experiment.h"

using namespace pgmorl_evolution;
namespace fs = std::filesystem;

namespace {

std::string tempDir(const std::string& name) {
  const std::string d = testing::TempDir() + "pgmorl_experiment_" + name + "_" + std::to_string(getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string errorOf(const std::string& yaml) {
  try {
    parsePlan(yaml, "plan.yaml");
  } catch (const PlanError& e) {
    return e.what();
  }
  return "";
}

void writeFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Plan, NamesFollowTheRegistry) {
  EXPECT_EQ(launchName("MO-HalfCheetah-v2"), "half_cheetah_v2");
  EXPECT_EQ(launchName("MO-Hopper-v3"), "hopper_v3");
  EXPECT_EQ(launchName("MO-Walker2d-v2"), "walker2d_v2");
  EXPECT_EQ(registryName("humanoid_v2"), "MO-Humanoid-v2");
  EXPECT_EQ(registryName("MO-Ant-v2"), "MO-Ant-v2");
  EXPECT_THROW(registryName("cartpole"), PlanError);
  // every launch file of the package is one registry problem
  for (const char* n : {"ant_v2", "half_cheetah_v2", "hopper_v2", "hopper_v3", "humanoid_v2", "swimmer_v2", "walker2d_v2"}) {
    EXPECT_EQ(launchName(registryName(n)), n);
  }
}

TEST(Plan, ExpandsProblemsAlgorithmsSeedsInOrder) {
  const Plan p = parsePlan(R"(
output_root: /tmp/pgmorl_plan_root
profile: paper
nice: 5
runs:
  - problems: [swimmer_v2, MO-HalfCheetah-v2]
    algorithms: [pgmorl, ra]
    seeds: 0-2
  - problems: hopper_v3
    seeds: [7]
    profile: quick
    launch_args: {num_learners: 3}
)");
  ASSERT_EQ(p.runs.size(), 2u * 2u * 3u + 1u);
  EXPECT_EQ(p.nice, 5);
  EXPECT_EQ(p.results_csv, "/tmp/pgmorl_plan_root/results.csv");
  EXPECT_EQ(p.runs[0].tag(), "swimmer_v2/pgmorl/seed 0 (paper)");
  EXPECT_EQ(p.runs[2].seed, 2u);
  EXPECT_EQ(p.runs[3].algorithm, "ra");
  EXPECT_EQ(p.runs[6].problem, "half_cheetah_v2");
  EXPECT_EQ(p.runs[6].dir, "/tmp/pgmorl_plan_root/half_cheetah_v2_paper/pgmorl/0");
  const PlannedRun& last = p.runs.back();
  EXPECT_EQ(last.dir, "/tmp/pgmorl_plan_root/hopper_v3_quick/pgmorl/7");
  ASSERT_EQ(last.launch_args.size(), 1u);
  EXPECT_EQ(last.launch_args[0].first, "num_learners");
  EXPECT_EQ(last.launch_args[0].second, "3");
  // meta (the META baseline, meta_node) is an algorithm of a plan too, also on 3 objectives
  const Plan pm = parsePlan("output_root: /tmp/pgmorl_plan_root\nruns:\n  - problems: [swimmer_v2, hopper_v3]\n"
                            "    algorithms: [meta, pgmorl]\n");
  ASSERT_EQ(pm.runs.size(), 4u);
  EXPECT_EQ(pm.runs[0].algorithm, "meta");
  EXPECT_EQ(pm.runs[0].dir, "/tmp/pgmorl_plan_root/swimmer_v2_paper/meta/0");
  EXPECT_EQ(pm.runs[3].tag(), "hopper_v3/pgmorl/seed 0 (paper)");
  // "prediction-guided" is pgmorl; the same run twice is a duplicate
  EXPECT_NE(errorOf("output_root: /tmp/x\nruns:\n  - problems: [swimmer_v2]\n    algorithms: [pgmorl, prediction-guided]\n")
                .find("duplicate run swimmer_v2/pgmorl/seed 0"),
            std::string::npos);
}

TEST(Plan, BadPlansAreRefusedWithTheirReason) {
  const std::string ok_head = "output_root: /tmp/x\nruns:\n";
  EXPECT_NE(errorOf(ok_head + "  - problems: [cartpole]\n").find("unknown problem 'cartpole'"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    algorithms: [nsga2]\n").find("unknown algorithm 'nsga2'"),
            std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [hopper_v3]\n    algorithms: [pfa]\n").find("pfa needs 2 objectives"),
            std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    seeds: [-1]\n").find("seed '-1'"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    seeds: 5-2\n").find("seed range"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    seeds: [1, 1]\n").find("duplicate run"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    seed: [1]\n").find("unknown key 'seed'"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    profile: long\n").find("profile 'long'"), std::string::npos);
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n    launch_args: {seed: 3}\n").find("set by the plan"),
            std::string::npos);
  EXPECT_NE(errorOf("runs:\n  - problems: [swimmer_v2]\n").find("'output_root'"), std::string::npos);
  EXPECT_NE(errorOf("output_root: /tmp/x\n").find("'runs'"), std::string::npos);
  EXPECT_NE(errorOf("output_root: /tmp/x\nruns: []\n").find("'runs'"), std::string::npos);
  EXPECT_NE(errorOf("output_root: /tmp/x\nrunz: []\n").find("unknown key 'runz'"), std::string::npos);
  EXPECT_NE(errorOf("output_root: [unclosed\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("- just a list\n").find("YAML map"), std::string::npos);
  // the entry's line is named
  EXPECT_NE(errorOf(ok_head + "  - problems: [swimmer_v2]\n  - problems: [nope]\n").find("plan.yaml:4"), std::string::npos);
  EXPECT_THROW(loadPlan("/nonexistent/plan.yaml"), PlanError);
}

TEST(Plan, UnwritableOutputIsRefusedBeforeAnythingRuns) {
  const std::string d = tempDir("unwritable");
  writeFile(d + "/a_file", "x");
  Plan p = parsePlan("output_root: " + d + "/a_file/below\nruns:\n  - problems: [swimmer_v2]\n", "plan.yaml");
  try {
    checkWritable(p);
    FAIL() << "no error";
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create folder " + d + "/a_file/below"), std::string::npos) << e.what();
  }
  Plan ok = parsePlan("output_root: " + d + "/fine\nruns:\n  - problems: [swimmer_v2]\n", "plan.yaml");
  EXPECT_NO_THROW(checkWritable(ok));
  EXPECT_TRUE(fs::is_directory(d + "/fine"));
  EXPECT_FALSE(fs::exists(d + "/fine/swimmer_v2_paper"));  // nothing else is made
  if (geteuid() != 0) {  // root writes anywhere
    fs::create_directories(d + "/ro");
    fs::permissions(d + "/ro", fs::perms::owner_read | fs::perms::owner_exec);
    Plan ro = parsePlan("output_root: " + d + "/ro\nruns:\n  - problems: [swimmer_v2]\n", "plan.yaml");
    EXPECT_THROW(checkWritable(ro), PlanError);
  }
}

TEST(RunFolder, StatesSummaryManifestAndResultsTable) {
  const std::string d = tempDir("folder");
  PlannedRun run;
  run.problem = "swimmer_v2";
  run.algorithm = "pgmorl";
  run.seed = 3;
  run.profile = "paper";
  run.dir = d + "/run";
  EXPECT_EQ(runState(run.dir), RunState::kNew);
  writeFile(run.dir + "/checkpoint.bin", "x");
  EXPECT_EQ(runState(run.dir), RunState::kResumable);
  EXPECT_THROW(summarizeRun(run), std::runtime_error);  // not finished
  {  // a META run's checkpoint is one to resume as well
    PlannedRun m = run;
    m.dir = d + "/meta_run";
    EXPECT_EQ(runState(m.dir), RunState::kNew);
    writeFile(m.dir + "/meta_checkpoint/state.txt", "x");
    EXPECT_EQ(runState(m.dir), RunState::kResumable);
  }
  writeFile(run.dir + "/policies/manifest.csv",
            "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n"
            "1,1,3,0.5,0.5,0,1.policy\n2,2,2,0.5,0.5,1,2.policy\n3,3,1,0.5,0.5,2,3.policy\n");
  writeFile(run.dir + "/run_summary.txt", "env_steps 1000\nwall_seconds 12.5\nfailed_tasks 1\n");
  EXPECT_EQ(runState(run.dir), RunState::kFinished);
  const ResultRow r = summarizeRun(run);
  EXPECT_EQ(r.env_steps, 1000u);
  EXPECT_DOUBLE_EQ(r.wall_seconds, 12.5);
  EXPECT_EQ(r.archive_size, 3u);
  EXPECT_EQ(r.cardinality, 3u);
  EXPECT_EQ(r.failed_tasks, 1);
  // staircase (1,3), (2,2), (3,1) from the origin: 3 + 2 + 1 = 6; sparsity ((1+1) + (1+1)) / 2 = 2
  EXPECT_DOUBLE_EQ(r.hypervolume, 6.0);
  EXPECT_DOUBLE_EQ(r.sparsity, 2.0);
  const std::string csv = d + "/results.csv";
  EXPECT_TRUE(appendResult(csv, r));
  EXPECT_FALSE(appendResult(csv, r));  // one row per run
  ResultRow other = r;
  other.seed = 4;
  EXPECT_TRUE(appendResult(csv, other));
  std::ifstream f(csv);
  std::string header, l1, l2, l3;
  std::getline(f, header), std::getline(f, l1), std::getline(f, l2);
  EXPECT_EQ(header, resultHeader());
  EXPECT_EQ(l1.rfind("swimmer_v2,pgmorl,3,paper,1000,12.5,3,6,2,", 0), 0u) << l1;
  EXPECT_EQ(l2.rfind("swimmer_v2,pgmorl,4,paper,", 0), 0u) << l2;
  EXPECT_FALSE(static_cast<bool>(std::getline(f, l3)));
  // a manifest with a bad number is named
  writeFile(run.dir + "/policies/manifest.csv", "policy_id,obj_a,obj_b\n1,x,2\n");
  try {
    readManifestFront(run.dir);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: 'x' is not a number"), std::string::npos) << e.what();
  }
}

TEST(RunFolder, ResultRowsStayOnePerRunAndCarryTheCodeVersion) {
  const std::string d = tempDir("rows");
  PlannedRun run;
  run.problem = "swimmer_v2";
  run.algorithm = "pgmorl";
  run.seed = 1;
  run.profile = "paper";
  run.dir = d + "/swimmer_v2_paper/pgmorl/1";
  writeFile(run.dir + "/policies/manifest.csv", "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n1,2,2,1,0,0,a\n");
  writeFile(run.dir + "/run_summary.txt", "env_steps 10\nwall_seconds 1\n");
  // a folder without provenance is marked, not guessed
  ResultRow r = summarizeRun(run);
  EXPECT_EQ(r.code_version, "unknown");
  // provenance names the code; a resume by other code joins the versions
  writeFile(run.dir + "/provenance.txt", "code_version: abc123\ncommit: abc123\ndirty: false\n");
  EXPECT_EQ(summarizeRun(run).code_version, "abc123");
  writeFile(run.dir + "/provenance.txt", "code_version: abc123\ncommit: abc123\nresumed_by: def456-dirty\n");
  r = summarizeRun(run);
  EXPECT_EQ(r.code_version, "abc123+def456-dirty");
  EXPECT_EQ(resultLine(r).substr(resultLine(r).rfind(',') + 1), "abc123+def456-dirty");

  // a table of the older header: its rows get "unknown", a duplicate of this run and its stale row go,
  // the current row is written once, last
  const std::string csv = d + "/results.csv";
  const std::string old_header =
      "problem,algorithm,seed,profile,env_steps,wall_seconds,archive_size,hypervolume,sparsity,expected_utility,"
      "cardinality,failed_tasks";
  writeFile(csv, old_header + "\n" + "hopper_v2,ra,0,paper,1,1,1,5,0,1,1,0\n" +
                     "swimmer_v2,pgmorl,1,paper,9,9,9,9,9,9,9,0\n" + "swimmer_v2,pgmorl,1,paper,9,9,9,9,9,9,9,0\n");
  EXPECT_TRUE(appendResult(csv, r));
  EXPECT_EQ(readFile(csv), resultHeader() + "\n" + "hopper_v2,ra,0,paper,1,1,1,5,0,1,1,0,unknown\n" + resultLine(r) +
                               "\n");
  EXPECT_FALSE(appendResult(csv, r));  // nothing new: the file is left alone
  // the run redone (another result): its row is replaced, not added
  ResultRow redone = r;
  redone.hypervolume = 7;
  redone.code_version = "fedcba";
  EXPECT_TRUE(appendResult(csv, redone));
  EXPECT_EQ(readFile(csv), resultHeader() + "\n" + "hopper_v2,ra,0,paper,1,1,1,5,0,1,1,0,unknown\n" +
                               resultLine(redone) + "\n");
  // a file that is not a results table is refused, untouched
  const std::string other = d + "/other.csv";
  writeFile(other, "a,b,c\n1,2,3\n");
  try {
    appendResult(other, r);
    ADD_FAILURE() << "a foreign table was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(other), std::string::npos) << e.what();
  }
  EXPECT_EQ(readFile(other), "a,b,c\n1,2,3\n");
}

TEST(Plan, TimeLimitsAreDurations) {
  EXPECT_DOUBLE_EQ(parseDuration("90", "x"), 90);
  EXPECT_DOUBLE_EQ(parseDuration("90s", "x"), 90);
  EXPECT_DOUBLE_EQ(parseDuration("1.5m", "x"), 90);
  EXPECT_DOUBLE_EQ(parseDuration("2h", "x"), 7200);
  for (const char* bad : {"", "h", "-5", "0", "5d", "5 m", "nan"}) {
    try {
      parseDuration(bad, "plan.yaml:3");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const PlanError& e) {
      EXPECT_NE(std::string(e.what()).find("plan.yaml:3: 'time_limit'"), std::string::npos) << e.what();
    }
  }
  const Plan p = parsePlan(
      "output_root: /tmp/x\ntime_limit: 2h\nruns:\n  - problems: [swimmer_v2]\n  - problems: [hopper_v2]\n"
      "    time_limit: 90m\n",
      "plan.yaml");
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(p.runs[0].time_limit_s, 7200);
  EXPECT_DOUBLE_EQ(p.runs[1].time_limit_s, 5400);
  EXPECT_DOUBLE_EQ(parsePlan("output_root: /tmp/x\nruns:\n  - problems: [swimmer_v2]\n").runs[0].time_limit_s, 0);
}

TEST(Runner, OneLockPerOutputRoot) {
  const std::string root = tempDir("lock");
  {
    ExperimentLock first(root);
    // a second holder (here: the same process through another open file) is refused with the pid
    try {
      ExperimentLock second(root);
      ADD_FAILURE() << "a second lock on one output root was granted";
    } catch (const PlanError& e) {
      EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(getpid())), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(root), std::string::npos) << e.what();
    }
  }
  ExperimentLock again(root);  // released with its holder
}

#ifdef PGMORL_EXPERIMENT_BIN
// The runner itself, with a launcher that only waits (a run that never ends): a second runner on the
// same output root is refused naming the first's pid, and the first stops its run at the time limit.
TEST(Runner, SecondRunnerRefusedAndTimeLimitStopsTheRun) {
  using pgmorl::test_support::runCommand;
  const std::string root = tempDir("runner");
  const std::string launcher = root + "/slow_launcher.sh";
  writeFile(launcher, "#!/bin/sh\nexec sleep 60\n");
  ASSERT_EQ(runCommand("chmod +x " + launcher).status, 0);
  const std::string plan = root + "/plan.yaml";
  writeFile(plan, "output_root: " + root + "/out\ntime_limit: 3s\nruns:\n  - problems: [swimmer_v2]\n");
  const std::string bin = PGMORL_EXPERIMENT_BIN;
  const std::string log = root + "/first.log";
  ASSERT_EQ(runCommand("setsid " + bin + " " + plan + " --launcher " + launcher + " > " + log + " 2>&1 & echo $! > " +
                       root + "/first.pid")
                .status,
            0);
  // the first runner holds the lock once its pid is in the lock file (polled, up to 10 s)
  const std::string lock = root + "/out/.pgmorl_experiment.lock";
  std::string pid;
  for (int i = 0; i < 200 && pid.empty(); ++i) {
    std::ifstream f(lock);
    std::getline(f, pid);
    if (pid.empty()) usleep(50000);
  }
  ASSERT_FALSE(pid.empty()) << readFile(log);
  const auto second = runCommand(bin + " " + plan + " --launcher " + launcher);
  EXPECT_EQ(second.status, 2) << second.output;
  EXPECT_NE(second.output.find("another pgmorl_experiment (pid " + pid + ") is running on " + root + "/out"),
            std::string::npos)
      << second.output;
  // the first ends by itself: its run stopped at 3 s (SIGINT to the launcher's group), counted failed
  std::string out;
  for (int i = 0; i < 400; ++i) {  // up to 20 s
    out = readFile(log);
    if (out.find("runs, 1 failed") != std::string::npos) break;
    usleep(50000);
  }
  EXPECT_NE(out.find("STOPPED at its time limit of 3 s"), std::string::npos) << out;
  EXPECT_NE(out.find("1 runs, 1 failed"), std::string::npos) << out;
}
#endif

TEST(Metrics, ExpectedUtilityAndCardinalityByHand) {
  // two points (1,0) and (0,1): E[max(w, 1 - w)], w ~ U(0,1), is 3/4
  EXPECT_NEAR(expectedUtility({{1, 0}, {0, 1}}, 200000), 0.75, 0.003);
  // one point: E[w . F] = mean of F (flat Dirichlet has mean 1/m)
  EXPECT_NEAR(expectedUtility({{2, 4, 6}}, 200000), 4.0, 0.01);
  // the unit vectors in 3-D: E[max w_k] for a flat Dirichlet(1,1,1) is (1/3)(1 + 1/2 + 1/3) = 11/18
  EXPECT_NEAR(expectedUtility({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 200000), 11.0 / 18.0, 0.003);
  EXPECT_EQ(expectedUtility({}), 0.0);
  // deterministic for a seed
  EXPECT_EQ(expectedUtility({{1, 2}, {2, 1}}, 1000, 5), expectedUtility({{1, 2}, {2, 1}}, 1000, 5));
  EXPECT_EQ(cardinality({{1, 3}, {2, 2}, {2, 2}, {1, 1}, {3, 1}}), 3u);  // duplicate and dominated dropped
  EXPECT_EQ(cardinality({}), 0u);
}

TEST(LearningCurve, StageFilesInIterationOrder) {
  const std::string d = tempDir("curve");
  writeFile(d + "/40/ep/objs.txt", "1.000000,1.000000\n");
  writeFile(d + "/100/ep/objs.txt", "1.000000,3.000000\n3.000000,1.000000\n");
  writeFile(d + "/60/ep/objs.txt", "2.000000,2.000000\n");
  writeFile(d + "/policies/manifest.csv", "policy_id\n");  // not a stage
  const auto c = learningCurve(d, 10);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].iterations, 40);
  EXPECT_EQ(c[1].iterations, 60);
  EXPECT_EQ(c[2].iterations, 100);
  EXPECT_EQ(c[2].env_steps, 1000u);
  EXPECT_DOUBLE_EQ(c[0].hypervolume, 1.0);
  EXPECT_DOUBLE_EQ(c[1].hypervolume, 4.0);
  EXPECT_DOUBLE_EQ(c[2].hypervolume, 5.0);  // 3 + 3 - 1
  EXPECT_DOUBLE_EQ(c[2].sparsity, pgmorl::sparsity({{1, 3}, {3, 1}}));
  writeLearningCurve(d, c);
  std::ifstream f(d + "/curve.csv");
  std::string header, first;
  std::getline(f, header), std::getline(f, first);
  EXPECT_EQ(header, "stage,iterations,env_steps,points,hypervolume,sparsity");
  EXPECT_EQ(first, "0,40,400,1,1,0");
}

#if defined(PGMORL_REPORT_SCRIPT) || defined(PGMORL_COLLECT_SCRIPT)
namespace {
// The results table's two layouts, spelled out rather than taken from resultHeader(): the report and
// the collector must read both, whichever one the runner writes now.
const std::string kOldHeader =
    "problem,algorithm,seed,profile,env_steps,wall_seconds,archive_size,hypervolume,sparsity,expected_utility,"
    "cardinality,failed_tasks";
const std::string kNewHeader = kOldHeader + ",code_version";
// two commits of 40 hex digits, and their 10-digit forms as the report shows them
const std::string kCommitA = "0123456789abcdef0123456789abcdef01234567";
const std::string kCommitB = "fedcba9876543210fedcba9876543210fedcba98";
const std::string kShortA = "0123456789", kShortB = "fedcba9876";
}  // namespace
#endif

#ifdef PGMORL_REPORT_SCRIPT
namespace {
pgmorl::test_support::CommandResult report(const std::string& args) {
  return pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_REPORT_SCRIPT + " " + args);
}
}  // namespace

TEST(Report, TableCurvesAndFrontsFromRunFolders) {
  // two seeds of PGMORL on Swimmer: HV 2e4 and 3e4 -> mean 2.5e4, sample std 7071; sparsity 10 and
  // 20 -> 15 +- 7.07; against the paper's 2.57e4 / 9.9 the ratios are 0.973 and 1.52
  const std::string root = tempDir("report");
  writeFile(root + "/results.csv", kOldHeader + "\n" +
                                       "swimmer_v2,pgmorl,0,paper,100,60,2,20000,10,100,2,0\n"
                                       "swimmer_v2,pgmorl,1,paper,100,60,2,30000,20,110,2,0\n");
  for (int s : {0, 1}) {
    const std::string d = root + "/swimmer_v2_paper/pgmorl/" + std::to_string(s);
    writeFile(d + "/curve.csv", "stage,iterations,env_steps,points,hypervolume,sparsity\n0,40,10,1,100,5\n1,50,20,2,200,4\n");
    writeFile(d + "/policies/manifest.csv",
              s == 0 ? "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n1,1,3,1,0,0,a\n2,3,1,0,1,1,b\n"
                     : "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n1,0,14,1,0,0,a\n2,1,4,1,0,0,b\n"
                       "3,2,3,1,0,0,c\n4,3,2,1,0,0,d\n5,4,1,1,0,0,e\n6,14,0,0,1,0,f\n");
  }
  const auto r = pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_REPORT_SCRIPT + " " + root);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string t = readFile(root + "/report/table1.md");
  EXPECT_NE(t.find("| swimmer_v2 | pgmorl | 2 | 2.5e+04 ± 7.07e+03 | 2.57e+04 | 0.973 | 15 ± 7.07 | 9.9 | 1.52 |"),
            std::string::npos)
      << t;
  // the older header has no code_version: its runs are shown as made by unknown code (expected utility
  // (100 + 110) / 2, cardinality 2, 100 env steps, 60 s = 1 min)
  EXPECT_NE(t.find("| 1.52 | 105 | 2 | 100 | 1 | unknown (no provenance) |"), std::string::npos) << t;
  // density.md: sparsity 10 and 20 over the two seeds, the paper's 9.9 outside that range; the 3
  // largest gaps per objective make all of seed 0's sparsity (two points, one gap of 2 per
  // objective) and 102 of seed 1's 104 per objective (gaps 1, 1, 1, 1, 10): mean (1 + 0.981) / 2
  const std::string d = readFile(root + "/report/density.md");
  EXPECT_NE(d.find("| swimmer_v2 | pgmorl | 2 | 10 | 15 | 20 | 9.9 | no | 0.99 (2) | unknown (no provenance) |"),
            std::string::npos)
      << d;
  EXPECT_TRUE(fs::file_size(root + "/report/curves_swimmer_v2.png") > 1000);
  EXPECT_TRUE(fs::file_size(root + "/report/fronts_swimmer_v2.png") > 1000);
  // no results table: a message and exit status 2
  const auto bad = pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_REPORT_SCRIPT + " " +
                                                   root + "/swimmer_v2_paper");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("no results table"), std::string::npos) << bad.output;

  // two roots: a first root with one PGMORL seed (HV 25700, sparsity 9.9: ratios 1.000 and 1.00)
  // takes PGMORL whole, so the second root's two seeds are not mixed in; RA, only in the second
  // root, comes from there (HV 23300 / 2.33e4 = 1.000)
  const std::string first = tempDir("report_first");
  // a problem with seed 2 only still gets its fronts drawn, at that seed
  writeFile(first + "/results.csv", kOldHeader + "\n" + "swimmer_v2,pgmorl,0,paper,100,60,2,25700,9.9,100,2,0\n" +
                                        "hopper_v2,pgmorl,2,paper,100,60,2,1000,1,10,2,0\n" +
                                        "hopper_v3,pgmorl,1,paper,100,60,3,1000,1,10,3,0\n");
  writeFile(first + "/hopper_v3_paper/pgmorl/1/policies/manifest.csv",
            "policy_id,obj_Speed,obj_Height,obj_Energy,w1,w2,w3,generation,file\n"
            "1,10,1,1,1,0,0,0,a\n2,1,10,1,0,1,0,0,b\n3,1,1,10,0,0,1,0,c\n");
  writeFile(first + "/hopper_v2_paper/pgmorl/2/policies/manifest.csv",
            "policy_id,obj_Speed,obj_Height,w1,w2,generation,file\n1,10,30,1,0,0,a\n2,30,10,0,1,1,b\n");
  writeFile(first + "/swimmer_v2_paper/pgmorl/0/curve.csv",
            "stage,iterations,env_steps,points,hypervolume,sparsity\n0,40,10,1,100,5\n");
  writeFile(first + "/swimmer_v2_paper/pgmorl/0/policies/manifest.csv",
            "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n1,1,3,1,0,0,a\n2,3,1,0,1,1,b\n");
  writeFile(root + "/results.csv", kOldHeader + "\n" +
                                       "swimmer_v2,pgmorl,0,paper,100,60,2,20000,10,100,2,0\n"
                                       "swimmer_v2,pgmorl,1,paper,100,60,2,30000,20,110,2,0\n"
                                       "swimmer_v2,ra,0,paper,100,60,2,23300,44.3,100,2,0\n");
  writeFile(root + "/swimmer_v2_paper/ra/0/policies/manifest.csv",
            "policy_id,obj_Speed,obj_Energy,w1,w2,generation,file\n1,1,2,1,0,0,a\n");
  const std::string merged = tempDir("report_merged");
  const auto two = pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_REPORT_SCRIPT + " " +
                                                   first + " " + root + " -o " + merged);
  ASSERT_EQ(two.status, 0) << two.output;
  const std::string m = readFile(merged + "/table1.md");
  EXPECT_NE(m.find("| runs from |"), std::string::npos) << m;
  EXPECT_NE(m.find("| swimmer_v2 | pgmorl | 1 | 2.57e+04 ± 0 | 2.57e+04 | 1.000 | 9.9 ± 0 | 9.9 | 1.00 |"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("| " + first + " |"), std::string::npos) << m;
  EXPECT_NE(m.find("| swimmer_v2 | ra | 1 | 2.33e+04 ± 0 | 2.33e+04 | 1.000 |"), std::string::npos) << m;
  EXPECT_NE(m.find("| " + root + " |"), std::string::npos) << m;
  EXPECT_TRUE(fs::file_size(merged + "/fronts_swimmer_v2.png") > 1000);
  EXPECT_TRUE(fs::exists(merged + "/fronts_hopper_v2.png"));
  EXPECT_NE(two.output.find("fronts_hopper_v2.png"), std::string::npos) << two.output;
  EXPECT_TRUE(fs::file_size(merged + "/fronts_hopper_v3.png") > 1000);  // the 3-D and barycentric views
  // the same root twice is refused
  const auto twice = pgmorl::test_support::runCommand(std::string("/usr/bin/python3 ") + PGMORL_REPORT_SCRIPT + " " +
                                                     root + " " + root + " -o " + merged);
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("named twice"), std::string::npos) << twice.output;
}

TEST(Report, CodeVersionsAreNamedAndNeverAveragedTogetherUnasked) {
  // the current header: Swimmer's two seeds come from one commit; Hopper-v2's seeds from two (one of them
  // dirty); Hopper-v3's one run was started by A and resumed by B; HalfCheetah RA has a run without
  // provenance and one with, which are two versions as well
  const std::string root = tempDir("report_versions");
  std::string table = kNewHeader + "\n";
  for (const std::string& row : {"swimmer_v2,pgmorl,0,paper,100,60,2,20000,10,100,2,0," + kCommitA,
                                 "swimmer_v2,pgmorl,1,paper,100,60,2,30000,20,110,2,0," + kCommitA,
                                 "hopper_v2,pgmorl,0,paper,100,60,2,1000,1,10,2,0," + kCommitA,
                                 "hopper_v2,pgmorl,1,paper,100,60,2,3000,3,10,2,0," + kCommitB + "-dirty",
                                 "hopper_v3,pgmorl,0,paper,100,60,3,1000,1,10,3,0," + kCommitA + "+" + kCommitB,
                                 std::string("half_cheetah_v2,ra,0,paper,100,60,2,5000,5,10,2,0,unknown"),
                                 "half_cheetah_v2,ra,1,paper,100,60,2,7000,7,10,2,0," + kCommitA})
    table += row + "\n";
  writeFile(root + "/results.csv", table);
  for (int s : {0, 1})
    writeFile(root + "/swimmer_v2_paper/pgmorl/" + std::to_string(s) + "/curve.csv",
              "stage,iterations,env_steps,points,hypervolume,sparsity\n0,40,10,1,100,5\n1,50,20,2,200,4\n");
  const std::string out = root + "/out";

  // refused: exit 2, both mixed rows named with their versions and seeds, nothing written
  const auto refused = report(root + " -o " + out);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("different code versions"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--mix-versions"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("hopper_v2 pgmorl: " + kShortA + " (seed 0), " + kShortB + "-dirty (seed 1)"),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("half_cheetah_v2 ra: " + kShortA + " (seed 1), unknown (no provenance) (seed 0)"),
            std::string::npos)
      << refused.output;
  EXPECT_EQ(refused.output.find("swimmer_v2 pgmorl:"), std::string::npos) << refused.output;  // one version
  EXPECT_FALSE(fs::exists(out));

  // --mix-versions: averaged (Hopper-v2 HV (1000 + 3000) / 2 = 2000, sample std 1414) and marked mixed
  const auto mixed = report(root + " -o " + out + " --mix-versions");
  ASSERT_EQ(mixed.status, 0) << mixed.output;
  const std::string t = readFile(out + "/table1.md");
  EXPECT_NE(t.find("| swimmer_v2 | pgmorl | 2 | 2.5e+04 ± 7.07e+03 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 1.52 | 105 | 2 | 100 | 1 | " + kShortA + " |"), std::string::npos) << t;
  EXPECT_NE(t.find("| hopper_v2 | pgmorl | 2 | 2e+03 ± 1.41e+03 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| mixed: " + kShortA + " (1), " + kShortB + "-dirty (1) |"), std::string::npos) << t;
  EXPECT_NE(t.find("| mixed: " + kShortA + " (1), unknown (no provenance) (1) |"), std::string::npos) << t;
  EXPECT_NE(t.find("| " + kShortA + "+" + kShortB + " |"), std::string::npos) << t;  // the resumed run
  // commits are shown at 10 digits
  EXPECT_EQ(t.find(kCommitA), std::string::npos) << t;
  const std::string d = readFile(out + "/density.md");
  EXPECT_NE(d.find("| hopper_v2 | pgmorl | 2 | 1 | 2 | 3 | 5e+03 | no | - | mixed: " + kShortA + " (1), " + kShortB +
                   "-dirty (1) |"),
            std::string::npos)
      << d;
  EXPECT_TRUE(fs::file_size(out + "/curves_swimmer_v2.png") > 1000);

  // an older-header root and a current-header root side by side: every row has one version, so no refusal
  const std::string older = tempDir("report_versions_old");
  writeFile(older + "/results.csv", kOldHeader + "\n" + "walker2d_v2,pgmorl,0,paper,100,60,2,1000,1,10,2,0\n");
  const std::string current = tempDir("report_versions_new");
  writeFile(current + "/results.csv",
            kNewHeader + "\n" + "walker2d_v2,ra,0,paper,100,60,2,1000,1,10,2,0," + kCommitB + "\n");
  const auto both = report(older + " " + current + " -o " + out);
  ASSERT_EQ(both.status, 0) << both.output;
  const std::string b = readFile(out + "/table1.md");
  EXPECT_NE(b.find("| unknown (no provenance) | " + older + " |"), std::string::npos) << b;
  EXPECT_NE(b.find("| " + kShortB + " | " + current + " |"), std::string::npos) << b;

  // a code_version that is no commit, and a row of the current header lacking the column, are named
  writeFile(current + "/results.csv", kNewHeader + "\n" + "walker2d_v2,ra,0,paper,100,60,2,1000,1,10,2,0,abc\n");
  auto bad = report(current);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("line 2: code_version 'abc' is not a 40-hex commit"), std::string::npos) << bad.output;
  writeFile(current + "/results.csv", kNewHeader + "\n" + "walker2d_v2,ra,0,paper,100,60,2,1000,1,10,2,0\n");
  bad = report(current);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("line 2: code_version ''"), std::string::npos) << bad.output;
  // a row of the current layout under the older header is not read as one of unknown code
  writeFile(current + "/results.csv",
            kOldHeader + "\n" + "walker2d_v2,ra,0,paper,100,60,2,1000,1,10,2,0," + kCommitB + "\n");
  bad = report(current);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("line 2: 13 fields, the header has 12"), std::string::npos) << bad.output;
}
#endif

#ifdef PGMORL_COLLECT_SCRIPT
namespace {
// a finished run folder as the runner leaves it: summary, curve, manifest and a policy state that
// must not be collected
void writeRun(const std::string& root, const std::string& rel, const std::string& tag) {
  writeFile(root + "/" + rel + "/run_summary.txt", "summary " + tag + "\n");
  writeFile(root + "/" + rel + "/curve.csv", "stage,iterations,env_steps,points,hypervolume,sparsity\n0,1,1,1,1,0\n");
  writeFile(root + "/" + rel + "/policies/manifest.csv", "policy_id,obj_A,obj_B,w1,w2,generation,file\n1,1,1,1,0,0,p1\n");
  writeFile(root + "/" + rel + "/policies/p1.bin", "state");
}

pgmorl::test_support::CommandResult collect(const std::string& args) {
  return pgmorl::test_support::runCommand(std::string("bash ") + PGMORL_COLLECT_SCRIPT + " " + args);
}
}  // namespace

TEST(Collect, MergesRowsIntoAnExistingTableAndCopiesOnlyText) {
  const std::string root = tempDir("collect_root"), dest = tempDir("collect_dest");
  // both tables in the older layout: the merged table gets the current header, every row code version
  // "unknown"
  const std::string h = kOldHeader + "\n", n = kNewHeader + "\n";
  // DEST already holds two runs from another machine; ROOT has a newer result for one of them
  writeFile(dest + "/results.csv", h + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0\n" +
                                       "hopper_v3,pgmorl,2,paper,1,1,1,200,1,1,1,0\n");
  writeFile(root + "/results.csv", h + "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0\n" +
                                       "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0\n" +
                                       "half_cheetah_v2,moead,1,paper,1,1,1,500,1,1,1,0\n");
  writeRun(root, "hopper_v3_paper/pgmorl/2", "new");
  writeRun(root, "half_cheetah_v2_paper/ra/1", "ra");
  writeRun(root, "half_cheetah_v2_paper/moead/1", "moead");
  const std::string before = readFile(dest + "/results.csv");

  // refusals change nothing: a run without a row, a malformed run name, a run whose manifest is gone
  auto r = collect(root + " " + dest + " hopper_v3/pgmorl/2 walker2d_v2/pgmorl/0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("walker2d_v2/pgmorl/0 has no row"), std::string::npos) << r.output;
  r = collect(root + " " + dest + " hopper_v3/pgmorl");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("'hopper_v3/pgmorl' is not problem/algorithm/seed"), std::string::npos) << r.output;
  fs::rename(root + "/half_cheetah_v2_paper/moead/1/policies/manifest.csv", root + "/moved.csv");
  r = collect(root + " " + dest);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("moead/1/policies/manifest.csv is missing"), std::string::npos) << r.output;
  fs::rename(root + "/moved.csv", root + "/half_cheetah_v2_paper/moead/1/policies/manifest.csv");
  EXPECT_EQ(readFile(dest + "/results.csv"), before);
  EXPECT_FALSE(fs::exists(dest + "/hopper_v3_paper"));

  // two named runs: DEST keeps its other row, the newer hopper_v3 row replaces the old one, moead stays out
  r = collect(root + " " + dest + " hopper_v3/pgmorl/2 half_cheetah_v2/ra/1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readFile(dest + "/results.csv"), n + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0,unknown\n" +
                                                 "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0,unknown\n" +
                                                 "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0,unknown\n");
  EXPECT_EQ(readFile(dest + "/hopper_v3_paper/pgmorl/2/run_summary.txt"), "summary new\n");
  EXPECT_TRUE(fs::exists(dest + "/half_cheetah_v2_paper/ra/1/curve.csv"));
  EXPECT_TRUE(fs::exists(dest + "/half_cheetah_v2_paper/ra/1/policies/manifest.csv"));
  EXPECT_FALSE(fs::exists(dest + "/half_cheetah_v2_paper/ra/1/policies/p1.bin"));
  EXPECT_FALSE(fs::exists(dest + "/half_cheetah_v2_paper/moead"));

  // no names: every finished run, and collecting again adds no duplicate row
  ASSERT_EQ(collect(root + " " + dest).status, 0);
  ASSERT_EQ(collect(root + " " + dest).status, 0);
  EXPECT_EQ(readFile(dest + "/results.csv"), n + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0,unknown\n" +
                                                 "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0,unknown\n" +
                                                 "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0,unknown\n" +
                                                 "half_cheetah_v2,moead,1,paper,1,1,1,500,1,1,1,0,unknown\n");

  // a table of another layout is not merged into
  const std::string other = tempDir("collect_other");
  writeFile(other + "/results.csv", "problem,algorithm,seed\nx,y,0\n");
  r = collect(root + " " + other);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("another header"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(other + "/results.csv"), "problem,algorithm,seed\nx,y,0\n");
}

TEST(Collect, MergesTheOlderHeaderWithTheCurrentOneAndCopiesProvenance) {
  const std::string root = tempDir("collect_prov_root"), dest = tempDir("collect_prov_dest");
  const std::string n = kNewHeader + "\n";
  // DEST in the older layout (runs made before provenance), ROOT in the current one: a newer hopper_v3
  // run, and a HalfCheetah run started by A and resumed by B with uncommitted changes
  writeFile(dest + "/results.csv", kOldHeader + "\n" + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0\n" +
                                       "hopper_v3,pgmorl,2,paper,1,1,1,200,1,1,1,0\n");
  writeFile(root + "/results.csv", n + "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0," + kCommitA + "\n" +
                                       "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0," + kCommitA + "+" + kCommitB +
                                       "-dirty\n");
  writeRun(root, "hopper_v3_paper/pgmorl/2", "a");
  writeRun(root, "half_cheetah_v2_paper/ra/1", "ab");
  const std::string prov =
      "code_version: " + kCommitA + "\ncommit: " + kCommitA + "\ndirty: false\nbuild_type: Release\n";
  writeFile(root + "/hopper_v3_paper/pgmorl/2/provenance.txt", prov);
  writeFile(root + "/hopper_v3_paper/pgmorl/2/config.yaml", "problem: hopper_v3\nseed: 2\n");
  auto r = collect(root + " " + dest);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(readFile(dest + "/results.csv"), n + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0,unknown\n" +
                                                 "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0," + kCommitA + "\n" +
                                                 "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0," + kCommitA + "+" +
                                                 kCommitB + "-dirty\n");
  EXPECT_EQ(readFile(dest + "/hopper_v3_paper/pgmorl/2/provenance.txt"), prov);
  EXPECT_EQ(readFile(dest + "/hopper_v3_paper/pgmorl/2/config.yaml"), "problem: hopper_v3\nseed: 2\n");
  EXPECT_FALSE(fs::exists(dest + "/half_cheetah_v2_paper/ra/1/provenance.txt"));  // it had none to copy

  // the reverse: an older-header ROOT into the current-header DEST; its row comes in as "unknown"
  const std::string old_root = tempDir("collect_prov_old");
  writeFile(old_root + "/results.csv", kOldHeader + "\n" + "walker2d_v2,pgmorl,0,paper,1,1,1,500,1,1,1,0\n");
  writeRun(old_root, "walker2d_v2_paper/pgmorl/0", "w");
  r = collect(old_root + " " + dest + " walker2d_v2/pgmorl/0");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string merged = readFile(dest + "/results.csv");
  EXPECT_EQ(merged, n + "swimmer_v2,pgmorl,0,paper,1,1,1,100,1,1,1,0,unknown\n" +
                        "hopper_v3,pgmorl,2,paper,1,1,1,300,1,1,1,0," + kCommitA + "\n" +
                        "half_cheetah_v2,ra,1,paper,1,1,1,400,1,1,1,0," + kCommitA + "+" + kCommitB + "-dirty\n" +
                        "walker2d_v2,pgmorl,0,paper,1,1,1,500,1,1,1,0,unknown\n");

  // a row whose field count does not fit its header is refused, DEST unchanged
  writeFile(old_root + "/results.csv", n + "walker2d_v2,pgmorl,0,paper,1,1,1,500,1,1,1,0\n");
  r = collect(old_root + " " + dest);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("line 2 has 12 fields, its header 13"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(dest + "/results.csv"), merged);

#ifdef PGMORL_REPORT_SCRIPT
  // the report reads the merged table: one version per row, each named
  const auto rep = report(dest);
  ASSERT_EQ(rep.status, 0) << rep.output;
  const std::string t = readFile(dest + "/report/table1.md");
  EXPECT_NE(t.find("| " + kShortA + "+" + kShortB + "-dirty |"), std::string::npos) << t;
  EXPECT_NE(t.find("| " + kShortA + " |"), std::string::npos) << t;
  EXPECT_NE(t.find("| unknown (no provenance) |"), std::string::npos) << t;
#endif
}
#endif

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// The runner's niceness reaches every process of a launch: a grandchild in a session of its own (as
// roslaunch starts its nodes) is found from the parent links and gets the nice value, and its
// scheduling group too where the kernel has autogroups.
TEST(Nice, ReachesADescendantInItsOwnSession) {
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const pid_t grandchild = fork();
    if (grandchild == 0) {
      setsid();
      const char ok = 'x';
      if (write(ready[1], &ok, 1) != 1) _exit(1);
      pause();
      _exit(0);
    }
    pause();
    _exit(0);
  }
  char got = 0;
  ASSERT_EQ(read(ready[0], &got, 1), 1);
  const std::vector<int> d = pgmorl_evolution::descendantProcesses(child);
  ASSERT_EQ(d.size(), 1u);
  const int gc = d[0];
  EXPECT_EQ(getsid(gc), gc);  // its own session, not the child's
  EXPECT_NE(getsid(gc), getsid(child));
  // the processes of this test are not descendants of the child
  EXPECT_EQ(std::count(d.begin(), d.end(), static_cast<int>(getpid())), 0);
  EXPECT_TRUE(pgmorl_evolution::applyNice(gc, 13));
  errno = 0;
  EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(gc)), 13);
  std::ifstream group("/proc/" + std::to_string(gc) + "/autogroup");
  std::string line;
  if (std::getline(group, line)) {
    EXPECT_NE(line.find("nice 13"), std::string::npos) << line;
  } else {
    std::cout << "no /proc/<pid>/autogroup on this kernel: the priority alone is checked\n";
  }
  // a process that has ended is reported, not an error
  kill(gc, SIGKILL);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  for (int i = 0; i < 100 && kill(gc, 0) == 0; ++i) usleep(10000);
  EXPECT_TRUE(pgmorl_evolution::descendantProcesses(child).empty());
  close(ready[0]);
  close(ready[1]);
}
