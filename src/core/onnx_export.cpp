// A policy's normaliser and actor mean as an ONNX ModelProto (onnx_export.h). The protobuf wire
// format is small enough to write directly: varints, length-delimited fields and packed doubles.
#include "pgmorl/onnx_export.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "pgmorl/atomic_file.h"
#include "pgmorl/network.h"

namespace pgmorl {

namespace {

// protobuf wire encoding of one message's fields
class Pb {
 public:
  void varint(uint32_t field, uint64_t v) {
    key(field, 0);
    raw(v);
  }
  void bytes(uint32_t field, const std::string& b) {
    key(field, 2);
    raw(b.size());
    s_ += b;
  }
  void message(uint32_t field, const Pb& m) { bytes(field, m.s_); }
  const std::string& str() const { return s_; }

 private:
  void key(uint32_t field, uint32_t wire) { raw((static_cast<uint64_t>(field) << 3) | wire); }
  void raw(uint64_t v) {
    while (v >= 0x80) {
      s_.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    s_.push_back(static_cast<char>(v));
  }
  std::string s_;
};

constexpr int kDouble = 11;  // TensorProto.DataType.DOUBLE

// TensorProto: dims (1), data_type (2), name (8), raw_data (9, little-endian doubles)
Pb tensor(const std::string& name, const std::vector<int64_t>& dims, const std::vector<double>& v) {
  Pb t;
  for (int64_t d : dims) t.varint(1, static_cast<uint64_t>(d));
  t.varint(2, kDouble);
  t.bytes(8, name);
  std::string raw(v.size() * sizeof(double), '\0');
  static_assert(sizeof(double) == 8, "IEEE doubles");
  std::memcpy(raw.data(), v.data(), raw.size());  // x86-64 and ARM64 are little-endian, as ONNX wants
  t.bytes(9, raw);
  return t;
}

// ValueInfoProto of a double matrix [batch x n]: name (1), type (2) = TypeProto.tensor_type (1)
// { elem_type (1), shape (2) { dim (1) { dim_param (2) | dim_value (1) } } }
Pb matrixInfo(const std::string& name, int64_t n) {
  Pb batch, width, shape, tt, type, vi;
  batch.bytes(2, "batch");
  width.varint(1, static_cast<uint64_t>(n));
  shape.message(1, batch);
  shape.message(1, width);
  tt.varint(1, kDouble);
  tt.message(2, shape);
  type.message(1, tt);
  vi.bytes(1, name);
  vi.message(2, type);
  return vi;
}

// NodeProto: input (1), output (2), name (3), op_type (4), attribute (5)
Pb node(const std::string& op, const std::vector<std::string>& in, const std::string& out, bool trans_b = false) {
  Pb n;
  for (const auto& i : in) n.bytes(1, i);
  n.bytes(2, out);
  n.bytes(3, out);
  n.bytes(4, op);
  if (trans_b) {  // AttributeProto: name (1), i (3), type (20) = INT (2)
    Pb a;
    a.bytes(1, "transB");
    a.varint(3, 1);
    a.varint(20, 2);
    n.message(5, a);
  }
  return n;
}

}  // namespace

std::string actorToOnnx(const ActorPolicy& p, const std::string& graph_name) {
  const NetShape& s = p.shape;
  s.validate();
  if (p.actor.size() != GaussianActor::numParams(s) || p.obs_rms.dim() != s.obs_dim)
    throw std::invalid_argument("actorToOnnx: actor parameters or observation normaliser do not fit the shape");
  const int64_t o = s.obs_dim, h = s.hidden, a = s.act_dim;
  std::vector<double> std_dev(o);
  for (int64_t i = 0; i < o; ++i) std_dev[i] = std::sqrt(p.obs_rms.var[i] + 1e-8);
  const float* w = p.actor.data();
  auto take = [&w](int64_t n) {
    std::vector<double> v(w, w + n);
    w += n;
    return v;
  };
  const std::vector<double> W1 = take(h * o), b1 = take(h), W2 = take(h * h), b2 = take(h), W3 = take(a * h), b3 = take(a);

  Pb g;
  g.message(1, node("Sub", {"observation", "obs_mean"}, "centred"));
  g.message(1, node("Div", {"centred", "obs_std"}, "scaled"));
  g.message(1, node("Clip", {"scaled", "clip_low", "clip_high"}, "normalised"));
  g.message(1, node("Gemm", {"normalised", "W1", "b1"}, "z1", true));
  g.message(1, node("Tanh", {"z1"}, "h1"));
  g.message(1, node("Gemm", {"h1", "W2", "b2"}, "z2", true));
  g.message(1, node("Tanh", {"z2"}, "h2"));
  g.message(1, node("Gemm", {"h2", "W_mean", "b_mean"}, "action_mean", true));
  g.bytes(2, graph_name);
  g.message(5, tensor("obs_mean", {o}, p.obs_rms.mean));
  g.message(5, tensor("obs_std", {o}, std_dev));
  g.message(5, tensor("clip_low", {}, {-10.0}));
  g.message(5, tensor("clip_high", {}, {10.0}));
  g.message(5, tensor("W1", {h, o}, W1));
  g.message(5, tensor("b1", {h}, b1));
  g.message(5, tensor("W2", {h, h}, W2));
  g.message(5, tensor("b2", {h}, b2));
  g.message(5, tensor("W_mean", {a, h}, W3));
  g.message(5, tensor("b_mean", {a}, b3));
  g.message(11, matrixInfo("observation", o));
  g.message(12, matrixInfo("action_mean", a));

  // ModelProto: ir_version (1), producer_name (2), graph (7), opset_import (8) { domain (1), version (2) }
  Pb opset, model;
  opset.bytes(1, "");
  opset.varint(2, 13);
  model.varint(1, 8);
  model.bytes(2, "pgmorl_export");
  model.message(7, g);
  model.message(8, opset);
  return model.str();
}

void writeOnnx(const ActorPolicy& policy, const std::string& path) {
  const std::string bytes = actorToOnnx(policy);
  writeFileAtomic(path, bytes);  // complete or absent, never a truncated model
}

}  // namespace pgmorl
