// The run configuration loader (config.h): every shipped config/*.yaml loads, and a misspelt or
// unknown key, a value of the wrong type or a missing key is refused with a message that names the
// file, the line and the full key. Scalars are typed as rosparam types them: PyYAML (Debian's
// python3-yaml) is the second method.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <fstream>
#include <sstream>
#include <string>

#include "pgmorl/limits.h"
#include "pgmorl/settings.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/experiment.h"
#include "pgmorl_sim/env.h"

namespace fs = std::filesystem;
using pgmorl_evolution::ConfigError;
using pgmorl_evolution::ConfigValue;
using pgmorl_evolution::loadProblemConfig;

namespace {

const std::string kDir = PGMORL_CONFIG_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped swimmer config with the line that starts with `from` (after indentation) replaced.
std::string edited(const std::string& from, const std::string& to) {
  std::istringstream in(slurp(kDir + "/swimmer_v2.yaml"));
  std::string out, line;
  bool found = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    if (!found && first != std::string::npos && line.compare(first, from.size(), from) == 0) {
      line = line.substr(0, first) + to;
      found = true;
    }
    out += line + "\n";
  }
  EXPECT_TRUE(found) << "no line starts with " << from;
  return out;
}

std::string writeTemp(const std::string& text, const std::string& name) {
  const std::string path = "/tmp/pgmorl_test_config_" + std::to_string(getpid()) + "_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// Loads `text` and expects a ConfigError whose message holds the file and every part.
void expectRefused(const std::string& text, const std::string& name, std::initializer_list<std::string> parts) {
  const std::string path = writeTemp(text, name);
  try {
    loadProblemConfig(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "no file name: " << what;
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "lacks '" << p << "': " << what;
  }
  std::remove(path.c_str());
}

int lineOf(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && line.compare(first, start.size(), start) == 0) return n;
  }
  return -1;
}

}  // namespace

TEST(Config, EveryShippedConfigLoadsAndNamesItsRegistryProblem) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(e.path().string());
    const auto c = loadProblemConfig(e.path().string());
    // one file per problem, named as its launch file
    EXPECT_EQ(pgmorl_evolution::launchName(c.problem), e.path().stem().string());
    EXPECT_EQ(c.evolution.obj_dim, pgmorl_sim::problemInfo(c.problem).obj_dim);
    EXPECT_EQ(c.profiles.count("paper"), 1u);
    EXPECT_EQ(c.profiles.count("quick"), 1u);
    for (const auto& kv : c.profiles) {
      const auto run = c.run(kv.first);
      EXPECT_GE(run.evolution.schedule.total_iters, 1);
      EXPECT_EQ(run.learner.total_iterations, run.evolution.schedule.total_iters);
      EXPECT_NO_THROW(run.learner.validate());
    }
  }
  // one file for each of pgmorl_sim's problems (other packages keep their configs themselves)
  int builtins = 0;
  for (const auto& p : pgmorl_sim::registry()) builtins += p.package == "pgmorl_sim";
  EXPECT_EQ(files, builtins);
}

