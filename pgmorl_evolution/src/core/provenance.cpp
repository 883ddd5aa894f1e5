// Provenance of a run folder (provenance.h).
#include "pgmorl_evolution/provenance.h"


#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pgmorl/build_info.h"

namespace pgmorl_evolution {

RunRecord runRecord(const ConfigValue& root, const NodeParams& p, const std::set<std::string>& operational,
                    bool allow_other_code) {
  RunRecord r;
  std::set<std::string> skip = operational;
  for (const char* k : {"algorithm", "seed", "profile", "num_tasks"}) skip.insert(k);
  // the pgmorl_plus section is part of that algorithm's settings only: a run of the others keeps its
  // identity (and resumes its checkpoints) whether the config has the section or not
  if (p.evo.algorithm != Algorithm::kPgmorlPlus) skip.insert(kPgmorlPlusSection);
  r.settings = flattenConfig(root, skip);
  r.settings.emplace_back("algorithm", "'" + p.algorithm_name + "'");
  r.settings.emplace_back("seed", std::to_string(p.seed));
  r.settings.emplace_back("profile", "'" + p.profile + "'");
  r.settings.emplace_back("num_tasks", std::to_string(p.evo.num_tasks));
  std::sort(r.settings.begin(), r.settings.end());
  r.config_yaml = toYaml(root);
  r.code_version = pgmorl::buildInfo().codeVersion();
  r.allow_other_code = allow_other_code;
  return r;
}

}  // namespace pgmorl_evolution
