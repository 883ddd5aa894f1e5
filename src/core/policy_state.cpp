#include "pgmorl/policy_state.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "pgmorl/rng.h"

namespace pgmorl {

namespace {
constexpr char kMagic[8] = {'P', 'G', 'M', 'O', 'P', 'S', 'T', '\0'};
constexpr uint32_t kVersion = 1;

// Orthogonal matrix (rows x cols) scaled by gain, row-major into out (torch.nn.init.orthogonal_ rule:
// Q of the QR of a Gaussian big x small matrix with R's diagonal made positive, transposed when
// rows < cols). That Q is exactly what Gram-Schmidt produces; run twice for numerical orthogonality.
void orthogonal(int rows, int cols, double gain, Rng& rng, float* out) {
  const int big = std::max(rows, cols), small = std::min(rows, cols);
  std::vector<double> q(static_cast<size_t>(big) * small);  // column j at q[j*big ...]
  for (int i = 0; i < big; ++i)
    for (int j = 0; j < small; ++j) q[static_cast<size_t>(j) * big + i] = rng.normal();
  for (int j = 0; j < small; ++j) {
    double* v = &q[static_cast<size_t>(j) * big];
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < j; ++k) {
        const double* u = &q[static_cast<size_t>(k) * big];
        double d = 0;
        for (int i = 0; i < big; ++i) d += u[i] * v[i];
        for (int i = 0; i < big; ++i) v[i] -= d * u[i];
      }
    double nrm = 0;
    for (int i = 0; i < big; ++i) nrm += v[i] * v[i];
    nrm = std::sqrt(nrm);
    for (int i = 0; i < big; ++i) v[i] /= nrm;
  }
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double x = rows >= cols ? q[static_cast<size_t>(j) * big + i] : q[static_cast<size_t>(i) * big + j];
      out[i * cols + j] = static_cast<float>(gain * x);
    }
}

// Initialises the W1..W3 of a 2-hidden-layer MLP in place (biases stay 0).
void initMlp(float* p, int in, int hidden, int out, double out_gain, Rng& rng) {
  const double g = std::sqrt(2.0);
  orthogonal(hidden, in, g, rng, p);
  p += static_cast<size_t>(hidden) * in + hidden;
  orthogonal(hidden, hidden, g, rng, p);
  p += static_cast<size_t>(hidden) * hidden + hidden;
  orthogonal(out, hidden, out_gain, rng, p);
}

template <class T>
void writeVec(std::ofstream& f, const std::vector<T>& v) {
  const uint64_t n = v.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  if (n) f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void writePod(std::ofstream& f, const T& x) {
  f.write(reinterpret_cast<const char*>(&x), sizeof x);
}
template <class T>
void readPod(std::ifstream& f, T& x, const std::string& path) {
  if (!f.read(reinterpret_cast<char*>(&x), sizeof x))
    throw std::invalid_argument("PolicyState::load: truncated file " + path);
}
template <class T>
void readVec(std::ifstream& f, std::vector<T>& v, const std::string& path) {
  uint64_t n = 0;
  readPod(f, n, path);
  if (n > (uint64_t(1) << 31)) throw std::invalid_argument("PolicyState::load: absurd array length in " + path);
  v.resize(n);
  if (n && !f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::invalid_argument("PolicyState::load: truncated file " + path);
}
void writeStats(std::ofstream& f, const RunningMeanStd& s) {
  writeVec(f, s.mean);
  writeVec(f, s.var);
  writePod(f, s.count);
}
void readStats(std::ifstream& f, RunningMeanStd& s, const std::string& path) {
  readVec(f, s.mean, path);
  readVec(f, s.var, path);
  readPod(f, s.count, path);
}
void checkSize(const char* field, size_t got, size_t want) {
  if (got != want)
    throw std::invalid_argument(std::string("PolicyState::validate: ") + field + " has " + std::to_string(got) +
                                " entries, shape needs " + std::to_string(want));
}
void checkFinite(const char* field, const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string("PolicyState::validate: ") + field + " not finite");
}
bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
bool sameBits(const RunningMeanStd& a, const RunningMeanStd& b) {
  return sameBits(a.mean, b.mean) && sameBits(a.var, b.var) && std::memcmp(&a.count, &b.count, sizeof(double)) == 0;
}
}  // namespace

