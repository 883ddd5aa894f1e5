// Run configuration files (config.h).
#include "pgmorl_evolution/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "pgmorl/limits.h"
#include "pgmorl/settings.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_sim/problem_catalog.h"

namespace pgmorl_evolution {

// ---------------- ConfigValue ----------------

const ConfigValue* ConfigValue::find(const std::string& key) const {
  for (const auto& kv : map)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

std::string ConfigValue::typeName() const {
  switch (type) {
    case Type::kNull: return "empty";
    case Type::kBool: return "a boolean";
    case Type::kInt: return "an integer";
    case Type::kDouble: return "a number";
    case Type::kString: return "a string";
    case Type::kMap: return "a map";
    case Type::kList: return "a list";
  }
  return "?";
}

std::string ConfigValue::shown() const {
  std::string out;
  switch (type) {
    case Type::kNull: out = "(empty)"; break;
    case Type::kBool: out = b ? "true" : "false"; break;
    case Type::kInt: out = std::to_string(i); break;
    case Type::kDouble: {
      std::ostringstream os;
      os << d;
      out = os.str();
      break;
    }
    case Type::kString: out = "'" + s + "'"; break;
    case Type::kMap: out = "{...}"; break;
    case Type::kList: out = "[...]"; break;
  }
  return out.size() > 80 ? out.substr(0, 80) + "..." : out;
}

namespace {

// YAML 1.1 plain scalars as PyYAML (rosparam) resolves them: a number needs a dot to be a float
// and its exponent needs a sign (1.0e6 is a string), yes/no/on/off are booleans.
ConfigValue scalar(const std::string& text, bool plain, int line) {
  static const std::regex kNull("^(~|null|Null|NULL|)$");
  static const std::regex kTrue("^(yes|Yes|YES|true|True|TRUE|on|On|ON)$");
  static const std::regex kFalse("^(no|No|NO|false|False|FALSE|off|Off|OFF)$");
  static const std::regex kInt("^[-+]?(0|[1-9][0-9_]*)$");
  static const std::regex kFloat("^([-+]?[0-9][0-9_]*\\.[0-9_]*([eE][-+][0-9]+)?|\\.[0-9_]+([eE][-+][0-9]+)?)$");
  static const std::regex kInf("^[-+]?\\.(inf|Inf|INF)$");
  static const std::regex kNan("^\\.(nan|NaN|NAN)$");
  ConfigValue v;
  v.line = line;
  v.s = text;
  auto noUnderscore = [](std::string t) {
    t.erase(std::remove(t.begin(), t.end(), '_'), t.end());
    return t;
  };
  if (!plain) {
    v.type = ConfigValue::Type::kString;
  } else if (std::regex_match(text, kNull)) {
    v.type = ConfigValue::Type::kNull;
  } else if (std::regex_match(text, kTrue) || std::regex_match(text, kFalse)) {
    v.type = ConfigValue::Type::kBool;
    v.b = std::regex_match(text, kTrue);
  } else if (std::regex_match(text, kInt)) {
    try {
      v.i = std::stoll(noUnderscore(text));
      v.type = ConfigValue::Type::kInt;
    } catch (const std::exception&) {
      v.type = ConfigValue::Type::kString;  // out of range: no use as a count
    }
  } else if (std::regex_match(text, kFloat)) {
    v.type = ConfigValue::Type::kDouble;
    v.d = std::stod(noUnderscore(text));
  } else if (std::regex_match(text, kInf)) {
    v.type = ConfigValue::Type::kDouble;
    v.d = text[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  } else if (std::regex_match(text, kNan)) {
    v.type = ConfigValue::Type::kDouble;
    v.d = std::nan("");
  } else {
    v.type = ConfigValue::Type::kString;
  }
  return v;
}

ConfigValue convert(const YAML::Node& n, const std::string& source) {
  const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
  ConfigValue v;
  v.line = line;
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      v.type = ConfigValue::Type::kNull;
      return v;
    case YAML::NodeType::Scalar:
      return scalar(n.Scalar(), n.Tag() == "?", line);
    case YAML::NodeType::Sequence:
      v.type = ConfigValue::Type::kList;
      for (const auto& e : n) v.list.push_back(convert(e, source));
      return v;
    case YAML::NodeType::Map:
      v.type = ConfigValue::Type::kMap;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar())
          throw ConfigError(source + ":" + std::to_string(line) + ": a key that is not a name");
        const std::string key = kv.first.Scalar();
        for (const auto& prev : v.map)
          if (prev.first == key)
            throw ConfigError(source + ":" + std::to_string(kv.first.Mark().line + 1) + ": key '" + key +
                              "' appears twice");
        v.map.emplace_back(key, convert(kv.second, source));
        if (v.map.back().second.line == 0) v.map.back().second.line = kv.first.Mark().line + 1;
      }
      return v;
  }
  return v;
}

// Edit distance, for "did you mean" on a misspelt key.
size_t distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Reads the keys of one section; every message goes through fail().
class Section {
 public:
  Section(const ConfigValue& v, const ConfigSource& src, std::string path) : v_(v), src_(src), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& key, const ConfigValue* at, const std::string& why) const {
    const int line = at && at->line > 0 ? at->line : v_.line;
    // an empty key names the section itself ("learner", not "learner/")
    const std::string name = key.empty() && !path_.empty() ? path_.substr(0, path_.size() - 1) : path_ + key;
    throw ConfigError(src_.name + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + src_.key_prefix +
                      name + " " + why);
  }

