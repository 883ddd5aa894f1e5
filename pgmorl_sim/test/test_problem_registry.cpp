// The registry as a user meets it, through pgmorl_problems: the built-ins listed with their sizes,
// every kind of broken declaration reported with the file and the key while the other problems stay
// usable, and --check's ranges against bounds worked out by hand from the problems' rules. The
// registry loads once per process, so each case runs the tool as a child with its own manifests
// ($PGMORL_PROBLEMS) and without ROS_PACKAGE_PATH (only pgmorl_sim's own manifest besides).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "pgmorl/test_support/run_command.h"

#ifndef PGMORL_PROBLEMS_TOOL
#error "PGMORL_PROBLEMS_TOOL must name the pgmorl_problems binary"
#endif

namespace {

std::string g_tmp;

pgmorl::test_support::CommandResult tool(const std::string& args, const std::string& manifests = "") {
  return pgmorl::test_support::runCommand("env -u ROS_PACKAGE_PATH PGMORL_PROBLEMS='" + manifests + "' " +
                                          PGMORL_PROBLEMS_TOOL + " " + args);
}

// A package folder with a package.xml (so the manifest's package has a name) and a manifest.
std::string package(const std::string& name, const std::string& manifest) {
  const std::string dir = g_tmp + "/" + name;
  const std::string cmd = "mkdir -p " + dir;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::ofstream(dir + "/package.xml") << "<package format=\"2\"><name>" << name << "</name></package>\n";
  std::ofstream(dir + "/problems.yaml") << manifest;
  return dir + "/problems.yaml";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(ProblemRegistry, ListsTheSevenBuiltinsWithTheirSizes) {
  const auto o = tool("");
  ASSERT_EQ(o.status, 0) << o.output;
  // obs = qpos minus the excluded root coordinates + qvel; act = actuators; the paper's objectives
  const char* want[] = {"MO-HalfCheetah-v2 17 6 2 pgmorl_sim c++", "MO-Hopper-v2 11 3 2 pgmorl_sim c++",
                        "MO-Hopper-v3 11 3 3 pgmorl_sim c++",      "MO-Swimmer-v2 8 2 2 pgmorl_sim c++",
                        "MO-Ant-v2 27 8 2 pgmorl_sim c++",         "MO-Walker2d-v2 17 6 2 pgmorl_sim c++",
                        "MO-Humanoid-v2 376 17 2 pgmorl_sim c++"};
  std::string expected;
  for (const char* w : want) expected += std::string(w) + "\n";
  EXPECT_EQ(o.output, expected);
}

TEST(ProblemRegistry, BrokenDeclarationsAreReportedWithFileAndKey) {
  const std::string unknown_key = package("pkg_unknown_key", "problems:\n  - library: x\n    modeldir: models\n");
  const std::string no_lib = package("pkg_no_lib", "problems:\n  - library: pgmorl_no_such_problems\n");
  const std::string no_symbols = package("pkg_no_symbols", "problems:\n  - library: /lib/x86_64-linux-gnu/libm.so.6\n");
  const std::string both = package("pkg_both", "problems:\n  - {library: a, yaml: b.yaml}\n");
  const std::string top = package("pkg_top", "problem:\n  - library: a\n");
  const std::string missing_yaml = package("pkg_missing_yaml", "problems:\n  - yaml: nowhere.yaml\n");
  const auto o = tool("", unknown_key + ":" + no_lib + ":" + no_symbols + ":" + both + ":" + top + ":" + missing_yaml);
  EXPECT_EQ(o.status, 1) << o.output;  // listed, but the declarations failed
  EXPECT_TRUE(has(o.output, unknown_key + " (package pkg_unknown_key): problems[0].modeldir: unknown key")) << o.output;
  EXPECT_TRUE(has(o.output, no_lib + " (package pkg_no_lib): problems[0].library: library 'pgmorl_no_such_problems' does not load"))
      << o.output;
  EXPECT_TRUE(has(o.output, no_symbols + " (package pkg_no_symbols): problems[0].library: library "
                            "/lib/x86_64-linux-gnu/libm.so.6 exports no problems")) << o.output;
  EXPECT_TRUE(has(o.output, both + " (package pkg_both): problems[0]: needs exactly one of library, yaml")) << o.output;
  EXPECT_TRUE(has(o.output, top + " (package pkg_top): problems: a list of")) << o.output;
  EXPECT_TRUE(has(o.output, missing_yaml + " (package pkg_missing_yaml): problems[0].yaml: ")) << o.output;
  EXPECT_TRUE(has(o.output, "nowhere.yaml")) << o.output;
  // the built-ins are unaffected
  EXPECT_TRUE(has(o.output, "MO-Hopper-v3 11 3 3 pgmorl_sim c++\n")) << o.output;
  // and a name that did not load says why
  const auto c = tool("--check pgmorl_no_such", no_lib);
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_TRUE(has(c.output, "unknown problem 'pgmorl_no_such'")) << c.output;
  EXPECT_TRUE(has(c.output, "these declarations did not load")) << c.output;
  EXPECT_TRUE(has(c.output, "pgmorl_no_such_problems")) << c.output;
}

TEST(ProblemRegistry, TwoProblemsOfOneNameAreRefusedBoth) {
  // a second package exporting the built-in library declares MO-Hopper-v3 (and the others) again
  const std::string twice = package("pkg_twice", "problems:\n  - library: pgmorl_builtin_problems\n    model_dir: /nonexistent\n");
  const auto c = tool("--check MO-Hopper-v3", twice);
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_TRUE(has(c.output, "problem 'MO-Hopper-v3' is refused: two problems of one name")) << c.output;
  EXPECT_TRUE(has(c.output, "package pgmorl_sim")) << c.output;
  EXPECT_TRUE(has(c.output, "package pkg_twice")) << c.output;
  // the file name is a name too: hopper_v3 is refused the same way
  const auto f = tool("--check hopper_v3", twice);
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_TRUE(has(f.output, "two problems of one name")) << f.output;
  const auto l = tool("", twice);
  EXPECT_EQ(l.status, 1) << l.output;
  EXPECT_FALSE(has(l.output, "MO-Hopper-v3 11 3 3")) << l.output;
}

TEST(ProblemRegistry, CheckPrintsRangesWithinTheRulesBounds) {
  const auto o = tool("--check swimmer_v2 --steps 1200 --seed 3");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "MO-Swimmer-v2: package pgmorl_sim (c++")) << o.output;
  // 1200 steps of a 500-step problem without termination: exactly 2 episodes end, both at the limit
  EXPECT_TRUE(has(o.output, "1200 random steps: 2 episodes ended (0 terminated, 2 at the time limit, 0 unstable)"))
      << o.output;
  // energy per step 0.3 - 0.15 |a|^2 with |a|^2 in [0, 2] for |a_i| <= 1: within [0, 0.3]
  const auto at = o.output.find("Energy Efficiency");
  ASSERT_NE(at, std::string::npos) << o.output;
  std::istringstream row(o.output.substr(at + std::string("Energy Efficiency").size()));
  double step_min, step_mean, step_max, ep_min, ep_max;
  row >> step_min >> step_mean >> step_max >> ep_min >> ep_max;
  EXPECT_GE(step_min, 0.0);
  EXPECT_LE(step_max, 0.3);
  EXPECT_LE(step_min, step_mean);
  EXPECT_LE(step_mean, step_max);
  // an episode is 500 such steps
  EXPECT_GE(ep_min, 500 * step_min - 1e-9);
  EXPECT_LE(ep_max, 500 * step_max + 1e-9);
  // a bad command line is refused with usage
  const auto bad = tool("--steps 0");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_TRUE(has(bad.output, "--steps must be in")) << bad.output;
  const auto unk = tool("--frobnicate");
  EXPECT_EQ(unk.status, 2) << unk.output;
  EXPECT_TRUE(has(unk.output, "unknown argument '--frobnicate'")) << unk.output;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  char tmpl[] = "/tmp/pgmorl_registry_XXXXXX";
  g_tmp = mkdtemp(tmpl);
  return RUN_ALL_TESTS();
}
