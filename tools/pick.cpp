// pgmorl_pick: chooses an archived policy of a run from its output folder alone.
//   pgmorl_pick OUTPUT_DIR --objectives 2500,3000,-500 [--raw]   nearest objective vector
//   pgmorl_pick OUTPUT_DIR --weight 0.6,0.3,0.1                  best weighted sum of the min-max
//                                                                normalised objectives
//   pgmorl_pick OUTPUT_DIR --list                                every archived policy
// --path-only prints only the chosen policy file (for policy:=$(pgmorl_pick ...)).
// --interpolate --out FILE (with --objectives or --weight): a policy anywhere on the continuous
//   front of the run's policy families (families.csv from pgmorl_analyze, or --families FILE):
//   --objectives: the segment/triangle of a family whose projection holds the target (refused when
//   the target lies more than --tolerance, normalised, off the front); --weight: the front point in
//   that direction of the normalised objectives. Its corners' parameters are blended (see
//   pgmorl/analysis/continuous_front.h) and saved to FILE. A target between two families (the
//   paper's hard switch) is reported; FILE then gets the corner policy of largest coefficient
//   unless --blend-across asks for the cross-family blend.
// Exit status: 0 found, 2 bad input (no manifest, malformed manifest, wrong vector length, no or
// stale families file, target off the front).
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/analysis/families.h"
#include "pgmorl/policy_pick.h"
#include <filesystem>

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: pgmorl_pick OUTPUT_DIR (--objectives F1,F2[,F3] [--raw] | --weight W1,W2[,W3] | --list) "
               "[--path-only]\n"
               "       pgmorl_pick OUTPUT_DIR (--objectives F1,F2[,F3] | --weight W1,W2[,W3]) --interpolate --out FILE\n"
               "                   [--families FILE] [--tolerance 0.05] [--blend-across] [--path-only]\n");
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

// --interpolate: writes the blended policy and prints where it lies; returns the exit status.
int interpolate(const pgmorl::Manifest& m, const std::string& mode, const std::vector<double>& vec,
                const std::string& families, const std::string& out, double tolerance, bool blend_across,
                bool path_only) {
  namespace an = pgmorl::analysis;
  const std::string fam_path = families.empty()
                                   ? (std::filesystem::path(m.path).parent_path() / "families.csv").string()
                                   : families;
  const std::vector<int> fam = an::readFamilies(fam_path, m);
  std::vector<std::vector<double>> objectives;
  for (const auto& e : m.entries) objectives.push_back(e.objectives);
  const an::ContinuousFront front(objectives, fam);
  const an::FrontLocation loc = mode == "--objectives" ? front.locate(vec) : front.locatePreference(vec);
  if (!loc.found)
    throw std::invalid_argument(mode == "--objectives"
                                    ? "the target is off the continuous front (outside every family's segments/triangles "
                                      "and every boundary between families)"
                                    : "the preference direction misses the continuous front");
  if (mode == "--objectives" && loc.offset > tolerance) {
    std::string near;
    for (double v : loc.on_front) near += (near.empty() ? "" : ",") + std::to_string(v);
    throw std::invalid_argument("the target lies " + std::to_string(loc.offset) +
                                " (normalised objectives) off the continuous front, more than --tolerance " +
                                std::to_string(tolerance) + "; the front point below it is " + near);
  }
  const an::FrontElement& el = *loc.element;
  std::vector<const pgmorl::PolicyState*> corners;
  std::vector<pgmorl::PolicyState> loaded;
  loaded.reserve(el.vertices.size());
  for (int v : el.vertices) loaded.push_back(pgmorl::PolicyState::load(m.entries[v].file));
  for (const auto& p : loaded) corners.push_back(&p);
  const bool inter = el.family < 0;
  size_t top = 0;
  for (size_t k = 1; k < loc.coefficients.size(); ++k)
    if (loc.coefficients[k] > loc.coefficients[top]) top = k;
  pgmorl::PolicyState result = (inter && !blend_across) ? loaded[top] : an::blendPolicies(corners, loc.coefficients);
  result.save(out);
  if (path_only) {
    std::printf("%s\n", out.c_str());
  } else {
    if (inter) {
      std::string fs;
      for (int v : el.vertices) fs += (fs.empty() ? "" : ", ") + std::to_string(fam[v]);
      std::printf("the target falls between families (%s): no family's continuous front covers it, so a hard switch\n"
                  "between families is needed there; %s\n",
                  fs.c_str(),
                  blend_across ? "blending across families anyway (--blend-across): expect large errors"
                               : "returning the corner policy of largest coefficient (--blend-across blends instead)");
    } else {
      std::printf("on the continuous front of family %d\n", el.family);
    }
    std::printf("  corners:");
    for (size_t k = 0; k < el.vertices.size(); ++k)
      std::printf(" policy %lld (family %d) x %.4f", static_cast<long long>(m.entries[el.vertices[k]].policy_id),
                  fam[el.vertices[k]], loc.coefficients[k]);
    std::printf("\n  front point");
    for (size_t i = 0; i < loc.on_front.size(); ++i)
      std::printf(" %s=%.6g", m.objective_names[i].c_str(), loc.on_front[i]);
    if (mode == "--objectives") std::printf("\n  offset from the target %.4g (normalised)", loc.offset);
    std::printf("\n  wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir, mode, families, out;
  std::vector<double> vec;
  bool raw = false, path_only = false, interp = false, blend_across = false;
  double tolerance = 0.05;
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
      } else if (a == "--interpolate") {
        interp = true;
      } else if (a == "--blend-across") {
        blend_across = true;
      } else if (a == "--families" || a == "--out" || a == "--tolerance") {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        const std::string v = argv[++i];
        if (a == "--families") families = v;
        if (a == "--out") out = v;
        if (a == "--tolerance") {
          const std::vector<double> t = parseVector(a, v);
          if (t.size() != 1 || t[0] < 0) throw std::invalid_argument("--tolerance needs one number >= 0");
          tolerance = t[0];
        }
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
    if (interp && (mode == "--list" || out.empty()))
      throw std::invalid_argument("--interpolate needs --objectives or --weight and --out FILE");
    const pgmorl::Manifest m = pgmorl::readManifest(dir);
    if (interp) return interpolate(m, mode, vec, families, out, tolerance, blend_across, path_only);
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
