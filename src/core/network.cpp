// GCC 12 reports false -Wmaybe-uninitialized positives inside Eigen's AVX-512 transpose kernels.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "pgmorl/network.h"

#include <stdexcept>
#include <string>

namespace pgmorl {

namespace {
using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CMapRow = Eigen::Map<const RowMat>;
using MapRow = Eigen::Map<RowMat>;
using CMapCol = Eigen::Map<const Eigen::MatrixXf>;
using MapCol = Eigen::Map<Eigen::MatrixXf>;
using CMapVec = Eigen::Map<const Eigen::VectorXf>;
using MapVec = Eigen::Map<Eigen::VectorXf>;

void checkDims(const char* where, int in, int hidden, int out, int n) {
  if (in <= 0 || hidden <= 0 || out <= 0 || n < 0)
    throw std::invalid_argument(std::string(where) + ": bad sizes in=" + std::to_string(in) + " hidden=" +
                                std::to_string(hidden) + " out=" + std::to_string(out) + " n=" + std::to_string(n));
}
}  // namespace

void NetShape::validate() const {
  if (obs_dim <= 0 || act_dim <= 0 || obj_dim <= 0 || hidden <= 0)
    throw std::invalid_argument("NetShape::validate: all sizes must be positive (obs_dim " + std::to_string(obs_dim) +
                                ", act_dim " + std::to_string(act_dim) + ", obj_dim " + std::to_string(obj_dim) +
                                ", hidden " + std::to_string(hidden) + ")");
}

size_t mlpNumParams(int in, int hidden, int out) {
  return static_cast<size_t>(hidden) * in + hidden + static_cast<size_t>(hidden) * hidden + hidden +
         static_cast<size_t>(out) * hidden + out;
}

void mlpForward(const float* p, int in, int hidden, int out, const float* x, int n, MlpCache& c, float* y) {
  checkDims("mlpForward", in, hidden, out, n);
  c.w1 = CMapRow(p, hidden, in);
  p += static_cast<size_t>(hidden) * in;
  c.b1 = CMapVec(p, hidden);
  p += hidden;
  c.w2 = CMapRow(p, hidden, hidden);
  p += static_cast<size_t>(hidden) * hidden;
  c.b2 = CMapVec(p, hidden);
  p += hidden;
  c.w3 = CMapRow(p, out, hidden);
  p += static_cast<size_t>(out) * hidden;
  c.b3 = CMapVec(p, out);
  c.x = CMapCol(x, in, n);
  c.h1.resize(hidden, n);
  c.h2.resize(hidden, n);
  c.h1.noalias() = c.w1 * c.x;
  c.h1.colwise() += c.b1;
  c.h1.array() = c.h1.array().tanh();
  c.h2.noalias() = c.w2 * c.h1;
  c.h2.colwise() += c.b2;
  c.h2.array() = c.h2.array().tanh();
  c.dy.resize(out, n);  // used as the aligned output buffer here, overwritten by mlpBackward
  c.dy.noalias() = c.w3 * c.h2;
  c.dy.colwise() += c.b3;
  MapCol(y, out, n) = c.dy;
}

void mlpBackward(const float* p, int in, int hidden, int out, const float* x, int n, MlpCache& c, const float* dy,
                 float* g) {
  (void)p;
  (void)x;
  checkDims("mlpBackward", in, hidden, out, n);
  if (c.h1.rows() != hidden || c.h1.cols() != n || c.h2.cols() != n || c.x.rows() != in || c.w3.rows() != out)
    throw std::invalid_argument("mlpBackward: cache does not hold a forward pass of " + std::to_string(n) + " samples");
  MapRow gw1(g, hidden, in);
  g += static_cast<size_t>(hidden) * in;
  MapVec gb1(g, hidden);
  g += hidden;
  MapRow gw2(g, hidden, hidden);
  g += static_cast<size_t>(hidden) * hidden;
  MapVec gb2(g, hidden);
  g += hidden;
  MapRow gw3(g, out, hidden);
  g += static_cast<size_t>(out) * hidden;
  MapVec gb3(g, out);
  c.dy = CMapCol(dy, out, n);
  gw3.noalias() += c.dy * c.h2.transpose();
  c.gsum = c.dy.rowwise().sum();  // into aligned storage: summation order independent of grad alignment
  gb3 += c.gsum;
  c.d2.resize(hidden, n);
  c.d1.resize(hidden, n);
  c.d2.noalias() = c.w3.transpose() * c.dy;
  c.d2.array() *= (1.0f - c.h2.array().square());
  gw2.noalias() += c.d2 * c.h1.transpose();
  c.gsum = c.d2.rowwise().sum();  // into aligned storage: summation order independent of grad alignment
  gb2 += c.gsum;
  c.d1.noalias() = c.w2.transpose() * c.d2;
  c.d1.array() *= (1.0f - c.h1.array().square());
  gw1.noalias() += c.d1 * c.x.transpose();
  c.gsum = c.d1.rowwise().sum();  // into aligned storage: summation order independent of grad alignment
  gb1 += c.gsum;
}

// ---------------- GaussianActor ----------------
GaussianActor::GaussianActor(const NetShape& shape) : shape_(shape) {
  shape_.validate();
  params_.assign(numParams(shape_), 0.0f);
}

size_t GaussianActor::numParams(const NetShape& s) {
  return mlpNumParams(s.obs_dim, s.hidden, s.act_dim) + static_cast<size_t>(s.act_dim);
}

const float* GaussianActor::logStd() const {
  return params_.data() + mlpNumParams(shape_.obs_dim, shape_.hidden, shape_.act_dim);
}

void GaussianActor::forwardMean(const NetShape& s, const float* params, const float* obs, int n, float* mean,
                                MlpCache& cache) {
  mlpForward(params, s.obs_dim, s.hidden, s.act_dim, obs, n, cache, mean);
}

void GaussianActor::forwardMean(const float* obs, int n, float* mean, MlpCache& cache) const {
  forwardMean(shape_, params_.data(), obs, n, mean, cache);
}

void GaussianActor::forwardMean(const float* obs, int n, float* mean) const {
  thread_local MlpCache cache;
  forwardMean(shape_, params_.data(), obs, n, mean, cache);
}

// ---------------- VectorCritic ----------------
VectorCritic::VectorCritic(const NetShape& shape) : shape_(shape) {
  shape_.validate();
  params_.assign(numParams(shape_), 0.0f);
}

size_t VectorCritic::numParams(const NetShape& s) { return mlpNumParams(s.obs_dim, s.hidden, s.obj_dim); }

void VectorCritic::forward(const NetShape& s, const float* params, const float* obs, int n, float* values,
                           MlpCache& cache) {
  mlpForward(params, s.obs_dim, s.hidden, s.obj_dim, obs, n, cache, values);
}

void VectorCritic::forward(const float* obs, int n, float* values, MlpCache& cache) const {
  forward(shape_, params_.data(), obs, n, values, cache);
}

void VectorCritic::forward(const float* obs, int n, float* values) const {
  thread_local MlpCache cache;
  forward(shape_, params_.data(), obs, n, values, cache);
}

}  // namespace pgmorl
