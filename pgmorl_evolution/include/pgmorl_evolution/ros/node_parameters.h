#pragma once
// evolution_node's parameters read from its private namespace (the ROS side of makeNodeParams).
#include <set>
#include <string>

#include <ros/ros.h>

#include "pgmorl_evolution/node_params.h"
#include "pgmorl_evolution/provenance.h"

namespace pgmorl_evolution
{
// The node's keys that say how it runs, not what it computes (output folder, learners, timeouts,
// resume, ...): allowed beside the config's keys, and left out of the settings a resume must match.
const std::set<std::string>& operationalKeys();

// All parameters of `pnh`; throws std::invalid_argument naming the first bad key. *record receives
// the run's settings, its configuration as loaded and the code version (RunLoop::record).
NodeParams readNodeParameters(const ros::NodeHandle& pnh, RunRecord* record);
}  // namespace pgmorl_evolution
