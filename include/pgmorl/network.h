#pragma once
// The MOPG networks (float32, Eigen): Gaussian actor obs -> 64 tanh -> 64 tanh -> mean with a
// state-independent log-std, and a vector critic obs -> 64 tanh -> 64 tanh -> obj_dim values.
// Flat parameter layouts (torch Linear convention, every W is out x in, row-major):
//   actor : W1[h x obs], b1[h], W2[h x h], b2[h], W_mean[act x h], b_mean[act], log_std[act]
//   critic: W1[h x obs], b1[h], W2[h x h], b2[h], W_value[obj x h], b_value[obj]
// Batches are row-major n x features (sample-major), i.e. Eigen column-major features x n.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace pgmorl {

struct NetShape {
  int obs_dim = 0;  // observation size [-]
  int act_dim = 0;  // action size [-]
  int obj_dim = 0;  // number of objectives = critic outputs [-]
  int hidden = 64;  // width of both tanh hidden layers [-]
  // Throws std::invalid_argument("NetShape::validate: ...") unless all sizes are positive.
  void validate() const;
  bool operator==(const NetShape& o) const {
    return obs_dim == o.obs_dim && act_dim == o.act_dim && obj_dim == o.obj_dim && hidden == o.hidden;
  }
};

// Activations kept by a training forward pass of a 2-hidden-layer tanh MLP (sized on first use,
// reused without allocation afterwards). One cache per thread. Inputs and weights are copied into
// aligned storage first so results are bit-identical whatever the callers' buffer alignment.
struct MlpCache {
  using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMat w1, w2, w3;         // aligned copies of the weights of the last forward pass
  Eigen::VectorXf b1, b2, b3;  // aligned copies of the biases
  Eigen::MatrixXf x;         // in x n aligned copy of the inputs
  Eigen::MatrixXf h1, h2;    // hidden x n post-tanh activations
  Eigen::MatrixXf d1, d2;    // hidden x n backward scratch
  Eigen::MatrixXf dy;        // out x n aligned copy of the output gradient
  Eigen::VectorXf gsum;      // bias-gradient scratch
};

// Size of a 2-hidden-layer tanh MLP's parameters (W1,b1,W2,b2,W3,b3) [floats].
size_t mlpNumParams(int in, int hidden, int out);
// y (n x out row-major) = MLP(x) for x (n x in row-major); `cache` keeps the activations.
void mlpForward(const float* params, int in, int hidden, int out, const float* x, int n,
                MlpCache& cache, float* y);
// grad (mlpNumParams floats) += d(sum dy . y)/dparams, using the weights, inputs and activations
// of the last mlpForward (same params and x); dy is n x out row-major. Allocation-free after the first call.
void mlpBackward(const float* params, int in, int hidden, int out, const float* x, int n,
                 MlpCache& cache, const float* dy, float* grad);

class GaussianActor {
 public:
  // Zero parameters of the given shape (use PolicyState::fresh for the orthogonal init).
  explicit GaussianActor(const NetShape& shape);
  // Number of actor parameters (layout above) [floats].
  static size_t numParams(const NetShape& shape);
  const float* params() const { return params_.data(); }
  float* params() { return params_.data(); }
  const NetShape& shape() const { return shape_; }
  // mean (n x act_dim) of the policy for obs (n x obs_dim); const and thread-safe (uses a
  // thread-local cache).
  void forwardMean(const float* obs, int n, float* mean) const;
  // Same with a caller-owned cache (allocation-free once sized).
  void forwardMean(const float* obs, int n, float* mean, MlpCache& cache) const;
  // The act_dim log standard deviations (inside params()).
  const float* logStd() const;
  // Same as forwardMean on an external parameter vector of numParams(shape) floats.
  static void forwardMean(const NetShape& shape, const float* params, const float* obs, int n,
                          float* mean, MlpCache& cache);

 private:
  NetShape shape_;
  std::vector<float> params_;
};

class VectorCritic {
 public:
  // Zero parameters of the given shape.
  explicit VectorCritic(const NetShape& shape);
  // Number of critic parameters (layout above) [floats].
  static size_t numParams(const NetShape& shape);
  const float* params() const { return params_.data(); }
  float* params() { return params_.data(); }
  const NetShape& shape() const { return shape_; }
  // values (n x obj_dim, normalised objective units) for obs (n x obs_dim); const, thread-safe.
  void forward(const float* obs, int n, float* values) const;
  // Same with a caller-owned cache.
  void forward(const float* obs, int n, float* values, MlpCache& cache) const;
  // Same on an external parameter vector of numParams(shape) floats.
  static void forward(const NetShape& shape, const float* params, const float* obs, int n,
                      float* values, MlpCache& cache);

 private:
  NetShape shape_;
  std::vector<float> params_;
};

}  // namespace pgmorl
