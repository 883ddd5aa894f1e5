#pragma once
// Test support only: a plain double-precision loop implementation of the 2-hidden-layer tanh MLP
// with the flat parameter layout of pgmorl/network.h (W1 [h x in] row-major, b1, W2 [h x h], b2,
// W3 [out x h], b3). Independent of the Eigen network, so tests can compare against it.
#include <cmath>
#include <vector>

namespace pgmorl {
namespace test_support {

// n samples x[n x in] (row-major) -> y[n x out] (row-major).
inline std::vector<double> naiveMlp(const std::vector<double>& p, int in, int h, int out,
                                    const std::vector<double>& x, int n) {
  std::vector<double> y(static_cast<size_t>(n) * out);
  const double* w1 = p.data();
  const double* b1 = w1 + h * in;
  const double* w2 = b1 + h;
  const double* b2 = w2 + h * h;
  const double* w3 = b2 + h;
  const double* b3 = w3 + out * h;
  std::vector<double> a(h), b(h);
  for (int s = 0; s < n; ++s) {
    for (int i = 0; i < h; ++i) {
      double z = b1[i];
      for (int j = 0; j < in; ++j) z += w1[i * in + j] * x[s * in + j];
      a[i] = std::tanh(z);
    }
    for (int i = 0; i < h; ++i) {
      double z = b2[i];
      for (int j = 0; j < h; ++j) z += w2[i * h + j] * a[j];
      b[i] = std::tanh(z);
    }
    for (int i = 0; i < out; ++i) {
      double z = b3[i];
      for (int j = 0; j < h; ++j) z += w3[i * h + j] * b[j];
      y[s * out + i] = z;
    }
  }
  return y;
}

}  // namespace test_support
}  // namespace pgmorl
