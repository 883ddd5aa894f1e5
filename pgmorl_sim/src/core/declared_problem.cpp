// Declared problems (declared_problem.h; the YAML vocabulary: docs/PROBLEM_YAML.md).
//
// Two halves: the loader reads the YAML strictly (every key known, every type checked, every name
// resolved on the compiled model) and compiles it into a Declaration of plain index arrays; the
// DeclaredEnv steps from the Declaration alone. Each quantity is computed with the same
// floating-point operations, in the same order, as the C++ problem classes in problems.cpp compute
// theirs, so that a declaration of a built-in reproduces it bit for bit.
#include "pgmorl_sim/declared_problem.h"

#include "declared_sums.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <stdexcept>

namespace pgmorl_sim {

namespace {

constexpr double kPi = 3.14159265358979323846;  // the constant problems.cpp converts degrees with

// ---------------------------------------------------------------- compiled form

// Where a scalar quantity lives in mjData (read right after the last mj_step of the env step).
enum class Source : unsigned char {
  kQpos,   // qpos[index]
  kXpos,   // xpos[index]: a body frame origin coordinate (3 * body + axis)
  kXipos,  // xipos[index]: a body centre-of-mass coordinate
  kCom,    // whole-model centre of mass along axis `index` (mass-weighted xipos of every body)
  kTilt,   // angle between body `index`'s z axis and the world z axis [rad]
};
struct Quantity {
  Source source = Source::kQpos;
  int index = 0;
  bool operator==(const Quantity& o) const { return source == o.source && index == o.index; }
};

// One contiguous run of observation entries copied from one mjData array.
struct ObsRun {
  mjtNum* mjData::*field;  // the array
  int offset, count;       // entries [offset, offset + count) of it
  bool clip;               // clip each entry to [lo, hi]
  double lo, hi;
};

enum class TermKind : unsigned char { kConstant, kAlive, kVelocity, kDisplacement, kPosition, kControlCost, kSum };
struct Term {
  TermKind kind = TermKind::kConstant;
  double weight = 1.0;
  double value = 0.0;     // constant, alive: weight * value, rounded once at load
  bool fma = false;       // added to the running sum as fma(weight, quantity, sum)
  bool clamped = false;   // control cost of the action clamped to the ctrlrange
  int tracked = 0;        // velocity, displacement: index into the tracked positions
  bool per_dt = false;    // displacement: divide the weighted displacement by dt
  Quantity quantity;      // position
  bool relative = false;  // position: subtract `reference`
  double reference = 0.0;
  bool has_lo = false, has_hi = false;  // clip of the term's value
  double lo = 0.0, hi = 0.0;
  int first = 0, count = 0;  // sum: its terms, Declaration::terms[first, first + count)
};

// Healthy while lo < x < hi (inclusive: lo <= x <= hi), x = |q| if abs; a side without a bound
// is not compared.
struct Rule {
  Quantity quantity;
  bool abs = false, inclusive = false, has_lo = false, has_hi = false;
  double lo = 0.0, hi = 0.0;
};

}  // namespace

struct Declaration {
  std::shared_ptr<const mjModel> model;  // the model compiled at load
  std::vector<ObsRun> obs;
  std::vector<Quantity> tracked;  // positions differentiated by velocity/displacement terms
  std::vector<Term> terms;        // objectives' terms first, then the terms of sums
  std::vector<int> objective_first, objective_count;
  std::vector<Rule> rules;
  bool clip_action = true;
  std::vector<double> ctrl_scale;        // empty: ctrl = action
  std::vector<double> ctrl_lo, ctrl_hi;  // the model's ctrlrange (clamped control cost)
  bool uses_sq = false, uses_clamped_sq = false, uses_alive = false;
  bool noise = false;
  std::vector<double> noise_qpos, noise_qvel;  // half-widths
  double dt = 0.0;
  int nsensordata = 0, na = 0;  // further sizes a substitute model must match
};

namespace {

// ---------------------------------------------------------------- the env

// Holds the env's own copy of its entry and the declaration, constructed before the Env base
// (which keeps a reference to the entry), so that an env outlives the entry it was made from.
struct DeclaredEnvOwner {
  DeclaredEnvOwner(const ProblemInfo& info, std::shared_ptr<const Declaration> decl)
      : own_info_(info), decl_(std::move(decl)) {}
  ProblemInfo own_info_;
  std::shared_ptr<const Declaration> decl_;
};

class DeclaredEnv : private DeclaredEnvOwner, public Env {
 public:
  DeclaredEnv(const ProblemInfo& info, std::shared_ptr<const mjModel> model, std::shared_ptr<const Declaration> decl)
      : DeclaredEnvOwner(info, std::move(decl)),
        Env(own_info_, std::move(model), static_cast<int>(decl_->tracked.size())),
        D_(*decl_) {}

 protected:
  void writeObs(double* obs) const override {
    for (const ObsRun& r : D_.obs) {
      const mjtNum* src = (d_->*r.field) + r.offset;
      if (r.clip) {
        for (int i = 0; i < r.count; ++i) obs[i] = std::min(std::max(src[i], r.lo), r.hi);
      } else {
        std::copy(src, src + r.count, obs);
      }
      obs += r.count;
    }
  }

  void readProgress(double* p) const override {
    const int n = static_cast<int>(D_.tracked.size());
    for (int k = 0; k < n; ++k) p[k] = read(D_.tracked[k]);
  }

