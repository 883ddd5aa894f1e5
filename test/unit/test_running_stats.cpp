// RunningMeanStd against a two-pass computation over all samples merged so far.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pgmorl/rng.h"
#include "pgmorl/running_stats.h"

using pgmorl::RunningMeanStd;

TEST(RunningMeanStd, StartsAtPrior) {
  RunningMeanStd s(3);
  EXPECT_EQ(s.dim(), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(s.mean[j], 0.0);
    EXPECT_EQ(s.var[j], 1.0);
  }
  EXPECT_EQ(s.count, 1e-4);
}

TEST(RunningMeanStd, MatchesTwoPassOverManyBatches) {
  const int d = 4;
  RunningMeanStd s(d);
  pgmorl::Rng rng(7);
  std::vector<double> all;
  int total = 0;
  for (int b = 0; b < 50; ++b) {
    const int rows = 1 + static_cast<int>(rng.uniformInt(6));
    std::vector<double> batch(rows * d);
    for (int r = 0; r < rows; ++r)
      for (int j = 0; j < d; ++j) batch[r * d + j] = 3.0 * j + (j + 1) * rng.normal();
    s.update(batch.data(), rows);
    all.insert(all.end(), batch.begin(), batch.end());
    total += rows;
  }
  // Two-pass statistics of the prior (1e-4 samples of mean 0 / var 1) plus all samples.
  const double c0 = 1e-4;
  for (int j = 0; j < d; ++j) {
    double sum = 0;
    for (int r = 0; r < total; ++r) sum += all[r * d + j];
    const double n = total + c0;
    const double mean = sum / n;  // prior contributes mean 0
    double m2 = c0 * (1.0 + mean * mean);  // prior: variance 1 about 0
    for (int r = 0; r < total; ++r) m2 += (all[r * d + j] - mean) * (all[r * d + j] - mean);
    EXPECT_NEAR(s.mean[j], mean, 1e-12 * (1 + std::abs(mean)));
    EXPECT_NEAR(s.var[j], m2 / n, 1e-10 * (m2 / n));
  }
  EXPECT_NEAR(s.count, total + c0, 1e-9);
}

TEST(RunningMeanStd, NormalizeClipsAndRounds) {
  RunningMeanStd s(2);
  s.mean = {1.0, -2.0};
  s.var = {4.0, 1e-6};
  const double x[2] = {3.0, 1.0};
  float f[2];
  double d[2];
  s.normalize(x, f, 10.0);
  s.normalize(x, d, 10.0);
  EXPECT_DOUBLE_EQ(d[0], 2.0 / std::sqrt(4.0 + 1e-8));
  EXPECT_EQ(d[1], 10.0);  // 3 / sqrt(1e-6 + 1e-8) ~ 2985 -> clipped
  EXPECT_EQ(f[0], static_cast<float>(d[0]));
  EXPECT_EQ(f[1], 10.0f);
  const double y[2] = {-1e9, -1e9};
  s.normalize(y, d, 5.0);
  EXPECT_EQ(d[0], -5.0);
}

TEST(RunningMeanStd, ValidateNamesProblem) {
  RunningMeanStd s(2);
  s.var.pop_back();
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RunningMeanStd::validate"), std::string::npos);
  }
  RunningMeanStd t(1);
  t.var[0] = -1;
  EXPECT_THROW(t.validate(), std::invalid_argument);
  EXPECT_THROW(RunningMeanStd(-1), std::invalid_argument);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
