#pragma once
// A finished run's Pareto set as a set of controllers (ROS-free; policy_node is its ROS shell):
// the run folder's manifest and every policy file, checked against the problem, and the choice of
// the active trade-off by weight or objective target, archived or interpolated on the continuous
// front (PickArchive, the logic of evolution_node's ~pick and pgmorl_pick). The families are
// pgmorl_analyze's families.csv where the analysis wrote it (so the front is the one it wrote to
// analysis/front.csv), else computed from the archive at the first interpolated request.
#include <memory>
#include <string>
#include <vector>

#include "pgmorl/actor_policy.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl_evolution/pick.h"
#include "pgmorl_sim/env.h"

namespace pgmorl_evolution {

class PolicySet {
 public:
  // run: the run's output folder (policies/manifest.csv), its policies folder or the manifest
  // itself. Throws std::invalid_argument with a message naming the file: no or malformed manifest,
  // a missing or malformed policy file, a run of another problem (run_summary.txt's problem line,
  // or objective names and policy sizes that do not fit), a stale families.csv.
  PolicySet(const std::string& run, const std::string& problem);

  const pgmorl_sim::ProblemInfo& info() const { return *info_; }
  const pgmorl::Manifest& manifest() const { return manifest_; }
  const std::string& run() const { return run_; }
  bool familiesFromFile() const { return families_from_file_; }  // families.csv was read
  std::size_t size() const { return manifest_.entries.size(); }

  // Never throws for a bad request: success false and a message naming the problem.
  PickResult choose(const PickRequest& request) const;

 private:
  std::string run_;
  const pgmorl_sim::ProblemInfo* info_;
  pgmorl::Manifest manifest_;
  PickArchive archive_;
  bool families_from_file_ = false;
};

}  // namespace pgmorl_evolution