  const ConfigValue& need(const std::string& key) {
    const ConfigValue* v = v_.find(key);
    if (!v) fail(key, nullptr, "is missing");
    return *v;
  }
  const ConfigValue* optional(const std::string& key) {
    return v_.find(key);
  }

  double number(const std::string& key, const ConfigValue& v) const {
    if (v.type == ConfigValue::Type::kDouble) return v.d;
    if (v.type == ConfigValue::Type::kInt) return static_cast<double>(v.i);
    fail(key, &v, "has the wrong type: " + v.shown() + " is " + v.typeName() + ", expected a number" +
                      (v.type == ConfigValue::Type::kString
                           ? " (YAML 1.1 reads 1.0e6 as a string: write 1.0e+6)"
                           : std::string()));
  }
  // The value of a declared setting (pgmorl/settings.h): a count (a YAML integer) or a number,
  // inside its declared range; `words`, when given, say what is wrong instead of the range.
  double declared(const pgmorl::Limit& l, const ConfigValue& v, const std::string& words = "") const {
    double x = 0.0;
    if (l.integer) {
      if (v.type != ConfigValue::Type::kInt)
        fail(l.name, &v, "has the wrong type: " + v.shown() + " is " + v.typeName() + ", expected an integer");
      x = static_cast<double>(v.i);
    } else {
      x = number(l.name, v);
    }
    if (!pgmorl::withinLimit(l, x)) {
      if (!words.empty()) fail(l.name, &v, words + ", got " + pgmorl::formatNumber(x));
      // the bound the value misses, then the whole range: "is 1, expected >= 2 (range 2..1000)"
      const bool low = x < l.min || (l.min_open && x == l.min);
      const std::string bound = !std::isfinite(x) ? "a finite number"
                                : low             ? (l.min_open ? "> " : ">= ") + pgmorl::formatNumber(l.min)
                                                  : (l.max_open ? "< " : "<= ") + pgmorl::formatNumber(l.max);
      const std::string unit = std::strcmp(l.unit, "-") == 0 ? std::string() : std::string(" [") + l.unit + "]";
      fail(l.name, &v,
           "is " + pgmorl::formatNumber(x) + ", expected " + bound + unit + " (range " + pgmorl::formatRange(l) + ")");
    }
    return x;
  }
  double declared(const pgmorl::Limit& l) { return declared(l, need(l.name)); }

  std::string text(const std::string& key) {
    const ConfigValue& v = need(key);
    if (v.type != ConfigValue::Type::kString)
      fail(key, &v, "has the wrong type: " + v.shown() + " is " + v.typeName() + ", expected a string");
    return v.s;
  }