// run.launch without config:= reads the config its problem's package keeps; for the seven that is
// this repository's config/ (pgmorl_sim's manifest points there), found by name or file name.
TEST(Config, AProblemsConfigIsFoundThroughTheRegistryAndMustBeOfThatProblem) {
  for (const auto& p : pgmorl_sim::registry()) {
    if (p.package != "pgmorl_sim") continue;
    const std::string path = pgmorl_evolution::problemConfigPath(pgmorl_sim::fileName(p.name));
    EXPECT_EQ(fs::path(path).filename().string(), pgmorl_sim::fileName(p.name) + ".yaml");
    EXPECT_EQ(fs::canonical(path), fs::canonical(fs::path(kDir) / (pgmorl_sim::fileName(p.name) + ".yaml")));
    EXPECT_EQ(pgmorl_evolution::problemConfigPath(p.name), path);
    const auto c = loadProblemConfig(path);
    EXPECT_NO_THROW(pgmorl_evolution::checkConfigProblem(c, path, p.name));
  }
  const auto swimmer = loadProblemConfig(pgmorl_evolution::problemConfigPath("swimmer_v2"));
  try {
    pgmorl_evolution::checkConfigProblem(swimmer, "FILE", "hopper_v3");
    ADD_FAILURE() << "a swimmer config accepted for hopper_v3";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("FILE: is the config of problem MO-Swimmer-v2, but the run is of problem "
                                         "MO-Hopper-v3 (problem:=hopper_v3)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pgmorl_evolution::problemConfigPath("no_such_problem"), ConfigError);
}

TEST(Config, ProfileSizesReplaceTheLearnersAndGiveTheSchedule) {
  const auto c = loadProblemConfig(kDir + "/hopper_v3.yaml");
  const auto quick = c.run("quick");
  EXPECT_EQ(quick.learner.steps_per_env, 512);
  EXPECT_EQ(quick.learner.num_envs, 4);
  // 204800 env steps / (512 x 4) = 100 iterations: warm-up 40 + 6 generations of 10
  EXPECT_EQ(quick.evolution.schedule.total_iters, 100);
  EXPECT_EQ(quick.evolution.schedule.numGenerations(), 6);
  EXPECT_EQ(c.run("paper").learner.steps_per_env, 2048);
  try {
    c.run("fast");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("profile_fast is missing"), std::string::npos) << e.what();
  }
}

TEST(Config, UnknownAndMisspeltKeysAreRefusedNamingKeyFileAndLine) {
  const std::string gama = edited("gamma:", "gama: 0.99");
  expectRefused(gama, "gama",
                {"learner/gama", "not a known key", "did you mean gamma", ":" + std::to_string(lineOf(gama, "gama:"))});
  // the names of other parts of the code are not this file's names
  expectRefused(edited("clip_coef:", "clip_param: 0.2"), "clip_param", {"learner/clip_param", "not a known key"});
  expectRefused(edited("sparsity_alpha:", "sparsity_weight: 1.0"), "sparsity_weight",
                {"evolution/sparsity_weight", "did you mean sparsity_alpha"});
  expectRefused(slurp(kDir + "/swimmer_v2.yaml") + "ppo: {num_steps: 2048}\n", "ppo", {"ppo", "not a known key"});
  expectRefused(edited("warmup_iterations:", "warmup_iteration: 40"), "profile_key",
                {"profile_paper/warmup_iteration", "did you mean warmup_iterations"});
  expectRefused(edited("evolution:", "evolutoin:"), "section", {"evolutoin", "did you mean evolution"});
  expectRefused(slurp(kDir + "/swimmer_v2.yaml") + "problem: MO-Hopper-v3\n", "twice", {"problem", "twice"});
}

TEST(Config, WrongTypesAndMissingKeysAreRefusedNamingTheKey) {
  // YAML 1.1 (rosparam) reads 1.0e6 as a string
  expectRefused(edited("sparsity_alpha:", "sparsity_alpha: 1.0e6"), "string_number",
                {"evolution/sparsity_alpha", "wrong type", "'1.0e6'", "a string", "1.0e+6"});
  expectRefused(edited("num_envs:", "num_envs: 4.0"), "float_count", {"learner/num_envs", "wrong type", "an integer"});
  expectRefused(edited("gamma:", "gamma: yes"), "bool", {"learner/gamma", "wrong type", "a boolean"});
  expectRefused("problem: MO-Swimmer-v2\nevolution: [1, 2]\n", "section_type", {"evolution", "a list", "expected a map"});
  expectRefused(edited("eval_episodes:", "# eval_episodes removed"), "missing", {"learner/eval_episodes", "is missing"});
  expectRefused(edited("problem:", "problem: MO-Foo-v0"), "problem", {"problem", "MO-Foo-v0", "not a known problem"});
  // values out of range name the key too
  expectRefused(edited("gamma:", "gamma: 1.5"), "gamma_range", {"learner/gamma", "(0, 1]"});
  expectRefused(edited("num_envs:", "num_envs: 100000"), "envs_range", {"learner/num_envs", "1..64"});
  expectRefused(edited("pbuffer_num:", "pbuffer_num: 1000000000"), "pbuf", {"evolution/pbuffer_num", "1..100000"});
  expectRefused(edited("env_steps_per_task:", "env_steps_per_task: -5000.0"), "budget",
                {"profile_paper/env_steps_per_task", "positive"});
  expectRefused("[1, 2]\n", "top", {"expected a map"});
  expectRefused("problem: [unclosed\n", "syntax", {"not valid YAML"});
  try {
    loadProblemConfig("/nonexistent/pgmorl.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/pgmorl.yaml"), std::string::npos);
  }
}

