#pragma once
// Number parsing of the learner package's command-line tools (pgmorl_meta, pgmorl_hyper): each
// refuses anything that is not wholly a number of its kind, naming the option.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace pgmorl_learner {
namespace cli {

struct BadArg : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

inline uint64_t parseU64(const std::string& opt, const std::string& s) {
  errno = 0;
  char* e = nullptr;
  if (s.empty() || s[0] == '-') throw BadArg(opt + ": '" + s + "' is not a non-negative integer");
  const unsigned long long v = std::strtoull(s.c_str(), &e, 10);
  if (*e != '\0' || errno == ERANGE) throw BadArg(opt + ": '" + s + "' is not a non-negative integer");
  return v;
}

inline int parseInt(const std::string& opt, const std::string& s) {
  const uint64_t v = parseU64(opt, s);
  if (v > 1000000000ULL) throw BadArg(opt + ": " + s + " is too large");
  return static_cast<int>(v);
}

inline double parseDouble(const std::string& opt, const std::string& s) {
  char* e = nullptr;
  const double v = std::strtod(s.c_str(), &e);
  if (s.empty() || *e != '\0' || !std::isfinite(v)) throw BadArg(opt + ": '" + s + "' is not a finite number");
  return v;
}

using ValuedOptions = std::map<std::string, std::function<void(const std::string&)>>;

// The options every learner tool takes, for a Config with problem, env_steps, seed and num_threads:
// --problem, --env-steps, --seed, --out (into `out`) and --threads. `have_steps` is set when
// --env-steps is given, since 0 is a value and cannot mark its absence. The references must outlive
// the map.
template <class Config>
ValuedOptions commonOptions(Config& cfg, std::string& out, bool& have_steps) {
  return {
      {"--problem", [&cfg](const std::string& v) { cfg.problem = v; }},
      {"--env-steps",
       [&cfg, &have_steps](const std::string& v) {
         cfg.env_steps = parseU64("--env-steps", v);
         have_steps = true;
       }},
      {"--seed", [&cfg](const std::string& v) { cfg.seed = parseU64("--seed", v); }},
      {"--out", [&out](const std::string& v) { out = v; }},
      {"--threads", [&cfg](const std::string& v) { cfg.num_threads = parseInt("--threads", v); }},
  };
}

// Throws BadArg naming --problem or --env-steps when the command line left it out.
template <class Config>
void requireProblemAndSteps(const Config& cfg, bool have_steps) {
  if (cfg.problem.empty()) throw BadArg("--problem is required (e.g. MO-Swimmer-v2)");
  if (!have_steps) throw BadArg("--env-steps is required");
}

// Walks argv: a name in `flags` calls its function, a name in `valued` calls its function with the
// argument after it. Returns false when -h or --help is given (the caller prints its usage), true
// otherwise. Throws BadArg on an unknown name or a value missing at the end.
inline bool parseArgs(int argc, char** argv,
                      const ValuedOptions& valued,
                      const std::map<std::string, std::function<void()>>& flags = {}) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") return false;
    if (const auto f = flags.find(a); f != flags.end()) {
      f->second();
    } else if (const auto v = valued.find(a); v != valued.end()) {
      if (i + 1 >= argc) throw BadArg(a + " needs a value");
      v->second(argv[++i]);
    } else {
      throw BadArg("unknown argument '" + a + "'");
    }
  }
  return true;
}

}  // namespace cli
}  // namespace pgmorl_learner