  const ConfigValue& map(const std::string& key) {
    const ConfigValue& v = need(key);
    if (v.type != ConfigValue::Type::kMap)
      fail(key, &v, "has the wrong type: " + v.shown() + " is " + v.typeName() + ", expected a map of settings");
    return v;
  }

  // The section's keys: any other key (not in `others` either) is refused before a value is read,
  // so that a misspelt key is reported as such (with the nearest known key), not as a missing one.
  void allow(const std::set<std::string>& keys, const std::set<std::string>& others = {}) const {
    for (const auto& kv : v_.map) {
      if (keys.count(kv.first) || others.count(kv.first)) continue;
      // suggest a near miss (edit distance <= 2), else a key with the same first word (at least 4
      // letters: sparsity_weight -> sparsity_alpha)
      std::string best, same_word;
      size_t best_d = 3;
      std::string list;
      const std::string word = kv.first.substr(0, kv.first.find('_'));
      for (const auto& k : keys) {
        list += (list.empty() ? "" : ", ") + k;
        const size_t d = distance(kv.first, k);
        if (d < best_d) {
          best_d = d;
          best = k;
        }
        if (word.size() >= 4 && word.size() < kv.first.size() && k.rfind(word + "_", 0) == 0 && same_word.empty())
          same_word = k;
      }
      if (best.empty()) best = same_word;
      fail(kv.first, &kv.second,
           "is not a known key" + (best.empty() ? std::string() : " (did you mean " + best + "?)") + "; known: " + list);
    }
  }

  const std::string& path() const { return path_; }

 private:
  const ConfigValue& v_;
  const ConfigSource& src_;
  std::string path_;
};

// The key names of a declared section (for Section::allow).
#define PGMORL_CONFIG_KEY(name, ...) #name,

