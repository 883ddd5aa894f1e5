#include "pgmorl/analysis/embedding.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pgmorl/rng.h"

namespace pgmorl::analysis {

namespace {

constexpr double kMachineEps = 2.220446049250313e-16;

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void needRows(const Matrix& x, int min_rows, const char* who) {
  if (x.rows() < min_rows)
    throw std::invalid_argument(std::string(who) + ": needs at least " + std::to_string(min_rows) +
                                " samples, got " + std::to_string(x.rows()));
  if (!x.allFinite()) throw std::invalid_argument(std::string(who) + ": the input has non-finite entries");
}

// Makes the entry of largest magnitude in every column positive (one fixed sign per axis, so that
// results compare across runs and libraries up to nothing).
void fixSigns(Matrix& m) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    Eigen::Index r = 0;
    m.col(c).cwiseAbs().maxCoeff(&r);
    if (m(r, c) < 0) m.col(c) = -m.col(c);
  }
}

// Indices of the k nearest other rows of every row (ascending distance, ties by index).
std::vector<std::vector<int>> nearestNeighbours(const Matrix& sq, int k) {
  const int n = static_cast<int>(sq.rows());
  std::vector<std::vector<int>> out(n);
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) {
    idx.clear();
    for (int j = 0; j < n; ++j)
      if (j != i) idx.push_back(j);
    std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int a, int b) {
      return sq(i, a) < sq(i, b) || (sq(i, a) == sq(i, b) && a < b);
    });
    out[i].assign(idx.begin(), idx.begin() + k);
  }
  return out;
}

// Gradient of KL(P || Q) with P scaled by p_scale (the early exaggeration) into grad (n x 2).
void tsneGradient(const Matrix& p, const Matrix& y, double p_scale, Matrix& grad) {
  const Eigen::Index n = y.rows();
  double z = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
      z += 2.0 / (1.0 + dx * dx + dy * dy);
    }
  grad.setZero(n, 2);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
      const double w = 1.0 / (1.0 + dx * dx + dy * dy);
      const double q = std::max(w / z, kMachineEps);
      const double f = 4.0 * (p_scale * p(i, j) - q) * w;
      grad(i, 0) += f * dx;
      grad(i, 1) += f * dy;
      grad(j, 0) -= f * dx;
      grad(j, 1) -= f * dy;
    }
}

// Top-`dims` eigenpairs of a symmetric matrix, largest first.
void topEigen(const Matrix& k, int dims, Eigen::VectorXd& vals, Matrix& vecs) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(k);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigen-decomposition did not converge");
  const Eigen::Index n = k.rows();
  vals.resize(dims);
  vecs.resize(n, dims);
  for (int c = 0; c < dims; ++c) {
    vals(c) = es.eigenvalues()(n - 1 - c);
    vecs.col(c) = es.eigenvectors().col(n - 1 - c);
  }
}

}  // namespace

void TsneOptions::validate() const {
  auto bad = [](const std::string& w) { throw std::invalid_argument("TsneOptions: " + w); };
  if (!(perplexity > 1.0) || !std::isfinite(perplexity)) bad("perplexity must be > 1, got " + std::to_string(perplexity));
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate))
    bad("learning_rate must be > 0, got " + std::to_string(learning_rate));
  if (iterations < 1) bad("iterations must be >= 1, got " + std::to_string(iterations));
  if (!(early_exaggeration >= 1.0)) bad("early_exaggeration must be >= 1");
  if (exaggeration_iterations < 0) bad("exaggeration_iterations must be >= 0");
}

Matrix squaredDistances(const Matrix& x) {
  const Eigen::VectorXd sq = x.rowwise().squaredNorm();
  Matrix d = (-2.0 * x * x.transpose()).colwise() + sq;
  d.rowwise() += sq.transpose();
  // the expansion can leave tiny negatives and a non-zero diagonal: exact values where known
  d = d.cwiseMax(0.0);
  d.diagonal().setZero();
  return d;
}

