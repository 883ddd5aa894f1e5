// One evolution run with its policy store, checkpoint and output files (run.h).
#include "pgmorl_evolution/run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/atomic_file.h"
#include "pgmorl/weights.h"
#include "pgmorl_evolution/config.h"

namespace pgmorl_evolution {

Run::Run(RunSettings settings)
    : s_(std::move(settings)),
      identity_(RunIdentity::of(s_.evo, s_.problem, s_.steps_per_env, s_.num_envs, s_.eval_episodes)),
      evo_(s_.evo) {
  s_.shape.validate();
  if (s_.shape.obj_dim != s_.evo.obj_dim) {
    throw std::invalid_argument("Run: the network has " + std::to_string(s_.shape.obj_dim) +
                                " objectives, the evolution " + std::to_string(s_.evo.obj_dim));
  }
}

uint64_t Run::envStepsPerIteration() const {
  return static_cast<uint64_t>(s_.evo.num_tasks) * static_cast<uint64_t>(s_.steps_per_env) *
         static_cast<uint64_t>(s_.num_envs);
}

uint64_t Run::budgetEnvSteps() const {
  return envStepsPerIteration() * static_cast<uint64_t>(s_.evo.schedule.total_iters);
}

uint64_t Run::stageIterations(std::size_t stage) const {
  const auto& sc = s_.evo.schedule;
  return static_cast<uint64_t>(stage == 0 ? sc.warmup_iters : sc.generation_lengths.at(stage - 1));
}

std::vector<Task> Run::rootTasks(uint64_t seed) {
  if (!root_ids_.empty() || !policies_.empty()) throw std::logic_error("Run::rootTasks: the run has started already");
  // the roots in the order the evolution takes them: the first start's are PGMORL's, each further
  // start adds one fresh policy per weight
  const std::vector<std::vector<double>> weights = evo_.rootWeights();
  std::vector<Task> roots;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    StoredPolicy rec;
    rec.state = pgmorl::PolicyState::fresh(s_.shape, seed * 1000003ULL + k);
    rec.weight = weights[k];
    const int64_t id = next_id_++;
    Task t;
    t.index = static_cast<int>(k);
    t.parent_policy = id;
    t.weight = rec.weight;
    t.iterations = 0;
    roots.push_back(std::move(t));
    policies_[id] = std::move(rec);
    root_ids_.push_back(id);
  }
  return roots;
}

std::vector<Task> Run::startFromRoots(const std::vector<Task>& roots,
                                      const std::vector<std::optional<TaskResult>>& results) {
  if (roots.size() != root_ids_.size() || results.size() != roots.size() || !root_f_.empty()) {
    throw std::invalid_argument("Run::startFromRoots: " + std::to_string(results.size()) + " results for " +
                                std::to_string(roots.size()) + " evaluation tasks of " +
                                std::to_string(root_ids_.size()) + " roots");
  }
  pgmorl::Front f;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    if (roots[k].parent_policy != root_ids_[k] || roots[k].iterations != 0)
      throw std::invalid_argument("Run::startFromRoots: task " + std::to_string(k) + " is not root " +
                                  std::to_string(root_ids_[k]) + "'s evaluation");
    if (!results[k])
      throw std::invalid_argument("Run::startFromRoots: root " + std::to_string(root_ids_[k]) +
                                  " could not be evaluated");
    const std::string why = checkResult(roots[k], *results[k]);
    if (!why.empty())
      throw std::invalid_argument("Run::startFromRoots: root " + std::to_string(root_ids_[k]) + ": " + why);
    f.push_back(results[k]->objectives.front());
  }
  root_f_ = f;
  std::vector<Task> tasks = evo_.start(root_ids_, root_f_);
  selected_steps_ = 0;
  if (!tasks.empty()) {
    selected_steps_ += tasks.size() * static_cast<uint64_t>(tasks.front().iterations) *
                       static_cast<uint64_t>(s_.steps_per_env) * static_cast<uint64_t>(s_.num_envs);
  }
  return tasks;
}

