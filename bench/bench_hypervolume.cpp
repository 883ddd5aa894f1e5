// Hypervolume benchmark: time of pgmorl::hypervolume for N = 1e2..1e5 mutually non-dominated
// points (unit-sphere octant) for m = 2 and 3, with the growth ratio per 10x N next to the
// N log N ratio; WFG for m = 4 on small N; and fast vs brute-force agreement on small fronts.
// Usage: bench_hypervolume [max_N (default 100000)]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <ctime>
#include <vector>

#include "pgmorl/hypervolume.h"

namespace {

pgmorl::Front sphereOctant(int n, int m, uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> nrm(0.0, 1.0);
  pgmorl::Front f(n, pgmorl::Objectives(m));
  for (auto& p : f) {
    double s = 0.0;
    for (auto& v : p) {
      v = std::fabs(nrm(gen)) + 1e-12;
      s += v * v;
    }
    for (auto& v : p) v /= std::sqrt(s);
  }
  return f;
}

// CPU time of this thread [s] (not wall time: the machine is shared, and a descheduled thread
// accumulates none).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Minimum thread CPU time of one call [s] over at least 5 calls and about 0.3 s. Before each call the
// front is rebuilt (untimed) in a new random point order: re-timing one identical input would
// let the branch predictor learn it for small N; rebuilding keeps the points as contiguous and
// as warm in cache as a front that a caller has just built.
double timeHv(const pgmorl::Front& f, double& hv) {
  std::mt19937_64 gen(f.size());
  std::vector<double> times;
  double total = 0.0;
  hv = pgmorl::hypervolume(f);
  std::vector<std::size_t> perm(f.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  for (std::size_t r = 0; (r < 5 || total < 0.3) && r < 20000; ++r) {
    std::shuffle(perm.begin(), perm.end(), gen);
    pgmorl::Front g;  // freshly allocated in the new order, like a front a caller just built
    g.reserve(f.size());
    for (std::size_t i : perm) g.push_back(f[i]);
    const double t0 = threadCpuSeconds();
    const double v = pgmorl::hypervolume(g);
    const double dt = threadCpuSeconds() - t0;
    if (v != hv) std::printf("  (order changed the result by %.3g)\n", v - hv);
    times.push_back(dt);
    total += dt;
  }
  return *std::min_element(times.begin(), times.end());
}

}  // namespace

int main(int argc, char** argv) {
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 100000;
  std::printf("Hypervolume time, N points on the unit-sphere octant (all non-dominated), ref = 0\n");
  std::printf("(thread CPU time, min over >= 5 calls filling >= 0.3 s, front rebuilt in a new random order before each call;\n ratio = t(N)/t(N/10); N log N ratio = 10 log(N)/log(N/10))\n");
  std::printf("%3s %8s %12s %16s %8s %12s %16s\n", "m", "N", "time [ms]", "hypervolume", "ratio",
              "NlogN ratio", "ns / (N log2 N)");
  for (int m = 2; m <= 3; ++m) {
    double prev = 0.0;
    for (int n = 100; n <= max_n; n *= 10) {
      double hv = 0.0;
      const double t = timeHv(sphereOctant(n, m, 42 + n), hv);
      const double per = t * 1e9 / (n * std::log2(double(n)));
      if (prev > 0.0) {
        std::printf("%3d %8d %12.4f %16.10f %8.2f %12.2f %16.2f\n", m, n, t * 1e3, hv, t / prev,
                    10.0 * std::log(double(n)) / std::log(n / 10.0), per);
      } else {
        std::printf("%3d %8d %12.4f %16.10f %8s %12s %16.2f\n", m, n, t * 1e3, hv, "-", "-", per);
      }
      prev = t;
    }
  }
  std::printf("\nm = 4 (WFG, slicing down to the 3-D sweep)\n");
  for (int n : {100, 300, 1000}) {
    if (n > max_n) break;
    double hv = 0.0;
    const double t = timeHv(sphereOctant(n, 4, 7 + n), hv);
    std::printf("%3d %8d %12.4f %16.10f\n", 4, n, t * 1e3, hv);
  }
  std::printf("\nFast vs brute force (grid counting), random fronts with dominated points:\n");
  std::printf("%3s %6s %22s %22s %10s\n", "m", "N", "fast", "brute force", "|diff|");
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int m = 2; m <= 4; ++m) {
    const int n = m == 4 ? 25 : 60;
    pgmorl::Front f = sphereOctant(n / 2, m, 100 + m);
    for (int i = 0; i < n / 2; ++i) {
      pgmorl::Objectives p(m);
      for (auto& v : p) v = u(gen);
      f.push_back(p);
    }
    const double fast = pgmorl::hypervolume(f), brute = pgmorl::hypervolumeBruteForce(f);
    worst = std::max(worst, std::fabs(fast - brute));
    std::printf("%3d %6zu %22.16f %22.16f %10.2e\n", m, f.size(), fast, brute, std::fabs(fast - brute));
  }
  std::printf("max |fast - brute| = %.2e\n", worst);
  return worst < 1e-9 ? 0 : 1;
}
