// pgmorl_pick: chooses an archived policy of a run from its output folder alone.
//   pgmorl_pick OUTPUT_DIR --objectives 2500,3000,-500 [--raw]   nearest objective vector
//   pgmorl_pick OUTPUT_DIR --weight 0.6,0.3,0.1                  best weighted sum of the min-max
//                                                                normalised objectives
//   pgmorl_pick OUTPUT_DIR --list                                every archived policy
// --path-only prints only the chosen policy file (for policy:=$(pgmorl_pick ...)).
// Exit status: 0 found, 2 bad input (no manifest, malformed manifest, wrong vector length).
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/policy_pick.h"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: pgmorl_pick OUTPUT_DIR (--objectives F1,F2[,F3] [--raw] | --weight W1,W2[,W3] | --list) "
               "[--path-only]\n");
}

std::vector<double> parseVector(const std::string& opt, const std::string& s) {
  std::vector<double> v;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = s.find(',', start);
    const std::string tok = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    char* e = nullptr;
    const double x = std::strtod(tok.c_str(), &e);
    if (tok.empty() || *e != '\0' || !std::isfinite(x))
      throw std::invalid_argument(opt + ": '" + tok + "' is not a finite number (expected e.g. 0.5,0.5)");
    v.push_back(x);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return v;
}

void printEntry(const pgmorl::Manifest& m, const pgmorl::ManifestEntry& e) {
  std::printf("policy_id %lld generation %lld file %s\n  objectives", static_cast<long long>(e.policy_id),
              static_cast<long long>(e.generation), e.file.c_str());
  for (size_t i = 0; i < e.objectives.size(); ++i) std::printf(" %s=%.6g", m.objective_names[i].c_str(), e.objectives[i]);
  std::printf("\n  weight");
  for (double w : e.weight) std::printf(" %.4g", w);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir, mode;
  std::vector<double> vec;
  bool raw = false, path_only = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--objectives" || a == "--weight") {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        if (!mode.empty()) throw std::invalid_argument("give only one of --objectives, --weight, --list");
        mode = a;
        vec = parseVector(a, argv[++i]);
      } else if (a == "--list") {
        if (!mode.empty()) throw std::invalid_argument("give only one of --objectives, --weight, --list");
        mode = a;
      } else if (a == "--raw") {
        raw = true;
      } else if (a == "--path-only") {
        path_only = true;
      } else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option " + a);
      } else if (dir.empty()) {
        dir = a;
      } else {
        throw std::invalid_argument("more than one output folder given: " + dir + ", " + a);
      }
    }
    if (dir.empty()) throw std::invalid_argument("the output folder of a run is required");
    if (mode.empty()) throw std::invalid_argument("give --objectives, --weight or --list");
    const pgmorl::Manifest m = pgmorl::readManifest(dir);
    if (mode == "--list") {
      std::printf("%zu archived policies in %s\n", m.entries.size(), m.path.c_str());
      for (const auto& e : m.entries) printEntry(m, e);
      return 0;
    }
    double score = 0.0;
    const size_t k = mode == "--objectives" ? pgmorl::pickNearestObjectives(m, vec, !raw, &score)
                                            : pgmorl::pickForPreference(m, vec, &score);
    if (path_only) {
      std::printf("%s\n", m.entries[k].file.c_str());
      return 0;
    }
    std::printf("%s of %zu archived policies (%s):\n",
                mode == "--objectives" ? (raw ? "nearest (raw distance)" : "nearest (range-normalised distance)")
                                       : "best for the preference",
                m.entries.size(), m.path.c_str());
    printEntry(m, m.entries[k]);
    std::printf("  %s %.6g\n", mode == "--objectives" ? "distance" : "normalised utility", score);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_pick: %s\n", e.what());
    usage();
    return 2;
  }
}
