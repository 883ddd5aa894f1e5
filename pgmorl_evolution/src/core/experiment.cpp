// Experiment plans, run-folder state and result metrics (experiment.h).
#include "pgmorl_evolution/experiment.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "pgmorl/atomic_file.h"
#include "pgmorl/front_io.h"
#include "pgmorl/hypervolume.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/provenance.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_sim/problem_catalog.h"

namespace fs = std::filesystem;

namespace pgmorl_evolution {

std::vector<int> descendantProcesses(int root) {
  // parent of every process: /proc/<pid>/stat is "pid (comm) state ppid ...", comm may hold spaces
  // and parentheses, so the fields are read after the last ')'
  std::map<int, std::vector<int>> children;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    int ppid = 0;
    if (rest >> state >> ppid) children[ppid].push_back(std::stoi(name));
  }
  // depth first from root; `seen` guards against a pid reused while /proc was read
  std::vector<int> out, pending = {root};
  std::set<int> seen = {root};
  while (!pending.empty()) {
    const int p = pending.back();
    pending.pop_back();
    for (int c : children[p])
      if (seen.insert(c).second) {
        out.push_back(c);
        pending.push_back(c);
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool applyNice(int pid, int nice) {
  bool any = setpriority(PRIO_PROCESS, static_cast<id_t>(pid), nice) == 0;
  const std::string group = "/proc/" + std::to_string(pid) + "/autogroup";
  std::ifstream current(group);
  std::string line;
  if (std::getline(current, line)) {
    // "/autogroup-123 nice 0": write only when it differs, so an unchanged group costs a read
    const auto at = line.rfind("nice ");
    if (at == std::string::npos || std::atoi(line.c_str() + at + 5) != nice) {
      std::ofstream w(group);
      w << nice;
      w.flush();
      any = any || static_cast<bool>(w);
    }
  }
  return any;
}

std::string launchName(const std::string& registry_name) { return pgmorl_sim::fileName(registry_name); }

std::string registryName(const std::string& name) {
  std::string known;
  for (const pgmorl_sim::ProblemDescription& p : pgmorl_sim::catalog().all()) {
    if (name == p.name || name == launchName(p.name)) return p.name;
    known += (known.empty() ? "" : ", ") + launchName(p.name);
  }
  throw PlanError("unknown problem '" + name + "' (known: " + known + ")");
}

std::string PlannedRun::tag() const {
  return problem + "/" + algorithm + "/seed " + std::to_string(seed) + " (" + profile + ")";
}

namespace {

std::string expandHome(const std::string& p) {
  if (p == "~" || p.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    if (!home) throw PlanError("'" + p + "' needs HOME, which is not set");
    return std::string(home) + p.substr(1);
  }
  return p;
}

std::string where(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? file + ":" + std::to_string(m.line + 1) : file;
}

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& file,
               const std::string& what) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw PlanError(where(file, kv.first) + ": unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
    }
  }
}

std::vector<std::string> stringList(const YAML::Node& n, const std::string& file, const std::string& key) {
  std::vector<std::string> out;
  if (n.IsScalar()) {
    out.push_back(n.as<std::string>());
  } else if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsScalar()) throw PlanError(where(file, e) + ": '" + key + "' must list names");
      out.push_back(e.as<std::string>());
    }
  } else {
    throw PlanError(where(file, n) + ": '" + key + "' must be a name or a list of names");
  }
  if (out.empty()) throw PlanError(where(file, n) + ": '" + key + "' is empty");
  return out;
}

uint64_t parseSeed(const std::string& s, const std::string& at) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(c); })) {
    throw PlanError(at + ": seed '" + s + "' is not an integer in 0..999999999");
  }
  return std::stoull(s);
}

