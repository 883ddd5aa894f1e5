#pragma once
// Optimisation graph (RL history tree) of PGMORL: one node per policy
// snapshot with the weight that produced it, its objectives, its parent and dF. Not thread-safe.
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl_evolution {

struct GraphNode {
  std::vector<double> weight;   // producing weight, L2-normalised, m entries
  pgmorl::Objectives objectives;  // F [objective units], m entries
  int parent = -1;              // parent node id, -1 for a root
  pgmorl::Objectives delta;     // F - F(parent) (zeros for a root)
  std::vector<int> children;    // child node ids, insertion order
};

class OptGraph {
 public:
  // obj_dim m >= 1; throws std::invalid_argument otherwise.
  explicit OptGraph(int obj_dim);
  // Adds a node (weight of any positive scale, stored L2-normalised); parent -1 or an existing
  // id. Returns its id (0, 1, ...). Throws std::invalid_argument on a size mismatch, a zero or
  // non-finite weight, non-finite objectives or an unknown parent.
  int addNode(const std::vector<double>& weight, const pgmorl::Objectives& objectives, int parent);
  const GraphNode& node(int id) const;  // throws std::out_of_range
  int size() const { return static_cast<int>(nodes_.size()); }
  int objDim() const { return obj_dim_; }
  const std::vector<GraphNode>& nodes() const { return nodes_; }

 private:
  int obj_dim_;
  std::vector<GraphNode> nodes_;
};

// Weight normalised to sum 1 (throws std::invalid_argument if the sum is 0 or not finite).
std::vector<double> sumNormalized(const std::vector<double>& w);
// Weight normalised to unit L2 length (throws std::invalid_argument if zero or not finite).
std::vector<double> l2Normalized(const std::vector<double>& w);

}  // namespace pgmorl_evolution