Matrix tsneJointProbabilities(const Matrix& sq_dist, double perplexity) {
  const Eigen::Index n = sq_dist.rows();
  if (sq_dist.cols() != n) throw std::invalid_argument("tsneJointProbabilities: distance matrix is not square");
  if (!(static_cast<double>(n - 1) > perplexity))
    throw std::invalid_argument("t-SNE: perplexity " + fmt(perplexity) + " needs more than " +
                                std::to_string(static_cast<long long>(std::floor(perplexity)) + 1) +
                                " samples, got " + std::to_string(n) + " (lower --perplexity)");
  const double target = std::log(perplexity);
  Matrix cond = Matrix::Zero(n, n);
  std::vector<double> pr(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    // entropy and normalisation are invariant to shifting the distances: subtracting the row's
    // smallest one keeps exp() from underflowing on the large distances of parameter vectors
    double dmin = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) dmin = std::min(dmin, sq_dist(i, j));
    double beta = 1.0, lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 200; ++step) {
      double sum = 0.0, wsum = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) {
          pr[j] = 0.0;
          continue;
        }
        const double d = sq_dist(i, j) - dmin;
        pr[j] = std::exp(-d * beta);
        sum += pr[j];
        wsum += d * pr[j];
      }
      const double h = std::log(sum) + beta * wsum / sum;
      for (Eigen::Index j = 0; j < n; ++j) cond(i, j) = pr[j] / sum;
      const double diff = h - target;
      if (std::fabs(diff) <= 1e-5) break;
      if (diff > 0) {
        lo = beta;
        beta = std::isinf(hi) ? beta * 2.0 : 0.5 * (beta + hi);
      } else {
        hi = beta;
        beta = std::isinf(lo) ? beta / 2.0 : 0.5 * (beta + lo);
      }
    }
  }
  Matrix p = cond + cond.transpose();
  p /= std::max(p.sum(), kMachineEps);
  p = p.cwiseMax(kMachineEps);
  p.diagonal().setZero();
  return p;
}

double tsneKl(const Matrix& p, const Matrix& y, Matrix* grad) {
  const Eigen::Index n = y.rows();
  if (p.rows() != n || p.cols() != n || y.cols() != 2) throw std::invalid_argument("tsneKl: P is not n x n or y not n x 2");
  double z = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
      z += 2.0 / (1.0 + dx * dx + dy * dy);
    }
  double kl = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
      const double q = std::max(1.0 / (1.0 + dx * dx + dy * dy) / z, kMachineEps);
      const double pij = p(i, j);
      if (pij > 0) kl += 2.0 * pij * std::log(std::max(pij, kMachineEps) / q);
    }
  if (grad) tsneGradient(p, y, 1.0, *grad);
  return kl;
}

TsneResult tsne(const Matrix& x, const TsneOptions& opt) {
  opt.validate();
  needRows(x, 3, "tsne");
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Index n = x.rows();
  const Matrix p = tsneJointProbabilities(squaredDistances(x), opt.perplexity);
  Matrix y(n, 2);
  if (opt.pca_init) {
    y = pca2(x);
    const double mean0 = y.col(0).mean();
    const double sd0 = std::sqrt((y.col(0).array() - mean0).square().mean());
    y *= sd0 > 0 ? 1e-4 / sd0 : 1.0;
  } else {
    pgmorl::Rng rng(opt.seed);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c) y(i, c) = 1e-4 * rng.normal();
  }
  Matrix update = Matrix::Zero(n, 2), gains = Matrix::Ones(n, 2), grad(n, 2);
  for (int it = 0; it < opt.iterations; ++it) {
    const bool exaggerated = it < opt.exaggeration_iterations;
    const double momentum = exaggerated ? 0.5 : 0.8;
    tsneGradient(p, y, exaggerated ? opt.early_exaggeration : 1.0, grad);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c) {
        double& g = gains(i, c);
        g = update(i, c) * grad(i, c) < 0.0 ? g + 0.2 : g * 0.8;
        g = std::max(g, 0.01);
        update(i, c) = momentum * update(i, c) - opt.learning_rate * g * grad(i, c);
        y(i, c) += update(i, c);
      }
  }
  TsneResult r;
  r.kl = tsneKl(p, y, nullptr);
  r.embedding = std::move(y);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Matrix pca2(const Matrix& x) {
  needRows(x, 2, "pca");
  const Matrix c = x.rowwise() - x.colwise().mean();
  // scores = U S of the centred data: the top eigenvectors of the n x n Gram matrix scaled by the
  // square roots of their eigenvalues (cheaper than the d x d covariance when d >> n)
  Eigen::VectorXd vals;
  Matrix vecs;
  topEigen(c * c.transpose(), 2, vals, vecs);
  Matrix s(x.rows(), 2);
  for (int k = 0; k < 2; ++k) s.col(k) = vecs.col(k) * std::sqrt(std::max(vals(k), 0.0));
  fixSigns(s);
  return s;
}

