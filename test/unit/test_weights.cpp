// The warm-up weight grid against the weights of the authors' implementation (exact doubles).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pgmorl/weights.h"

TEST(SimplexWeightGrid, TwoObjectivesDelta02ExactDoubles) {
  const auto w = pgmorl::simplexWeightGrid(2, 0.2);
  const std::vector<std::vector<double>> expected = {{0.0, 1.0},
                                                     {0.2, 0.8},
                                                     {0.4, 0.6},
                                                     {0.6000000000000001, 0.3999999999999999},
                                                     {0.8, 0.19999999999999996},
                                                     {1.0, 0.0}};
  ASSERT_EQ(w.size(), expected.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    ASSERT_EQ(w[i].size(), 2u);
    EXPECT_EQ(w[i][0], expected[i][0]) << i;  // bit-exact, as the reference's accumulation
    EXPECT_EQ(w[i][1], expected[i][1]) << i;
  }
}

TEST(SimplexWeightGrid, ThreeObjectivesDelta025InOrder) {
  const auto w = pgmorl::simplexWeightGrid(3, 0.25);
  const std::vector<std::vector<double>> expected = {
      {0, 0, 1},      {0, .25, .75},  {0, .5, .5},   {0, .75, .25}, {0, 1, 0},
      {.25, 0, .75},  {.25, .25, .5}, {.25, .5, .25}, {.25, .75, 0}, {.5, 0, .5},
      {.5, .25, .25}, {.5, .5, 0},    {.75, 0, .25}, {.75, .25, 0}, {1, 0, 0}};
  EXPECT_EQ(w, expected);
}

TEST(SimplexWeightGrid, SizesOfTheOtherGrids) {
  // performance-buffer directions for Hopper-v3 (pbuffer_num 20): C(21,2) = 210
  const auto dirs = pgmorl::simplexWeightGrid(3, 1.0 / 19.0);
  EXPECT_EQ(dirs.size(), 210u);
  // 3-objective candidate grid, step delta/2 = 0.125: C(10,2) = 45
  const auto cand = pgmorl::simplexWeightGrid(3, 0.125);
  EXPECT_EQ(cand.size(), 45u);
  for (const auto& v : dirs) {
    double s = 0.0;
    for (double x : v) {
      EXPECT_GT(x, -1e-12);
      s += x;
    }
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  // n = 11 and n = 21 of the supplement's Table 5 (delta 0.1 for m = 2, 0.2 for m = 3)
  EXPECT_EQ(pgmorl::simplexWeightGrid(2, 0.1).size(), 11u);
  EXPECT_EQ(pgmorl::simplexWeightGrid(3, 0.2).size(), 21u);
  EXPECT_EQ(pgmorl::simplexWeightGrid(1, 0.2), (std::vector<std::vector<double>>{{1.0}}));
  // min/max weight bounds on the leading components
  const auto bounded = pgmorl::simplexWeightGrid(2, 0.2, 0.2, 0.6);
  ASSERT_EQ(bounded.size(), 3u);
  EXPECT_EQ(bounded[0][0], 0.2);
  EXPECT_EQ(bounded[2][0], 0.6000000000000001);
}

TEST(SimplexWeightGrid, BadArguments) {
  EXPECT_THROW(pgmorl::simplexWeightGrid(0, 0.2), std::invalid_argument);
  EXPECT_THROW(pgmorl::simplexWeightGrid(2, 0.0), std::invalid_argument);
  EXPECT_THROW(pgmorl::simplexWeightGrid(2, NAN), std::invalid_argument);
  EXPECT_THROW(pgmorl::simplexWeightGrid(2, 0.2, 0.8, 0.2), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