  void computeReward(const double* a, const double* before, const double* after, double* reward) const override {
    Scratch s{a, before, after, 0.0, 0.0, false};
    const int n = info_.act_dim;
    if (D_.uses_sq) s.sq = declared::sumSquares(a, n);
    if (D_.uses_clamped_sq) s.sq_clamped = declared::sumSquaresClamped(a, D_.ctrl_lo.data(), D_.ctrl_hi.data(), n);
    if (D_.uses_alive) s.terminated = isTerminated();
    const int m = static_cast<int>(D_.objective_first.size());
    for (int j = 0; j < m; ++j) reward[j] = sum(D_.objective_first[j], D_.objective_count[j], s);
  }

  bool isTerminated() const override {
    for (const Rule& r : D_.rules) {
      double x = read(r.quantity);
      if (r.abs) x = std::abs(x);
      if (r.inclusive) {
        if (r.has_lo && !(x >= r.lo)) return true;
        if (r.has_hi && !(x <= r.hi)) return true;
      } else {
        if (r.has_lo && !(x > r.lo)) return true;
        if (r.has_hi && !(x < r.hi)) return true;
      }
    }
    return false;
  }

  bool envClipsAction() const override { return D_.clip_action; }
  bool resetNoise() const override { return D_.noise; }
  double resetNoiseHalfWidth(bool qvel, int i) const override { return qvel ? D_.noise_qvel[i] : D_.noise_qpos[i]; }
  const double* ctrlScale() const override { return D_.ctrl_scale.empty() ? nullptr : D_.ctrl_scale.data(); }

 private:
  struct Scratch {
    const double *a, *before, *after;
    double sq, sq_clamped;  // sums of squares of the action (clamped to the ctrlrange)
    bool terminated;
  };

  double read(const Quantity& q) const {
    switch (q.source) {
      case Source::kQpos: return d_->qpos[q.index];
      case Source::kXpos: return d_->xpos[q.index];
      case Source::kXipos: return d_->xipos[q.index];
      case Source::kCom: return declared::centreOfMass(m_, d_, q.index);
      case Source::kTilt: return std::acos(std::min(std::max(d_->xmat[9 * q.index + 8], -1.0), 1.0));
    }
    return 0.0;
  }

  // Left to right from the first term's value (not from 0.0, which would turn a lone -0.0 into +0.0).
  double sum(int first, int count, const Scratch& s) const {
    double r = term(D_.terms[first], s);
    for (int k = first + 1; k < first + count; ++k) {
      const Term& t = D_.terms[k];
      if (t.fma)
        r = std::fma(t.weight, quantity(t, s), r);
      else
        r += term(t, s);
    }
    return r;
  }

  // The quantity a term weighs (constant, alive: their value, already weighted).
  double quantity(const Term& t, const Scratch& s) const {
    switch (t.kind) {
      case TermKind::kConstant: return t.value;
      case TermKind::kAlive: return s.terminated ? 0.0 : t.value;
      case TermKind::kVelocity: return (s.after[t.tracked] - s.before[t.tracked]) / D_.dt;
      case TermKind::kDisplacement: return s.after[t.tracked] - s.before[t.tracked];
      case TermKind::kPosition: {
        const double x = read(t.quantity);
        return t.relative ? x - t.reference : x;
      }
      case TermKind::kControlCost: return t.clamped ? s.sq_clamped : s.sq;
      case TermKind::kSum: return sum(t.first, t.count, s);
    }
    return 0.0;
  }

  double term(const Term& t, const Scratch& s) const {
    double v = quantity(t, s);
    if (t.kind != TermKind::kConstant && t.kind != TermKind::kAlive) v = t.weight * v;
    if (t.per_dt) v = v / D_.dt;
    if (t.has_hi) v = std::min(t.hi, v);
    if (t.has_lo) v = std::max(t.lo, v);
    return v;
  }

  const Declaration& D_;
};

// ---------------------------------------------------------------- strict YAML reading

using Keys = std::initializer_list<const char*>;

std::string joined(Keys keys) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw std::invalid_argument(file_ + ": " + (key.empty() ? "" : key + ": ") + msg);
  }

  static std::string shown(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "nothing";
  }

