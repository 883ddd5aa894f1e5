#include "pgmorl/policy_state.h"

#include "pgmorl/actor_policy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "pgmorl/atomic_file.h"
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
void writeVec(std::ostream& f, const std::vector<T>& v) {
  const uint64_t n = v.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  if (n) f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void writePod(std::ostream& f, const T& x) {
  f.write(reinterpret_cast<const char*>(&x), sizeof x);
}
void writeStats(std::ostream& f, const RunningMeanStd& s) {
  writeVec(f, s.mean);
  writeVec(f, s.var);
  writePod(f, s.count);
}

// Reads a policy-state record field by field. Every read is checked against the bytes left in
// the stream first, and every array length against the length the record's shape gives, so a
// corrupt or truncated record is refused before anything is allocated for it; messages name the
// source (`where`) and the field.
class StreamReader {
 public:
  StreamReader(std::istream& in, const std::string& where) : where_(where), in_(in) {
    const std::streampos here = in_.tellg();
    if (here != std::streampos(-1) && in_.seekg(0, std::ios::end)) {
      const std::streampos end = in_.tellg();
      in_.seekg(here);
      if (end != std::streampos(-1) && end >= here) {
        pos_ = static_cast<uint64_t>(std::streamoff(here));
        size_ = static_cast<uint64_t>(std::streamoff(end));
        sized_ = true;
      }
    }
    in_.clear(in_.rdstate() & ~std::ios::eofbit);
    if (!in_) throw std::runtime_error(where_ + ": the stream is not readable");
  }
  uint64_t size() const { return size_; }
  uint64_t offset() const { return pos_; }
  [[noreturn]] void fail(const std::string& what) const { throw std::invalid_argument(where_ + ": " + what); }
  void bytes(const char* field, void* out, uint64_t n) {
    if (sized_ && n > size_ - pos_)
      fail(std::string("truncated at ") + field + ": it needs " + std::to_string(n) + " bytes at offset " +
           std::to_string(pos_) + " but the file has " + std::to_string(size_) + " bytes");
    if (n && !in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n))) {
      if (!sized_ && in_.eof())
        fail(std::string("truncated at ") + field + ": it needs " + std::to_string(n) + " bytes at offset " +
             std::to_string(pos_) + " but the stream ends first");
      throw std::runtime_error(where_ + ": read failed at " + field);
    }
    pos_ += n;
  }
  template <class T>
  void pod(const char* field, T& x) {
    bytes(field, &x, sizeof x);
  }
  // An array whose stored length must be `want`.
  template <class T>
  void vec(const char* field, std::vector<T>& v, uint64_t want) {
    uint64_t n = 0;
    pod(field, n);
    if (n != want)
      fail(std::string(field) + " has length " + std::to_string(n) + " but the file's shape needs " +
           std::to_string(want));
    if (sized_ && n > (size_ - pos_) / sizeof(T))
      fail(std::string("truncated in ") + field + ": " + std::to_string(n) + " entries need " +
           std::to_string(n * sizeof(T)) + " bytes at offset " + std::to_string(pos_) + " but the file has " +
           std::to_string(size_) + " bytes");
    if (sized_) {
      v.resize(n);
      bytes(field, v.data(), n * sizeof(T));
      return;
    }
    // a stream of unknown length: grow with what actually arrives
    constexpr uint64_t kChunk = (uint64_t(1) << 20) / sizeof(T);
    v.clear();
    for (uint64_t done = 0; done < n;) {
      const uint64_t k = std::min(kChunk, n - done);
      v.resize(done + k);
      bytes(field, v.data() + done, k * sizeof(T));
      done += k;
    }
  }

 private:
  std::string where_;
  std::istream& in_;
  uint64_t size_ = 0;
  uint64_t pos_ = 0;
  bool sized_ = false;
};