std::vector<uint64_t> seedList(const YAML::Node& n, const std::string& file) {
  std::vector<uint64_t> out;
  auto add = [&](const std::string& s, const YAML::Node& at) {
    const auto dash = s.find('-');
    if (dash != std::string::npos && dash > 0) {  // a range "a-b"
      const uint64_t a = parseSeed(s.substr(0, dash), where(file, at)), b = parseSeed(s.substr(dash + 1), where(file, at));
      if (b < a || b - a > 1000) throw PlanError(where(file, at) + ": seed range '" + s + "' is empty or too long");
      for (uint64_t v = a; v <= b; ++v) out.push_back(v);
    } else {
      out.push_back(parseSeed(s, where(file, at)));
    }
  };
  if (n.IsScalar()) {
    add(n.as<std::string>(), n);
  } else if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsScalar()) throw PlanError(where(file, e) + ": 'seeds' must list integers");
      add(e.as<std::string>(), e);
    }
  } else {
    throw PlanError(where(file, n) + ": 'seeds' must be an integer, a range \"a-b\" or a list");
  }
  if (out.empty()) throw PlanError(where(file, n) + ": 'seeds' is empty");
  return out;
}

std::string checkedProfile(const std::string& p, const std::string& at) {
  if (p != "paper" && p != "quick") throw PlanError(at + ": profile '" + p + "' is unknown (paper | quick)");
  return p;
}

}  // namespace

