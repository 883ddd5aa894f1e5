#pragma once
// Clustering of embedded policies into families: k-means (k-means++ seeding, restarts), the
// silhouette coefficient that chooses k, and the adjusted Rand index that compares two
// clusterings (the t-SNE parameter study). ROS-free, deterministic for a seed.
#include <cstdint>
#include <vector>

#include "pgmorl/analysis/embedding.h"

namespace pgmorl::analysis {

struct KMeansResult {
  std::vector<int> labels;  // n cluster indices in [0, k)
  Matrix centres;           // k x d
  double inertia = 0.0;     // sum of squared distances to the assigned centres
};

// Lloyd's k-means from `restarts` k-means++ seedings (Rng(seed) drives all of them); the lowest
// inertia wins. At most max_iterations Lloyd steps per restart, stopping when no label changes.
// An emptied cluster takes the point farthest from its centre. Throws std::invalid_argument when
// k < 1, k > n ("k = .. is larger than the .. samples"), restarts < 1 or the data is not finite.
KMeansResult kmeans(const Matrix& x, int k, int restarts, uint64_t seed, int max_iterations = 300);

// Mean silhouette coefficient of `labels` on the rows of x (Euclidean): s_i = (b_i - a_i) /
// max(a_i, b_i), 0 for members of singleton clusters. Throws std::invalid_argument unless
// 2 <= number of distinct labels <= n - 1.
double silhouette(const Matrix& x, const std::vector<int>& labels);

// Adjusted Rand index (Hubert & Arabie 1985) of two labelings of the same samples; 1 for
// identical partitions whatever the label names. Throws std::invalid_argument on a length mismatch.
double adjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b);

struct ChooseKResult {
  KMeansResult best;
  int k = 0;
  std::vector<double> silhouettes;  // silhouette of k = 2 .. k_max (index k - 2)
};
// k-means for every k in [2, k_max] (k_max clipped to n - 1); the k of highest silhouette wins
// (ties: the smaller k). Throws std::invalid_argument when n < 3.
ChooseKResult chooseK(const Matrix& x, int k_max, int restarts, uint64_t seed);

}  // namespace pgmorl::analysis
