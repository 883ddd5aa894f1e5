// bench_tsne: wall time of the exact t-SNE (default parameters: perplexity 50, learning rate 50,
// 2000 iterations) and of k-means with the silhouette choice of k on n synthetic policies.
//   bench_tsne [n 3000] [dim 200] [iterations 2000]
// The data: n points in 6 Gaussian clusters in `dim` dimensions (one thread; the cost is O(n^2)
// per iteration, so the time scales with n^2 x iterations). CPU time is printed beside wall time
// because a shared machine stretches the latter.
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <random>

#include "pgmorl/analysis/clustering.h"
#include "pgmorl/analysis/embedding.h"

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 3000;
  const int dim = argc > 2 ? std::atoi(argv[2]) : 200;
  const int iters = argc > 3 ? std::atoi(argv[3]) : 2000;
  if (n < 200 || dim < 1 || iters < 1) {
    std::fprintf(stderr, "usage: bench_tsne [n >= 200] [dim >= 1] [iterations >= 1]\n");
    return 2;
  }
  std::mt19937_64 g(0);
  std::normal_distribution<double> nd(0, 1);
  pgmorl::analysis::Matrix x(n, dim);
  std::vector<int> truth(n);
  for (int i = 0; i < n; ++i) {
    truth[i] = i % 6;
    for (int d = 0; d < dim; ++d) x(i, d) = nd(g) + (d == truth[i] ? 8.0 : 0.0);
  }
  pgmorl::analysis::TsneOptions o;
  o.iterations = iters;
  const std::clock_t c0 = std::clock();
  const auto r = pgmorl::analysis::tsne(x, o);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const auto ck = pgmorl::analysis::chooseK(r.embedding, 8, 10, 0);
  std::printf("t-SNE n=%d dim=%d iterations=%d: %.1f s wall, %.1f s CPU (%.2f ms CPU per iteration), KL %.4f; "
              "k-means chose k=%d, ARI vs truth %.4f\n",
              n, dim, iters, r.seconds, cpu, 1e3 * cpu / iters, r.kl, ck.k,
              pgmorl::analysis::adjustedRandIndex(truth, ck.best.labels));
  return 0;
}
