// The build's provenance record (build_info.h) against a second source: git itself, run in the
// source tree (the test's working directory), and /proc/cpuinfo read by grep.
#include <gtest/gtest.h>

#include <string>

#include "pgmorl/build_info.h"
#include "pgmorl/test_support/run_command.h"

using pgmorl::test_support::runCommand;

namespace {
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }
}  // namespace

TEST(BuildInfo, RecordsTheCommitAndTheFlagsOfThisBuild) {
  const pgmorl::BuildInfo& b = pgmorl::buildInfo();
  const auto head = runCommand("git rev-parse HEAD");
  if (head.status != 0) GTEST_SKIP() << "not a git clone: " << head.output;
  EXPECT_EQ(b.commit, firstLine(head.output)) << b.source;
  EXPECT_TRUE(b.dirty == "true" || b.dirty == "false") << b.dirty;
  EXPECT_EQ(b.codeVersion(), b.dirty == "true" ? b.commit + "-dirty" : b.commit);
  EXPECT_NE(b.compiler, "");
  if (b.build_type == "Release") EXPECT_NE(b.cxx_flags.find("-O3"), std::string::npos) << b.cxx_flags;
}

TEST(BuildInfo, ParsesRecordsAndSaysWhatIsUnknown) {
  const auto b = pgmorl::parseBuildInfo("commit: abc\ndirty: true\ncompiler: GNU 12\ncxx_flags: -O3 -march=x\nx: y\n", "f");
  EXPECT_EQ(b.commit, "abc");
  EXPECT_EQ(b.codeVersion(), "abc-dirty");
  EXPECT_EQ(b.cxx_flags, "-O3 -march=x");
  const auto none = pgmorl::parseBuildInfo("", "nowhere");
  EXPECT_EQ(none.codeVersion(), "unknown");
  EXPECT_EQ(none.source, "nowhere");
}

TEST(BuildInfo, CpuModelIsProcCpuinfos) {
  const auto grep = runCommand("grep -m1 '^model name' /proc/cpuinfo | sed 's/^[^:]*: *//'");
  if (grep.output.empty()) GTEST_SKIP() << "no model name in /proc/cpuinfo";
  EXPECT_EQ(pgmorl::cpuModel(), firstLine(grep.output));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
