#pragma once
// Continuous Pareto representation: within each policy family the archived objective vectors are
// joined into segments (2 objectives: consecutive members sorted by the first objective) or a
// triangle mesh (3 objectives: Delaunay triangulation by qhull), and a point on a segment or
// triangle is reached by blending the parameters of its corner policies with the point's
// barycentric coefficients. Elements joining members of different families ("inter-family",
// the boundaries between families) are kept apart: the paper's Table 4 measures both kinds.
//
// Geometry happens in normalised objective space g = (F - min) / range (range over the archive,
// 1 where 0), projected onto the hyperplane orthogonal to (1, ..., 1). Mutually non-dominated
// points never differ by a multiple of (1, ..., 1), so the projection of a Pareto archive is
// one-to-one and a 2-D (3-objective) front becomes a planar point set for the triangulation.
// ROS-free.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"

namespace pgmorl::analysis {

struct FrontElement {
  std::vector<int> vertices;  // archive indices: 2 (segment) or 3 (triangle)
  int family = -1;            // family of all vertices; -1 for an inter-family element
  double measure = 0.0;       // length / area in projected normalised objective space [-]
};

struct FrontOptions {
  // 3 objectives: a triangle is dropped when its longest projected edge exceeds edge_factor times
  // the median edge of the triangulation it belongs to (Delaunay covers the convex hull; without
  // this, slivers bridge gaps and concave bays where the archive has no policy). <= 0 keeps all.
  double edge_factor = 3.0;
};

// Where a target objective vector lies on the continuous front.
struct FrontLocation {
  bool found = false;
  const FrontElement* element = nullptr;  // the element it lies on
  std::vector<double> coefficients;       // barycentric coefficients of the element's vertices
  std::vector<double> on_front;           // sum_k c_k F(vertex_k), the front point [objective units]
  double offset = 0.0;  // normalised distance between the target and on_front (off the front) [-]
};

class ContinuousFront {
 public:
  // objectives: n archive members x m (m = 2 or 3); family: n family labels >= 0. Throws
  // std::invalid_argument on m outside {2, 3}, n < 2, a length mismatch, non-finite values.
  ContinuousFront(std::vector<std::vector<double>> objectives, std::vector<int> family,
                  const FrontOptions& opt = FrontOptions());

  int numObjectives() const { return m_; }
  size_t size() const { return f_.size(); }
  const std::vector<std::vector<double>>& objectives() const { return f_; }
  const std::vector<int>& families() const { return family_; }
  const std::vector<FrontElement>& intraElements() const { return intra_; }
  const std::vector<FrontElement>& interElements() const { return inter_; }

  // Normalised objective vector and its projection (m - 1 coordinates).
  std::vector<double> normalise(const std::vector<double>& f) const;
  std::vector<double> project(const std::vector<double>& g) const;

  // The element whose projection contains the target's projection (tolerance 1e-9 on the
  // coefficients), intra-family elements first, then inter-family ones; among several, the
  // smallest offset. found = false when the projection falls outside every element.
  FrontLocation locate(const std::vector<double>& target) const;

  // The front point in preference direction w (m entries >= 0, sum > 0): the intersection of the
  // ray { lambda * w, lambda > 0 } in normalised objective space with the elements, the farthest
  // one (largest lambda) when several. found = false when the ray misses the front.
  FrontLocation locatePreference(const std::vector<double>& w) const;

  // `count` points drawn from `elements` (probability proportional to measure, uniform within):
  // each a location with its coefficients. Deterministic in seed. Empty when count <= 0 or the
  // elements have no measure.
  std::vector<FrontLocation> sample(const std::vector<FrontElement>& elements, int count, uint64_t seed) const;

 private:
  FrontLocation makeLocation(const FrontElement& e, const std::vector<double>& c,
                             const std::vector<double>* target) const;
  void buildSegments();
  void buildTriangles(const FrontOptions& opt);
  int m_ = 0;
  std::vector<std::vector<double>> f_;
  std::vector<int> family_;
  std::vector<double> lo_, span_;
  std::vector<std::vector<double>> proj_;  // n projected normalised points
  std::vector<FrontElement> intra_, inter_;
};

// The policy at barycentric coefficients c (>= -1e-9, renormalised to sum 1) of same-shape
// policies. The observation normaliser is folded into each first layer (W/s, b - W mu/s with
// s = sqrt(var + 1e-8)), those raw-observation layers are blended, and the result is unfolded
// with the normaliser whose mean and variance are the coefficient-weighted mixture of the corners'
// (mean sum c mu, variance sum c (var + mu^2) - mean^2). Unclipped, the blended first layer as a
// function of raw observations is therefore exactly the blend of the corners' (plain blending of
// W and mu would not be, as every corner normalises differently). All other weights blend
// linearly; the objective normaliser mixes like the observation one; Adam state starts afresh.
// A corner with c = 1 comes back as itself up to float rounding. Throws std::invalid_argument on
// an empty list, a size mismatch, differing shapes or bad coefficients.
// kPlain blends every stored number linearly instead, the normaliser's mean and variance included
// (for comparison: each corner's first layer then meets another normalisation than it was trained with).
enum class BlendMode { kFoldNormaliser, kPlain };
pgmorl::PolicyState blendPolicies(const std::vector<const pgmorl::PolicyState*>& corners,
                                  const std::vector<double>& c, BlendMode mode = BlendMode::kFoldNormaliser);

// Relative error of an evaluated objective vector against its target: ||F - T|| / ||T||.
double relativeError(const std::vector<double>& evaluated, const std::vector<double>& target);

// Table 4: targets sampled on intra- and inter-family elements, each blended from its corners and
// evaluated with `evaluate` (threads calls in parallel; it must be thread-safe).
struct AccuracySample {
  bool inter = false;
  int family = -1;                  // element family (-1 inter)
  std::vector<int> vertices;        // archive indices
  std::vector<double> coefficients;
  std::vector<double> target, evaluated;  // [objective units]
  double error = 0.0;               // relativeError [-]
};
struct AccuracyReport {
  std::vector<AccuracySample> samples;
  double mean_intra = 0.0, mean_inter = 0.0;  // mean relative errors (NaN when none) [-]
  int count_intra = 0, count_inter = 0;
  double seconds = 0.0;
};
using EvaluateFn = std::function<std::vector<double>(const pgmorl::PolicyState&)>;
AccuracyReport measureAccuracy(const ContinuousFront& front, const std::vector<pgmorl::PolicyState>& policies,
                               int intra_count, int inter_count, uint64_t seed, const EvaluateFn& evaluate,
                               int threads = 1, BlendMode mode = BlendMode::kFoldNormaliser);

}  // namespace pgmorl::analysis
