#pragma once
// Pareto dominance, non-dominated filtering and the external Pareto archive (EP) of PGMORL.
// All objectives are MAXIMISED. ROS-free; no shared state, so every
// function is thread-safe on distinct arguments.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pgmorl {

// One objective vector F(pi) [objective units], m entries, larger is better.
using Objectives = std::vector<double>;
// A set of objective vectors, all of the same length m.
using Front = std::vector<Objectives>;

// True if a Pareto-dominates b: a >= b in all m objectives and a > b in at least one.
bool dominates(const double* a, const double* b, int m);
// Same on vectors; throws std::invalid_argument if the lengths differ.
bool dominates(const Objectives& a, const Objectives& b);
// True if a >= b in all m objectives (equality allowed; a point weakly dominates itself).
bool weaklyDominates(const double* a, const double* b, int m);

// Indices (ascending) of the points of `points` that no other point strictly dominates; exact
// duplicates are all kept. O(N log N) for m = 2, O(N^2 m) otherwise. Throws std::invalid_argument
// on inconsistent lengths.
std::vector<std::size_t> nonDominatedIndices(const Front& points);
// The points selected by nonDominatedIndices, in input order.
Front nonDominated(const Front& points);

// One archive member: its objectives and the caller's id of the policy that produced them.
struct ArchiveEntry {
  Objectives objectives;  // [objective units], m entries, all >= 0
  int64_t id = -1;        // caller-defined policy id (-1 if none given)
};

// External Pareto archive EP: the non-dominated, non-negative subset of every point ever
// offered, exact duplicates kept, sorted by objective 1 ascending (ties: older entries first,
// then offer order). Not thread-safe.
class ParetoArchive {
 public:
  // obj_dim >= 1 objectives per point; throws std::invalid_argument otherwise.
  explicit ParetoArchive(int obj_dim);

  // EP <- non-dominated(EP U points) minus points with any objective < 0. ids (empty, or one per
  // point) tag the new entries. Returns how many of the offered points are in EP afterwards.
  // Throws std::invalid_argument on a length mismatch or a non-finite objective (EP unchanged).
  std::size_t update(const Front& points, const std::vector<int64_t>& ids = {});
  // Convenience for one point.
  bool insert(const Objectives& point, int64_t id = -1);

  const std::vector<ArchiveEntry>& entries() const { return entries_; }
  Front objectives() const;              // entries' objectives, archive order
  std::vector<int64_t> ids() const;      // entries' ids, archive order
  std::size_t size() const { return entries_.size(); }
  int objDim() const { return obj_dim_; }
  void clear() { entries_.clear(); }

 private:
  int obj_dim_;
  std::vector<ArchiveEntry> entries_;
};

// Incremental "virtual archive" insertion of the 3-objective task selection, on a front
// kept in archive order. If p has a negative objective nothing changes. Otherwise p is rejected
// when some existing q has q >= p - tol in all objectives and q > p + tol in at least one
// (tested before removals); the existing points that p weakly dominates are removed in any case;
// an accepted p is inserted before the first remaining point with a strictly larger objective 1
// (else appended). Returns true if p was inserted. Throws std::invalid_argument on a length
// mismatch.
bool virtualArchiveInsert(Front& front, const Objectives& p, double tol = 1e-5);

// The 2-objective virtual insertion of the task selection: front <- non-dominated,
// non-negative subset of (front U {p}), sorted by objective 1 ascending (stable). Returns true
// if p is in the result.
bool archiveInsert(Front& front, const Objectives& p);

// Sorts a front by objective 1 ascending (stable).
void sortByFirstObjective(Front& front);

}  // namespace pgmorl
