// pgmorl_export --onnx: the graph is accepted by Debian's python3-onnx checker (full check with
// shape inference) and, evaluated op by op from the parsed file (test/unit/onnx_reference.py; onnx
// 1.12 has no reference evaluator), gives our forward pass: to 1e-12 against the same computation
// in double precision written out here, to float rounding against the float forward pass that
// evaluation uses. Observations beyond the normaliser's clip are included. Bad input: exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/onnx_export.h"
#include "pgmorl/policy_state.h"

#ifndef PGMORL_EXPORT_BIN
#error "PGMORL_EXPORT_BIN must be defined"
#endif

namespace fs = std::filesystem;

namespace {

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The exported computation in double: normalise, clip, two tanh layers, the mean layer.
std::vector<double> forwardDouble(const pgmorl::PolicyState& p, const std::vector<double>& x) {
  const int o = p.shape.obs_dim, h = p.shape.hidden, a = p.shape.act_dim;
  const float* w = p.actor.data();
  std::vector<double> in(o);
  for (int i = 0; i < o; ++i)
    in[i] = std::min(10.0, std::max(-10.0, (x[i] - p.obs_rms.mean[i]) / std::sqrt(p.obs_rms.var[i] + 1e-8)));
  auto layer = [&w](const std::vector<double>& v, int out, bool act) {
    const int n = static_cast<int>(v.size());
    const float* W = w;
    const float* b = w + out * n;
    std::vector<double> y(out);
    for (int r = 0; r < out; ++r) {
      double s = b[r];
      for (int c = 0; c < n; ++c) s += static_cast<double>(W[r * n + c]) * v[c];
      y[r] = act ? std::tanh(s) : s;
    }
    w += out * n + out;
    return y;
  };
  const auto h1 = layer(in, h, true);
  const auto h2 = layer(h1, h, true);
  return layer(h2, a, false);
}

TEST(OnnxExport, CheckerAcceptsAndGraphEqualsOurForwardPass) {
  const fs::path dir = fs::temp_directory_path() / "pgmorl_onnx_export";
  fs::remove_all(dir);
  fs::create_directories(dir);
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(pgmorl::NetShape{17, 6, 2, 64}, 5);
  std::mt19937_64 gen(9);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int i = 0; i < 17; ++i) {  // a normaliser that has seen data
    p.obs_rms.mean[i] = n01(gen);
    p.obs_rms.var[i] = std::exp(n01(gen));
  }
  for (float& v : p.actor) v *= 3.0f;  // weights large enough that tanh saturates somewhere
  p.save((dir / "p.policy").string());
  ASSERT_EQ(sh(std::string(PGMORL_EXPORT_BIN) + " " + (dir / "p.policy").string() + " --onnx " +
               (dir / "p.onnx").string() + " > " + (dir / "export.log").string() + " 2>&1"), 0);
  std::vector<std::vector<double>> xs;
  std::ofstream obs(dir / "obs.txt");
  obs.precision(17);
  for (int k = 0; k < 50; ++k) {
    std::vector<double> x(17);
    for (int i = 0; i < 17; ++i) x[i] = p.obs_rms.mean[i] + (k < 5 ? 40.0 : 2.0) * n01(gen);  // first few clip
    for (double v : x) obs << v << ' ';
    obs << '\n';
    xs.push_back(x);
  }
  obs.close();
  ASSERT_EQ(sh("/usr/bin/python3 test/unit/onnx_reference.py " + (dir / "p.onnx").string() + " " +
               (dir / "obs.txt").string() + " " + (dir / "out.txt").string() + " 2> " + (dir / "py.log").string()),
            0) << std::ifstream(dir / "py.log").rdbuf();
  std::ifstream out(dir / "out.txt");
  pgmorl::MlpCache cache;
  double worst_double = 0.0, worst_float = 0.0;
  for (const auto& x : xs) {
    std::vector<double> y(6);
    for (double& v : y) ASSERT_TRUE(out >> v);
    const std::vector<double> d = forwardDouble(p, x);
    std::vector<float> nx(17), mean(6);
    p.obs_rms.normalize(x.data(), nx.data());
    pgmorl::GaussianActor::forwardMean(p.shape, p.actor.data(), nx.data(), 1, mean.data(), cache);
    for (int j = 0; j < 6; ++j) {
      worst_double = std::max(worst_double, std::abs(y[j] - d[j]) / (1.0 + std::abs(d[j])));
      worst_float = std::max(worst_float, std::abs(y[j] - mean[j]) / (1.0 + std::abs(d[j])));
    }
  }
  std::printf("ONNX graph vs double forward: %.3g, vs float forward pass: %.3g (relative)\n", worst_double, worst_float);
  EXPECT_LT(worst_double, 1e-12);
  EXPECT_LT(worst_float, 1e-5);
  EXPECT_GT(worst_float, 0.0);  // the float pass rounds; equality would mean the graph was not run

  // bad input
  EXPECT_EQ(sh(std::string(PGMORL_EXPORT_BIN) + " " + (dir / "none.policy").string() + " --onnx " +
               (dir / "x.onnx").string() + " 2> /dev/null"), 2);
  EXPECT_EQ(sh(std::string(PGMORL_EXPORT_BIN) + " " + (dir / "p.policy").string() + " --onnx " +
               (dir / "no" / "x.onnx").string() + " 2> /dev/null"), 2);
  EXPECT_EQ(sh(std::string(PGMORL_EXPORT_BIN) + " " + (dir / "p.policy").string() + " 2> /dev/null"), 2);
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