Matrix isomap2(const Matrix& x, int neighbours) {
  needRows(x, 3, "isomap");
  const int n = static_cast<int>(x.rows());
  if (neighbours < 1 || neighbours >= n)
    throw std::invalid_argument("isomap: neighbours must be in [1, " + std::to_string(n - 1) + "], got " +
                                std::to_string(neighbours));
  const Matrix sq = squaredDistances(x);
  const auto nb = nearestNeighbours(sq, neighbours);
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (int i = 0; i < n; ++i)
    for (int j : nb[i]) {
      const double d = std::sqrt(sq(i, j));
      adj[i].push_back({j, d});
      adj[j].push_back({i, d});
    }
  Matrix g(n, n);
  using Item = std::pair<double, int>;
  for (int s = 0; s < n; ++s) {
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    dist[s] = 0.0;
    pq.push({0.0, s});
    while (!pq.empty()) {
      const auto [d, u] = pq.top();
      pq.pop();
      if (d > dist[u]) continue;
      for (const auto& [v, w] : adj[u])
        if (d + w < dist[v]) {
          dist[v] = d + w;
          pq.push({dist[v], v});
        }
    }
    for (int t = 0; t < n; ++t) {
      if (std::isinf(dist[t]))
        throw std::invalid_argument("isomap: the " + std::to_string(neighbours) +
                                    "-nearest-neighbour graph is disconnected (raise --neighbours)");
      g(s, t) = dist[t];
    }
  }
  Matrix k = -0.5 * g.cwiseProduct(g);
  const Eigen::VectorXd rm = k.rowwise().mean();
  const double all = k.mean();
  k = (k.colwise() - rm).rowwise() - rm.transpose();
  k.array() += all;
  Eigen::VectorXd vals;
  Matrix vecs;
  topEigen(k, 2, vals, vecs);
  Matrix e(n, 2);
  for (int c = 0; c < 2; ++c) e.col(c) = vecs.col(c) * std::sqrt(std::max(vals(c), 0.0));
  fixSigns(e);
  return e;
}

Matrix lle2(const Matrix& x, int neighbours, double reg) {
  needRows(x, 4, "lle");
  const int n = static_cast<int>(x.rows());
  if (neighbours < 2 || neighbours >= n)
    throw std::invalid_argument("lle: neighbours must be in [2, " + std::to_string(n - 1) + "], got " +
                                std::to_string(neighbours));
  const auto nb = nearestNeighbours(squaredDistances(x), neighbours);
  Matrix w = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    Matrix z(neighbours, x.cols());
    for (int a = 0; a < neighbours; ++a) z.row(a) = x.row(nb[i][a]) - x.row(i);
    Matrix c = z * z.transpose();
    const double tr = c.trace();
    c.diagonal().array() += tr > 0 ? reg * tr : reg;
    Eigen::VectorXd wi = c.ldlt().solve(Eigen::VectorXd::Ones(neighbours));
    wi /= wi.sum();
    for (int a = 0; a < neighbours; ++a) w(i, nb[i][a]) = wi(a);
  }
  const Matrix iw = Matrix::Identity(n, n) - w;
  Eigen::SelfAdjointEigenSolver<Matrix> es(iw.transpose() * iw);
  if (es.info() != Eigen::Success) throw std::runtime_error("lle: eigen-decomposition did not converge");
  Matrix e = es.eigenvectors().middleCols(1, 2);
  fixSigns(e);
  return e;
}

Matrix embed2(const std::string& method, const Matrix& x, const TsneOptions& tsne_opt, int neighbours) {
  if (method == "tsne") return tsne(x, tsne_opt).embedding;
  if (method == "pca") return pca2(x);
  if (method == "isomap") return isomap2(x, neighbours);
  if (method == "lle") return lle2(x, neighbours);
  throw std::invalid_argument("unknown embedding method '" + method + "' (tsne, pca, isomap, lle)");
}

}  // namespace pgmorl::analysis