Plan parsePlan(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw PlanError(file + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw PlanError(file + ": a plan is a YAML map with output_root and runs");
  checkKeys(root, {"output_root", "profile", "results", "nice", "time_limit", "runs"}, file, "the plan");
  Plan plan;
  plan.file = file;
  try {
    if (!root["output_root"] || !root["output_root"].IsScalar() || root["output_root"].as<std::string>().empty()) {
      throw PlanError(file + ": 'output_root' (the folder for the run folders) is required");
    }
    plan.output_root = expandHome(root["output_root"].as<std::string>());
    std::string profile = "paper";
    if (root["profile"]) profile = checkedProfile(root["profile"].as<std::string>(), where(file, root["profile"]));
    plan.results_csv = plan.output_root + "/results.csv";
    if (root["results"]) {
      const std::string r = expandHome(root["results"].as<std::string>());
      if (r.empty()) throw PlanError(where(file, root["results"]) + ": 'results' is empty");
      plan.results_csv = r.front() == '/' ? r : plan.output_root + "/" + r;
    }
    if (root["nice"]) {
      plan.nice = root["nice"].as<int>();
      if (plan.nice < 0 || plan.nice > 19) throw PlanError(where(file, root["nice"]) + ": 'nice' must be in 0..19");
    }
    double time_limit = 0;
    if (root["time_limit"]) time_limit = parseDuration(root["time_limit"].as<std::string>(), where(file, root["time_limit"]));
    const YAML::Node runs = root["runs"];
    if (!runs || !runs.IsSequence() || runs.size() == 0) {
      throw PlanError(file + ": 'runs' must be a non-empty list of entries");
    }
    std::set<std::string> seen;
    for (const auto& e : runs) {
      if (!e.IsMap()) throw PlanError(where(file, e) + ": a run entry is a map with 'problems'");
      checkKeys(e, {"problems", "algorithms", "seeds", "profile", "launch_args", "time_limit"}, file, "a run entry");
      const double entry_limit =
          e["time_limit"] ? parseDuration(e["time_limit"].as<std::string>(), where(file, e["time_limit"])) : time_limit;
      if (!e["problems"]) throw PlanError(where(file, e) + ": a run entry needs 'problems'");
      const auto problems = stringList(e["problems"], file, "problems");
      const auto algorithms =
          e["algorithms"] ? stringList(e["algorithms"], file, "algorithms") : std::vector<std::string>{"pgmorl"};
      const auto seeds = e["seeds"] ? seedList(e["seeds"], file) : std::vector<uint64_t>{0};
      const std::string prof =
          e["profile"] ? checkedProfile(e["profile"].as<std::string>(), where(file, e["profile"])) : profile;
      std::vector<std::pair<std::string, std::string>> args;
      if (e["launch_args"]) {
        if (!e["launch_args"].IsMap()) throw PlanError(where(file, e["launch_args"]) + ": 'launch_args' must be a map");
        static const std::set<std::string> reserved = {"profile", "algorithm", "seed", "output_dir", "resume"};
        for (const auto& kv : e["launch_args"]) {
          const std::string k = kv.first.as<std::string>();
          if (reserved.count(k)) {
            throw PlanError(where(file, kv.first) + ": launch argument '" + k + "' is set by the plan itself");
          }
          if (!kv.second.IsScalar()) throw PlanError(where(file, kv.second) + ": launch argument '" + k + "' must be a value");
          args.emplace_back(k, kv.second.as<std::string>());
        }
      }
      for (const auto& p : problems) {
        std::string reg;
        try {
          reg = registryName(p);
        } catch (const PlanError& err) {
          throw PlanError(where(file, e["problems"]) + ": " + err.what());
        }
        const int m = pgmorl_sim::describe(reg).obj_dim;
        for (const auto& a : algorithms) {
          // meta: the META baseline (meta_node), not one of Evolution's algorithms
          const bool meta = a == "meta";
          Algorithm alg = Algorithm::kPgmorl;
          try {
            if (!meta) alg = parseAlgorithm(a);
          } catch (const std::exception&) {
            throw PlanError(where(file, e["algorithms"]) + ": unknown algorithm '" + a + "' (" +
                            algorithmNames(" | ") + " | meta)");
          }
          if (!meta && alg == Algorithm::kPfa && m != 2) {
            throw PlanError(where(file, e["algorithms"]) + ": pfa needs 2 objectives, " + launchName(reg) + " has " +
                            std::to_string(m));
          }
          for (uint64_t s : seeds) {
            PlannedRun r;
            r.problem = launchName(reg);
            r.algorithm = meta ? "meta" : algorithmName(alg);
            r.seed = s;
            r.profile = prof;
            r.dir = plan.output_root + "/" + r.problem + "_" + prof + "/" + r.algorithm + "/" + std::to_string(s);
            r.launch_args = args;
            r.time_limit_s = entry_limit;
            if (!seen.insert(r.dir).second) throw PlanError(where(file, e) + ": duplicate run " + r.tag());
            plan.runs.push_back(std::move(r));
          }
        }
      }
    }
  } catch (const YAML::Exception& ex) {
    throw PlanError(file + ": " + ex.what());
  }
  return plan;
}

Plan loadPlan(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw PlanError(path + ": cannot read the plan");
  std::stringstream ss;
  ss << f.rdbuf();
  return parsePlan(ss.str(), path);
}

double parseDuration(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = used ? text.substr(used) : "";
  const double scale = unit.empty() || unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : 0;
  if (!used || scale == 0 || !(v > 0) || !std::isfinite(v))
    throw PlanError(where + ": 'time_limit' must be a positive duration: seconds, or a number with s, m or h "
                    "(e.g. 5400, 90m, 2h); got '" + text + "'");
  return v * scale;
}

ExperimentLock::ExperimentLock(const std::string& output_root) {
  const std::string path = output_root + "/.pgmorl_experiment.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw PlanError("cannot open the runner's lock " + path + ": " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = pread(fd_, buf, sizeof buf - 1, 0);
    std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "unknown";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw PlanError("another pgmorl_experiment (pid " + pid + ") is running on " + output_root +
                    "; one runner per output root (its runs and results.csv would collide)");
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // the lock holds without the pid; only the message of a refused second runner loses it
  }
}

ExperimentLock::~ExperimentLock() {
  if (fd_ >= 0) ::close(fd_);
}

void checkWritable(const Plan& plan) {
  for (const std::string& dir : {plan.output_root, fs::path(plan.results_csv).parent_path().string()}) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw PlanError(plan.file + ": cannot create folder " + dir + ": " + ec.message());
    const std::string probe = dir + "/.pgmorl_write_probe";
    {
      std::ofstream f(probe);
      if (!(f << "x")) throw PlanError(plan.file + ": folder " + dir + " is not writable");
    }
    fs::remove(probe, ec);
  }
}

RunState runState(const std::string& dir) {
  if (fs::exists(dir + "/run_summary.txt")) return RunState::kFinished;
  if (fs::exists(dir + "/checkpoint.bin")) return RunState::kResumable;
  if (fs::exists(dir + "/meta_checkpoint/state.txt")) return RunState::kResumable;  // a META run
  return RunState::kNew;
}

