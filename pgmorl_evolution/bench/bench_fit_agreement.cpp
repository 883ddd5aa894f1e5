// Benchmark of faithfulness: do our hyperbolic fits end where the PGMORL authors' fits ended, on
// the data sets their own selection code fitted? The fits come from
//   scripts/reference_selection_replay.py HIST_DIR REF_REPO --fits FITS.txt
// which records every scipy least_squares call of their prediction model (its inputs and its end
// point). Each data set is refitted here by fitHyperbolicTrf (the reference_trf setting) and, with
// --multistart, by fitHyperbolic, and compared: the same minimum (cost within 1e-4 relative and
// every parameter within 1e-3 of its bound range), or ours lower / higher. A node's fit recurs
// over stages while its neighbourhood is unchanged, so distinct data sets are counted too.
// Usage: bench_fit_agreement FITS.txt [--multistart] [--show N (differences listed, default 20)]
// Line format: stage node objective n cost A a b c x_1..x_n y_1..y_n s_1..s_n
// Exit status 0, or 2 on an unreadable or malformed file.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl_evolution/prediction.h"

namespace {

struct Record {
  int stage = 0, node = 0, objective = 0;
  double cost = 0, p[4] = {0, 0, 0, 0};
  std::vector<double> xs, ys, ss;
};

bool parse(const std::string& line, Record& r) {
  std::istringstream is(line);
  int n = 0;
  if (!(is >> r.stage >> r.node >> r.objective >> n >> r.cost >> r.p[0] >> r.p[1] >> r.p[2] >> r.p[3]) || n < 1)
    return false;
  for (auto* v : {&r.xs, &r.ys, &r.ss}) {
    v->resize(static_cast<std::size_t>(n));
    for (double& x : *v)
      if (!(is >> x)) return false;
  }
  std::string extra;
  return !(is >> extra);
}

struct Tally {
  int same = 0, lower = 0, higher = 0, shown = 0;
  std::set<std::string> distinct_all, distinct_same;
};

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  bool multistart = false;
  int show = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--multistart") {
      multistart = true;
    } else if (a == "--show" && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < 0) {
        std::fprintf(stderr, "bench_fit_agreement: --show wants a count >= 0, got %s\n", argv[i]);
        return 2;
      }
      show = static_cast<int>(v);
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: bench_fit_agreement FITS.txt [--multistart] [--show N]\n");
      return 0;
    } else if (path.empty() && a[0] != '-') {
      path = a;
    } else {
      std::fprintf(stderr, "bench_fit_agreement: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (path.empty()) {
    std::fprintf(stderr, "usage: bench_fit_agreement FITS.txt [--multistart] [--show N]\n");
    return 2;
  }
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bench_fit_agreement: cannot read %s\n", path.c_str());
    return 2;
  }
  Tally trf, ms;
  std::string line;
  int lineno = 0, count = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    Record r;
    if (!parse(line, r)) {
      std::fprintf(stderr, "bench_fit_agreement: %s line %d: expected 'stage node objective n cost A a b c' and "
                   "3n values\n", path.c_str(), lineno);
      return 2;
    }
    ++count;
    // the data set itself (everything after the authors' result) identifies a recurring fit
    std::istringstream is(line);
    std::string tok, key;
    for (int k = 0; is >> tok; ++k)
      if (k >= 9) key += tok + ' ';
    auto tally = [&](Tally& t, const pgmorl_evolution::FitResult& f, const char* name) {
      t.distinct_all.insert(key);
      if (pgmorl_evolution::sameFitMinimum(f, r.cost, {r.p[0], r.p[1], r.p[2], r.p[3]}, r.ys)) {
        ++t.same;
        t.distinct_same.insert(key);
        return;
      }
      (f.cost < r.cost ? t.lower : t.higher)++;
      if (t.shown++ < show)
        std::printf("  %s differs: stage %d node %d objective %d (%zu samples): ours %.8g at (%g, %g, %g, %g) [%s], "
                    "theirs %.8g at (%g, %g, %g, %g)\n", name, r.stage, r.node, r.objective, r.xs.size(), f.cost,
                    f.params.A, f.params.a, f.params.b, f.params.c, f.message.c_str(), r.cost, r.p[0], r.p[1], r.p[2],
                    r.p[3]);
    };
    try {
      tally(trf, pgmorl_evolution::fitHyperbolicTrf(r.xs, r.ys, r.ss), "reference_trf");
      if (multistart) tally(ms, pgmorl_evolution::fitHyperbolic(r.xs, r.ys, r.ss), "multistart");
    } catch (const std::invalid_argument& e) {  // non-finite samples
      std::fprintf(stderr, "bench_fit_agreement: %s line %d: %s\n", path.c_str(), lineno, e.what());
      return 2;
    }
  }
  auto report = [&](const Tally& t, const char* name) {
    std::printf("%s: same minimum as the authors' fit on %d of %d fits (%.2f %%; ours lower %d, higher %d); "
                "distinct data sets %zu of %zu\n", name, t.same, count, count ? 100.0 * t.same / count : 0.0, t.lower,
                t.higher, t.distinct_same.size(), t.distinct_all.size());
  };
  report(trf, "reference_trf");
  if (multistart) report(ms, "multistart");
  return 0;
}
