#pragma once
// Choosing an archived policy of a finished (or running) run from its output folder alone: reads
// <output_dir>/policies/manifest.csv (header "policy_id,obj_<name>...,w1..wm,generation,file", one
// row per archive member; every run writes it through formatManifest below: evolution runs, META
// and pgmorl_hyper) and picks the member nearest a requested objective vector or best under a
// preference weight. ROS-free.
#include <cstdint>
#include <string>
#include <vector>

namespace pgmorl {

// One archive member of the manifest.
struct ManifestEntry {
  int64_t policy_id = 0;            // unique id of the policy within the run [-]
  std::vector<double> objectives;   // m objective values F(pi) [objective units]
  std::vector<double> weight;       // m weight entries of the task that produced it [-]
  int64_t generation = 0;           // generation that produced it (0 = warm-up) [-]
  std::string file;                 // absolute path of the PolicyState file
};

// The archive of one run as listed by its manifest.
struct Manifest {
  std::string path;                          // manifest file read
  std::vector<std::string> objective_names;  // m names (from the obj_<name> columns)
  std::vector<ManifestEntry> entries;        // archive members in file order
};

// The leading columns every manifest-like table of a run shares: "policy_id,obj_<name>...,w1..wm",
// m = objective_names.size(). Spaces and commas of a name become '_' so that the header stays one
// CSV cell per column ("Running Speed" -> obj_Running_Speed).
std::string manifestLeadingColumns(const std::vector<std::string>& objective_names);

// The whole text of a manifest.csv, header and one row per entry in the given order, in the format
// readManifest reads. Each entry's `file` is written as given (the writers give the name inside the
// policies folder); numbers carry 17 significant digits, so every objective and weight reads back
// exactly. Throws std::invalid_argument("formatManifest: ...") when an entry's objectives or weight
// do not have one value per objective name.
std::string formatManifest(const std::vector<std::string>& objective_names, const std::vector<ManifestEntry>& entries);

// Reads the manifest of `location`: an output folder (uses <dir>/policies/manifest.csv), a
// policies folder (<dir>/manifest.csv) or the manifest file itself. Throws std::runtime_error
// naming the paths tried when none exists, std::invalid_argument("readManifest: ...") naming the
// line and column on a malformed file (missing columns, non-numeric or non-finite values, m < 1,
// no rows).
Manifest readManifest(const std::string& location);

// Index of the member whose objectives are nearest `target` (m values) in Euclidean distance;
// normalized: each objective divided by its range over the archive (max - min; 1 where 0) first.
// Ties: the first in file order. Throws std::invalid_argument("pickNearestObjectives: ...") on a
// wrong length or non-finite target; `distance` (optional) receives the distance [normalised or
// objective units].
size_t pickNearestObjectives(const Manifest& m, const std::vector<double>& target, bool normalized,
                             double* distance = nullptr);

// Index of the member maximising sum_i w_i * (F_i - min_i) / range_i, the weighted sum of the
// min-max normalised objectives (range 1 where 0) for a preference w (m entries, finite, >= 0,
// sum > 0; normalised to sum 1). Ties: first in file order. Throws
// std::invalid_argument("pickForPreference: ...") on a bad weight; `utility` (optional) gets the score.
size_t pickForPreference(const Manifest& m, const std::vector<double>& weight, double* utility = nullptr);

}  // namespace pgmorl