  // A map whose keys are all in `known` (each once).
  void map(const YAML::Node& n, const std::string& key, Keys known) const {
    if (!n.IsMap()) fail(key, "expected a map, got " + shown(n));
    std::vector<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) fail(sub(key, k), "key appears twice");
      seen.push_back(k);
      bool ok = false;
      for (const char* c : known) ok = ok || k == c;
      if (!ok) fail(sub(key, k), "unknown key '" + k + "' (known: " + joined(known) + ")");
    }
  }

  static std::string sub(const std::string& key, const std::string& k) { return key.empty() ? k : key + "." + k; }
  static std::string at(const std::string& key, size_t i) { return key + "[" + std::to_string(i) + "]"; }

  void require(const YAML::Node& parent, const std::string& key, const char* k) const {
    if (!parent[k]) fail(sub(key, k), "missing (required)");
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Tag() != "?") fail(key, "expected a number, got " + shown(n));
    const std::string& t = n.Scalar();
    if (t == ".inf" || t == "+.inf" || t == ".Inf" || t == "+.Inf") return HUGE_VAL;
    if (t == "-.inf" || t == "-.Inf") return -HUGE_VAL;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || errno == ERANGE || std::isnan(v) ||
        t.find_first_of("xXnN") != std::string::npos)  // no hex floats, no nan/inf spellings of strtod
      fail(key, "expected a number, got " + shown(n));
    return v;
  }

  // A number [rad], or {deg: x} converted as problems.cpp does: x * kPi / 180.0.
  double angle(const YAML::Node& n, const std::string& key) const {
    if (n.IsMap()) {
      map(n, key, {"deg"});
      require(n, key, "deg");
      return number(n["deg"], sub(key, "deg")) * kPi / 180.0;
    }
    return number(n, key);
  }

  int integer(const YAML::Node& n, const std::string& key, long lo, long hi) const {
    if (!n.IsScalar() || n.Tag() != "?") fail(key, "expected an integer, got " + shown(n));
    const std::string& t = n.Scalar();
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || errno == ERANGE) fail(key, "expected an integer, got " + shown(n));
    if (v < lo || v > hi)
      fail(key, std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(v);
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar() && n.Tag() == "?") {
      const std::string& t = n.Scalar();
      if (t == "true" || t == "True") return true;
      if (t == "false" || t == "False") return false;
    }
    fail(key, "expected true or false, got " + shown(n));
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string, got " + shown(n));
    return n.Scalar();
  }

  bool isString(const YAML::Node& n, const char* s) const { return n.IsScalar() && n.Scalar() == s; }

  void list(const YAML::Node& n, const std::string& key, bool nonempty = true) const {
    if (!n.IsSequence()) fail(key, "expected a list, got " + shown(n));
    if (nonempty && n.size() == 0) fail(key, "empty list");
  }

  // One name or a list of names.
  std::vector<std::string> names(const YAML::Node& n, const std::string& key) const {
    std::vector<std::string> v;
    if (n.IsSequence()) {
      list(n, key);
      for (size_t i = 0; i < n.size(); ++i) v.push_back(string(n[i], at(key, i)));
    } else {
      v.push_back(string(n, key));
    }
    return v;
  }

  // A number for every entry, or a list of exactly `size` numbers.
  std::vector<double> perEntry(const YAML::Node& n, const std::string& key, int size, const char* what) const {
    if (n.IsSequence()) {
      if (static_cast<int>(n.size()) != size)
        fail(key, std::to_string(n.size()) + " values, the model has " + what + " = " + std::to_string(size));
      std::vector<double> v;
      for (size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], at(key, i)));
      return v;
    }
    return std::vector<double>(size, number(n, key));
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// ---------------------------------------------------------------- the compiler

const char* const kAxes[] = {"x", "y", "z"};

class Compiler {
 public:
  Compiler(const Reader& r, const mjModel* m, const mjData* d0) : R(r), m_(m), d0_(d0) {}

  int joint(const YAML::Node& n, const std::string& key) const {
    const std::string name = R.string(n, key);
    const int id = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
    if (id < 0) R.fail(key, "the model has no joint '" + name + "' (joints: " + listNames(mjOBJ_JOINT, m_->njnt) + ")");
    return id;
  }

  int body(const YAML::Node& n, const std::string& key) const {
    const std::string name = R.string(n, key);
    const int id = mj_name2id(m_, mjOBJ_BODY, name.c_str());
    if (id < 0) R.fail(key, "the model has no body '" + name + "' (bodies: " + listNames(mjOBJ_BODY, m_->nbody) + ")");
    return id;
  }

  int axis(const YAML::Node& parent, const std::string& key) const {
    const std::string k = Reader::sub(key, "axis");
    if (!parent["axis"]) R.fail(k, "missing (required: x, y or z)");
    const YAML::Node n = parent["axis"];
    for (int a = 0; a < 3; ++a)
      if (R.isString(n, kAxes[a])) return a;
    R.fail(k, "expected x, y or z, got " + Reader::shown(n));
  }

  // The qpos address of a joint with a single coordinate (slide or hinge).
  int scalarJointQpos(const YAML::Node& n, const std::string& key) const {
    const int j = joint(n, key);
    const int type = m_->jnt_type[j];
    if (type != mjJNT_SLIDE && type != mjJNT_HINGE)
      R.fail(key, "joint '" + n.Scalar() + "' is not a slide or hinge joint (use qpos: <index> for one coordinate)");
    return m_->jnt_qposadr[j];
  }

  // A scalar quantity: exactly one of joint, qpos, body (+axis), body_com (+axis), com (axis),
  // body_height, body_tilt. `allowed` says which of these the caller accepts.
  Quantity quantity(const YAML::Node& t, const std::string& key, Keys allowed) const {
    std::vector<std::string> found;
    for (const char* k : allowed)
      if (t[k]) found.push_back(k);
    if (found.size() != 1)
      R.fail(key,
             found.empty() ? "needs one of: " + joined(allowed) : "has both '" + found[0] + "' and '" + found[1] + "'");
    const std::string& k = found[0];
    const std::string kk = Reader::sub(key, k);
    Quantity q;
    if (k == "joint") {
      q = {Source::kQpos, scalarJointQpos(t[k], kk)};
    } else if (k == "qpos") {
      q = {Source::kQpos, R.integer(t[k], kk, 0, m_->nq - 1)};
    } else if (k == "body") {
      q = {Source::kXpos, 3 * body(t[k], kk) + axis(t, key)};
    } else if (k == "body_com") {
      q = {Source::kXipos, 3 * body(t[k], kk) + axis(t, key)};
    } else if (k == "body_height") {
      q = {Source::kXpos, 3 * body(t[k], kk) + 2};
    } else if (k == "body_tilt") {
      q = {Source::kTilt, body(t[k], kk)};
    } else if (k == "com") {
      const YAML::Node n = t[k];
      int a = -1;
      for (int i = 0; i < 3; ++i)
        if (R.isString(n, kAxes[i])) a = i;
      if (a < 0) R.fail(kk, "expected x, y or z, got " + Reader::shown(n));
      q = {Source::kCom, a};
    }
    return q;
  }

