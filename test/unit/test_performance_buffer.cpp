// Performance buffer (the paper's supplement B) on hand-made cases, with bucket
// indices checked against a second formula (atan2 / brute-force smallest angle).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "pgmorl/performance_buffer.h"

using pgmorl::Objectives;

TEST(PerformanceBuffer, TwoObjectiveAngleBuckets) {
  pgmorl::PerformanceBuffer buf(2, 100, 2);
  EXPECT_EQ(buf.numBuckets(), 100);
  // theta from the objective-2 axis: (3,4) -> acos(0.8) = 0.6435 rad -> 40.97 bins of pi/200
  EXPECT_EQ(buf.bucketOf({3, 4}), 40);
  EXPECT_EQ(buf.bucketOf({4, 3}), 59);
  EXPECT_EQ(buf.bucketOf({1e-3, 1}), 0);
  EXPECT_EQ(buf.bucketOf({1, 1e-3}), 99);
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(0.01, 10.0);
  for (int t = 0; t < 1000; ++t) {
    const Objectives f = {u(gen), u(gen)};
    const double theta = std::atan2(f[0], f[1]);
    const double bins = theta / (M_PI / 200.0);
    if (std::fabs(bins - std::round(bins)) < 1e-9) continue;  // skip bin edges
    EXPECT_EQ(buf.bucketOf(f), static_cast<int>(std::floor(bins)));
  }
}

TEST(PerformanceBuffer, RejectsSmallOrNegativeObjectives) {
  pgmorl::PerformanceBuffer buf(2);
  EXPECT_EQ(buf.bucketOf({0.0, 5.0}), -1);
  EXPECT_EQ(buf.bucketOf({5.0, -1.0}), -1);
  EXPECT_EQ(buf.bucketOf({5.0, 5e-8}), -1);
  EXPECT_GE(buf.bucketOf({5.0, 2e-7}), 0);
  EXPECT_FALSE(buf.insert({0.0, 1.0}, 1));
  EXPECT_TRUE(buf.population().empty());
  // with a reference point the test is on F - ref
  pgmorl::PerformanceBuffer shifted(2, 100, 2, {1.0, 1.0});
  EXPECT_EQ(shifted.bucketOf({1.5, 3.0}), buf.bucketOf({0.5, 2.0}));
  EXPECT_EQ(shifted.bucketOf({0.9, 3.0}), -1);
  EXPECT_THROW(buf.bucketOf({1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(buf.bucketOf({1, NAN}), std::invalid_argument);
}

TEST(PerformanceBuffer, KeepsTheFarthestPerBucketInDescendingOrder) {
  pgmorl::PerformanceBuffer buf(2, 100, 2);
  // all along (1,2) (one bucket, away from bin edges), distances sqrt(5) * {1, 3, 2, 2, 0.5}
  EXPECT_TRUE(buf.insert({1, 2}, 10));
  EXPECT_TRUE(buf.insert({3, 6}, 11));   // before the smaller one
  EXPECT_TRUE(buf.insert({2, 4}, 12));   // between; {1,2} drops out
  EXPECT_FALSE(buf.insert({2, 4}, 13));  // equal to the last, bucket full: not stored
  EXPECT_FALSE(buf.insert({0.5, 1}, 14));
  const int b = buf.bucketOf({1, 2});
  EXPECT_EQ(b, 29);  // atan2(1, 2) / (pi/200) = 29.5
  ASSERT_EQ(buf.bucket(b).size(), 2u);
  EXPECT_EQ(buf.populationIds(), (std::vector<int64_t>{11, 12}));
  EXPECT_EQ(buf.bucket(b)[0].id, 11);
  EXPECT_EQ(buf.bucket(b)[1].id, 12);
  EXPECT_NEAR(buf.bucket(b)[0].distance, 3.0 * std::sqrt(5.0), 1e-12);
  // equal distance with room: placed after the existing one
  pgmorl::PerformanceBuffer big(2, 100, 3);
  big.insert({2, 4}, 1);
  big.insert({2, 4}, 2);
  big.insert({1, 2}, 3);
  EXPECT_EQ(big.populationIds(), (std::vector<int64_t>{1, 2, 3}));
  EXPECT_THROW(buf.bucket(100), std::out_of_range);
}

TEST(PerformanceBuffer, PopulationIsBucketOrderThenDistance) {
  pgmorl::PerformanceBuffer buf(2, 100, 2);
  // bucket 59 gets (4,3) and (8,6); bucket 40 gets (3,4); bucket 0 gets (0.001,1)
  buf.rebuild({{4, 3}, {3, 4}, {8, 6}, {0.001, 1}, {-1, 1}}, {0, 1, 2, 3, 4});
  EXPECT_EQ(buf.populationIds(), (std::vector<int64_t>{3, 1, 2, 0}));
  // rebuild empties first
  buf.rebuild({{3, 4}}, {7});
  EXPECT_EQ(buf.populationIds(), (std::vector<int64_t>{7}));
  EXPECT_THROW(buf.rebuild({{3, 4}}, {}), std::invalid_argument);
}

TEST(PerformanceBuffer, ThreeObjectiveDirections) {
  pgmorl::PerformanceBuffer buf(3, 20, 2);
  ASSERT_EQ(buf.numBuckets(), 210);
  // independent direction list: integer simplex points (i, j, 19-i-j)/19, lexicographic
  std::vector<std::vector<double>> dirs;
  for (int i = 0; i <= 19; ++i) {
    for (int j = 0; i + j <= 19; ++j) {
      std::vector<double> d = {double(i), double(j), double(19 - i - j)};
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (auto& v : d) v /= n;
      dirs.push_back(d);
    }
  }
  ASSERT_EQ(dirs.size(), 210u);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(buf.directions()[i][k], dirs[i][k], 1e-12);
  }
  // bucket = smallest angle, by brute force over acos of the cosines
  std::mt19937_64 gen(2);
  std::uniform_real_distribution<double> u(0.01, 5.0);
  for (int t = 0; t < 500; ++t) {
    const Objectives f = {u(gen), u(gen), u(gen)};
    const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    int best = -1;
    double best_angle = 10.0, second = 10.0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const double c = (f[0] * dirs[i][0] + f[1] * dirs[i][1] + f[2] * dirs[i][2]) / fn;
      const double a = std::acos(std::min(1.0, c));
      if (a < best_angle) {
        second = best_angle;
        best_angle = a;
        best = static_cast<int>(i);
      } else if (a < second) {
        second = a;
      }
    }
    if (second - best_angle < 1e-9) continue;  // near-tie
    EXPECT_EQ(buf.bucketOf(f), best);
  }
  // a point exactly along a grid direction lands in it
  // (1,2,16)/19: i = 0 holds 20 directions, then j = 0, 1, 2 -> index 22
  EXPECT_EQ(buf.bucketOf({1.0 / 19, 2.0 / 19, 16.0 / 19}), 22);
}

TEST(PerformanceBuffer, BadConstruction) {
  EXPECT_THROW(pgmorl::PerformanceBuffer(1), std::invalid_argument);
  EXPECT_THROW(pgmorl::PerformanceBuffer(2, 0), std::invalid_argument);
  EXPECT_THROW(pgmorl::PerformanceBuffer(3, 1), std::invalid_argument);
  EXPECT_THROW(pgmorl::PerformanceBuffer(2, 100, 0), std::invalid_argument);
  EXPECT_THROW(pgmorl::PerformanceBuffer(2, 100, 2, {0, 0, 0}), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