const char* runStateName(RunState s) {
  switch (s) {
    case RunState::kNew: return "new";
    case RunState::kResumable: return "resumable";
    case RunState::kFinished: return "finished";
  }
  return "?";
}

std::map<std::string, std::string> readRunSummary(const std::string& dir) {
  const std::string path = dir + "/run_summary.txt";
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": missing (the run has not finished)");
  std::map<std::string, std::string> out;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    const auto sp = line.find(' ');
    if (sp == std::string::npos || sp == 0) throw std::runtime_error(path + " line " + std::to_string(n) + ": not 'key value'");
    out[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return out;
}

pgmorl::Front readManifestFront(const std::string& dir) {
  const std::string path = dir + "/policies/manifest.csv";
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": missing");
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty");
  std::vector<int> obj_cols;
  {
    std::stringstream ss(line);
    std::string col;
    for (int i = 0; std::getline(ss, col, ','); ++i) {
      if (col.rfind("obj_", 0) == 0) obj_cols.push_back(i);
    }
  }
  if (obj_cols.empty()) throw std::runtime_error(path + ": no obj_* columns in the header");
  pgmorl::Front front;
  int n = 1;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    pgmorl::Objectives p;
    for (int col : obj_cols) {
      if (col >= static_cast<int>(cells.size())) throw std::runtime_error(path + " line " + std::to_string(n) + ": too few columns");
      char* end = nullptr;
      const double v = std::strtod(cells[col].c_str(), &end);
      if (end == cells[col].c_str() || *end != '\0' || !std::isfinite(v)) {
        throw std::runtime_error(path + " line " + std::to_string(n) + ": '" + cells[col] + "' is not a number");
      }
      p.push_back(v);
    }
    front.push_back(std::move(p));
  }
  return front;
}

double expectedUtility(const pgmorl::Front& front, int samples, uint64_t seed) {
  if (front.empty() || samples <= 0) return 0.0;
  const std::size_t m = front.front().size();
  std::mt19937_64 gen(seed);
  std::exponential_distribution<double> ex(1.0);  // normalised exponentials: flat Dirichlet
  std::vector<double> w(m);
  double total = 0.0;
  for (int s = 0; s < samples; ++s) {
    double sum = 0.0;
    for (auto& v : w) sum += (v = ex(gen));
    for (auto& v : w) v /= sum;
    double best = -INFINITY;
    for (const auto& p : front) {
      double u = 0.0;
      for (std::size_t k = 0; k < m; ++k) u += w[k] * p[k];
      best = std::max(best, u);
    }
    total += best;
  }
  return total / samples;
}

std::size_t cardinality(const pgmorl::Front& front) {
  pgmorl::Front nd = pgmorl::nonDominated(front);
  std::sort(nd.begin(), nd.end());
  return static_cast<std::size_t>(std::unique(nd.begin(), nd.end()) - nd.begin());
}

std::string resultHeader() {
  return "problem,algorithm,seed,profile,env_steps,wall_seconds,archive_size,hypervolume,sparsity,expected_utility,"
         "cardinality,failed_tasks,code_version";
}

std::string resultLine(const ResultRow& r) {
  std::ostringstream os;
  os.precision(10);
  os << r.problem << ',' << r.algorithm << ',' << r.seed << ',' << r.profile << ',' << r.env_steps << ','
     << r.wall_seconds << ',' << r.archive_size << ',' << r.hypervolume << ',' << r.sparsity << ','
     << r.expected_utility << ',' << r.cardinality << ',' << r.failed_tasks << ',' << r.code_version;
  return os.str();
}