  // The value of a quantity in the model's initial configuration (qpos0, after mj_forward).
  double initial(const Quantity& q) const {
    switch (q.source) {
      case Source::kQpos: return m_->qpos0[q.index];
      case Source::kXpos: return d0_->xpos[q.index];
      case Source::kXipos: return d0_->xipos[q.index];
      case Source::kCom: return declared::centreOfMass(m_, d0_, q.index);
      case Source::kTilt: return std::acos(std::min(std::max(d0_->xmat[9 * q.index + 8], -1.0), 1.0));
    }
    return 0.0;
  }

  std::string listNames(mjtObj type, int n) const {
    std::string s;
    for (int i = 0; i < n; ++i) {
      const char* name = mj_id2name(m_, type, i);
      if (name && *name) s += (s.empty() ? "" : ", ") + std::string(name);
    }
    return s.empty() ? "none named" : s;
  }

  const Reader& R;
  const mjModel* m_;
  const mjData* d0_;
};

// mjData arrays an observation block may read: name, member, entries per row, what a row is.
enum class Rows : unsigned char { kNq, kNv, kNa, kNu, kNsensordata, kNbody };
struct Field {
  const char* name;
  mjtNum* mjData::*member;
  int width;
  Rows rows;
};
const Field kFields[] = {
    {"qpos", &mjData::qpos, 1, Rows::kNq},
    {"qvel", &mjData::qvel, 1, Rows::kNv},
    {"qacc", &mjData::qacc, 1, Rows::kNv},
    {"act", &mjData::act, 1, Rows::kNa},
    {"ctrl", &mjData::ctrl, 1, Rows::kNu},
    {"qfrc_actuator", &mjData::qfrc_actuator, 1, Rows::kNv},
    {"actuator_force", &mjData::actuator_force, 1, Rows::kNu},
    {"sensordata", &mjData::sensordata, 1, Rows::kNsensordata},
    {"xpos", &mjData::xpos, 3, Rows::kNbody},
    {"xquat", &mjData::xquat, 4, Rows::kNbody},
    {"xipos", &mjData::xipos, 3, Rows::kNbody},
    {"subtree_com", &mjData::subtree_com, 3, Rows::kNbody},
    {"cinert", &mjData::cinert, 10, Rows::kNbody},
    {"cvel", &mjData::cvel, 6, Rows::kNbody},
    {"cfrc_ext", &mjData::cfrc_ext, 6, Rows::kNbody},
    {"cfrc_int", &mjData::cfrc_int, 6, Rows::kNbody},
};

int rowCount(Rows r, const mjModel* m) {
  switch (r) {
    case Rows::kNq: return m->nq;
    case Rows::kNv: return m->nv;
    case Rows::kNa: return m->na;
    case Rows::kNu: return m->nu;
    case Rows::kNsensordata: return m->nsensordata;
    case Rows::kNbody: return m->nbody;
  }
  return 0;
}
const char* rowName(Rows r) {
  const char* const names[] = {"nq", "nv", "na", "nu", "nsensordata", "nbody"};
  return names[static_cast<int>(r)];
}

