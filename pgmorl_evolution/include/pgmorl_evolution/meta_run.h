#pragma once
// META in the ROS graph without ROS: the dispatch of runMeta's task lists through the generic
// learner pool, the run folder's protocol and the outputs meta_node adds to runMeta's (the front
// report it publishes, run_summary.txt). meta_node keeps only its parameters, the actionlib
// client and the topics.
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/front_report.h"
#include "pgmorl_evolution/learner_pool.h"
#include "pgmorl_evolution/output.h"
#include "pgmorl_learner/meta.h"
#include "pgmorl_sim/problem_catalog.h"

namespace pgmorl_evolution {

using MetaLearnerClient = BasicLearnerClient<pgmorl_learner::MetaTaskSpec, pgmorl_learner::MetaTaskOutcome>;
using MetaTaskPoll = BasicTaskPoll<pgmorl_learner::MetaTaskOutcome>;
using MetaPool = BasicLearnerPool<pgmorl_learner::MetaTaskSpec, pgmorl_learner::MetaTaskOutcome>;

// META's settings of a run config: its problem, PGMORL's budget on it (num_tasks x steps_per_env x
// num_envs x T_total; num_tasks 0: the config's) and its evaluation episodes; META's own settings
// keep their defaults.
pgmorl_learner::MetaConfig metaConfigOf(const RunConfig& rc, int num_tasks = 0);

// The first of `names` (the parameter server's, absolute) under `ns` whose key below ns is not in
// `known`, as "<ns>/<key> (known: ...)"; "" if there is none.
std::string unknownParam(const std::vector<std::string>& names, const std::string& ns,
                         const std::set<std::string>& known);

// runMeta's dispatch function over `pool`: each call (a meta-batch, or the adaptation) is one stage
// of the pool, numbered from 0, whose outcomes are checked against their specs
// (MetaTaskOutcome::check). The outer update needs every task, so a task the pool drops after
// task_attempts failures ends the run: std::runtime_error naming the task and its last failure.
// keep_going as for runStage (false: std::runtime_error). The pool must outlive the function.
pgmorl_learner::MetaDispatchFn poolDispatch(MetaPool& pool, std::function<bool()> keep_going = nullptr);

// The folder of one META run. The constructor checks it before anything is read or changed:
// std::invalid_argument when it holds a run (a checkpoint, a manifest or a summary) and neither
// resume nor overwrite is given (or both are), std::runtime_error when resume is given without a
// checkpoint; an existing folder is locked at once (OutputDirLock: a second node on it stops here).
class MetaRunFolder {
 public:
  MetaRunFolder(std::string dir, bool resume, bool overwrite);
  // Makes the folder ready for runMeta (called once the learners are there, so that a run that
  // cannot start leaves the folder as it was): with overwrite the earlier run's files are removed;
  // the folder is made and locked; an old summary is removed (its presence marks a finished run).
  // Returns whether an earlier run was removed.
  bool prepare();
  const std::string& dir() const { return dir_; }
  std::string summaryPath() const { return runSummaryPath(dir_); }
  bool hasRun() const { return has_run_; }

 private:
  std::string dir_;
  bool resume_, overwrite_, has_run_ = false;
  std::optional<OutputDirLock> lock_;
};

// The front of a finished run as the other algorithms publish their archive: the non-dominated
// adapted policies (policy_id = the adapted policy's id, its preference as the weight), their
// hypervolume (origin as the reference point) and sparsity.
FrontReport metaFrontReport(const pgmorl_learner::MetaResult& r, const pgmorl_sim::ProblemDescription& info,
                            uint64_t budget_env_steps);

// What run_summary.txt says beyond the front and the plan.
struct MetaSummaryInfo {
  uint64_t seed = 0;
  std::string profile;
  double wall_seconds = 0.0;
  int lost_learners = 0;
};
// run_summary.txt of a finished run: one "key value" line each (doubles at 17 digits).
std::string metaSummaryText(const FrontReport& front, const pgmorl_learner::MetaPlan& plan,
                            const MetaSummaryInfo& info);
// Writes `text` to <dir>/run_summary.txt through a temporary file and a rename, so that a reader
// sees the whole file or none. std::runtime_error naming the path on an I/O failure.
void writeMetaSummary(const std::string& dir, const std::string& text);

// What a META run folder records of how it was made (provenance.txt and config.yaml, provenance.h):
// the problem's config tree as loaded and, under `meta`, every setting the run used
// (MetaConfig::identity: the budget, batch sizes and step sizes after the fit to the budget).
// The folder gets it through recordProvenance (provenance.h), as evolution_node's runs do.
std::string metaConfigYaml(const ConfigValue& config_root, const pgmorl_learner::MetaConfig& m);

}  // namespace pgmorl_evolution
