// PolicyState: orthogonal init properties, bit-exact save/load, validation messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"

using namespace pgmorl;

namespace {
// max |W W^T - gain^2 I| (rows <= cols) or |W^T W - gain^2 I| (rows > cols) for a row-major W.
double orthoError(const float* w, int rows, int cols, double gain) {
  const bool tall = rows > cols;
  const int k = tall ? cols : rows;
  double err = 0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      double s = 0;
      if (tall)
        for (int i = 0; i < rows; ++i) s += double(w[i * cols + a]) * w[i * cols + b];
      else
        for (int j = 0; j < cols; ++j) s += double(w[a * cols + j]) * w[b * cols + j];
      err = std::max(err, std::abs(s - (a == b ? gain * gain : 0.0)));
    }
  return err;
}
}  // namespace

TEST(PolicyState, FreshIsOrthogonalWithZeroBiases) {
  NetShape s{11, 3, 2, 64};
  PolicyState p = PolicyState::fresh(s, 42);
  p.validate();
  const int o = s.obs_dim, h = s.hidden;
  const float* a = p.actor.data();
  EXPECT_LT(orthoError(a, h, o, std::sqrt(2.0)), 1e-5);
  for (int i = 0; i < h; ++i) EXPECT_EQ(a[h * o + i], 0.0f);
  EXPECT_LT(orthoError(a + h * o + h, h, h, std::sqrt(2.0)), 1e-5);
  const float* wm = a + h * o + h + h * h + h;
  EXPECT_LT(orthoError(wm, s.act_dim, h, 1.0), 1e-5);
  for (int i = 0; i < 2 * s.act_dim; ++i) EXPECT_EQ(wm[s.act_dim * h + i], 0.0f);  // b_mean and log_std
  const float* wv = p.critic.data() + h * o + h + h * h + h;
  EXPECT_LT(orthoError(wv, s.obj_dim, h, std::sqrt(2.0)), 1e-5);
  EXPECT_EQ(p.adam_step, 0u);
  EXPECT_EQ(p.adam_m.size(), p.actor.size() + p.critic.size());
  // deterministic in the seed, different across seeds
  EXPECT_TRUE(PolicyState::fresh(s, 42) == p);
  EXPECT_FALSE(PolicyState::fresh(s, 43) == p);
}

TEST(PolicyState, SaveLoadRoundTripsBitExactly) {
  NetShape s{5, 2, 3, 16};
  PolicyState p = PolicyState::fresh(s, 1);
  Rng rng(5);
  for (auto& v : p.adam_m) v = static_cast<float>(rng.normal());
  for (auto& v : p.adam_v) v = static_cast<float>(rng.uniform());
  p.adam_step = 1234567;
  p.learning_rate = 2.9e-4 / 3.0;
  p.obs_rms.mean[1] = 1.0 / 3.0;
  p.obs_rms.var[4] = 0.1 + 1e-17;
  p.obs_rms.count = 8192.0001;
  p.obj_rms.var[2] = 123.456;
  const std::string path = ::testing::TempDir() + "/ps_roundtrip.bin";
  p.save(path);
  PolicyState q = PolicyState::load(path);
  EXPECT_TRUE(q == p);
  q.actor[0] = std::nextafter(q.actor[0], 10.0f);
  EXPECT_FALSE(q == p);
  std::remove(path.c_str());
}

TEST(PolicyState, LoadRejectsBadFiles) {
  const std::string path = ::testing::TempDir() + "/ps_bad.bin";
  {
    std::ofstream f(path, std::ios::binary);
    f << "garbage file";
  }
  EXPECT_THROW(PolicyState::load(path), std::invalid_argument);
  PolicyState p = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  p.save(path);
  {  // truncate
    std::ifstream in(path, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(all.data(), all.size() / 2);
  }
  EXPECT_THROW(PolicyState::load(path), std::invalid_argument);
  EXPECT_THROW(PolicyState::load(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

TEST(PolicyState, ValidateNamesFieldAndSizes) {
  PolicyState p = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  p.critic.pop_back();
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("critic"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(p.critic.size())), std::string::npos) << m;
  }
  PolicyState r = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  r.actor[0] = NAN;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}

TEST(Rng, DeterministicAndUniform) {
  Rng a(9), b(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  Rng c(1);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = c.normal();
    s += z;
    s2 += z * z;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  std::vector<int> v(10);
  for (int i = 0; i < 10; ++i) v[i] = i;
  c.shuffle(v);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sorted[i], i);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