std::vector<Task> Run::start(const RootEvaluator& evaluate, uint64_t seed) {
  const std::vector<Task> roots = rootTasks(seed);
  std::vector<std::optional<TaskResult>> results;
  for (const Task& t : roots) {
    TaskResult r;
    r.objectives.push_back(evaluate(policy(t.parent_policy).state));
    r.states.push_back(policy(t.parent_policy).state);
    results.push_back(std::move(r));
  }
  return startFromRoots(roots, results);
}

void Run::recordSettings(std::vector<std::pair<std::string, std::string>> settings, std::string code_version,
                         bool allow_other_code) {
  std::sort(settings.begin(), settings.end());
  settings_ = std::move(settings);
  code_version_ = std::move(code_version);
  allow_other_code_ = allow_other_code;
}

std::vector<Task> Run::resume(const Checkpoint& c) {
  const std::string why = c.identity.mismatch(identity_);
  if (!why.empty()) throw std::invalid_argument("the checkpoint belongs to another run (" + why + ")");
  resume_note_.clear();
  if (c.settings.empty()) {
    resume_note_ = "the checkpoint records no settings (an older format): only the run's identity was checked";
  } else if (!settings_.empty()) {
    const std::string diff = settingsMismatch(c.settings, settings_);
    if (!diff.empty())
      throw std::invalid_argument("the run was started with other settings (" + diff +
                                  "); resume with the settings it was started with, or start afresh with overwrite");
  }
  if (!c.settings.empty() && !settings_.empty() && c.code_version != code_version_) {
    if (!allow_other_code_)
      throw std::invalid_argument("the run was started by code version " + c.code_version + ", this is " +
                                  code_version_ + "; resume with the code that started it, or set resume_other_code "
                                  "to continue with this code");
    resume_note_ = "continuing a run started by code version " + c.code_version + " with " + code_version_;
  }
  std::vector<Task> tasks;
  try {
    tasks = replayCheckpoint(c, evo_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("it is inconsistent: ") + e.what());
  }
  root_ids_ = c.root_ids;
  root_f_ = c.root_objectives;
  stage_log_ = c.stages;
  next_id_ = c.next_id;
  env_steps_ = c.env_steps;
  policies_.clear();
  for (const auto& cp : c.policies) policies_[cp.id] = {cp.state, cp.weight, cp.generation};
  failed_tasks_ = 0;
  selected_steps_ = 0;
  const uint64_t per_task_it = static_cast<uint64_t>(s_.steps_per_env) * static_cast<uint64_t>(s_.num_envs);
  for (std::size_t st = 0; st < stage_log_.size(); ++st) {
    selected_steps_ += stage_log_[st].size() * stageIterations(st) * per_task_it;
    for (const auto& t : stage_log_[st]) failed_tasks_ += t.empty() ? 1 : 0;
  }
  if (!tasks.empty()) selected_steps_ += tasks.size() * static_cast<uint64_t>(tasks.front().iterations) * per_task_it;
  for (const Task& t : tasks) {
    if (!hasPolicy(t.parent_policy)) {
      throw std::invalid_argument("the checkpoint lacks the state of policy " + std::to_string(t.parent_policy) +
                                  ", parent of next task " + std::to_string(t.index));
    }
  }
  return tasks;
}

std::vector<int64_t> Run::reserveIds(const std::vector<Task>& tasks) {
  std::vector<int64_t> base(tasks.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    base[t] = next_id_;
    next_id_ += tasks[t].iterations;
  }
  return base;
}

