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
#include "pgmorl/settings.h"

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
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::num_envs), "1..64");
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::gamma), "(0, 1]");
  EXPECT_EQ(pgmorl::formatRange(pgmorl::limits::adam_beta1), "[0, 1)");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::num_envs, 65, "config."),
            "config.num_envs is 65, expected 1..64 [envs]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::eval_episodes, 2.5),
            "eval_episodes is 2.5, expected 1..100 (a whole number) [episodes]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::gamma, 0.0), "gamma is 0, expected (0, 1]");
  EXPECT_EQ(pgmorl::checkLimit(pgmorl::limits::lr, 3e-4), "");
}

namespace
{
// the text of docs/NODES.md between "<!-- <name>: begin -->" and "<!-- <name>: end -->"
std::string docsBetweenMarkers(const std::string& name)
{
  // the test runs in the package's source folder
  std::ifstream in("docs/NODES.md");
  EXPECT_TRUE(in.good()) << "docs/NODES.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- " + name + ": begin -->\n", end = "<!-- " + name + ": end -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  EXPECT_NE(b, std::string::npos) << begin;
  EXPECT_NE(e, std::string::npos) << end;
  if (b == std::string::npos || e == std::string::npos || e < b)
    return "";
  return doc.substr(b + begin.size(), e - b - begin.size());
}
}  // namespace

TEST(Limits, TheDocsCarryTheDeclaredTable)
{
  EXPECT_EQ(docsBetweenMarkers("limits table"), pgmorl::limitsMarkdown())
      << "regenerate the rows with: pgmorl_limits_table";
}

// The settings table of docs/NODES.md is the one the declaration prints, and it has one row per
// declared setting: counted here from the lists themselves, not from the printed text.
TEST(Limits, TheDocsCarryTheDeclaredSettings)
{
  const std::string table = pgmorl::settingsMarkdown();
  EXPECT_EQ(docsBetweenMarkers("settings table"), table) << "regenerate the rows with: pgmorl_settings_table";
  size_t declared = 1;  // prediction_fit, the one name-valued setting
#define COUNT(...) ++declared;
  PGMORL_EVOLUTION_SETTINGS(COUNT)
  PGMORL_LEARNER_SETTINGS(COUNT)
  PGMORL_PROFILE_SETTINGS(COUNT)
  PGMORL_PLUS_SETTINGS(COUNT)
#undef COUNT
#define COUNT(name) ++declared;
  PGMORL_PROFILE_OVERRIDES(COUNT)
#undef COUNT
  size_t rows = 0;
  for (size_t at = table.find("\n| `"); at != std::string::npos; at = table.find("\n| `", at + 1))
    ++rows;
  EXPECT_EQ(rows, declared);
  // the learner's rows are the table of limits' entries, in its order
  for (const pgmorl::Limit& l : pgmorl::limits::kAll)
  {
    if (std::string(l.name) == "batch_steps" || std::string(l.name) == "total_iterations")
      continue;
    const std::string row = "| `learner` | `" + std::string(l.name) + "` | " + (l.integer ? "count" : "number") +
                            " | " + pgmorl::formatRange(l) + " | " + l.unit + " | ";
    EXPECT_NE(table.find(row), std::string::npos) << row;
  }
  // a row as written by hand: the discount
  EXPECT_NE(table.find("| `learner` | `gamma` | number | (0, 1] | - | 0.995 | discount factor"), std::string::npos);
  EXPECT_NE(table.find("| `profile_<name>` | `num_envs` | count | 1..64 | envs | the learner's | optional"),
            std::string::npos);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