std::string fieldNames() {
  std::string s;
  for (const Field& f : kFields) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

void compileObservation(const YAML::Node& obs, const Compiler& C, Declaration& D, ProblemInfo& info) {
  const Reader& R = C.R;
  const mjModel* m = C.m_;
  const std::string key = "observation";
  R.list(obs, key);
  int dim = 0;
  for (size_t b = 0; b < obs.size(); ++b) {
    const std::string bk = Reader::at(key, b);
    const YAML::Node n = obs[b];
    R.map(n, bk, {"field", "from", "to", "joints", "bodies", "sensors", "clip"});
    R.require(n, bk, "field");
    const std::string fname = R.string(n["field"], Reader::sub(bk, "field"));
    const Field* f = nullptr;
    for (const Field& c : kFields)
      if (fname == c.name) f = &c;
    if (!f) R.fail(Reader::sub(bk, "field"), "unknown field '" + fname + "' (known: " + fieldNames() + ")");
    const int rows = rowCount(f->rows, m);
    // selection: rows [from, to), or named joints / bodies / sensors; default all rows
    std::vector<std::pair<int, int>> spans;  // entry offset, count
    const int selectors =
        (n["from"] || n["to"] ? 1 : 0) + (n["joints"] ? 1 : 0) + (n["bodies"] ? 1 : 0) + (n["sensors"] ? 1 : 0);
    if (selectors > 1) R.fail(bk, "choose one of from/to, joints, bodies, sensors");
    if (n["joints"]) {
      const std::string k = Reader::sub(bk, "joints");
      if (f->rows != Rows::kNq && f->rows != Rows::kNv)
        R.fail(k, "joints select entries of qpos or of the nv-sized arrays, not of " + fname);
      const YAML::Node jn = n["joints"];
      const size_t count = jn.IsSequence() ? jn.size() : 1;
      if (jn.IsSequence()) R.list(jn, k);
      for (size_t i = 0; i < count; ++i) {
        const int j = jn.IsSequence() ? C.joint(jn[i], Reader::at(k, i)) : C.joint(jn, k);
        const int type = m->jnt_type[j];
        const int nqj = type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1;
        const int nvj = type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1;
        if (f->member == &mjData::qpos)
          spans.emplace_back(m->jnt_qposadr[j], nqj);
        else
          spans.emplace_back(m->jnt_dofadr[j], nvj);
      }
    } else if (n["bodies"]) {
      const std::string k = Reader::sub(bk, "bodies");
      if (f->rows != Rows::kNbody) R.fail(k, "bodies select rows of the per-body arrays, not of " + fname);
      const YAML::Node bn = n["bodies"];
      const std::vector<std::string> bs = R.names(bn, k);
      for (size_t i = 0; i < bs.size(); ++i) {
        const int id = C.body(bn.IsSequence() ? bn[i] : bn, bn.IsSequence() ? Reader::at(k, i) : k);
        spans.emplace_back(f->width * id, f->width);
      }
    } else if (n["sensors"]) {
      const std::string k = Reader::sub(bk, "sensors");
      if (f->member != &mjData::sensordata) R.fail(k, "sensors select entries of sensordata, not of " + fname);
      const YAML::Node sn = n["sensors"];
      const std::vector<std::string> ss = R.names(sn, k);
      for (size_t i = 0; i < ss.size(); ++i) {
        const int id = mj_name2id(m, mjOBJ_SENSOR, ss[i].c_str());
        if (id < 0)
          R.fail(sn.IsSequence() ? Reader::at(k, i) : k,
                 "the model has no sensor '" + ss[i] + "' (sensors: " + C.listNames(mjOBJ_SENSOR, m->nsensor) + ")");
        spans.emplace_back(m->sensor_adr[id], m->sensor_dim[id]);
      }
    } else {
      const std::string size = fname + " has " + rowName(f->rows) + " = " + std::to_string(rows) + " rows";
      const int from = n["from"] ? R.integer(n["from"], Reader::sub(bk, "from"), 0, 1 << 30) : 0;
      const int to = n["to"] ? R.integer(n["to"], Reader::sub(bk, "to"), 0, 1 << 30) : rows;
      if (from >= rows) R.fail(Reader::sub(bk, "from"), std::to_string(from) + " is out of range: " + size);
      if (to > rows) R.fail(Reader::sub(bk, "to"), std::to_string(to) + " is out of range: " + size);
      if (to < from)
        R.fail(Reader::sub(bk, "to"), "to (" + std::to_string(to) + ") is below from (" + std::to_string(from) + ")");
      if (to == from)
        R.fail(bk, "selects no entries (" + fname + " has " + rowName(f->rows) + " = " + std::to_string(rows) + ")");
      spans.emplace_back(f->width * from, f->width * (to - from));
    }
    bool clip = false;
    double lo = 0.0, hi = 0.0;
    if (n["clip"]) {
      const std::string k = Reader::sub(bk, "clip");
      R.list(n["clip"], k);
      if (n["clip"].size() != 2) R.fail(k, "expected [low, high]");
      lo = R.number(n["clip"][0], Reader::at(k, 0));
      hi = R.number(n["clip"][1], Reader::at(k, 1));
      if (!(lo <= hi)) R.fail(k, "low is above high");
      clip = true;
    }
    // adjacent spans of one array with the same clipping become one run (one copy per step)
    for (const auto& s : spans) {
      const bool joins = !D.obs.empty() && D.obs.back().field == f->member &&
                         D.obs.back().offset + D.obs.back().count == s.first && D.obs.back().clip == clip &&
                         (!clip || (D.obs.back().lo == lo && D.obs.back().hi == hi));
      if (joins)
        D.obs.back().count += s.second;
      else
        D.obs.push_back(ObsRun{f->member, s.first, s.second, clip, lo, hi});
      dim += s.second;
    }
    if (fname != "qpos" && fname != "qvel" &&
        std::find(info.extra_obs_fields.begin(), info.extra_obs_fields.end(), fname) == info.extra_obs_fields.end())
      info.extra_obs_fields.push_back(fname);
  }
  info.obs_dim = dim;
}

void compileTerms(const YAML::Node& list, const std::string& key, const Compiler& C, Declaration& D, int& first,
                  int& count);

const Keys kTermKinds = {"constant", "alive", "velocity", "displacement", "position", "control_cost", "sum"};
const Keys kPositionSources = {"joint", "qpos", "body", "body_com", "com"};

// Fills D.terms[index] from the YAML term `t` (sums recurse, appending their terms at the end).
// `leading`: the term opens its list (its value starts the sum, so it cannot be fused into it).
void compileTerm(const YAML::Node& t, const std::string& key, const Compiler& C, Declaration& D, size_t index,
                 bool leading) {
  const Reader& R = C.R;
  if (!t.IsMap()) R.fail(key, "expected a map with 'term', got " + Reader::shown(t));
  R.require(t, key, "term");
  const std::string kind = R.string(t["term"], Reader::sub(key, "term"));
  Term x;
  if (kind == "constant" || kind == "alive") {
    R.map(t, key, {"term", "value", "weight", "clip"});
    R.require(t, key, "value");
    x.kind = kind == "constant" ? TermKind::kConstant : TermKind::kAlive;
    x.value = R.number(t["value"], Reader::sub(key, "value"));
    if (x.kind == TermKind::kAlive) D.uses_alive = true;
  } else if (kind == "velocity" || kind == "displacement" || kind == "position") {
    if (kind == "velocity")
      R.map(t, key, {"term", "joint", "qpos", "body", "body_com", "com", "axis", "weight", "fma", "clip"});
    else if (kind == "displacement")
      R.map(t, key,
            {"term", "joint", "qpos", "body", "body_com", "com", "axis", "divide_by_dt", "weight", "fma", "clip"});
    else
      R.map(t, key,
            {"term", "joint", "qpos", "body", "body_com", "com", "axis", "relative_to", "weight", "fma", "clip"});
    const Quantity q = C.quantity(t, key, kPositionSources);
    if (kind == "position") {
      x.kind = TermKind::kPosition;
      x.quantity = q;
      if (t["relative_to"]) {
        x.relative = true;
        x.reference = R.isString(t["relative_to"], "start")
                          ? C.initial(q)
                          : R.number(t["relative_to"], Reader::sub(key, "relative_to"));
      }
    } else {
      x.kind = kind == "velocity" ? TermKind::kVelocity : TermKind::kDisplacement;
      auto it = std::find(D.tracked.begin(), D.tracked.end(), q);
      if (it == D.tracked.end()) {
        if (static_cast<int>(D.tracked.size()) >= Env::kMaxTracked)
          R.fail(key, "more than " + std::to_string(Env::kMaxTracked) + " distinct positions differentiated");
        D.tracked.push_back(q);
        it = D.tracked.end() - 1;
      }
      x.tracked = static_cast<int>(it - D.tracked.begin());
      if (t["divide_by_dt"]) x.per_dt = R.boolean(t["divide_by_dt"], Reader::sub(key, "divide_by_dt"));
    }
  } else if (kind == "control_cost") {
    R.map(t, key, {"term", "clamp_to_ctrlrange", "weight", "fma", "clip"});
    x.kind = TermKind::kControlCost;
    if (t["clamp_to_ctrlrange"]) x.clamped = R.boolean(t["clamp_to_ctrlrange"], Reader::sub(key, "clamp_to_ctrlrange"));
    (x.clamped ? D.uses_clamped_sq : D.uses_sq) = true;
  } else if (kind == "sum") {
    R.map(t, key, {"term", "terms", "weight", "fma", "clip"});
    R.require(t, key, "terms");
    x.kind = TermKind::kSum;
  } else {
    R.fail(key, "unknown term '" + kind + "' (known: " + joined(kTermKinds) + ")");
  }
  if (t["weight"]) x.weight = R.number(t["weight"], Reader::sub(key, "weight"));
  // a constant's weight is applied once, here (one rounding, like a literal in C++)
  if (x.kind == TermKind::kConstant || x.kind == TermKind::kAlive) x.value = x.weight * x.value;
  if (t["clip"]) {
    const std::string k = Reader::sub(key, "clip");
    const YAML::Node c = t["clip"];
    R.list(c, k);
    if (c.size() != 2) R.fail(k, "expected [low, high] (null for no bound)");
    if (!c[0].IsNull()) {
      x.has_lo = true;
      x.lo = R.number(c[0], Reader::at(k, 0));
    }
    if (!c[1].IsNull()) {
      x.has_hi = true;
      x.hi = R.number(c[1], Reader::at(k, 1));
    }
    if (x.has_lo && x.has_hi && !(x.lo <= x.hi)) R.fail(k, "low is above high");
  }
  if (t["fma"] && R.boolean(t["fma"], Reader::sub(key, "fma"))) {
    const std::string k = Reader::sub(key, "fma");
    if (leading) R.fail(k, "the first term of a list starts the sum; there is nothing to fuse it into");
    if (x.has_lo || x.has_hi) R.fail(k, "a clipped term cannot be fused into the sum");
    if (x.per_dt) R.fail(k, "a displacement divided by dt cannot be fused into the sum");
    x.fma = true;
  }
  D.terms[index] = x;
  if (x.kind == TermKind::kSum) {
    int first = 0, count = 0;
    compileTerms(t["terms"], Reader::sub(key, "terms"), C, D, first, count);
    D.terms[index].first = first;
    D.terms[index].count = count;
  }
}

// Compiles a list of terms into consecutive slots of D.terms (their sums' terms follow later).
void compileTerms(const YAML::Node& list, const std::string& key, const Compiler& C, Declaration& D, int& first,
                  int& count) {
  C.R.list(list, key);
  first = static_cast<int>(D.terms.size());
  count = static_cast<int>(list.size());
  D.terms.resize(D.terms.size() + list.size());
  for (size_t i = 0; i < list.size(); ++i) compileTerm(list[i], Reader::at(key, i), C, D, first + i, i == 0);
}

const Keys kRuleSources = {"joint", "qpos", "body_height", "body_tilt"};

void compileTermination(const YAML::Node& n, const Compiler& C, Declaration& D) {
  const Reader& R = C.R;
  const std::string key = "termination";
  R.map(n, key, {"healthy", "non_finite"});
  if (n["non_finite"] && !R.boolean(n["non_finite"], "termination.non_finite"))
    R.fail("termination.non_finite", "a non-finite state always ends the episode (unstable); only true is accepted");
  if (!n["healthy"]) return;
  const std::string hk = "termination.healthy";
  R.list(n["healthy"], hk, false);
  for (size_t i = 0; i < n["healthy"].size(); ++i) {
    const YAML::Node r = n["healthy"][i];
    const std::string rk = Reader::at(hk, i);
    R.map(r, rk, {"joint", "qpos", "body_height", "body_tilt", "abs", "min", "max", "inclusive"});
    Rule x;
    if (r["abs"]) x.abs = R.boolean(r["abs"], Reader::sub(rk, "abs"));
    if (r["inclusive"]) x.inclusive = R.boolean(r["inclusive"], Reader::sub(rk, "inclusive"));
    if (r["min"]) {
      x.has_lo = true;
      x.lo = R.angle(r["min"], Reader::sub(rk, "min"));
    }
    if (r["max"]) {
      x.has_hi = true;
      x.hi = R.angle(r["max"], Reader::sub(rk, "max"));
    }
    if (!x.has_lo && !x.has_hi) R.fail(rk, "needs min, max or both");
    if (x.has_lo && x.has_hi && !(x.lo <= x.hi)) R.fail(rk, "min is above max");
    // a list of joints or bodies is one rule per entry, in the listed order
    std::vector<Quantity> qs;
    if (r["joint"] && r["joint"].IsSequence()) {
      if (r["qpos"] || r["body_height"] || r["body_tilt"]) R.fail(rk, "has more than one of: " + joined(kRuleSources));
      const std::string k = Reader::sub(rk, "joint");
      R.list(r["joint"], k);
      for (size_t j = 0; j < r["joint"].size(); ++j)
        qs.push_back({Source::kQpos, C.scalarJointQpos(r["joint"][j], Reader::at(k, j))});
    } else {
      qs.push_back(C.quantity(r, rk, kRuleSources));
    }
    for (const Quantity& q : qs) {
      x.quantity = q;
      D.rules.push_back(x);
    }
  }
}

std::vector<double> bounds(const YAML::Node& n, const std::string& key, const Reader& R, const mjModel* m, int side) {
  if (R.isString(n, "ctrlrange")) {
    std::vector<double> v(m->nu);
    for (int i = 0; i < m->nu; ++i) {
      if (!m->actuator_ctrllimited[i])
        R.fail(key, "actuator " + std::to_string(i) + " has no ctrlrange (ctrllimited is false)");
      v[i] = m->actuator_ctrlrange[2 * i + side];
    }
    return v;
  }
  return R.perEntry(n, key, m->nu, "nu");
}

void compileAction(const YAML::Node& n, const Reader& R, const mjModel* m, Declaration& D, ProblemInfo& info) {
  const std::string key = "action";
  R.map(n, key, {"dim", "low", "high", "clip", "scale"});
  if (n["dim"]) {
    const int dim = R.integer(n["dim"], "action.dim", 0, 1 << 20);
    if (dim != m->nu)
      R.fail("action.dim", std::to_string(dim) + " does not fit the model: nu = " + std::to_string(m->nu));
  }
  R.require(n, key, "low");
  R.require(n, key, "high");
  info.act_dim = m->nu;
  info.action_low = bounds(n["low"], "action.low", R, m, 0);
  info.action_high = bounds(n["high"], "action.high", R, m, 1);
  for (int i = 0; i < m->nu; ++i)
    if (!(info.action_low[i] <= info.action_high[i]))
      R.fail("action", "low[" + std::to_string(i) + "] is above high[" + std::to_string(i) + "]");
  if (n["clip"]) D.clip_action = R.boolean(n["clip"], "action.clip");
  if (n["scale"]) D.ctrl_scale = R.perEntry(n["scale"], "action.scale", m->nu, "nu");
}

std::shared_ptr<const mjModel> compileModel(const std::string& path, const Reader& R) {
  installMujocoHandlers();
  if (!std::ifstream(path).good()) R.fail("model", "model file not found: " + path);
  char err[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  } catch (const std::exception& e) {
    R.fail("model", "cannot compile " + path + ": " + e.what());
  }
  if (!m) R.fail("model", "cannot compile " + path + ": " + err);
  return std::shared_ptr<const mjModel>(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

// Throws when `m` (a model handed to the factory) is not shaped like the declaration's.
void checkSubstitute(const ProblemInfo& info, const Declaration& D, const mjModel* m) {
  auto bad = [&](const char* what, long got, long want) {
    if (got != want)
      throw std::invalid_argument(info.declared_in + ": model for " + info.name + " has " + what + " = " +
                                  std::to_string(got) + ", the declaration was compiled for " + std::to_string(want));
  };
  bad("nq", m->nq, info.nq);
  bad("nv", m->nv, info.nv);
  bad("nu", m->nu, info.nu);
  bad("nbody", m->nbody, info.nbody);
  bad("na", m->na, D.na);
  bad("nsensordata", m->nsensordata, D.nsensordata);
  if (m->opt.timestep * info.frame_skip != info.dt)
    throw std::invalid_argument(info.declared_in + ": model for " + info.name + " has another timestep (" +
                                std::to_string(m->opt.timestep) + " s)");
}

ProblemInfo compileFile(const YAML::Node& root, const Reader& R, const std::string& yaml_path,
                        const std::string& package);

}  // namespace

ProblemInfo loadDeclaredProblem(const std::string& yaml_path, const std::string& package) {
  const Reader R(yaml_path);
  if (!std::ifstream(yaml_path).good()) R.fail("", "cannot read the file");
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    R.fail("", std::string("not valid YAML: ") + e.what());
  }
  // const from here on: yaml-cpp's non-const operator[] may add the keys it is asked for
  const YAML::Node& root = loaded;
  try {
    return compileFile(root, R, yaml_path, package);
  } catch (const YAML::Exception& e) {
    R.fail("", std::string("malformed YAML: ") + e.what());
  }
}

namespace {

ProblemInfo compileFile(const YAML::Node& root, const Reader& R, const std::string& yaml_path,
                        const std::string& package) {
  namespace fs = std::filesystem;
  R.map(root, "",
        {"name", "description", "model", "timestep", "frame_skip", "horizon", "observation", "action", "objectives",
         "termination", "reset_noise"});
  for (const char* k : {"name", "model", "frame_skip", "horizon", "observation", "action", "objectives"})
    R.require(root, "", k);
  if (root["description"]) R.string(root["description"], "description");

  ProblemInfo info;
  info.name = R.string(root["name"], "name");
  info.model_file = R.string(root["model"], "model");
  info.package = package;
  info.kind = "yaml";
  info.declared_in = yaml_path;
  fs::path mp(info.model_file);
  if (mp.is_relative()) mp = fs::absolute(fs::path(yaml_path)).parent_path() / mp;
  info.model_path = mp.lexically_normal().string();

  auto decl = std::make_shared<Declaration>();
  Declaration& D = *decl;
  D.model = compileModel(info.model_path, R);
  const mjModel* m = D.model.get();
  info.nq = m->nq;
  info.nv = m->nv;
  info.nu = m->nu;
  info.nbody = m->nbody;
  D.na = m->na;
  D.nsensordata = m->nsensordata;

  info.frame_skip = R.integer(root["frame_skip"], "frame_skip", 1, 1000000);
  info.horizon = R.integer(root["horizon"], "horizon", 1, 1000000000);
  if (root["timestep"]) {
    const double ts = R.number(root["timestep"], "timestep");
    if (std::abs(m->opt.timestep - ts) > 1e-12 * ts)
      R.fail("timestep", std::to_string(ts) + " s does not fit the model: its timestep is " +
                             std::to_string(m->opt.timestep) + " s (" + info.model_path + ")");
  }
  info.dt = m->opt.timestep * info.frame_skip;
  D.dt = info.dt;

  // the initial configuration, for positions relative to the start
  mjData* d0 = mj_makeData(m);
  if (!d0) R.fail("model", "mj_makeData failed for " + info.model_path);
  std::unique_ptr<mjData, void (*)(mjData*)> d0_owner(d0, mj_deleteData);
  try {
    mj_resetData(m, d0);
    mj_forward(m, d0);
  } catch (const std::exception& e) {
    R.fail("model", std::string("forward pass at the initial configuration failed: ") + e.what());
  }
  const Compiler C(R, m, d0);

  compileObservation(root["observation"], C, D, info);
  compileAction(root["action"], R, m, D, info);

  const YAML::Node objs = root["objectives"];
  R.list(objs, "objectives");
  // the objectives' own terms take the first slots so that sums can append theirs behind them
  for (size_t j = 0; j < objs.size(); ++j) {
    const std::string ok = Reader::at("objectives", j);
    R.map(objs[j], ok, {"name", "terms"});
    R.require(objs[j], ok, "name");
    R.require(objs[j], ok, "terms");
    info.objective_names.push_back(R.string(objs[j]["name"], Reader::sub(ok, "name")));
    int first = 0, count = 0;
    compileTerms(objs[j]["terms"], Reader::sub(ok, "terms"), C, D, first, count);
    D.objective_first.push_back(first);
    D.objective_count.push_back(count);
  }
  info.obj_dim = static_cast<int>(objs.size());

  if (root["termination"]) compileTermination(root["termination"], C, D);

  D.noise_qpos.assign(m->nq, 0.0);
  D.noise_qvel.assign(m->nv, 0.0);
  if (root["reset_noise"]) {
    const YAML::Node n = root["reset_noise"];
    R.map(n, "reset_noise", {"qpos", "qvel"});
    if (n["qpos"]) D.noise_qpos = R.perEntry(n["qpos"], "reset_noise.qpos", m->nq, "nq");
    if (n["qvel"]) D.noise_qvel = R.perEntry(n["qvel"], "reset_noise.qvel", m->nv, "nv");
    for (double w : D.noise_qpos)
      if (!(w >= 0.0) || !std::isfinite(w)) R.fail("reset_noise.qpos", "half-widths must be finite and >= 0");
    for (double w : D.noise_qvel)
      if (!(w >= 0.0) || !std::isfinite(w)) R.fail("reset_noise.qvel", "half-widths must be finite and >= 0");
    D.noise = true;
  }
  D.ctrl_lo.assign(m->nu, -HUGE_VAL);
  D.ctrl_hi.assign(m->nu, HUGE_VAL);
  for (int i = 0; i < m->nu; ++i)
    if (m->actuator_ctrllimited[i]) {
      D.ctrl_lo[i] = m->actuator_ctrlrange[2 * i];
      D.ctrl_hi[i] = m->actuator_ctrlrange[2 * i + 1];
    }

  std::shared_ptr<const Declaration> compiled = decl;
  info.create = [compiled](const ProblemInfo& i, std::shared_ptr<const mjModel> model) -> std::unique_ptr<Env> {
    if (!model)
      model = compiled->model;
    else if (model != compiled->model)
      checkSubstitute(i, *compiled, model.get());
    return std::unique_ptr<Env>(new DeclaredEnv(i, std::move(model), compiled));
  };
  return info;
}

}  // namespace

}  // namespace pgmorl_sim