std::string Run::checkResult(const Task& t, const TaskResult& r) const {
  // an evaluation task (0 iterations) returns its one evaluation and the state it evaluated
  const std::size_t expected = static_cast<std::size_t>(std::max(1, t.iterations));
  if (r.objectives.size() != expected || r.states.size() != r.objectives.size()) {
    return "the learner returned " + std::to_string(r.objectives.size()) + " snapshots (" +
           std::to_string(r.states.size()) + " states) for a task of " + std::to_string(t.iterations) + " iterations";
  }
  for (std::size_t i = 0; i < r.objectives.size(); ++i) {
    if (r.objectives[i].size() != static_cast<std::size_t>(s_.evo.obj_dim)) {
      return "snapshot " + std::to_string(i + 1) + " has " + std::to_string(r.objectives[i].size()) +
             " objectives, expected " + std::to_string(s_.evo.obj_dim);
    }
    for (double f : r.objectives[i]) {
      if (!std::isfinite(f)) return "snapshot " + std::to_string(i + 1) + " has a non-finite objective";
    }
    if (!(r.states[i].shape == s_.shape) || r.states[i].actor.empty()) {
      return "snapshot " + std::to_string(i + 1) + " lacks its policy state or has another network shape";
    }
  }
  return {};
}

std::vector<Task> Run::finishStage(const std::vector<Task>& tasks, const std::vector<int64_t>& base,
                                   std::vector<std::optional<TaskResult>> results) {
  if (results.size() != tasks.size() || base.size() != tasks.size()) {
    throw std::invalid_argument("Run::finishStage: " + std::to_string(results.size()) + " results and " +
                                std::to_string(base.size()) + " id ranges for " + std::to_string(tasks.size()) +
                                " tasks");
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (!results[t]) continue;
    const std::string why = checkResult(tasks[t], *results[t]);
    if (!why.empty()) throw std::invalid_argument("Run::finishStage: task " + std::to_string(t) + ": " + why);
  }
  const uint32_t stage = static_cast<uint32_t>(stage_log_.size());
  std::vector<std::vector<Snapshot>> snaps(tasks.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (!results[t]) {
      ++failed_tasks_;
      continue;
    }
    TaskResult& r = *results[t];
    for (std::size_t i = 0; i < r.objectives.size(); ++i) {
      const int64_t id = base[t] + static_cast<int64_t>(i);
      policies_[id] = {std::move(r.states[i]), tasks[t].weight, stage};
      snaps[t].push_back({id, r.objectives[i]});
    }
    env_steps_ += r.env_steps;
  }
  std::vector<Task> next = evo_.finishStage(snaps);
  stage_log_.push_back(std::move(snaps));
  prune(next);
  if (!next.empty()) {
    selected_steps_ += next.size() * static_cast<uint64_t>(next.front().iterations) *
                       static_cast<uint64_t>(s_.steps_per_env) * static_cast<uint64_t>(s_.num_envs);
  }
  return next;
}

void Run::prune(const std::vector<Task>& next) {
  std::set<int64_t> keep;
  for (int64_t id : evo_.archive().ids()) keep.insert(id);
  for (const auto& m : evo_.population()) keep.insert(m.policy_id);
  for (const auto& t : next) keep.insert(t.parent_policy);
  for (auto it = policies_.begin(); it != policies_.end();) it = keep.count(it->first) ? std::next(it) : policies_.erase(it);
}

