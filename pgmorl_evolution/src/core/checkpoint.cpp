// Checkpoint file of an evolution run: binary, little-endian host layout, "PGMORLCK" + version,
// payload, FNV-1a 64 checksum of everything before it. Written atomically.
#include "pgmorl_evolution/checkpoint.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <istream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "pgmorl/atomic_file.h"

namespace pgmorl_evolution {
namespace {

constexpr char kMagic[8] = { 'P', 'G', 'M', 'O', 'R', 'L', 'C', 'K' };
// 2: the run's settings as loaded and its code version follow the identity; 1 (without them) still loads
constexpr uint32_t kVersion = 2;

uint64_t fnv1a(const char* data, std::size_t n) {
  uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

// The bytes [begin, end) of a file held in memory as a seekable input stream buffer whose reading
// starts at `from`, positions counted from `begin` (nothing is copied).
class InputBytes : public std::streambuf {
 public:
  InputBytes(const char* begin, const char* from, const char* end) : from_(from) {
    setg(const_cast<char*>(begin), const_cast<char*>(from), const_cast<char*>(end));
  }
  std::size_t consumed() const { return static_cast<std::size_t>(gptr() - from_); }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
    if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
    const off_type base = dir == std::ios_base::beg   ? 0
                          : dir == std::ios_base::cur ? gptr() - eback()
                                                      : egptr() - eback();
    const off_type to = base + off;
    if (to < 0 || to > egptr() - eback()) return pos_type(off_type(-1));
    setg(eback(), eback() + to, egptr());
    return pos_type(to);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }

 private:
  const char* from_;
};

class Writer {
 public:
  template <typename T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "pod");
    buf_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    buf_.append(s);
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    pod<uint64_t>(v.size());
    if (!v.empty()) buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void policy(const pgmorl::PolicyState& p) {
    std::ostringstream out;
    pgmorl::writePolicyState(out, p);
    buf_.append(out.str());
  }
  std::string& buf() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  // Reads data[0, n) of the file that starts at `base`.
  Reader(const std::string& path, const char* base, const char* data, std::size_t n)
      : path_(path), base_(base), p_(data), end_(data + n) {}
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument("loadCheckpoint: " + path_ + ": " + why);
  }
  template <typename T>
  T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  std::string str() {
    const uint64_t n = pod<uint64_t>();
    need(n);
    std::string s(p_, p_ + n);
    p_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> vec() {
    const uint64_t n = pod<uint64_t>();
    if (n > static_cast<uint64_t>(end_ - p_) / sizeof(T)) fail("truncated (array of " + std::to_string(n) + ")");
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
    return v;
  }
  uint64_t count(uint64_t max_items) {
    const uint64_t n = pod<uint64_t>();
    if (n > max_items) fail("implausible count " + std::to_string(n) + " (corrupt)");
    return n;
  }
  // One policy record (pgmorl::readPolicyState: read and validated; offsets in its messages
  // count from the file's start).
  pgmorl::PolicyState policy(const std::string& what) {
    InputBytes bytes(base_, p_, end_);
    std::istream in(&bytes);
    pgmorl::PolicyState s = pgmorl::readPolicyState(in, "loadCheckpoint: " + path_ + ": " + what);
    p_ += bytes.consumed();
    return s;
  }
  bool atEnd() const { return p_ == end_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  void need(uint64_t n) const {
    if (n > static_cast<uint64_t>(end_ - p_)) fail("truncated");
  }
  std::string path_;
  const char* base_;
  const char* p_;
  const char* end_;
};

void writeTask(Writer& w, const Task& t) {
  w.pod<int32_t>(t.index);
  w.pod<int64_t>(t.parent_policy);
  w.pod<int32_t>(t.parent_node);
  w.vec(t.weight);
  w.pod<int32_t>(t.iterations);
  w.vec(t.prediction);
}

Task readTask(Reader& r) {
  Task t;
  t.index = r.pod<int32_t>();
  t.parent_policy = r.pod<int64_t>();
  t.parent_node = r.pod<int32_t>();
  t.weight = r.vec<double>();
  t.iterations = r.pod<int32_t>();
  t.prediction = r.vec<double>();
  return t;
}

template <typename T>
std::string show(const T& v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string showVec(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + show(v[i]);
  return s + "]";
}

}  // namespace

RunIdentity RunIdentity::of(const EvolutionConfig& cfg, const std::string& problem, int steps_per_env, int num_envs,
                            int eval_episodes) {
  RunIdentity r;
  r.problem = problem;
  r.algorithm = algorithmName(cfg.algorithm);
  r.seed = cfg.seed;
  r.obj_dim = cfg.obj_dim;
  r.num_tasks = cfg.num_tasks;
  r.total_iters = cfg.schedule.total_iters;
  r.warmup_iters = cfg.schedule.warmup_iters;
  r.update_iter = cfg.schedule.update_iter;
  r.steps_per_env = steps_per_env;
  r.num_envs = num_envs;
  r.eval_episodes = eval_episodes;
  r.delta_weight = cfg.delta_weight;
  r.min_weight = cfg.min_weight;
  r.max_weight = cfg.max_weight;
  r.sparsity_alpha = cfg.sparsity_alpha;
  r.pbuffer_num = cfg.pbuffer_num;
  r.pbuffer_size = cfg.pbuffer_size;
  r.num_weight_candidates = cfg.num_weight_candidates;
  return r;
}

std::string RunIdentity::mismatch(const RunIdentity& o) const {
  auto diff = [](const char* name, const auto& a, const auto& b) {
    return std::string(name) + ": checkpoint " + show(a) + ", this run " + show(b);
  };
#define PGMORL_CK_FIELD(f) \
  if (!(f == o.f)) return diff(#f, f, o.f);
  PGMORL_CK_FIELD(problem)
  PGMORL_CK_FIELD(algorithm)
  PGMORL_CK_FIELD(seed)
  PGMORL_CK_FIELD(obj_dim)
  PGMORL_CK_FIELD(num_tasks)
  PGMORL_CK_FIELD(total_iters)
  PGMORL_CK_FIELD(warmup_iters)
  PGMORL_CK_FIELD(update_iter)
  PGMORL_CK_FIELD(steps_per_env)
  PGMORL_CK_FIELD(num_envs)
  PGMORL_CK_FIELD(eval_episodes)
  PGMORL_CK_FIELD(delta_weight)
  PGMORL_CK_FIELD(min_weight)
  PGMORL_CK_FIELD(max_weight)
  PGMORL_CK_FIELD(sparsity_alpha)
  PGMORL_CK_FIELD(pbuffer_num)
  PGMORL_CK_FIELD(pbuffer_size)
  PGMORL_CK_FIELD(num_weight_candidates)
#undef PGMORL_CK_FIELD
  return "";
}

void Checkpoint::captureVerification(const Evolution& evo) {
  archive.clear();
  for (const auto& e : evo.archive().entries()) archive.emplace_back(e.id, e.objectives);
  population = evo.population();
  next_tasks = evo.tasks();
  graph_size = evo.graph().size();
}

void saveCheckpoint(const Checkpoint& c, const std::string& path) {
  Writer w;
  w.buf().append(kMagic, sizeof(kMagic));
  w.pod(kVersion);
  const RunIdentity& id = c.identity;
  w.str(id.problem);
  w.str(id.algorithm);
  w.pod(id.seed);
  for (int v : { id.obj_dim, id.num_tasks, id.total_iters, id.warmup_iters, id.update_iter, id.steps_per_env,
                 id.num_envs, id.eval_episodes, id.pbuffer_num, id.pbuffer_size, id.num_weight_candidates })
    w.pod<int32_t>(v);
  for (double v : { id.delta_weight, id.min_weight, id.max_weight, id.sparsity_alpha }) w.pod(v);
  w.str(c.code_version);
  w.pod<uint64_t>(c.settings.size());
  for (const auto& kv : c.settings) {
    w.str(kv.first);
    w.str(kv.second);
  }
  w.vec(c.root_ids);
  w.pod<uint64_t>(c.root_objectives.size());
  for (const auto& f : c.root_objectives) w.vec(f);
  w.pod<uint64_t>(c.stages.size());
  for (const auto& stage : c.stages) {
    w.pod<uint64_t>(stage.size());
    for (const auto& task : stage) {
      w.pod<uint64_t>(task.size());
      for (const auto& s : task) {
        w.pod(s.policy_id);
        w.vec(s.objectives);
      }
    }
  }
  w.pod<uint64_t>(c.policies.size());
  for (const auto& p : c.policies) {
    w.pod(p.id);
    w.policy(p.state);
    w.vec(p.weight);
    w.pod(p.generation);
  }
  w.pod(c.next_id);
  w.pod(c.env_steps);
  w.pod(c.elapsed_seconds);
  w.pod<uint64_t>(c.archive.size());
  for (const auto& a : c.archive) {
    w.pod(a.first);
    w.vec(a.second);
  }
  w.pod<uint64_t>(c.population.size());
  for (const auto& m : c.population) {
    w.pod(m.policy_id);
    w.pod<int32_t>(m.node);
    w.vec(m.objectives);
  }
  w.pod<uint64_t>(c.next_tasks.size());
  for (const auto& t : c.next_tasks) writeTask(w, t);
  w.pod<int32_t>(c.graph_size);
  const uint64_t sum = fnv1a(w.buf().data(), w.buf().size());
  w.pod(sum);

  // written to <path>.tmp, fsync'ed and renamed: a kill or a full disk at any moment leaves the
  // previous checkpoint or the new one, complete
  try {
    pgmorl::writeFileAtomic(path, w.buf());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("saveCheckpoint: ") + e.what());
  }
}

Checkpoint loadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("loadCheckpoint: cannot open " + path);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader head(path, data.data(), data.data(), data.size());
  if (data.size() < sizeof(kMagic) + sizeof(uint32_t) + sizeof(uint64_t) ||
      std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0)
    head.fail("not an evolution checkpoint (bad magic or too short)");
  uint32_t version;
  std::memcpy(&version, data.data() + sizeof(kMagic), sizeof(version));
  if (version != kVersion && version != 1)
    head.fail("checkpoint version " + std::to_string(version) + ", expected " + std::to_string(kVersion) + " or 1");
  const std::size_t body = data.size() - sizeof(uint64_t);
  uint64_t stored;
  std::memcpy(&stored, data.data() + body, sizeof(stored));
  if (stored != fnv1a(data.data(), body)) head.fail("checksum mismatch (corrupt or truncated file)");

  Reader r(path, data.data(), data.data() + sizeof(kMagic) + sizeof(uint32_t),
           body - sizeof(kMagic) - sizeof(uint32_t));
  Checkpoint c;
  RunIdentity& id = c.identity;
  id.problem = r.str();
  id.algorithm = r.str();
  id.seed = r.pod<uint64_t>();
  for (int* v : { &id.obj_dim, &id.num_tasks, &id.total_iters, &id.warmup_iters, &id.update_iter, &id.steps_per_env,
                  &id.num_envs, &id.eval_episodes, &id.pbuffer_num, &id.pbuffer_size, &id.num_weight_candidates })
    *v = r.pod<int32_t>();
  for (double* v : { &id.delta_weight, &id.min_weight, &id.max_weight, &id.sparsity_alpha }) *v = r.pod<double>();
  const uint64_t max_items = r.left();  // every item takes at least one byte
  if (version >= 2) {
    c.code_version = r.str();
    c.settings.resize(r.count(max_items));
    for (auto& kv : c.settings) {
      kv.first = r.str();
      kv.second = r.str();
    }
  }
  c.root_ids = r.vec<int64_t>();
  c.root_objectives.resize(r.count(max_items));
  for (auto& f : c.root_objectives) f = r.vec<double>();
  c.stages.resize(r.count(max_items));
  for (auto& stage : c.stages) {
    stage.resize(r.count(max_items));
    for (auto& task : stage) {
      task.resize(r.count(max_items));
      for (auto& s : task) {
        s.policy_id = r.pod<int64_t>();
        s.objectives = r.vec<double>();
      }
    }
  }
  c.policies.resize(r.count(max_items));
  for (auto& p : c.policies) {
    p.id = r.pod<int64_t>();
    p.state = r.policy("policy " + std::to_string(p.id));
    p.weight = r.vec<double>();
    p.generation = r.pod<uint32_t>();
  }
  c.next_id = r.pod<int64_t>();
  c.env_steps = r.pod<uint64_t>();
  c.elapsed_seconds = r.pod<double>();
  c.archive.resize(r.count(max_items));
  for (auto& a : c.archive) {
    a.first = r.pod<int64_t>();
    a.second = r.vec<double>();
  }
  c.population.resize(r.count(max_items));
  for (auto& m : c.population) {
    m.policy_id = r.pod<int64_t>();
    m.node = r.pod<int32_t>();
    m.objectives = r.vec<double>();
  }
  c.next_tasks.resize(r.count(max_items));
  for (auto& t : c.next_tasks) t = readTask(r);
  c.graph_size = r.pod<int32_t>();
  if (!r.atEnd()) r.fail(std::to_string(r.left()) + " unexpected trailing bytes");
  return c;
}

std::vector<Task> replayCheckpoint(const Checkpoint& c, Evolution& evo) {
  // The replay re-runs the selection, so it reproduces the run only under the selection settings and the
  // prediction-fit arithmetic that wrote the checkpoint; the hint names the usual cause of a difference.
  auto fail = [](const std::string& why) {
    throw std::invalid_argument("replayCheckpoint: " + why +
                                " (a checkpoint resumes only with the selection settings and pgmorl version that "
                                "wrote it)");
  };
  std::vector<Task> tasks = evo.start(c.root_ids, c.root_objectives);
  for (std::size_t s = 0; s < c.stages.size(); ++s) {
    if (tasks.empty()) fail("the checkpoint has " + std::to_string(c.stages.size()) + " stages but the run ends after " +
                            std::to_string(s));
    tasks = evo.finishStage(c.stages[s]);
  }
  const auto& entries = evo.archive().entries();
  if (entries.size() != c.archive.size())
    fail("replayed archive has " + std::to_string(entries.size()) + " points, the checkpoint " +
         std::to_string(c.archive.size()));
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i].id != c.archive[i].first || entries[i].objectives != c.archive[i].second)
      fail("archive point " + std::to_string(i) + " differs: replayed id " + std::to_string(entries[i].id) + " " +
           showVec(entries[i].objectives) + ", checkpoint id " + std::to_string(c.archive[i].first) + " " +
           showVec(c.archive[i].second));
  const auto& pop = evo.population();
  if (pop.size() != c.population.size())
    fail("replayed population has " + std::to_string(pop.size()) + " members, the checkpoint " +
         std::to_string(c.population.size()));
  for (std::size_t i = 0; i < pop.size(); ++i)
    if (pop[i].policy_id != c.population[i].policy_id || pop[i].node != c.population[i].node ||
        pop[i].objectives != c.population[i].objectives)
      fail("population member " + std::to_string(i) + " differs");
  if (evo.graph().size() != c.graph_size)
    fail("replayed graph has " + std::to_string(evo.graph().size()) + " nodes, the checkpoint " +
         std::to_string(c.graph_size));
  if (tasks.size() != c.next_tasks.size())
    fail("replay gives " + std::to_string(tasks.size()) + " next tasks, the checkpoint " +
         std::to_string(c.next_tasks.size()));
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].parent_policy != c.next_tasks[i].parent_policy || tasks[i].weight != c.next_tasks[i].weight ||
        tasks[i].iterations != c.next_tasks[i].iterations || tasks[i].parent_node != c.next_tasks[i].parent_node)
      fail("next task " + std::to_string(i) + " differs: replayed parent " + std::to_string(tasks[i].parent_policy) +
           " weight " + showVec(tasks[i].weight) + ", checkpoint parent " +
           std::to_string(c.next_tasks[i].parent_policy) + " weight " + showVec(c.next_tasks[i].weight));
  return tasks;
}

}  // namespace pgmorl_evolution
