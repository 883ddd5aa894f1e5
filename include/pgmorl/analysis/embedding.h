#pragma once
// Two-dimensional embeddings of policy parameter vectors for the Pareto analysis (families are
// clusters in the embedding): exact t-SNE (van der Maaten & Hinton 2008, optimised as
// scikit-learn's exact method does), PCA, Isomap and LLE. Rows of every matrix are samples.
// ROS-free, deterministic for a seed.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace pgmorl::analysis {

using Matrix = Eigen::MatrixXd;  // n samples x d features, or n x 2 embeddings

struct TsneOptions {
  double perplexity = 50.0;      // effective number of neighbours (needs n - 1 > perplexity) [-]
  double learning_rate = 50.0;   // gradient-descent step [-]
  int iterations = 2000;         // total iterations, the exaggeration phase included [-]
  double early_exaggeration = 12.0;  // P multiplied by this in the first exaggeration_iterations [-]
  int exaggeration_iterations = 250; // [-]
  bool pca_init = true;          // start from the PCA scores scaled to std 1e-4, else N(0, 1e-4^2)
  uint64_t seed = 0;             // random start (pca_init false) [-]
  // Throws std::invalid_argument("TsneOptions: ...") naming the bad field.
  void validate() const;
};

// Squared Euclidean distances between the rows of x (n x n, zero diagonal).
Matrix squaredDistances(const Matrix& x);

// Symmetric joint probabilities of t-SNE: per row a Gaussian whose bandwidth is found by
// bisection so that its entropy is log(perplexity) (natural log), then P = (P_cond + P_cond^T)
// normalised to sum 1, entries at least 2.2e-16 off the diagonal, 0 on it. Throws
// std::invalid_argument when n - 1 <= perplexity (the rows cannot reach it).
Matrix tsneJointProbabilities(const Matrix& sq_dist, double perplexity);

// KL(P || Q) of embedding y (n x 2) under Student-t (one degree of freedom) similarities Q,
// and its gradient with respect to y written to `grad` (n x 2) when not null.
double tsneKl(const Matrix& p, const Matrix& y, Matrix* grad);

struct TsneResult {
  Matrix embedding;  // n x 2
  double kl = 0.0;   // final KL(P || Q) (without exaggeration) [nats]
  double seconds = 0.0;  // wall time of the optimisation [s]
};
// Exact t-SNE of the rows of x into 2-D: gradient descent with momentum 0.5 during the
// exaggeration phase and 0.8 after it, per-coordinate adaptive gains (+0.2 / *0.8, at least 0.01).
TsneResult tsne(const Matrix& x, const TsneOptions& opt);

// PCA scores on the first two principal axes of the centred rows (sign fixed so that the entry of
// largest magnitude in each score column is positive).
Matrix pca2(const Matrix& x);

// Isomap: symmetric k-nearest-neighbour graph with Euclidean edge lengths, all-pairs shortest paths
// (Dijkstra), classical MDS of the geodesic distances into 2-D (kernel -1/2 H D^2 H, top two
// eigenvectors scaled by the square roots of their eigenvalues). Throws std::invalid_argument when
// the graph is disconnected (naming the neighbour count) or neighbours >= n.
Matrix isomap2(const Matrix& x, int neighbours);

// Locally linear embedding (standard variant): reconstruction weights from the k nearest
// neighbours with regulariser reg * trace(C), then the eigenvectors of (I - W)^T (I - W) with
// the 2nd and 3rd smallest eigenvalues. Throws std::invalid_argument when neighbours >= n.
Matrix lle2(const Matrix& x, int neighbours, double reg = 1e-3);

// Dispatch by name: "tsne", "pca", "isomap", "lle" (neighbours used by isomap and lle). Throws
// std::invalid_argument naming an unknown method.
Matrix embed2(const std::string& method, const Matrix& x, const TsneOptions& tsne_opt, int neighbours);

}  // namespace pgmorl::analysis