PolicyState PolicyState::fresh(const NetShape& shape, uint64_t seed) {
  shape.validate();
  PolicyState s;
  s.shape = shape;
  s.actor.assign(GaussianActor::numParams(shape), 0.0f);
  s.critic.assign(VectorCritic::numParams(shape), 0.0f);
  Rng rng(seed);
  initMlp(s.actor.data(), shape.obs_dim, shape.hidden, shape.act_dim, 1.0, rng);  // log_std stays 0
  initMlp(s.critic.data(), shape.obs_dim, shape.hidden, shape.obj_dim, std::sqrt(2.0), rng);
  s.adam_m.assign(s.actor.size() + s.critic.size(), 0.0f);
  s.adam_v.assign(s.actor.size() + s.critic.size(), 0.0f);
  s.adam_step = 0;
  s.learning_rate = 3e-4;
  s.obs_rms = RunningMeanStd(shape.obs_dim);
  s.obj_rms = RunningMeanStd(shape.obj_dim);
  return s;
}

void PolicyState::validate() const {
  shape.validate();
  checkSize("actor", actor.size(), GaussianActor::numParams(shape));
  checkSize("critic", critic.size(), VectorCritic::numParams(shape));
  checkSize("adam_m", adam_m.size(), actor.size() + critic.size());
  checkSize("adam_v", adam_v.size(), actor.size() + critic.size());
  checkSize("obs_rms", obs_rms.mean.size(), static_cast<size_t>(shape.obs_dim));
  checkSize("obj_rms", obj_rms.mean.size(), static_cast<size_t>(shape.obj_dim));
  checkFinite("actor", actor);
  checkFinite("critic", critic);
  checkFinite("adam_m", adam_m);
  checkFinite("adam_v", adam_v);
  if (!std::isfinite(learning_rate) || learning_rate < 0)
    throw std::invalid_argument("PolicyState::validate: learning_rate must be finite and >= 0");
  obs_rms.validate();
  obj_rms.validate();
}

void PolicyState::save(const std::string& path) const {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("PolicyState::save: cannot open " + path);
  f.write(kMagic, sizeof kMagic);
  writePod(f, kVersion);
  const int32_t dims[4] = {shape.obs_dim, shape.act_dim, shape.obj_dim, shape.hidden};
  f.write(reinterpret_cast<const char*>(dims), sizeof dims);
  writeVec(f, actor);
  writeVec(f, critic);
  writeVec(f, adam_m);
  writeVec(f, adam_v);
  writePod(f, adam_step);
  writePod(f, learning_rate);
  writeStats(f, obs_rms);
  writeStats(f, obj_rms);
  if (!f) throw std::runtime_error("PolicyState::save: write failed for " + path);
}

PolicyState PolicyState::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("PolicyState::load: cannot open " + path);
  char magic[8];
  if (!f.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw std::invalid_argument("PolicyState::load: " + path + " is not a policy-state file");
  uint32_t version = 0;
  readPod(f, version, path);
  if (version != kVersion)
    throw std::invalid_argument("PolicyState::load: " + path + " has version " + std::to_string(version) +
                                ", expected " + std::to_string(kVersion));
  int32_t dims[4];
  for (auto& d : dims) readPod(f, d, path);
  PolicyState s;
  s.shape = NetShape{dims[0], dims[1], dims[2], dims[3]};
  readVec(f, s.actor, path);
  readVec(f, s.critic, path);
  readVec(f, s.adam_m, path);
  readVec(f, s.adam_v, path);
  readPod(f, s.adam_step, path);
  readPod(f, s.learning_rate, path);
  readStats(f, s.obs_rms, path);
  readStats(f, s.obj_rms, path);
  s.validate();
  return s;
}

bool PolicyState::operator==(const PolicyState& o) const {
  return shape == o.shape && sameBits(actor, o.actor) && sameBits(critic, o.critic) && sameBits(adam_m, o.adam_m) &&
         sameBits(adam_v, o.adam_v) && adam_step == o.adam_step &&
         std::memcmp(&learning_rate, &o.learning_rate, sizeof(double)) == 0 && sameBits(obs_rms, o.obs_rms) &&
         sameBits(obj_rms, o.obj_rms);
}

}  // namespace pgmorl