BudgetProfile readProfile(Section& s) {
#define PGMORL_CONFIG_OVERRIDE_KEY(name) #name,
  s.allow({PGMORL_PROFILE_SETTINGS(PGMORL_CONFIG_KEY) PGMORL_PROFILE_OVERRIDES(PGMORL_CONFIG_OVERRIDE_KEY)});
#undef PGMORL_CONFIG_OVERRIDE_KEY
  namespace P = pgmorl::settings::profile;
  BudgetProfile b;
  // the budget says what it is (a positive budget) rather than give its range
  const auto read = [&s](const pgmorl::Limit& l) {
    const std::string words = &l == &P::env_steps_per_task ? "must be a positive budget of at most 1e11 env steps" : "";
    return s.declared(l, s.need(l.name), words);
  };
#define PGMORL_CONFIG_READ(name, type, ...) b.name = static_cast<type>(read(P::name));
  PGMORL_PROFILE_SETTINGS(PGMORL_CONFIG_READ)
#undef PGMORL_CONFIG_READ
  // the optional learner sizes, in the learner's ranges
#define PGMORL_CONFIG_OVERRIDE(name) \
  if (const ConfigValue* v = s.optional(#name)) b.name = static_cast<int>(s.declared(pgmorl::limits::name, *v));
  PGMORL_PROFILE_OVERRIDES(PGMORL_CONFIG_OVERRIDE)
#undef PGMORL_CONFIG_OVERRIDE
  return b;
}

void readEvolution(Section& s, EvolutionConfig& e) {
  namespace E = pgmorl::settings::evolution;
  s.allow({PGMORL_EVOLUTION_SETTINGS(PGMORL_CONFIG_KEY) E::prediction_fit.name});
#define PGMORL_CONFIG_READ(name, type, ...) e.name = static_cast<type>(s.declared(E::name));
  PGMORL_EVOLUTION_SETTINGS(PGMORL_CONFIG_READ)
#undef PGMORL_CONFIG_READ
  {
    // warm-up grid size C(k + m - 1, m - 1) with k = ceil(1 / delta) steps per component; the
    // 3-objective candidate grid uses delta / 2
    const int m = e.obj_dim;
    const double k = std::ceil(1.0 / (m >= 3 ? e.delta_weight / 2.0 : e.delta_weight) - 1e-9);
    double size = 1.0;  // product of (k + i) / i, i = 1 .. m - 1
    for (int i = 1; i < m && size <= 1e18; ++i) size *= (k + i) / i;
    if (!(size <= kMaxWeightGrid))
      s.fail("delta_weight", s.optional("delta_weight"),
             "= " + std::to_string(e.delta_weight) + " gives a weight grid of about " +
                 (size < 1e18 ? std::to_string(static_cast<long long>(size)) : std::string("more than 1e18")) +
                 " points for " + std::to_string(m) + " objectives; at most " +
                 std::to_string(static_cast<int>(kMaxWeightGrid)) + " are allowed");
  }
  if (!(e.min_weight < e.max_weight))
    s.fail("min_weight", s.optional("min_weight"), "and max_weight must satisfy 0 <= min < max <= 1");
  const std::string fit = s.text(E::prediction_fit.name);
  if (fit == "reference_trf")
    e.prediction.fit = FitMethod::kReferenceTrf;
  else if (fit == "multistart")
    e.prediction.fit = FitMethod::kMultiStart;
  else
    s.fail(E::prediction_fit.name, s.optional(E::prediction_fit.name),
           "= '" + fit + "' is unknown (" + E::prediction_fit.options + ")");
}

// MopgConfig::validate's verdict as a message on the section's key it names.
void validateLearner(Section& s, pgmorl_learner::MopgConfig& c) {
  c.total_iterations = 1;
  try {
    c.validate();
  } catch (const std::exception& e) {
    // "MopgConfig::validate: <field> ...": name the field's key when the message starts with one
    std::string why = e.what();
    const auto colon = why.find(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    const std::string first = why.substr(0, why.find(' '));
    const ConfigValue* at = s.optional(first);
    if (at) s.fail(first, at, why.substr(first.size() + 1));
    s.fail("", nullptr, why);
  }
}

// The learner settings of a section, each in its declared range: every key when `every_key` (the
// learner section), else only those the section names, which replace `c`'s (pgmorl_plus/learner).
void readLearner(Section& s, pgmorl_learner::MopgConfig& c, bool every_key = true) {
  s.allow({PGMORL_LEARNER_SETTINGS(PGMORL_CONFIG_KEY)});
#define PGMORL_CONFIG_READ(name, type, ...)                                   \
  if (const ConfigValue* v = every_key ? &s.need(#name) : s.optional(#name)) \
    c.name = static_cast<type>(s.declared(pgmorl::limits::name, *v));
  PGMORL_LEARNER_SETTINGS(PGMORL_CONFIG_READ)
#undef PGMORL_CONFIG_READ
  validateLearner(s, c);
}

#undef PGMORL_CONFIG_KEY

}  // namespace

ConfigValue parseYaml(const std::string& text, const std::string& source) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  return convert(n, source);
}

ConfigValue readYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseYaml(ss.str(), path);
}

ProblemConfig parseProblemConfig(const ConfigValue& root, const ConfigSource& source,
                                 const std::set<std::string>& other_keys) {
  if (root.type != ConfigValue::Type::kMap)
    throw ConfigError(source.name + ": expected a map of settings at the top, got " + root.typeName());
  ProblemConfig c;
  c.source = source;
  Section top(root, source, "");
  std::set<std::string> others = other_keys;
  for (const auto& kv : root.map)
    if (kv.first.rfind("profile_", 0) == 0 && kv.first.size() > 8) others.insert(kv.first);
  top.allow({"problem", "evolution", "learner", kPgmorlPlusSection}, others);
  c.problem = top.text("problem");
  try {
    c.evolution.obj_dim = pgmorl_sim::describe(c.problem).obj_dim;
  } catch (const std::exception& e) {
    top.fail("problem", root.find("problem"), "= '" + c.problem + "' is not a known problem (" + e.what() + ")");
  }
  {
    Section s(top.map("evolution"), source, "evolution/");
    readEvolution(s, c.evolution);
  }
  {
    Section s(top.map("learner"), source, "learner/");
    readLearner(s, c.learner);
  }
  // the beyond-the-paper algorithm's own settings (optional): without them it trains like PGMORL
  c.plus_learner = c.learner;
  if (top.optional(kPgmorlPlusSection)) {
    Section plus(top.map(kPgmorlPlusSection), source, std::string(kPgmorlPlusSection) + "/");
    plus.allow({"learner", "warmup_learner", "warmup_starts", "gap_fill_iterations"});
    if (const ConfigValue* v = plus.optional("warmup_starts"))
      c.plus_warmup_starts = static_cast<int>(plus.declared(pgmorl::settings::plus::warmup_starts, *v));
    if (const ConfigValue* v = plus.optional("gap_fill_iterations"))
      c.plus_gap_fill_iterations = static_cast<int>(plus.declared(pgmorl::settings::plus::gap_fill_iterations, *v));
    if (plus.optional("learner")) {
      Section s(plus.map("learner"), source, plus.path() + "learner/");
      readLearner(s, c.plus_learner, false);
    }
    if (plus.optional("warmup_learner")) {
      c.plus_warmup_learner = c.plus_learner;
      Section s(plus.map("warmup_learner"), source, plus.path() + "warmup_learner/");
      // the schedule and the step count of every stage come from one rollout size, and every policy
      // of a run is evaluated alike, so the warm-up may change how it learns but not how many steps an
      // iteration takes or how a policy is evaluated
      for (const char* key : {"steps_per_env", "num_envs"})
        if (const ConfigValue* v = s.optional(key))
          s.fail(key, v, "cannot differ in the warm-up: the run's schedule is built from one rollout size");
      if (const ConfigValue* v = s.optional("eval_episodes"))
        s.fail("eval_episodes", v, "cannot differ in the warm-up: every policy of a run is evaluated alike");
      readLearner(s, *c.plus_warmup_learner, false);
    }
  }
  for (const auto& kv : root.map) {
    if (kv.first.rfind("profile_", 0) != 0 || kv.first.size() == 8) continue;
    const std::string name = kv.first.substr(8);
    Section s(top.map(kv.first), source, kv.first + "/");
    BudgetProfile b = readProfile(s);
    // the profile must give a schedule, and learner sizes that work for every algorithm
    const pgmorl_learner::MopgConfig sized = b.sized(c.learner);
    const int T = sized.steps_per_env;
    const int E = sized.num_envs;
    try {
      const Schedule sched = makeSchedule(b.env_steps_per_task, T, E, b.warmup_iterations, b.update_iterations);
      if (sched.total_iters > 1000000)
        throw std::invalid_argument(std::to_string(sched.total_iters) + " iterations per task, at most 1000000");
    } catch (const std::exception& e) {
      top.fail(kv.first, &kv.second, std::string("gives no valid schedule: ") + e.what());
    }
    try {
      sized.validate();
      b.sized(c.plus_learner).validate();
      if (c.plus_warmup_learner) b.sized(*c.plus_warmup_learner).validate();
    } catch (const std::exception& e) {
      top.fail(kv.first, &kv.second, std::string("gives learner sizes that do not work: ") + e.what());
    }
    c.profiles[name] = b;
  }
  if (c.profiles.empty()) top.fail("profile_<name>", nullptr, "is missing: the config has no budget profile");
  return c;
}

const pgmorl_learner::MopgConfig& ProblemConfig::learnerOf(Algorithm algorithm) const {
  return algorithm == Algorithm::kPgmorlPlus ? plus_learner : learner;
}

const pgmorl_learner::MopgConfig* ProblemConfig::warmupLearnerOf(Algorithm algorithm) const {
  return algorithm == Algorithm::kPgmorlPlus && plus_warmup_learner ? &*plus_warmup_learner : nullptr;
}

pgmorl_learner::MopgConfig BudgetProfile::sized(const pgmorl_learner::MopgConfig& learner) const {
  pgmorl_learner::MopgConfig c = learner;
#define PGMORL_CONFIG_APPLY(name) \
  if (name > 0) c.name = name;
  PGMORL_PROFILE_OVERRIDES(PGMORL_CONFIG_APPLY)
#undef PGMORL_CONFIG_APPLY
  return c;
}

ProblemConfig loadProblemConfig(const std::string& path) {
  return parseProblemConfig(readYamlFile(path), ConfigSource{path, ""});
}

std::string problemConfigPath(const std::string& problem) {
  const pgmorl_sim::ProblemDescription* info = nullptr;
  try {
    info = &pgmorl_sim::describe(problem);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (info->config_path.empty() || !std::ifstream(info->config_path).good())
    throw ConfigError("no run settings for problem " + info->name + ": expected " + info->config_path +
                      " (config/<file name>.yaml beside its package's problems manifest, " + info->declared_in +
                      "); write one, or give the config file (config:=FILE)");
  return info->config_path;
}

void checkConfigProblem(const ProblemConfig& config, const std::string& source, const std::string& problem) {
  std::string want;
  try {
    want = pgmorl_sim::describe(problem).name;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (config.problem != want)
    throw ConfigError(source + ": is the config of problem " + config.problem + ", but the run is of problem " + want +
                      " (problem:=" + problem + ")");
}

RunConfig ProblemConfig::run(const std::string& profile, Algorithm algorithm) const {
  const auto it = profiles.find(profile);
  if (it == profiles.end()) {
    std::string known;
    for (const auto& kv : profiles) known += (known.empty() ? "" : "|") + kv.first;
    throw ConfigError(source.name + ": " + source.key_prefix + "profile_" + profile + " is missing: profile '" +
                      profile + "' is not in the config (" + known + ")");
  }
  RunConfig r;
  r.problem = problem;
  r.profile = profile;
  r.budget = it->second;
  r.evolution = evolution;
  r.learner = r.budget.sized(learnerOf(algorithm));
  const bool plus = algorithm == Algorithm::kPgmorlPlus;
  const int starts = plus ? plus_warmup_starts : 1;
  const int gap_fill = plus ? plus_gap_fill_iterations : 0;
  try {
    // a warm-up that fills the budget exactly is a run of the warm-up only, as PGMORL's is when m_w
    // reaches T_total; one that needs more is refused
    r.evolution.schedule = makeSchedule(r.budget.env_steps_per_task, r.learner.steps_per_env, r.learner.num_envs,
                                        r.budget.warmup_iterations, r.budget.update_iterations, starts, gap_fill);
  } catch (const std::invalid_argument& e) {
    // every profile was checked with one start when the config was read: only pgmorl_plus's own
    // settings fail here
    std::string what = "/warmup_starts = " + std::to_string(starts);
    if (gap_fill > 0) what += std::string(" with ") + kPgmorlPlusSection + "/gap_fill_iterations = " + std::to_string(gap_fill);
    throw ConfigError(source.name + ": " + source.key_prefix + kPgmorlPlusSection + what +
                      " does not fit the budget of " + source.key_prefix + "profile_" + profile + ": " + e.what());
  }
  r.learner.total_iterations = r.evolution.schedule.lineageIters();
  if (const pgmorl_learner::MopgConfig* w = warmupLearnerOf(algorithm)) {
    r.warmup_learner = r.budget.sized(*w);
    r.warmup_learner->total_iterations = r.learner.total_iterations;
  }
  return r;
}

namespace {

// The canonical text of a scalar (flattenConfig, toYaml): it reads back as the same type and value.
std::string canonical(const ConfigValue& v) {
  switch (v.type) {
    case ConfigValue::Type::kNull: return "~";
    case ConfigValue::Type::kBool: return v.b ? "true" : "false";
    case ConfigValue::Type::kInt: return std::to_string(v.i);
    case ConfigValue::Type::kDouble: {
      if (std::isnan(v.d)) return ".nan";
      if (std::isinf(v.d)) return v.d > 0 ? ".inf" : "-.inf";
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v.d);
      std::string t = buf;
      // YAML 1.1 needs a dot to read a float (and a signed exponent, which %g writes)
      const auto e = t.find_first_of("eE");
      const std::string mantissa = t.substr(0, e);
      if (mantissa.find('.') == std::string::npos) t.insert(e == std::string::npos ? t.size() : e, ".0");
      return t;
    }
    case ConfigValue::Type::kString: {
      std::string q = "'";
      for (char c : v.s) q += c == '\'' ? std::string("''") : std::string(1, c);
      return q + "'";
    }
    default: return "";
  }
}

void flattenInto(const ConfigValue& v, const std::string& path, std::vector<std::pair<std::string, std::string>>& out) {
  if (v.type == ConfigValue::Type::kMap) {
    for (const auto& kv : v.map) flattenInto(kv.second, path.empty() ? kv.first : path + "/" + kv.first, out);
    if (v.map.empty()) out.emplace_back(path, "{}");
  } else if (v.type == ConfigValue::Type::kList) {
    for (std::size_t k = 0; k < v.list.size(); ++k) flattenInto(v.list[k], path + "[" + std::to_string(k) + "]", out);
    if (v.list.empty()) out.emplace_back(path, "[]");
  } else {
    out.emplace_back(path, canonical(v));
  }
}

bool isScalar(const ConfigValue& v) {
  return v.type != ConfigValue::Type::kMap && v.type != ConfigValue::Type::kList;
}

// A value in YAML's flow style ({key: value, ...}, [a, b]).
std::string flow(const ConfigValue& v) {
  std::string out;
  if (v.type == ConfigValue::Type::kMap) {
    for (const auto& kv : v.map) out += (out.empty() ? "" : ", ") + kv.first + ": " + flow(kv.second);
    return "{" + out + "}";
  }
  if (v.type == ConfigValue::Type::kList) {
    for (const auto& e : v.list) out += (out.empty() ? "" : ", ") + flow(e);
    return "[" + out + "]";
  }
  return canonical(v);
}

void yamlInto(const ConfigValue& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (const auto& kv : v.map) {
    const ConfigValue& c = kv.second;
    out += pad + kv.first + ":";
    if (c.type == ConfigValue::Type::kMap && !c.map.empty()) {
      out += "\n";
      yamlInto(c, indent + 2, out);
    } else if (c.type == ConfigValue::Type::kMap) {
      out += " {}\n";
    } else if (c.type == ConfigValue::Type::kList) {
      if (std::all_of(c.list.begin(), c.list.end(), isScalar)) {
        out += " " + flow(c) + "\n";
      } else {
        out += "\n";
        for (const auto& item : c.list) {
          out += pad + "  - " + flow(item) + "\n";
        }
      }
    } else {
      out += " " + canonical(c) + "\n";
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> flattenConfig(const ConfigValue& root,
                                                               const std::set<std::string>& skip_top) {
  std::vector<std::pair<std::string, std::string>> out;
  if (root.type == ConfigValue::Type::kMap) {
    for (const auto& kv : root.map)
      if (!skip_top.count(kv.first)) flattenInto(kv.second, kv.first, out);
  } else {
    flattenInto(root, "", out);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string settingsMismatch(const std::vector<std::pair<std::string, std::string>>& checkpoint,
                             const std::vector<std::pair<std::string, std::string>>& run) {
  std::size_t i = 0, j = 0;
  while (i < checkpoint.size() || j < run.size()) {
    if (j == run.size() || (i < checkpoint.size() && checkpoint[i].first < run[j].first))
      return checkpoint[i].first + ": checkpoint " + checkpoint[i].second + ", this run (absent)";
    if (i == checkpoint.size() || run[j].first < checkpoint[i].first)
      return run[j].first + ": checkpoint (absent), this run " + run[j].second;
    if (checkpoint[i].second != run[j].second)
      return checkpoint[i].first + ": checkpoint " + checkpoint[i].second + ", this run " + run[j].second;
    ++i;
    ++j;
  }
  return "";
}

std::string toYaml(const ConfigValue& root) {
  if (root.type != ConfigValue::Type::kMap) return canonical(root) + "\n";
  std::string out;
  yamlInto(root, 0, out);
  return out;
}

}  // namespace pgmorl_evolution
