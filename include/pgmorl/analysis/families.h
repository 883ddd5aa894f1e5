#pragma once
// Policy families of a run's archive (<run>/policies/manifest.csv + <id>.policy files): the
// actors' flattened parameter vectors (network.h layout, log-std included; normaliser statistics
// and critics left out, since the families are about the behaviour the actor encodes) embedded
// in 2-D and clustered by k-means. Families are numbered by ascending mean first objective so
// that 2-objective families read left to right along the front. ROS-free.
#include <string>
#include <vector>

#include "pgmorl/analysis/clustering.h"
#include "pgmorl/analysis/embedding.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/policy_state.h"

namespace pgmorl::analysis {

// The manifest and every listed policy file. Throws std::runtime_error naming the manifest paths
// tried (no manifest) or the first missing policy file, std::invalid_argument on a malformed
// manifest or policy file, or when the policies differ in network shape.
struct Archive {
  pgmorl::Manifest manifest;
  std::vector<pgmorl::PolicyState> policies;  // in manifest order
  std::vector<std::vector<double>> objectives() const;
};
Archive loadArchive(const std::string& location);

// n x (actor parameters) matrix of the archive's actors.
Matrix actorParameters(const std::vector<pgmorl::PolicyState>& policies);

struct FamilyOptions {
  std::string method = "tsne";  // tsne, pca, isomap, lle
  TsneOptions tsne;             // tsne only
  int neighbours = 10;          // isomap, lle [-]
  int k = 0;                    // families; 0 = chosen by silhouette over 2 .. k_max
  int k_max = 8;
  int restarts = 10;            // k-means++ restarts
  uint64_t seed = 0;            // k-means (t-SNE has its own)
};

struct FamilyResult {
  Matrix embedding;                 // n x 2
  std::vector<int> family;          // n labels in [0, k)
  int k = 0;
  std::vector<double> silhouettes;  // k = 2 .. k_max when chosen, else the one k given (k >= 2)
  double embed_seconds = 0.0;       // wall time of the embedding [s]
};
// Embeds the rows of `params` and clusters the embedding. Throws std::invalid_argument on
// k > n ("k = .. is larger than the archive of .. policies"), too few policies for the
// perplexity, or bad options.
FamilyResult findFamilies(const Matrix& params, const std::vector<std::vector<double>>& objectives,
                          const FamilyOptions& opt);

// families.csv: header "policy_id,family,embed_x,embed_y", one row per manifest entry in order.
void writeFamilies(const std::string& path, const pgmorl::Manifest& m, const FamilyResult& r);
// Family labels of the manifest's entries from a families.csv. Throws std::runtime_error when the
// file is missing (naming it and how to make it) and std::invalid_argument when its policy ids do
// not match the manifest's (a stale file) or a row is malformed.
std::vector<int> readFamilies(const std::string& path, const pgmorl::Manifest& m);

// One row of the t-SNE parameter study: the families found with one parameter changed from the
// defaults, k held at the defaults' k, compared by adjusted Rand index with the defaults' families.
struct StudyRow {
  std::string parameter;  // "default", "perplexity", "learning_rate", "iterations"
  double value = 0.0;
  double ari = 0.0;       // vs the default families [-]
  double kl = 0.0;        // final KL divergence [nats]
  double seconds = 0.0;
  std::string note;       // why a setting was skipped (empty when it ran)
};
// Perplexity 40..80 (step 10), learning rate 10, 50, 100, 200, iterations 500, 1000, 2000, 5000;
// perplexities the archive is too small for are reported as skipped.
std::vector<StudyRow> tsneParameterStudy(const Matrix& params, const FamilyOptions& defaults, int k);

}  // namespace pgmorl::analysis
