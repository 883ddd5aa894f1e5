// Front parsing/writing and the pgmorl_hv tool: accepted formats, error messages naming the
// line, and the tool's output and exit codes (run as a real process).
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>

#include "pgmorl/front_io.h"

using pgmorl::Front;

namespace {

std::string parseError(const std::string& text) {
  try {
    pgmorl::parseFrontString(text, "f.txt");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// The tool sits next to this test executable (<ws>/devel/lib/pgmorl/).
std::string toolPath() {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  std::string self = n > 0 ? std::string(buf.data(), n) : "";
  return self.substr(0, self.rfind('/') + 1) + "pgmorl_hv";
}

// Runs a shell command, returns its exit status and combined output.
int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST(FrontIo, ParsesCsvWhitespaceCommentsAndBlankLines) {
  const Front f = pgmorl::parseFrontString(
      "# header comment\n"
      "1,2.5\n"
      "\n"
      "  3   4e-1  # trailing comment\n"
      "\t-5 , 6\r\n"
      "   \n");
  EXPECT_EQ(f, (Front{{1, 2.5}, {3, 0.4}, {-5, 6}}));
  EXPECT_TRUE(pgmorl::parseFrontString("# only comments\n\n").empty());
  EXPECT_EQ(pgmorl::parseFrontString("7"), (Front{{7}}));
}

TEST(FrontIo, MalformedLinesAreNamed) {
  const std::string e1 = parseError("1,2\n\n1,abc\n");
  EXPECT_NE(e1.find("f.txt line 3"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'abc' is not a number"), std::string::npos) << e1;
  const std::string e2 = parseError("# c\n1 2\n1 2 3\n");
  EXPECT_NE(e2.find("line 3: 3 values, but line 2 has 2"), std::string::npos) << e2;
  const std::string e3 = parseError("1,nan\n");
  EXPECT_NE(e3.find("line 1: 'nan' is not finite"), std::string::npos) << e3;
  const std::string e4 = parseError("1,2\n1,,2\n");
  EXPECT_NE(e4.find("line 2: empty field"), std::string::npos) << e4;
  const std::string e5 = parseError("1,2,\n");
  EXPECT_NE(e5.find("line 1: empty field"), std::string::npos) << e5;
  const std::string e6 = parseError("1.5x 2\n");
  EXPECT_NE(e6.find("'1.5x' is not a number"), std::string::npos) << e6;
  const std::string e7 = parseError("1 2\ninf 3\n");
  EXPECT_NE(e7.find("line 2: 'inf' is not finite"), std::string::npos) << e7;
}

TEST(FrontIo, ParseVector) {
  EXPECT_EQ(pgmorl::parseVector("1,2,3"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(pgmorl::parseVector(" -1 0.5 "), (std::vector<double>{-1, 0.5}));
  try {
    pgmorl::parseVector("1,x", "--ref");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--ref: 'x' is not a number"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pgmorl::parseVector("  "), std::invalid_argument);
}

TEST(FrontIo, WriteThenParseRoundTripsAtSixDecimals) {
  const Front f = {{1.25, 2.0}, {3.1234564, -0.5}};
  std::ostringstream out;
  pgmorl::writeFront(out, f);
  EXPECT_EQ(out.str(), "1.250000,2.000000\n3.123456,-0.500000\n");
  EXPECT_EQ(pgmorl::parseFrontString(out.str()), (Front{{1.25, 2.0}, {3.123456, -0.5}}));
}

TEST(HvTool, PrintsHypervolumeAndSparsity) {
  const std::string tool = toolPath();
  ASSERT_EQ(access(tool.c_str(), X_OK), 0) << "pgmorl_hv not built next to the test: " << tool;
  const std::string file = ::testing::TempDir() + "pgmorl_hv_front.txt";
  {
    std::ofstream f(file);
    // staircase (1,3),(2,2),(3,1) (HV 6) plus a dominated point; sparsity of the 3 points:
    // objective-wise gaps 1,1 and 1,1 -> 4 / 2 = 2
    f << "# front\n1,3\n2 2\n\n3,1\n0.5,0.5\n";
  }
  std::string out;
  EXPECT_EQ(run(tool + " " + file, out), 0) << out;
  EXPECT_NE(out.find("N = 4\n"), std::string::npos) << out;
  EXPECT_NE(out.find("m = 2\n"), std::string::npos) << out;
  EXPECT_NE(out.find("non_dominated = 3\n"), std::string::npos) << out;
  EXPECT_NE(out.find("hypervolume = 6\n"), std::string::npos) << out;
  EXPECT_NE(out.find("sparsity = 2\n"), std::string::npos) << out;
  // reference point (1,1): only (2,2) is strictly above it, box [1,2]x[1,2] = 1
  EXPECT_EQ(run(tool + " --ref 1,1 " + file, out), 0) << out;
  EXPECT_NE(out.find("hypervolume = 1\n"), std::string::npos) << out;
  // stdin
  EXPECT_EQ(run("printf '2 3 4\\n' | " + tool + " -", out), 0) << out;
  EXPECT_NE(out.find("hypervolume = 24\n"), std::string::npos) << out;
  EXPECT_EQ(run(tool + " --help", out), 0);
  EXPECT_NE(out.find("NON-DOMINATED"), std::string::npos) << out;
}

TEST(HvTool, BadInputExitsWithCode2AndNamesTheLine) {
  const std::string tool = toolPath();
  ASSERT_EQ(access(tool.c_str(), X_OK), 0) << "pgmorl_hv not built next to the test: " << tool;
  std::string out;
  EXPECT_EQ(run("printf '1,2\\n3,x\\n' | " + tool, out), 2);
  EXPECT_NE(out.find("line 2: 'x' is not a number"), std::string::npos) << out;
  EXPECT_EQ(run("printf '1,2\\n3,4,5\\n' | " + tool, out), 2);
  EXPECT_NE(out.find("line 2: 3 values, but line 1 has 2"), std::string::npos) << out;
  EXPECT_EQ(run("printf '1,NaN\\n' | " + tool, out), 2);
  EXPECT_NE(out.find("line 1: 'NaN' is not finite"), std::string::npos) << out;
  EXPECT_EQ(run("printf '1,2\\n' | " + tool + " --ref 0,0,0", out), 2);
  EXPECT_NE(out.find("--ref has 3 values, the front has 2 objectives"), std::string::npos) << out;
  EXPECT_EQ(run(tool + " /nonexistent/front.txt", out), 2);
  EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
  EXPECT_EQ(run(tool + " --bogus", out), 2);
  EXPECT_NE(out.find("unknown option"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
