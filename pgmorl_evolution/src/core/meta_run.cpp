// META's dispatch through the learner pool, its run folder and its summary (meta_run.h).
#include "pgmorl_evolution/meta_run.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pgmorl/hypervolume.h"
#include "pgmorl/pareto.h"

namespace pgmorl_evolution {

namespace fs = std::filesystem;
using pgmorl_learner::MetaTaskOutcome;
using pgmorl_learner::MetaTaskSpec;

template class BasicLearnerPool<MetaTaskSpec, MetaTaskOutcome>;

pgmorl_learner::MetaConfig metaConfigOf(const RunConfig& rc, int num_tasks) {
  pgmorl_learner::MetaConfig m;
  m.problem = rc.problem;
  const int tasks = num_tasks > 0 ? num_tasks : rc.evolution.num_tasks;
  m.env_steps = static_cast<uint64_t>(tasks) * static_cast<uint64_t>(rc.learner.steps_per_env) *
                static_cast<uint64_t>(rc.learner.num_envs) * static_cast<uint64_t>(rc.evolution.schedule.total_iters);
  m.eval_episodes = rc.learner.eval_episodes;
  return m;
}

std::string unknownParam(const std::vector<std::string>& names, const std::string& ns,
                         const std::set<std::string>& known) {
  const std::string prefix = ns + "/";
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string key = n.substr(prefix.size(), n.find('/', prefix.size()) - prefix.size());
    if (known.count(key)) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    return prefix + key + " (known: " + list + ")";
  }
  return "";
}

pgmorl_learner::MetaDispatchFn poolDispatch(MetaPool& pool, std::function<bool()> keep_going) {
  auto stage = std::make_shared<uint32_t>(0);
  return [&pool, keep_going, stage](const std::vector<MetaTaskSpec>& specs) {
    const uint32_t number = (*stage)++;
    auto out = pool.runStage(
        specs, number, [](const MetaTaskSpec& s, const MetaTaskOutcome& o) { return o.check(s); }, keep_going);
    std::vector<MetaTaskOutcome> res;
    res.reserve(out.size());
    for (std::size_t t = 0; t < out.size(); ++t) {
      if (!out[t]) {
        const TaskRecord& rec = pool.lastStage().at(t);
        throw std::runtime_error("META task " + std::to_string(t) + " of dispatch " + std::to_string(number) +
                                 " failed " + std::to_string(rec.failures) + " times, last: " + rec.last_failure);
      }
      res.push_back(std::move(*out[t]));
    }
    return res;
  };
}

MetaRunFolder::MetaRunFolder(std::string dir, bool resume, bool overwrite)
    : dir_(std::move(dir)), resume_(resume), overwrite_(overwrite) {
  if (dir_.empty()) throw std::invalid_argument("the output folder's name is empty");
  if (resume_ && overwrite_) throw std::invalid_argument("overwrite cannot be true together with resume");
  // one run per folder: a second node on an existing folder stops here, before it reads or changes
  // anything; a new folder is locked when it is made (prepare)
  if (fs::exists(dir_)) lock_.emplace(dir_);
  const std::string checkpoint = dir_ + "/meta_checkpoint/state.txt";
  has_run_ = fs::exists(checkpoint) || fs::exists(dir_ + "/policies/manifest.csv") || fs::exists(summaryPath());
  if (has_run_ && !resume_ && !overwrite_) {
    throw std::invalid_argument(dir_ +
                                " already holds a run: pass resume:=true to continue it or overwrite:=true to start "
                                "over (or choose another output_dir); nothing was changed");
  }
  if (resume_ && !fs::exists(checkpoint)) {
    throw std::runtime_error("resume:=true but there is no checkpoint " + checkpoint);
  }
}

bool MetaRunFolder::prepare() {
  const bool replaced = overwrite_ && has_run_;
  if (replaced) {
    for (const char* f : {"meta_checkpoint", "policies", "run_summary.txt", "front.txt", "adapted.csv", "meta_log.csv",
                          "meta.policy"}) {
      fs::remove_all(dir_ + "/" + f);
    }
    has_run_ = false;
  }
  makeDirs(dir_);
  if (!lock_) lock_.emplace(dir_);
  fs::remove(summaryPath());
  return replaced;
}

FrontReport metaFrontReport(const pgmorl_learner::MetaResult& r, const pgmorl_sim::ProblemDescription& info,
                            uint64_t budget_env_steps) {
  pgmorl::ParetoArchive archive(info.obj_dim);
  for (const pgmorl_learner::AdaptedPolicy& a : r.adapted) archive.update({a.objectives}, {a.id});
  FrontReport rep;
  rep.generation = static_cast<uint32_t>(r.plan.meta_iterations);
  rep.num_generations = rep.generation;
  rep.total_env_steps = r.env_steps;
  rep.budget_env_steps = budget_env_steps;
  rep.problem = info.name;
  rep.algorithm = "meta";
  rep.objective_names = info.objective_names;
  for (const pgmorl::ArchiveEntry& e : archive.entries()) {
    FrontPoint fp;
    fp.policy_id = e.id;
    fp.objectives = e.objectives;
    // ids are the adapted policies' positions (runMeta numbers them 0..n-1)
    fp.weight = r.adapted.at(static_cast<std::size_t>(e.id)).weight;
    fp.generation = rep.generation;
    rep.points.push_back(std::move(fp));
  }
  const pgmorl::Front front = archive.objectives();
  rep.hypervolume = pgmorl::hypervolume(front);
  rep.sparsity = pgmorl::sparsity(front);
  rep.reference_point.assign(static_cast<std::size_t>(info.obj_dim), 0.0);
  return rep;
}

std::string metaSummaryText(const FrontReport& front, const pgmorl_learner::MetaPlan& plan,
                            const MetaSummaryInfo& info) {
  std::ostringstream o;
  o.precision(17);
  // a task that fails task_attempts times ends a META run, so a finished one has no failed task
  o << "problem " << front.problem << "\n"
    << "algorithm meta\n"
    << "seed " << info.seed << "\n"
    << "profile " << info.profile << "\n"
    << "env_steps " << front.total_env_steps << "\n"
    << "budget_env_steps " << front.budget_env_steps << "\n"
    << "meta_iterations " << plan.meta_iterations << "\n"
    << "meta_env_steps " << plan.meta_steps << "\n"
    << "adapt_weights " << plan.adapt_weights << "\n"
    << "adapt_env_steps " << plan.adapt_steps << "\n"
    << "wall_seconds " << info.wall_seconds << "\n"
    << "archive_size " << front.points.size() << "\n"
    << "hypervolume " << front.hypervolume << "\n"
    << "sparsity " << front.sparsity << "\n"
    << "failed_tasks 0\n"
    << "lost_learners " << info.lost_learners << "\n";
  return o.str();
}

void writeMetaSummary(const std::string& dir, const std::string& text) {
  const std::string path = runSummaryPath(dir);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!(f << text) || !f.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

std::string metaConfigYaml(const ConfigValue& config_root, const pgmorl_learner::MetaConfig& m) {
  const std::string text = m.settingsYaml();
  const ConfigValue meta = parseYaml(text, "META settings");
  ConfigValue root = config_root;
  if (root.type != ConfigValue::Type::kMap) throw std::invalid_argument("metaConfigYaml: the config is not a map");
  if (root.find("meta")) throw std::invalid_argument("metaConfigYaml: the config already has a 'meta' entry");
  root.map.push_back(meta.map.front());
  return toYaml(root);
}

}  // namespace pgmorl_evolution