std::vector<Task> Run::gapFillTasks(int max_tasks) {
  std::vector<Task> tasks;
  if (s_.evo.schedule.gap_fill_iters <= 0 || max_tasks <= 0 || !evo_.done()) return tasks;
  // the most one evaluation can take: every episode runs to the time limit
  const uint64_t worst = static_cast<uint64_t>(std::max(1, s_.eval_episodes)) *
                         static_cast<uint64_t>(std::max(1, s_.horizon));
  const uint64_t budget = budgetEnvSteps();
  const uint64_t left = budget > env_steps_ ? budget - env_steps_ : 0;
  const uint64_t fits = left / worst;
  if (fits == 0) return tasks;
  const std::size_t want = std::min<uint64_t>(static_cast<uint64_t>(max_tasks), fits);
  const auto& entries = evo_.archive().entries();
  const int m = s_.evo.obj_dim;
  if (entries.size() < static_cast<std::size_t>(m) || (m != 2 && m != 3)) return tasks;
  std::vector<std::vector<double>> f;
  for (const auto& e : entries) f.push_back(e.objectives);
  std::optional<pgmorl::analysis::ContinuousFront> front;
  try {
    front.emplace(f, std::vector<int>(f.size(), 0));
  } catch (const std::invalid_argument&) {
    return tasks;  // a front the elements cannot be built on (e.g. three collinear points): nothing to fill
  }
  // untried elements, largest first; ties by their corner ids, so the order is the same every time
  struct Gap {
    double measure;
    std::vector<int64_t> ids;
  };
  std::vector<Gap> gaps;
  for (const pgmorl::analysis::FrontElement& el : front->intraElements()) {
    Gap g{el.measure, {}};
    for (int v : el.vertices) g.ids.push_back(entries[static_cast<std::size_t>(v)].id);
    std::sort(g.ids.begin(), g.ids.end());
    if (!(g.measure > 0) || gap_tried_.count(g.ids)) continue;
    gaps.push_back(std::move(g));
  }
  std::sort(gaps.begin(), gaps.end(), [](const Gap& a, const Gap& b) {
    return a.measure != b.measure ? a.measure > b.measure : a.ids < b.ids;
  });
  if (gaps.size() > want) gaps.resize(want);
  const uint32_t generation = static_cast<uint32_t>(stage_log_.size());
  for (const Gap& g : gaps) {
    gap_tried_.insert(g.ids);
    std::vector<const pgmorl::PolicyState*> corners;
    std::vector<double> weight(static_cast<std::size_t>(m), 0.0);
    for (int64_t id : g.ids) {
      const StoredPolicy& p = policy(id);
      corners.push_back(&p.state);
      for (int k = 0; k < m; ++k) weight[static_cast<std::size_t>(k)] += p.weight.at(static_cast<std::size_t>(k));
    }
    double sum = 0.0;
    for (double w : weight) sum += w;
    for (double& w : weight) w = sum > 0 ? w / sum : 1.0 / m;
    const std::vector<double> c(corners.size(), 1.0 / static_cast<double>(corners.size()));
    const int64_t id = next_id_++;
    policies_[id] = {pgmorl::analysis::blendPolicies(corners, c), weight, generation};
    Task t;
    t.index = static_cast<int>(tasks.size());
    t.parent_policy = id;
    t.weight = weight;
    t.iterations = 0;
    tasks.push_back(std::move(t));
  }
  if (!tasks.empty()) ++gap_.rounds;
  return tasks;
}

std::string Run::checkGapFillResult(const Task& t, const TaskResult& r) const {
  std::string why = checkResult(t, r);
  if (!why.empty()) return why;
  const uint64_t episodes = static_cast<uint64_t>(std::max(1, s_.eval_episodes));
  if (r.eval_steps < episodes || r.eval_steps > episodes * static_cast<uint64_t>(std::max(1, s_.horizon)))
    return "gap-filling evaluation of policy " + std::to_string(t.parent_policy) + " reports " +
           std::to_string(r.eval_steps) + " evaluation steps for " + std::to_string(episodes) +
           " episode(s) of at most " + std::to_string(s_.horizon) + " steps";
  return "";
}

