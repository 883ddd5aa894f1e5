#pragma once
// A run's record of how it was started (settings for the checkpoint, the configuration as loaded,
// the code version) and the provenance files of its folder, which pgmorl/provenance.h writes for
// every kind of run folder. ROS-free.
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pgmorl/provenance.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/node_params.h"

namespace pgmorl_evolution {

using pgmorl::noteResumeProvenance;
using pgmorl::readProvenance;
using pgmorl::recordProvenance;
using pgmorl::writeProvenance;

// What a run records of how it was started: its settings for the checkpoint (Run::recordSettings),
// the configuration as loaded for config.yaml, and the code version.
struct RunRecord {
  std::vector<std::pair<std::string, std::string>> settings;
  std::string config_yaml;
  std::string code_version;
  bool allow_other_code = false;  // a resume by other code goes on (resume_other_code)
};
// The record of a run whose loaded configuration tree is `root` (a config file, or a node's private
// parameters with the config in them) and whose checked parameters are `p`: every key of the tree
// but the operational ones (`operational`: output folder, learners, timeouts, resume, ...), plus
// the algorithm, seed, profile and task count as the run uses them; the code version of this build.
RunRecord runRecord(const ConfigValue& root, const NodeParams& p, const std::set<std::string>& operational,
                    bool allow_other_code);

}  // namespace pgmorl_evolution
