// Optimisation graph.
#include "pgmorl_evolution/opt_graph.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pgmorl_evolution {

std::vector<double> sumNormalized(const std::vector<double>& w) {
  double s = 0.0;
  for (double v : w) s += v;
  if (!std::isfinite(s) || s == 0.0) {
    throw std::invalid_argument("sumNormalized: weight sum is " + std::to_string(s));
  }
  std::vector<double> out(w);
  for (double& v : out) v /= s;
  return out;
}

std::vector<double> l2Normalized(const std::vector<double>& w) {
  double s = 0.0;
  for (double v : w) s += v * v;
  s = std::sqrt(s);
  if (!std::isfinite(s) || s == 0.0) {
    throw std::invalid_argument("l2Normalized: weight norm is " + std::to_string(s));
  }
  std::vector<double> out(w);
  for (double& v : out) v /= s;
  return out;
}

OptGraph::OptGraph(int obj_dim) : obj_dim_(obj_dim) {
  if (obj_dim < 1) {
    throw std::invalid_argument("OptGraph::OptGraph: obj_dim must be >= 1, got " +
                                std::to_string(obj_dim));
  }
}

int OptGraph::addNode(const std::vector<double>& weight, const pgmorl::Objectives& objectives,
                      int parent) {
  if (static_cast<int>(weight.size()) != obj_dim_ ||
      static_cast<int>(objectives.size()) != obj_dim_) {
    throw std::invalid_argument("OptGraph::addNode: weight has " + std::to_string(weight.size()) +
                                " and objectives " + std::to_string(objectives.size()) +
                                " entries, the graph has " + std::to_string(obj_dim_));
  }
  for (double v : objectives) {
    if (!std::isfinite(v)) throw std::invalid_argument("OptGraph::addNode: non-finite objective");
  }
  if (parent < -1 || parent >= size()) {
    throw std::invalid_argument("OptGraph::addNode: unknown parent " + std::to_string(parent) +
                                " (graph has " + std::to_string(size()) + " nodes)");
  }
  GraphNode n;
  try {
    n.weight = l2Normalized(weight);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("OptGraph::addNode: ") + e.what());
  }
  n.objectives = objectives;
  n.parent = parent;
  n.delta.assign(obj_dim_, 0.0);
  if (parent >= 0) {
    for (int k = 0; k < obj_dim_; ++k) n.delta[k] = objectives[k] - nodes_[parent].objectives[k];
  }
  nodes_.push_back(std::move(n));
  const int id = size() - 1;
  if (parent >= 0) nodes_[parent].children.push_back(id);
  return id;
}

const GraphNode& OptGraph::node(int id) const {
  if (id < 0 || id >= size()) {
    throw std::out_of_range("OptGraph::node: id " + std::to_string(id) + " outside [0, " +
                            std::to_string(size()) + ")");
  }
  return nodes_[id];
}

}  // namespace pgmorl_evolution