PolicyState readRecord(StreamReader& r) {
  int32_t dims[4];
  const char* const dim_names[4] = {"obs_dim", "act_dim", "obj_dim", "hidden"};
  for (int i = 0; i < 4; ++i) {
    r.pod(dim_names[i], dims[i]);
    if (dims[i] < 1 || dims[i] > PolicyState::kMaxFileDim)
      r.fail(std::string(dim_names[i]) + " is " + std::to_string(dims[i]) + ", expected 1.." +
             std::to_string(PolicyState::kMaxFileDim));
  }
  PolicyState s;
  s.shape = NetShape{dims[0], dims[1], dims[2], dims[3]};
  const uint64_t na = GaussianActor::numParams(s.shape), nc = VectorCritic::numParams(s.shape);
  const uint64_t od = static_cast<uint64_t>(dims[0]), md = static_cast<uint64_t>(dims[2]);
  r.vec("actor", s.actor, na);
  r.vec("critic", s.critic, nc);
  r.vec("adam_m", s.adam_m, na + nc);
  r.vec("adam_v", s.adam_v, na + nc);
  r.pod("adam_step", s.adam_step);
  r.pod("learning_rate", s.learning_rate);
  r.vec("obs_rms.mean", s.obs_rms.mean, od);
  r.vec("obs_rms.var", s.obs_rms.var, od);
  r.pod("obs_rms.count", s.obs_rms.count);
  r.vec("obj_rms.mean", s.obj_rms.mean, md);
  r.vec("obj_rms.var", s.obj_rms.var, md);
  r.pod("obj_rms.count", s.obj_rms.count);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return s;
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

void writePolicyState(std::ostream& f, const PolicyState& s) {
  const int32_t dims[4] = {s.shape.obs_dim, s.shape.act_dim, s.shape.obj_dim, s.shape.hidden};
  f.write(reinterpret_cast<const char*>(dims), sizeof dims);
  writeVec(f, s.actor);
  writeVec(f, s.critic);
  writeVec(f, s.adam_m);
  writeVec(f, s.adam_v);
  writePod(f, s.adam_step);
  writePod(f, s.learning_rate);
  writeStats(f, s.obs_rms);
  writeStats(f, s.obj_rms);
}

PolicyState readPolicyState(std::istream& in, const std::string& where) {
  StreamReader r(in, where);
  return readRecord(r);
}

void PolicyState::save(const std::string& path) const {
  // written whole and renamed into place: a policy file is complete or absent, never truncated
  pgmorl::AtomicFile f(path);
  f.write(kMagic, sizeof kMagic);
  writePod(f, kVersion);
  writePolicyState(f, *this);
  try {
    f.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("PolicyState::save: ") + e.what());
  }
}

PolicyState PolicyState::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("PolicyState::load: cannot open " + path);
  StreamReader r(f, "PolicyState::load: " + path);
  if (r.size() == 0) r.fail("the file is empty (0 bytes), not a policy-state file");
  if (r.size() < sizeof kMagic)
    r.fail("only " + std::to_string(r.size()) + " bytes, too short for a policy-state file");
  char magic[sizeof kMagic];
  r.bytes("magic", magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) r.fail("bad magic, not a policy-state file");
  uint32_t version = 0;
  r.pod("version", version);
  if (version != kVersion) r.fail("version is " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  PolicyState s = readRecord(r);
  if (r.offset() != r.size())
    r.fail(std::to_string(r.size() - r.offset()) + " bytes after the end of the policy state (offset " +
           std::to_string(r.offset()) + ")");
  return s;
}

bool PolicyState::operator==(const PolicyState& o) const {
  return shape == o.shape && sameBits(actor, o.actor) && sameBits(critic, o.critic) && sameBits(adam_m, o.adam_m) &&
         sameBits(adam_v, o.adam_v) && adam_step == o.adam_step &&
         std::memcmp(&learning_rate, &o.learning_rate, sizeof(double)) == 0 && sameBits(obs_rms, o.obs_rms) &&
         sameBits(obj_rms, o.obj_rms);
}

ActorPolicy::ActorPolicy(const PolicyState& s) : shape(s.shape), actor(s.actor), obs_rms(s.obs_rms) {}

bool ActorPolicy::operator==(const ActorPolicy& o) const {
  return shape == o.shape && sameBits(actor, o.actor) && sameBits(obs_rms, o.obs_rms);
}

}  // namespace pgmorl