TEST(Config, ScalarsAreTypedAsPyYamlTypesThem) {
  const char* scalars[] = {"1.0e6", "1.0e+6", "3.0e-4", "1e+6", "42", "-7", "0.995", ".5", "yes", "off", "True",
                           "~", "'12'", "abc", "1_000", "+3", ".inf"};
  std::string yaml, py = "import yaml,sys\nd=yaml.safe_load(sys.stdin)\nfor k in sorted(d, key=int): "
                         "v=d[k]; print(type(v).__name__)\n";
  for (size_t i = 0; i < sizeof(scalars) / sizeof(*scalars); ++i)
    yaml += "\"" + std::to_string(i) + "\": " + scalars[i] + "\n";
  const std::string in = writeTemp(yaml, "scalars");
  const std::string script = writeTemp(py, "script");
  FILE* f = popen(("/usr/bin/python3 " + script + " < " + in).c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof(buf), f)) out += buf;
  ASSERT_EQ(pclose(f), 0) << "python3-yaml missing?";
  const ConfigValue v = pgmorl_evolution::readYamlFile(in);
  std::istringstream types(out);
  for (size_t i = 0; i < sizeof(scalars) / sizeof(*scalars); ++i) {
    std::string t;
    std::getline(types, t);
    const ConfigValue* c = v.find(std::to_string(i));
    ASSERT_NE(c, nullptr);
    const std::string ours = c->type == ConfigValue::Type::kInt      ? "int"
                             : c->type == ConfigValue::Type::kDouble ? "float"
                             : c->type == ConfigValue::Type::kBool   ? "bool"
                             : c->type == ConfigValue::Type::kNull   ? "NoneType"
                                                                     : "str";
    EXPECT_EQ(ours, t) << scalars[i];
  }
  std::remove(in.c_str());
  std::remove(script.c_str());
}

// The settings a checkpoint records: flattened by hand for a small tree, and a config written back as
// YAML (the run folder's config.yaml) reads back to the same settings for every shipped config.
TEST(Config, SettingsFlattenCanonicallyAndRoundTripThroughYaml) {
  using namespace pgmorl_evolution;
  const ConfigValue t = parseYaml(
      "problem: MO-Swimmer-v2\nlearner: {lr: 3.0e-4, gamma: 0.995, steps: 512, clip: 1.0, on: yes}\n"
      "names: [a, 'it''s']\nempty: {}\nbig: 1.0e+20\nn: ~\n",
      "t");
  const std::vector<std::pair<std::string, std::string>> want = {
      {"big", "1.0e+20"},       {"empty", "{}"},         {"learner/clip", "1.0"},
      {"learner/gamma", "0.99500000000000000"}, {"learner/lr", "0.00029999999999999997"},
      {"learner/on", "true"},   {"learner/steps", "512"}, {"n", "~"},
      {"names[0]", "'a'"},      {"names[1]", "'it''s'"}, {"problem", "'MO-Swimmer-v2'"}};
  auto got = flattenConfig(t);
  // 0.995 has no exact binary value: its 17 digits are whatever the double prints as
  char g[40];
  std::snprintf(g, sizeof g, "%.17g", 0.995);
  auto w = want;
  w[3].second = g;
  EXPECT_EQ(got, w);
  EXPECT_EQ(flattenConfig(t, {"learner", "names"}).size(), 4u);  // big, empty, n, problem
  EXPECT_EQ(settingsMismatch(got, got), "");
  auto changed = got;
  changed[2].second = "2.0";
  EXPECT_EQ(settingsMismatch(got, changed), "learner/clip: checkpoint 1.0, this run 2.0");
  EXPECT_EQ(flattenConfig(parseYaml(toYaml(t), "back")), got) << toYaml(t);
  for (const auto& entry : fs::directory_iterator(kDir)) {
    if (entry.path().extension() != ".yaml") continue;
    const ConfigValue file = readYamlFile(entry.path().string());
    const std::string yaml = toYaml(file);
    EXPECT_EQ(flattenConfig(parseYaml(yaml, entry.path().string() + " (written back)")), flattenConfig(file))
        << entry.path() << "\n" << yaml;
    // and the written-back file is a config that loads
    EXPECT_NO_THROW(parseProblemConfig(parseYaml(yaml, "back"), {"back", ""})) << entry.path();
  }
}