void Run::finishGapFill(const std::vector<Task>& tasks, std::vector<std::optional<TaskResult>> results) {
  if (results.size() != tasks.size())
    throw std::invalid_argument("Run::finishGapFill: " + std::to_string(results.size()) + " results for " +
                                std::to_string(tasks.size()) + " tasks");
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].iterations != 0 || !hasPolicy(tasks[t].parent_policy))
      throw std::invalid_argument("Run::finishGapFill: task " + std::to_string(t) + " is not a gap-filling evaluation");
    if (!results[t]) continue;
    const std::string why = checkGapFillResult(tasks[t], *results[t]);
    if (!why.empty()) throw std::invalid_argument("Run::finishGapFill: task " + std::to_string(t) + ": " + why);
  }
  std::vector<Snapshot> evaluated;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (!results[t]) {
      ++failed_tasks_;
      continue;
    }
    env_steps_ += results[t]->eval_steps;
    gap_.env_steps += results[t]->eval_steps;
    ++gap_.candidates;
    gap_.evaluated.push_back(results[t]->objectives.front());
    evaluated.push_back({tasks[t].parent_policy, results[t]->objectives.front()});
  }
  evo_.admit(evaluated);
  // the blends the archive does not hold are of no further use
  std::set<int64_t> keep;
  for (int64_t id : evo_.archive().ids()) keep.insert(id);
  for (const Task& t : tasks) {
    if (keep.count(t.parent_policy))
      ++gap_.admitted;
    else
      policies_.erase(t.parent_policy);
  }
}

const StoredPolicy& Run::policy(int64_t id) const {
  const auto it = policies_.find(id);
  if (it == policies_.end()) throw std::out_of_range("Run: no stored policy " + std::to_string(id));
  return it->second;
}

Checkpoint Run::checkpoint(double elapsed_seconds) const {
  Checkpoint c;
  c.identity = identity_;
  c.settings = settings_;
  c.code_version = code_version_;
  c.root_ids = root_ids_;
  c.root_objectives = root_f_;
  c.stages = stage_log_;
  for (const auto& kv : policies_) c.policies.push_back({kv.first, kv.second.state, kv.second.weight, kv.second.generation});
  c.next_id = next_id_;
  c.env_steps = env_steps_;
  c.elapsed_seconds = elapsed_seconds;
  c.captureVerification(evo_);
  return c;
}

void Run::savePolicies(const std::string& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Run::savePolicies: cannot create " + dir + ": " + ec.message());
  // Each policy file, then the manifest, is written whole and renamed into place
  // (pgmorl::writeFileAtomic); the manifest comes last, so every file it names is complete.
  std::vector<pgmorl::ManifestEntry> rows;
  try {
    for (const auto& e : evo_.archive().entries()) {
      const StoredPolicy& rec = policy(e.id);
      const std::string file = std::to_string(e.id) + ".policy";
      rec.state.save(dir + "/" + file);
      rows.push_back({static_cast<int64_t>(e.id), e.objectives, rec.weight, rec.generation, file});
    }
    pgmorl::writeFileAtomic(dir + "/manifest.csv", pgmorl::formatManifest(s_.objective_names, rows));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("Run::savePolicies: ") + e.what());
  }
}

pgmorl::Manifest Run::pickArchive(std::vector<pgmorl::PolicyState>* states) const {
  pgmorl::Manifest m;
  m.path = "evolution_node archive";
  m.objective_names = s_.objective_names;
  if (states) states->clear();
  for (const auto& e : evo_.archive().entries()) {
    const StoredPolicy& rec = policy(e.id);
    pgmorl::ManifestEntry me;
    me.policy_id = e.id;
    me.objectives = e.objectives;
    me.weight = rec.weight;
    me.generation = rec.generation;
    m.entries.push_back(std::move(me));
    if (states) states->push_back(rec.state);
  }
  return m;
}

}  // namespace pgmorl_evolution

namespace pgmorl_evolution {

TaskResult taskResultOf(pgmorl_learner::TaskOutcome&& outcome) {
  TaskResult r;
  r.objectives.reserve(outcome.snapshots.size());
  r.states.reserve(outcome.snapshots.size());
  for (pgmorl_learner::TaskSnapshot& s : outcome.snapshots) {
    r.objectives.push_back(std::move(s.objectives));
    r.states.push_back(std::move(s.policy));
  }
  for (const pgmorl_learner::TaskSnapshot& s : outcome.snapshots)
    for (uint32_t len : s.episode_lengths) r.eval_steps += len;
  r.env_steps = outcome.env_steps;
  r.timing = outcome.timing;
  return r;
}

}  // namespace pgmorl_evolution
