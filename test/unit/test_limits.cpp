// The table of shared limits (pgmorl/limits.h): each range accepts its bounds (or, when open, the
// nearest double inside) and refuses the value just outside with a message naming the key; the
// entries are unique; docs/NODES.md carries exactly the rows the declaration prints.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "pgmorl/limits.h"

namespace
{
// the value just outside a bound: the next whole number for a count, the next double otherwise
double justBelow(const pgmorl::Limit& l)
{
  if (l.min_open)
    return l.min;
  return l.integer ? l.min - 1 : std::nextafter(l.min, -std::numeric_limits<double>::infinity());
}
double justAbove(const pgmorl::Limit& l)
{
  if (l.max_open)
    return l.max;
  return l.integer ? l.max + 1 : std::nextafter(l.max, std::numeric_limits<double>::infinity());
}
double lowestInside(const pgmorl::Limit& l)
{
  return l.min_open ? std::nextafter(l.min, l.max) : l.min;
}
double highestInside(const pgmorl::Limit& l)
{
  return l.max_open ? std::nextafter(l.max, l.min) : l.max;
}
}  // namespace

TEST(Limits, EveryRangeHoldsAtItsBounds)
{
  std::set<std::string> names;
  for (const pgmorl::Limit& l : pgmorl::limits::kAll)
  {
    SCOPED_TRACE(l.name);
    EXPECT_TRUE(names.insert(l.name).second) << "duplicate entry";
    EXPECT_LT(l.min, l.max);
    EXPECT_EQ(pgmorl::findLimit(l.name), &l);
    EXPECT_TRUE(pgmorl::withinLimit(l, lowestInside(l)));
    EXPECT_TRUE(pgmorl::withinLimit(l, highestInside(l)));
    EXPECT_EQ(pgmorl::checkLimit(l, lowestInside(l)), "");
    for (double bad : {justBelow(l), justAbove(l), std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
    {
      const std::string why = pgmorl::checkLimit(l, bad, "config.");
      EXPECT_EQ(why.rfind(std::string("config.") + l.name + " is ", 0), 0u) << why;
      EXPECT_NE(why.find(pgmorl::formatRange(l)), std::string::npos) << why;
    }
    if (l.integer)
    {
      EXPECT_FALSE(pgmorl::withinLimit(l, l.min + 0.5));
    }
  }
  EXPECT_EQ(pgmorl::findLimit("no_such_key"), nullptr);
}

TEST(Limits, MessagesAndRangesReadAsWritten)
{
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::kNumEnvs), "1..64");
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::kGamma), "(0, 1]");
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::kAdamBeta1), "[0, 1)");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::kNumEnvs, 65, "config."),
            "config.num_envs is 65, expected 1..64 [envs]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::kEvalEpisodes, 2.5),
            "eval_episodes is 2.5, expected 1..100 (a whole number) [episodes]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::kGamma, 0.0), "gamma is 0, expected (0, 1]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::kLr, 3e-4), "");
}

TEST(Limits, TheDocsCarryTheDeclaredTable)
{
  // the test runs in the package's source folder
  std::ifstream in("docs/NODES.md");
  ASSERT_TRUE(in.good()) << "docs/NODES.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- limits table: begin -->\n", end = "<!-- limits table: end -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  ASSERT_LT(b, e);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), pgmorl::limitsMarkdown())
      << "regenerate the rows with: pgmorl_limits_table";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