ResultRow summarizeRun(const PlannedRun& run) {
  const auto kv = readRunSummary(run.dir);
  auto get = [&](const std::string& k) {
    const auto it = kv.find(k);
    if (it == kv.end()) throw std::runtime_error(run.dir + "/run_summary.txt: no '" + k + "'");
    return it->second;
  };
  ResultRow r;
  r.problem = run.problem;
  r.algorithm = run.algorithm;
  r.seed = run.seed;
  r.profile = run.profile;
  r.env_steps = std::stoull(get("env_steps"));
  r.wall_seconds = std::stod(get("wall_seconds"));
  r.failed_tasks = kv.count("failed_tasks") ? std::stoi(kv.at("failed_tasks")) : 0;
  const pgmorl::Front front = readManifestFront(run.dir);
  r.archive_size = front.size();
  r.hypervolume = pgmorl::hypervolume(front);
  r.sparsity = pgmorl::sparsity(front);
  r.expected_utility = expectedUtility(front);
  r.cardinality = cardinality(front);
  const auto prov = readProvenance(run.dir);
  if (prov.count("code_version") && !prov.at("code_version").empty()) {
    r.code_version = prov.at("code_version");
    if (prov.count("resumed_by")) {
      std::istringstream others(prov.at("resumed_by"));
      for (std::string v; others >> v;) r.code_version += "+" + v;
    }
  }
  return r;
}

bool appendResult(const std::string& csv, const ResultRow& r) {
  const std::string header = resultHeader();
  const std::string old_header = header.substr(0, header.rfind(','));  // before code_version
  const std::string key = r.problem + "," + r.algorithm + "," + std::to_string(r.seed) + "," + r.profile + ",";
  const std::string line = resultLine(r);
  std::vector<std::string> rows;
  std::string before;
  bool same = false;
  {
    std::ifstream f(csv);
    if (f) {
      std::ostringstream all;
      all << f.rdbuf();
      before = all.str();
    }
    std::istringstream in(before);
    std::string first;
    if (std::getline(in, first) && !first.empty()) {
      const bool old = first == old_header;
      if (!old && first != header)
        throw std::runtime_error(csv + ": not a results table of this version (header '" + first + "'); nothing written");
      int mine = 0;
      for (std::string row; std::getline(in, row);) {
        if (row.empty()) continue;
        if (old) row += ",unknown";
        if (row.rfind(key, 0) == 0) {
          ++mine;
          same = same || row == line;
          continue;  // the run's row goes last, once
        }
        rows.push_back(row);
      }
      same = same && mine == 1 && !old;
    }
  }
  if (same) return false;
  rows.push_back(line);
  std::string text = header + "\n";
  for (const auto& row : rows) text += row + "\n";
  if (text == before) return false;
  // written whole under a temporary name and renamed: a full disk or a kill leaves the earlier table
  pgmorl::writeFileAtomic(csv, text);
  return true;
}

std::vector<CurvePoint> learningCurve(const std::string& dir, uint64_t env_steps_per_iteration) {
  std::vector<CurvePoint> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty() || name.size() > 9 ||
        !std::all_of(name.begin(), name.end(), [](char c) { return std::isdigit(c); })) {
      continue;
    }
    const fs::path objs = entry.path() / "ep" / "objs.txt";
    if (!fs::exists(objs)) continue;
    std::ifstream f(objs);
    const pgmorl::Front front = pgmorl::parseFront(f, objs.string());
    CurvePoint c;
    c.iterations = std::stoi(name);
    c.env_steps = static_cast<uint64_t>(c.iterations) * env_steps_per_iteration;
    c.points = front.size();
    c.hypervolume = pgmorl::hypervolume(front);
    c.sparsity = pgmorl::sparsity(front);
    out.push_back(c);
  }
  if (ec) throw std::runtime_error(dir + ": " + ec.message());
  std::sort(out.begin(), out.end(), [](const CurvePoint& a, const CurvePoint& b) { return a.iterations < b.iterations; });
  return out;
}

void writeLearningCurve(const std::string& dir, const std::vector<CurvePoint>& curve) {
  pgmorl::AtomicFile f(dir + "/curve.csv");  // written whole: complete or absent
  f.precision(10);
  f << "stage,iterations,env_steps,points,hypervolume,sparsity\n";
  for (std::size_t i = 0; i < curve.size(); ++i) {
    f << i << ',' << curve[i].iterations << ',' << curve[i].env_steps << ',' << curve[i].points << ','
      << curve[i].hypervolume << ',' << curve[i].sparsity << '\n';
  }
  f.commit();
}

}  // namespace pgmorl_evolution