// Every declared setting (pgmorl/settings.h) is read with its declared range: the value just outside
// either end is refused naming the file, the key and the range; the values at the ends (the nearest
// inside for an open end) are read as they are, or refused only by a rule across settings (a
// profile's schedule or learner sizes, the weight grid, a batch smaller than its minibatches), never by the key's own
// range. Counts given as a fraction are refused as the wrong type.
namespace {
struct Declared {
  std::string section;  // the key's section in the file
  const pgmorl::Limit* limit;
  std::function<double(const pgmorl_evolution::ProblemConfig&)> read;  // the loaded value
};

std::vector<Declared> declaredSettings() {
  using pgmorl_evolution::ProblemConfig;
  std::vector<Declared> all;
#define ADD_EVOLUTION(name, ...)                                  \
  all.push_back({"evolution", &pgmorl::settings::evolution::name, \
                 [](const ProblemConfig& c) { return double(c.evolution.name); }});
  PGMORL_EVOLUTION_SETTINGS(ADD_EVOLUTION)
#undef ADD_EVOLUTION
#define ADD_LEARNER(name, ...) \
  all.push_back({"learner", &pgmorl::limits::name, [](const ProblemConfig& c) { return double(c.learner.name); }});
  PGMORL_LEARNER_SETTINGS(ADD_LEARNER)
#undef ADD_LEARNER
#define ADD_PROFILE(name, ...)                                      \
  all.push_back({"profile_paper", &pgmorl::settings::profile::name, \
                 [](const ProblemConfig& c) { return double(c.profiles.at("paper").name); }});
  PGMORL_PROFILE_SETTINGS(ADD_PROFILE)
#undef ADD_PROFILE
#define ADD_OVERRIDE(name)                               \
  all.push_back({"profile_paper", &pgmorl::limits::name, \
                 [](const ProblemConfig& c) { return double(c.profiles.at("paper").name); }});
  PGMORL_PROFILE_OVERRIDES(ADD_OVERRIDE)
#undef ADD_OVERRIDE
  return all;
}

// The shipped swimmer config, with `section`/`key` set to `value` (a count as a YAML integer).
ConfigValue withValue(const std::string& section, const pgmorl::Limit& l, double value, bool as_integer) {
  ConfigValue root = pgmorl_evolution::readYamlFile(kDir + "/swimmer_v2.yaml");
  ConfigValue v;
  if (as_integer) {
    v.type = ConfigValue::Type::kInt;
    v.i = static_cast<int64_t>(value);
  } else {
    v.type = ConfigValue::Type::kDouble;
    v.d = value;
  }
  for (auto& kv : root.map) {
    if (kv.first != section) continue;
    for (auto& entry : kv.second.map)
      if (entry.first == l.name) {
        entry.second = v;
        return root;
      }
    kv.second.map.emplace_back(l.name, v);  // an optional key the file does not give
    return root;
  }
  ADD_FAILURE() << "no section " << section;
  return root;
}

std::string loadError(const ConfigValue& root) {
  try {
    pgmorl_evolution::parseProblemConfig(root, {"FILE", ""});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, EveryDeclaredSettingIsReadWithItsDeclaredRange) {
  const double inf = std::numeric_limits<double>::infinity();
  int read_as_given = 0, cross_rules = 0;
  for (const Declared& d : declaredSettings()) {
    const pgmorl::Limit& l = *d.limit;
    const std::string key = d.section + "/" + l.name;
    SCOPED_TRACE(key);
    const double low = l.min_open ? std::nextafter(l.min, inf) : l.min;
    const double high = l.max_open ? std::nextafter(l.max, -inf) : l.max;
    const double below = l.min_open ? l.min : (l.integer ? l.min - 1 : std::nextafter(l.min, -inf));
    const double above = l.max_open ? l.max : (l.integer ? l.max + 1 : std::nextafter(l.max, inf));
    for (double v : {below, above}) {
      SCOPED_TRACE("just outside: " + pgmorl::formatNumber(v));
      const std::string why = loadError(withValue(d.section, l, v, l.integer));
      EXPECT_NE(why.find("FILE"), std::string::npos) << why;
      EXPECT_NE(why.find(key + " "), std::string::npos) << why;
      // the budget's words are its own; every other message gives the bound missed and the range
      const bool low = v == below;
      const std::string bound = std::isinf(v) ? "a finite number"
                                : low         ? (l.min_open ? "> " : ">= ") + pgmorl::formatNumber(l.min)
                                              : (l.max_open ? "< " : "<= ") + pgmorl::formatNumber(l.max);
      const std::string words = &l == &pgmorl::settings::profile::env_steps_per_task
                                    ? "must be a positive budget of at most 1e11 env steps"
                                    : key + " is " + pgmorl::formatNumber(v) + ", expected " + bound;
      EXPECT_NE(why.find(words), std::string::npos) << why;
      if (&l != &pgmorl::settings::profile::env_steps_per_task) {
        EXPECT_NE(why.find("(range " + pgmorl::formatRange(l) + ")"), std::string::npos) << why;
      }
    }
    for (double v : {low, high}) {
      SCOPED_TRACE("at the end: " + pgmorl::formatNumber(v));
      const ConfigValue root = withValue(d.section, l, v, l.integer);
      const std::string why = loadError(root);
      if (why.empty()) {
        ++read_as_given;
        EXPECT_EQ(d.read(pgmorl_evolution::parseProblemConfig(root, {"FILE", ""})), v);
      } else {
        ++cross_rules;
        EXPECT_EQ(why.find(key + " is "), std::string::npos) << why;
        EXPECT_EQ(why.find("positive budget"), std::string::npos) << why;
        EXPECT_TRUE(why.find("gives no valid schedule") != std::string::npos ||
                    why.find("gives learner sizes that do not work") != std::string::npos ||
                    why.find("gives a weight grid") != std::string::npos ||
                    why.find("smaller than minibatches") != std::string::npos)
            << why;
      }
    }
    if (l.integer) {
      const std::string why = loadError(withValue(d.section, l, low + 0.5, false));
      EXPECT_NE(why.find(key + " has the wrong type"), std::string::npos) << why;
      EXPECT_NE(why.find("expected an integer"), std::string::npos) << why;
    }
  }
  // most ends are read as given; the rest are runs whose other settings do not fit them
  EXPECT_GT(read_as_given, 2 * cross_rules) << read_as_given << " read, " << cross_rules << " refused across settings";
  // the profile's budget: a 1 step budget has no iteration, and 1e11 steps are too many iterations
  EXPECT_NE(loadError(withValue("profile_paper", pgmorl::settings::profile::env_steps_per_task, 1.0, false))
                .find("profile_paper gives no valid schedule"),
            std::string::npos);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Every declared learner setting as "name=value;" (total_iterations too), to compare two configs whole.
std::string learnerText(const pgmorl_learner::MopgConfig& c) {
  std::ostringstream o;
  o.precision(17);
#define PGMORL_TEST_TEXT(name, ...) o << #name << '=' << c.name << ';';
  PGMORL_LEARNER_SETTINGS(PGMORL_TEST_TEXT)
#undef PGMORL_TEST_TEXT
  o << "total_iterations=" << c.total_iterations;
  return o.str();
}

// The pgmorl_plus section: learner settings that replace the learner's for that algorithm only.
TEST(Config, PgmorlPlusLearnerSettingsReplaceTheLearnersForThatAlgorithmOnly) {
  using pgmorl_evolution::Algorithm;
  const std::string base = slurp(kDir + "/half_cheetah_v2.yaml");
  ASSERT_EQ(base.find("pgmorl_plus:"), std::string::npos) << "the test needs a config without the section";
  const std::string path =
      writeTemp(base + "pgmorl_plus:\n  learner:\n    gamma: 0.999\n    epochs: 5\n", "plus");
  const auto c = loadProblemConfig(path);
  const auto plain = loadProblemConfig(kDir + "/half_cheetah_v2.yaml");
  // the named settings change, every other one is the learner section's
  EXPECT_DOUBLE_EQ(c.plus_learner.gamma, 0.999);
  EXPECT_EQ(c.plus_learner.epochs, 5);
  EXPECT_DOUBLE_EQ(c.learner.gamma, plain.learner.gamma);
  EXPECT_EQ(c.learner.epochs, plain.learner.epochs);
  auto back = c.plus_learner;
  back.gamma = c.learner.gamma;
  back.epochs = c.learner.epochs;
  EXPECT_EQ(learnerText(back), learnerText(c.learner));
  // what a run of each algorithm carries, with the profile's sizes and T_total
  const auto plus_run = c.run("paper", Algorithm::kPgmorlPlus);
  const auto pgmorl_run = c.run("paper", Algorithm::kPgmorl);
  EXPECT_DOUBLE_EQ(plus_run.learner.gamma, 0.999);
  EXPECT_DOUBLE_EQ(pgmorl_run.learner.gamma, plain.learner.gamma);
  EXPECT_EQ(learnerText(pgmorl_run.learner), learnerText(plain.run("paper").learner));
  EXPECT_EQ(plus_run.learner.total_iterations, pgmorl_run.learner.total_iterations);
  // without the section the algorithm trains with the learner section
  EXPECT_EQ(learnerText(plain.plus_learner), learnerText(plain.learner));
  std::remove(path.c_str());
  // its keys are the learner's, in the learner's ranges, and the section holds learner settings only
  expectRefused(base + "pgmorl_plus:\n  learner:\n    gama: 0.999\n", "plus_key",
                {"pgmorl_plus/learner/gama", "not a known key", "did you mean gamma"});
  expectRefused(base + "pgmorl_plus:\n  learner:\n    gamma: 1.5\n", "plus_range", {"pgmorl_plus/learner/gamma", "(0, 1]"});
  expectRefused(base + "pgmorl_plus:\n  learner:\n    epochs: 2.5\n", "plus_type",
                {"pgmorl_plus/learner/epochs", "wrong type", "an integer"});
  expectRefused(base + "pgmorl_plus:\n  evolution:\n    num_tasks: 6\n", "plus_section",
                {"pgmorl_plus/evolution", "not a known key", "known: gap_fill_iterations, learner, warmup_learner, warmup_starts"});
  expectRefused(base + "pgmorl_plus: [1]\n", "plus_list", {"pgmorl_plus", "expected a map"});
  // the rules across settings hold for its learner too: 4 x 4 steps hold fewer than 32 minibatches
  expectRefused(base + "pgmorl_plus:\n  learner:\n    steps_per_env: 4\n", "plus_rule",
                {"pgmorl_plus/learner", "smaller than minibatches 32"});
}

// The two shipped pgmorl_plus sections (docs/BEYOND.md) reach pgmorl_plus's tasks and nothing else: each
// names its settings in the file's text, every other learner setting is the learner section's, and a pgmorl
// run of the same config trains with the learner section alone.
TEST(Config, ShippedPgmorlPlusSectionsChangeOnlyTheSettingsTheyName) {
  using pgmorl_evolution::Algorithm;
  const auto walker = loadProblemConfig(kDir + "/walker2d_v2.yaml");
  EXPECT_NE(slurp(kDir + "/walker2d_v2.yaml").find("\npgmorl_plus:"), std::string::npos);
  EXPECT_DOUBLE_EQ(walker.learner.gae_lambda, 0.95);
  EXPECT_DOUBLE_EQ(walker.plus_learner.gae_lambda, 0.99);
  auto back = walker.plus_learner;
  back.gae_lambda = walker.learner.gae_lambda;
  EXPECT_EQ(learnerText(back), learnerText(walker.learner));
  EXPECT_FALSE(walker.plus_warmup_learner.has_value());
  EXPECT_EQ(walker.plus_gap_fill_iterations, 0);
  EXPECT_DOUBLE_EQ(walker.run("paper", Algorithm::kPgmorlPlus).learner.gae_lambda, 0.99);
  EXPECT_DOUBLE_EQ(walker.run("paper", Algorithm::kPgmorl).learner.gae_lambda, 0.95);
  const auto swimmer = loadProblemConfig(kDir + "/swimmer_v2.yaml");
  EXPECT_DOUBLE_EQ(swimmer.plus_learner.gamma, 0.9999);
  back = swimmer.plus_learner;
  back.gamma = swimmer.learner.gamma;
  EXPECT_EQ(learnerText(back), learnerText(swimmer.learner));
  EXPECT_EQ(swimmer.plus_gap_fill_iterations, 4);
  EXPECT_DOUBLE_EQ(swimmer.run("paper", Algorithm::kPgmorl).learner.gamma, 0.995);
  // the other five problems have no section: their pgmorl_plus learner is the learner section
  for (const char* f :
       {"half_cheetah_v2.yaml", "hopper_v2.yaml", "hopper_v3.yaml", "ant_v2.yaml", "humanoid_v2.yaml"}) {
    const auto c = loadProblemConfig(kDir + "/" + f);
    EXPECT_EQ(learnerText(c.plus_learner), learnerText(c.learner)) << f;
    EXPECT_EQ(c.plus_gap_fill_iterations, 0) << f;
  }
}

// pgmorl_plus/warmup_learner: settings the warm-up stage's tasks carry, on top of pgmorl_plus/learner's.
TEST(Config, PgmorlPlusWarmupSettingsReplaceThoseOfItsWarmupStageOnly) {
  using pgmorl_evolution::Algorithm;
  const std::string base = slurp(kDir + "/half_cheetah_v2.yaml");
  ASSERT_EQ(base.find("pgmorl_plus:"), std::string::npos) << "the test needs a config without the section";
  const std::string path = writeTemp(
      base + "pgmorl_plus:\n  learner:\n    epochs: 5\n  warmup_learner:\n    gamma: 0.9999\n    lr: 1.0e-4\n", "plus_wu");
  const auto c = loadProblemConfig(path);
  std::remove(path.c_str());
  const auto plain = loadProblemConfig(kDir + "/half_cheetah_v2.yaml");
  ASSERT_TRUE(c.plus_warmup_learner.has_value());
  // the warm-up's values replace only the keys it names, on top of pgmorl_plus/learner's
  EXPECT_DOUBLE_EQ(c.plus_warmup_learner->gamma, 0.9999);
  EXPECT_DOUBLE_EQ(c.plus_warmup_learner->lr, 1.0e-4);
  EXPECT_EQ(c.plus_warmup_learner->epochs, 5);
  auto back = *c.plus_warmup_learner;
  back.gamma = c.plus_learner.gamma;
  back.lr = c.plus_learner.lr;
  EXPECT_EQ(learnerText(back), learnerText(c.plus_learner));
  EXPECT_DOUBLE_EQ(c.plus_learner.gamma, plain.learner.gamma);
  // only pgmorl_plus has a warm-up of its own; a run's warm-up has the profile's sizes and T_total
  EXPECT_EQ(c.warmupLearnerOf(Algorithm::kPgmorl), nullptr);
  EXPECT_EQ(c.warmupLearnerOf(Algorithm::kRandom), nullptr);
  ASSERT_NE(c.warmupLearnerOf(Algorithm::kPgmorlPlus), nullptr);
  const auto plus_run = c.run("paper", Algorithm::kPgmorlPlus);
  ASSERT_TRUE(plus_run.warmup_learner.has_value());
  EXPECT_DOUBLE_EQ(plus_run.warmup_learner->gamma, 0.9999);
  EXPECT_DOUBLE_EQ(plus_run.learner.gamma, plain.learner.gamma);
  EXPECT_EQ(plus_run.warmup_learner->total_iterations, plus_run.learner.total_iterations);
  EXPECT_EQ(plus_run.warmup_learner->steps_per_env, plus_run.learner.steps_per_env);
  EXPECT_FALSE(c.run("paper", Algorithm::kPgmorl).warmup_learner.has_value());
  // without the warm-up section there is none, even with pgmorl_plus/learner
  EXPECT_FALSE(plain.plus_warmup_learner.has_value());
  EXPECT_FALSE(plain.run("paper", Algorithm::kPgmorlPlus).warmup_learner.has_value());
  // its keys are the learner's, in their ranges; the rollout size, which the schedule is built from, stays
  expectRefused(base + "pgmorl_plus:\n  warmup_learner:\n    gama: 0.9\n", "wu_key",
                {"pgmorl_plus/warmup_learner/gama", "not a known key", "did you mean gamma"});
  expectRefused(base + "pgmorl_plus:\n  warmup_learner:\n    gamma: 0\n", "wu_range",
                {"pgmorl_plus/warmup_learner/gamma", "(0, 1]"});
  expectRefused(base + "pgmorl_plus:\n  warmup_learner:\n    steps_per_env: 1024\n", "wu_steps",
                {"pgmorl_plus/warmup_learner/steps_per_env", "cannot differ in the warm-up"});
  expectRefused(base + "pgmorl_plus:\n  warmup_learner:\n    num_envs: 8\n", "wu_envs",
                {"pgmorl_plus/warmup_learner/num_envs", "cannot differ in the warm-up"});
  expectRefused(base + "pgmorl_plus:\n  warmup_learner:\n    eval_episodes: 3\n", "wu_eval",
                {"pgmorl_plus/warmup_learner/eval_episodes", "evaluated alike"});
  expectRefused(base + "pgmorl_plus:\n  warmup_learner: 3\n", "wu_scalar", {"pgmorl_plus/warmup_learner", "expected a map"});
  expectRefused(base + "pgmorl_plus:\n  warmup:\n    gamma: 0.9\n", "wu_section",
                {"pgmorl_plus/warmup", "not a known key", "known: gap_fill_iterations, learner, warmup_learner, warmup_starts"});
}

// pgmorl_plus/gap_fill_iterations: iterations per task left for gap filling, for pgmorl_plus only, the
// learning rate's schedule unchanged (the
// schedule's arithmetic is test_schedule's); out of range, or more than a profile's budget holds
// beside the warm-up, is refused naming the keys and the profile.
TEST(Config, PgmorlPlusGapFillingShortensItsGenerationsOnly) {
  using pgmorl_evolution::Algorithm;
  const std::string base = slurp(kDir + "/half_cheetah_v2.yaml");
  ASSERT_EQ(base.find("pgmorl_plus:"), std::string::npos) << "the test needs a config without the section";
  const std::string path = writeTemp(base + "pgmorl_plus:\n  gap_fill_iterations: 5\n", "plus_gap");
  const auto c = loadProblemConfig(path);
  std::remove(path.c_str());
  EXPECT_EQ(c.plus_gap_fill_iterations, 5);
  EXPECT_EQ(loadProblemConfig(kDir + "/half_cheetah_v2.yaml").plus_gap_fill_iterations, 0);
  // MO-HalfCheetah-v2's paper budget: T_total 610, m_w 80, m_t 20: 525 iterations of generations
  const auto plus = c.run("paper", Algorithm::kPgmorlPlus);
  EXPECT_EQ(plus.evolution.schedule.gap_fill_iters, 5);
  EXPECT_EQ(plus.evolution.schedule.total_iters, 610);
  EXPECT_EQ(plus.evolution.schedule.stageEnds().back(), 605);
  EXPECT_EQ(plus.evolution.schedule.lineageIters(), 610);  // the learning rate as without gap filling
  EXPECT_EQ(plus.learner.total_iterations, 610);
  EXPECT_EQ(plus.evolution.schedule.numGenerations(), 27);  // 26 of 20 and one of 5
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kMoead}) {
    const auto r = c.run("paper", a);
    EXPECT_EQ(r.evolution.schedule.gap_fill_iters, 0);
    EXPECT_EQ(r.evolution.schedule.lineageIters(), 610);
  }
  expectRefused(base + "pgmorl_plus:\n  gap_fill_iterations: -1\n", "gap_neg", {"pgmorl_plus/gap_fill_iterations", "0"});
  expectRefused(base + "pgmorl_plus:\n  gap_fill_iterations: 2.5\n", "gap_real", {"pgmorl_plus/gap_fill_iterations"});
  // the quick profile's 60 iterations (warm-up 30) hold 30 of gap filling, not 31; the paper's hold 31
  const std::string big_path = writeTemp(base + "pgmorl_plus:\n  gap_fill_iterations: 31\n", "plus_gap_big");
  const auto big = loadProblemConfig(big_path);
  std::remove(big_path.c_str());
  EXPECT_EQ(big.run("paper", Algorithm::kPgmorlPlus).evolution.schedule.gap_fill_iters, 31);
  EXPECT_EQ(big.run("quick", Algorithm::kPgmorl).evolution.schedule.gap_fill_iters, 0);
  try {
    big.run("quick", Algorithm::kPgmorlPlus);
    ADD_FAILURE() << "31 iterations of gap filling fit the quick budget";
  } catch (const pgmorl_evolution::ConfigError& e) {
    const std::string what = e.what();
    for (const char* want : {"pgmorl_plus/gap_fill_iterations = 31", "profile_quick", "60 iterations per task"})
      EXPECT_NE(what.find(want), std::string::npos) << what;
  }
}

// pgmorl_plus/warmup_starts: several fresh policies per warm-up weight, for pgmorl_plus only, with the
// budget kept (the schedule's own arithmetic is test_schedule's); a count out of range, or one whose
// warm-up needs more than a profile's budget, is refused naming the key; one that fills the budget
// exactly runs the warm-up only.
TEST(Config, PgmorlPlusWarmupStartsShortenItsGenerationsOnly) {
  using pgmorl_evolution::Algorithm;
  const std::string base = slurp(kDir + "/half_cheetah_v2.yaml");
  ASSERT_EQ(base.find("pgmorl_plus:"), std::string::npos) << "the test needs a config without the section";
  const std::string path = writeTemp(base + "pgmorl_plus:\n  warmup_starts: 2\n", "plus_starts");
  const auto c = loadProblemConfig(path);
  std::remove(path.c_str());
  EXPECT_EQ(c.plus_warmup_starts, 2);
  EXPECT_EQ(loadProblemConfig(kDir + "/half_cheetah_v2.yaml").plus_warmup_starts, 1);
  // MO-HalfCheetah-v2's paper budget: T_total 610, m_w 80, m_t 20
  const auto plus = c.run("paper", Algorithm::kPgmorlPlus);
  EXPECT_EQ(plus.evolution.schedule.warmup_starts, 2);
  EXPECT_EQ(plus.evolution.schedule.total_iters, 610);
  EXPECT_EQ(plus.evolution.schedule.lineageIters(), 530);
  EXPECT_EQ(plus.learner.total_iterations, 530);  // the learning rate reaches its end with the last stage
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kMoead, Algorithm::kRandom}) {
    const auto r = c.run("paper", a);
    EXPECT_EQ(r.evolution.schedule.warmup_starts, 1);
    EXPECT_EQ(r.evolution.schedule.lineageIters(), 610);
    EXPECT_EQ(r.learner.total_iterations, 610);
  }
  expectRefused(base + "pgmorl_plus:\n  warmup_starts: 0\n", "starts_zero", {"pgmorl_plus/warmup_starts", "1"});
  expectRefused(base + "pgmorl_plus:\n  warmup_starts: 17\n", "starts_big", {"pgmorl_plus/warmup_starts", "16"});
  expectRefused(base + "pgmorl_plus:\n  warmup_starts: 1.5\n", "starts_real", {"pgmorl_plus/warmup_starts"});
  // 7 starts: the paper's 610 iterations hold a warm-up of 7 x 80 and 50 of generations; the quick
  // profile's 60 (warm-up 30) cannot hold its 7 x 30
  const std::string tight_path = writeTemp(base + "pgmorl_plus:\n  warmup_starts: 7\n", "plus_tight");
  const auto tight = loadProblemConfig(tight_path);
  std::remove(tight_path.c_str());
  EXPECT_EQ(tight.run("paper", Algorithm::kPgmorlPlus).evolution.schedule.lineageIters(), 130);
  EXPECT_EQ(tight.run("quick", Algorithm::kPgmorl).evolution.schedule.warmup_starts, 1);
  // 2 starts fill the quick profile's 60 iterations exactly: the warm-up is the whole run
  const auto quick2 = c.run("quick", Algorithm::kPgmorlPlus).evolution.schedule;
  EXPECT_EQ(quick2.warmup_starts, 2);
  EXPECT_TRUE(quick2.generation_lengths.empty());
  EXPECT_EQ(quick2.lineageIters(), 30);
  try {
    tight.run("quick", Algorithm::kPgmorlPlus);
    ADD_FAILURE() << "7 warm-up starts fit the quick budget";
  } catch (const pgmorl_evolution::ConfigError& e) {
    const std::string what = e.what();
    for (const char* want : {"pgmorl_plus/warmup_starts = 7", "profile_quick", "7 starts x 30"})
      EXPECT_NE(what.find(want), std::string::npos) << what;
  }
}
