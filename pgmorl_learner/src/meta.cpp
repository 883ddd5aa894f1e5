// GCC 12 reports false -Wmaybe-uninitialized positives inside Eigen's vectorised kernels.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "pgmorl_learner/meta.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pgmorl/atomic_file.h"
#include "pgmorl/front_io.h"
#include "pgmorl/pareto.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/rng.h"
#include "pgmorl_learner/meta_math.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace pgmorl_learner {

namespace fs = std::filesystem;
using meta::Mat;
using meta::Samples;
using meta::Vec;

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("MetaConfig: " + what); }

// Stream seeds: splitmix64 finaliser over the combined words, so every (purpose, iteration,
// task, step) gets an independent stream whatever the thread count or a resume point.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
uint64_t streamSeed(uint64_t seed, uint64_t purpose, uint64_t a = 0, uint64_t b = 0, uint64_t c = 0) {
  return mix(mix(mix(mix(seed) ^ purpose) ^ a) ^ (b * 0x100000001B3ULL + c));
}
enum : uint64_t { kInit = 1, kTaskWeights = 2, kTrainNoise = 3, kAdaptWeights = 4, kAdaptNoise = 5, kEnv = 6 };

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Batch {
  Samples s;
  double mean_return = 0.0;  // scalarised reward summed over the batch, per trajectory
};

// A collected batch of fast_batch trajectories of `steps` steps: returns, the fitted linear
// baseline and GAE on w . r, normalised advantages.
Batch toBatch(const pgmorl_sim::Trajectory& tr, const std::vector<double>& w, double gamma, double lambda) {
  const int envs = tr.num_envs, steps = tr.steps_per_env;
  const int n = envs * steps, od = tr.obs_dim, ad = tr.act_dim, md = tr.obj_dim;
  Batch b;
  b.s.obs = Eigen::Map<const Eigen::MatrixXf>(tr.observations.data(), od, n).cast<double>();
  b.s.act = Eigen::Map<const Eigen::MatrixXf>(tr.actions.data(), ad, n).cast<double>();
  Vec r(n);
  std::vector<uint8_t> done(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = 0.0;
    for (int j = 0; j < md; ++j) x += w[static_cast<size_t>(j)] * tr.rewards[static_cast<size_t>(i) * md + j];
    r[i] = x;
    done[static_cast<size_t>(i)] = tr.terminated[static_cast<size_t>(i)] || tr.truncated[static_cast<size_t>(i)];
  }
  b.mean_return = r.sum() / envs;
  const std::vector<int> ts = meta::episodeTimeSteps(done, envs, steps);
  const Vec ret = meta::discountedReturns(r, done, envs, steps, gamma);
  const Mat feat = meta::baselineFeatures(b.s.obs, ts);
  meta::LinearBaseline bl;
  bl.fit(feat, ret);
  b.s.adv = meta::normalizeAdvantages(meta::gae(r, bl.predict(feat), done, envs, steps, gamma, lambda));
  return b;
}

MetaBatchData toData(const Batch& b) {
  MetaBatchData d;
  const Eigen::MatrixXf obs = b.s.obs.cast<float>(), act = b.s.act.cast<float>();  // exact: they were floats
  d.observations.assign(obs.data(), obs.data() + obs.size());
  d.actions.assign(act.data(), act.data() + act.size());
  d.advantages.assign(b.s.adv.data(), b.s.adv.data() + b.s.adv.size());
  d.mean_return = b.mean_return;
  return d;
}

Samples toSamples(const MetaBatchData& d, int obs_dim, int act_dim) {
  const int n = static_cast<int>(d.advantages.size());
  Samples s;
  s.obs = Eigen::Map<const Eigen::MatrixXf>(d.observations.data(), obs_dim, n).cast<double>();
  s.act = Eigen::Map<const Eigen::MatrixXf>(d.actions.data(), act_dim, n).cast<double>();
  s.adv = Eigen::Map<const Vec>(d.advantages.data(), n);
  return s;
}

// Merges into `acc` what a task's rollouts added to the normaliser: `end` is `start` updated with
// the task's observations, so their count, mean and variance follow from the two (the inverse of
// RunningMeanStd::update), and are merged as one batch (the same formula as update).
void mergeDelta(pgmorl::RunningMeanStd& acc, const pgmorl::RunningMeanStd& start, const pgmorl::RunningMeanStd& end) {
  const double n = end.count - start.count;
  if (!(n > 0)) return;
  const double tot = acc.count + n;
  for (int j = 0; j < acc.dim(); ++j) {
    const size_t i = static_cast<size_t>(j);
    const double delta_s = (end.mean[i] - start.mean[i]) * end.count / n;  // batch mean - start mean
    const double bm = start.mean[i] + delta_s;
    const double m2b = end.var[i] * end.count - start.var[i] * start.count - delta_s * delta_s * start.count * n / end.count;
    const double bv = std::max(0.0, m2b / n);
    const double delta = bm - acc.mean[i];
    const double m2 = acc.var[i] * acc.count + bv * n + delta * delta * acc.count * n / tot;
    acc.mean[i] += delta * n / tot;
    acc.var[i] = m2 / tot;
  }
  acc.count = tot;
}

// One task of a meta-batch: its preference, inner batches, adaptation path and outer batch.
struct TaskData {
  std::vector<double> w;
  std::vector<Samples> inner;
  std::vector<Vec> path;
  Samples outer;
  meta::OldPolicy old;
  double pre_return = 0.0, post_return = 0.0;
};

std::string logHeader() {
  return "iteration,env_steps,pre_adapt_return,post_adapt_return,loss_before,loss_after,kl_after,ls_tries,accepted,"
         "seconds,rollout_seconds\n";
}
std::string logRow(const MetaIterationLog& l) {
  std::ostringstream o;
  o.precision(10);
  o << l.iteration << ',' << l.env_steps << ',' << l.pre_return << ',' << l.post_return << ',' << l.loss_before << ','
    << l.loss_after << ',' << l.kl_after << ',' << l.ls_tries << ',' << (l.accepted ? 1 : 0) << ',' << l.seconds << ','
    << l.rollout_seconds << '\n';
  return o.str();
}

// Checkpoint: meta_checkpoint/state.txt names the policy file of the same iteration, so a crash
// between the two writes leaves the previous, consistent pair.
struct Checkpoint {
  std::string identity;
  int iterations = 0;
  uint64_t env_steps = 0;
  std::string policy_file;
  std::vector<std::string> log_rows;
};

void saveCheckpoint(const std::string& dir, const Checkpoint& c, const pgmorl::PolicyState& p) {
  fs::create_directories(dir);
  const std::string file = "meta_" + std::to_string(c.iterations) + ".policy";
  p.save(dir + "/" + file);
  std::ostringstream o;
  o << "identity " << c.identity << "\niterations " << c.iterations << "\nenv_steps " << c.env_steps << "\npolicy "
    << file << "\n";
  for (const std::string& r : c.log_rows) o << "log " << r;
  pgmorl::writeFileAtomic(dir + "/state.txt", o.str());
  for (const auto& e : fs::directory_iterator(dir)) {  // older policies are no longer referenced
    const std::string n = e.path().filename().string();
    if (n != file && n.rfind("meta_", 0) == 0 && e.path().extension() == ".policy") fs::remove(e.path());
  }
}

Checkpoint loadCheckpoint(const std::string& dir) {
  const std::string path = dir + "/state.txt";
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("runMeta: no checkpoint at " + path);
  Checkpoint c;
  std::string line;
  bool have[4] = {false, false, false, false};
  while (std::getline(f, line)) {
    const size_t sp = line.find(' ');
    const std::string key = line.substr(0, sp), val = sp == std::string::npos ? "" : line.substr(sp + 1);
    try {
      if (key == "identity") c.identity = val, have[0] = true;
      else if (key == "iterations") c.iterations = std::stoi(val), have[1] = true;
      else if (key == "env_steps") c.env_steps = std::stoull(val), have[2] = true;
      else if (key == "policy") c.policy_file = val, have[3] = true;
      else if (key == "log") c.log_rows.push_back(val + "\n");
      else throw std::invalid_argument("unknown key '" + key + "'");
    } catch (const std::exception& e) {
      throw std::invalid_argument("runMeta: " + path + ": bad line '" + line + "': " + e.what());
    }
  }
  for (int k = 0; k < 4; ++k)
    if (!have[k]) throw std::invalid_argument("runMeta: " + path + ": missing identity/iterations/env_steps/policy");
  if (c.iterations < 0 || c.policy_file.find('/') != std::string::npos)
    throw std::invalid_argument("runMeta: " + path + ": bad iterations or policy file name");
  return c;
}

}  // namespace

std::string MetaTaskSpec::check(const pgmorl_sim::ProblemInfo& info) const {
  const auto n = [](auto v) { return std::to_string(v); };
  if (kind != Kind::kTrain && kind != Kind::kAdapt) return "kind is " + n(static_cast<int>(kind)) + ", expected 1 (train) or 2 (adapt)";
  if (problem != info.name) return "problem is '" + problem + "' but this simulator runs " + info.name;
  if (weight.size() != static_cast<size_t>(info.obj_dim))
    return "weight has " + n(weight.size()) + " entries but " + info.name + " has " + n(info.obj_dim) + " objectives";
  double sum = 0.0;
  for (double w : weight) {
    if (!std::isfinite(w) || w < 0) return "weight has a negative or non-finite entry";
    sum += w;
  }
  if (std::abs(sum - 1.0) > 1e-6) return "weight sums to " + n(sum) + ", expected 1";
  if (!(policy.shape.obs_dim == info.obs_dim && policy.shape.act_dim == info.act_dim && policy.shape.obj_dim == info.obj_dim))
    return "policy sizes (obs " + n(policy.shape.obs_dim) + ", act " + n(policy.shape.act_dim) + ", obj " +
           n(policy.shape.obj_dim) + ") do not fit " + info.name;
  try {
    policy.validate();
  } catch (const std::exception& e) {
    return std::string("policy: ") + e.what();
  }
  if (fast_batch < 1 || fast_batch > 1024) return "fast_batch is " + n(fast_batch) + ", expected 1..1024";
  if (rollout_steps < 1 || rollout_steps > 100000) return "rollout_steps is " + n(rollout_steps) + ", expected 1..100000";
  if (steps < 1 || steps > 100) return "steps is " + n(steps) + ", expected 1..100";
  if (static_cast<uint64_t>(fast_batch) * static_cast<uint64_t>(rollout_steps) > 4000000)
    return "fast_batch x rollout_steps is " + n(static_cast<uint64_t>(fast_batch) * rollout_steps) +
           " samples, more than 4000000";
  if (!(fast_lr > 0) || !std::isfinite(fast_lr)) return "fast_lr must be finite and > 0";
  if (!(gamma >= 0 && gamma <= 1)) return "gamma must be in [0, 1]";
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) return "gae_lambda must be in [0, 1]";
  const size_t batches = static_cast<size_t>(kind == Kind::kTrain ? steps + 1 : steps);
  if (noise_seeds.size() != batches || env_seeds.size() != batches)
    return "noise_seeds and env_seeds have " + n(noise_seeds.size()) + " and " + n(env_seeds.size()) +
           " entries, expected one per batch (" + n(batches) + ")";
  if (kind == Kind::kAdapt && (eval_episodes < 1 || eval_episodes > 1000))
    return "eval_episodes is " + n(eval_episodes) + ", expected 1..1000";
  return "";
}

MetaTaskOutcome runMetaTask(const MetaTaskSpec& spec, const MetaBatchFn& batch, const pgmorl_sim::EvalFn& eval) {
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(spec.problem);
  const std::string why = spec.check(info);
  if (!why.empty()) throw std::invalid_argument("runMetaTask: " + why);
  const bool train = spec.kind == MetaTaskSpec::Kind::kTrain;
  const pgmorl::NetShape& shape = spec.policy.shape;
  pgmorl::PolicyState p = spec.policy;  // its normaliser follows the task's rollouts
  Vec th = meta::fromFloat(p.actor);
  MetaTaskOutcome out;
  const int batches = train ? spec.steps + 1 : spec.steps;
  pgmorl_sim::Trajectory tr;
  for (int k = 0; k < batches; ++k) {
    p.actor = meta::toFloat(th);
    const size_t kk = static_cast<size_t>(k);
    batch(p, spec.fast_batch, spec.rollout_steps, spec.env_seeds[kk], spec.noise_seeds[kk], tr);
    p.obs_rms = tr.obs_stats;
    const Batch b = toBatch(tr, spec.weight, spec.gamma, spec.gae_lambda);
    out.env_steps += static_cast<uint64_t>(spec.fast_batch) * static_cast<uint64_t>(spec.rollout_steps);
    if (train) out.batches.push_back(toData(b));
    // the step by the function the outer update re-derives the path with, so that both agree to the bit
    if (k < spec.steps) th = meta::adaptPath(shape, th, {b.s}, spec.fast_lr).back();
  }
  out.obs_rms = p.obs_rms;
  if (!train) {
    p.actor = meta::toFloat(th);
    out.actor = p.actor;
    out.objectives = eval(p, spec.eval_episodes, spec.eval_seed).mean_objectives;
  }
  return out;
}

MetaBatchFn inProcessMetaBatch(const std::string& problem, int threads) {
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
  std::shared_ptr<const mjModel> model = pgmorl_sim::loadModel(info);
  const std::string name = info.name;
  return [name, model, threads](const pgmorl::PolicyState& policy, int envs, int steps, uint64_t env_seed,
                                uint64_t noise_seed, pgmorl_sim::Trajectory& out) {
    pgmorl_sim::RolloutSession session(name, envs, env_seed, threads, model);
    pgmorl::RunningMeanStd rms = policy.obs_rms;
    session.collect(policy.shape, policy.actor.data(), rms, steps, noise_seed, out);
    out.obs_stats = rms;
  };
}

pgmorl_sim::EvalFn inProcessMetaEval(const std::string& problem) {
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
  std::shared_ptr<const mjModel> model = pgmorl_sim::loadModel(info);
  const std::string name = info.name;
  return [name, model](const pgmorl::ActorPolicy& p, int episodes, uint64_t seed) {
    return pgmorl_sim::evaluate(p, name, episodes, seed, model);
  };
}

MetaDispatchFn inProcessDispatch(const std::string& problem, int threads) {
  auto pool = std::make_shared<pgmorl_sim::ThreadPool>(threads);
  const MetaBatchFn batch = inProcessMetaBatch(problem, 1);
  const pgmorl_sim::EvalFn eval = inProcessMetaEval(problem);
  return [pool, batch, eval](const std::vector<MetaTaskSpec>& specs) {
    std::vector<MetaTaskOutcome> out(specs.size());
    pool->parallelFor(static_cast<int>(specs.size()), [&](int i) {
      out[static_cast<size_t>(i)] = runMetaTask(specs[static_cast<size_t>(i)], batch, eval);
    });
    return out;
  };
}

MetaPlan planMeta(const MetaConfig& cfg) {
  cfg.validate();
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(cfg.problem);
  MetaPlan p;
  p.rollout_steps = cfg.rollout_steps > 0 ? cfg.rollout_steps : info.horizon;
  p.batch_steps = static_cast<uint64_t>(cfg.fast_batch) * static_cast<uint64_t>(p.rollout_steps);
  p.iteration_steps = static_cast<uint64_t>(cfg.meta_batch) * static_cast<uint64_t>(cfg.inner_steps + 1) * p.batch_steps;
  const uint64_t per_weight = static_cast<uint64_t>(cfg.adapt_steps) * p.batch_steps;
  const uint64_t N = cfg.adapt_weights > 0
                         ? static_cast<uint64_t>(cfg.adapt_weights)
                         : static_cast<uint64_t>(std::floor(cfg.adapt_fraction * static_cast<double>(cfg.env_steps) /
                                                            static_cast<double>(per_weight)));
  if (N < 1)
    bad("env_steps " + std::to_string(cfg.env_steps) + " leaves no adapted preference: one needs " +
        std::to_string(per_weight) + " steps (adapt_steps x fast_batch x rollout steps), i.e. a budget of at least " +
        std::to_string(static_cast<uint64_t>(std::ceil(static_cast<double>(per_weight) / cfg.adapt_fraction))) +
        " at adapt_fraction " + std::to_string(cfg.adapt_fraction));
  if (N > 1000000) bad("adapt_weights " + std::to_string(N) + " is above 1000000");
  p.adapt_weights = static_cast<int>(N);
  p.adapt_steps = N * per_weight;
  if (p.adapt_steps + p.iteration_steps > cfg.env_steps)
    bad("env_steps " + std::to_string(cfg.env_steps) + " is below one meta-iteration (" +
        std::to_string(p.iteration_steps) + " steps) plus the adaptation (" + std::to_string(p.adapt_steps) +
        " steps): at least " + std::to_string(p.iteration_steps + p.adapt_steps) + " needed");
  p.meta_iterations = static_cast<int>((cfg.env_steps - p.adapt_steps) / p.iteration_steps);
  p.meta_steps = static_cast<uint64_t>(p.meta_iterations) * p.iteration_steps;
  // the run settings (config/<problem>.yaml learner.eval_episodes) are not this library's to read:
  // 1 unless given, as every config but Humanoid's (6: pass --eval-episodes 6 there)
  p.eval_episodes = cfg.eval_episodes > 0 ? cfg.eval_episodes : 1;
  return p;
}

MetaConfig fitMetaToBudget(const MetaConfig& cfg, const MetaFixed& fixed, std::string* note) {
  if (note) note->clear();
  // meta-iterations of a candidate, 0 when not even one (with the adaptation) fits
  const auto iterations = [](const MetaConfig& c) {
    try {
      return planMeta(c).meta_iterations;
    } catch (const std::invalid_argument&) {
      return 0;
    }
  };
  cfg.validate();  // bad settings are named as such, not fitted
  if (iterations(cfg) >= kMetaMinIterations) return cfg;
  MetaConfig c = cfg;
  // meta_batch first: of the two, pytorch-maml-rl's value is the larger multiple of the floor
  bool meta_next = true;
  while (iterations(c) < kMetaMinIterations) {
    const bool can_meta = !fixed.meta_batch && c.meta_batch > kMetaMinBatch;
    const bool can_fast = !fixed.fast_batch && c.fast_batch > kMetaMinBatch;
    if (!can_meta && !can_fast) break;
    if (can_meta && (meta_next || !can_fast))
      c.meta_batch = std::max(kMetaMinBatch, c.meta_batch / 2);
    else
      c.fast_batch = std::max(kMetaMinBatch, c.fast_batch / 2);
    meta_next = !meta_next;
  }
  if (note && (c.meta_batch != cfg.meta_batch || c.fast_batch != cfg.fast_batch)) {
    const int it = iterations(c);
    *note = "budget " + std::to_string(cfg.env_steps) + " holds " + std::to_string(iterations(cfg)) +
            " meta-iterations at meta_batch " + std::to_string(cfg.meta_batch) + ", fast_batch " +
            std::to_string(cfg.fast_batch) + " (fewer than " + std::to_string(kMetaMinIterations) +
            "): fitted to meta_batch " + std::to_string(c.meta_batch) + ", fast_batch " + std::to_string(c.fast_batch) +
            " (" + std::to_string(it) + " meta-iterations)";
  }
  return c;
}

void checkMetaFolder(const std::string& out_dir, bool resume) {
  if (!resume && !out_dir.empty() &&
      (fs::exists(out_dir + "/meta_checkpoint/state.txt") || fs::exists(out_dir + "/policies/manifest.csv")))
    throw std::invalid_argument("runMeta: " + out_dir +
                                " already holds a META run (checkpoint or manifest): resume it or use another folder");
}

MetaResult runMeta(const MetaConfig& cfg, const std::string& out_dir, bool resume,
                   const std::function<void(const std::string&)>& progress, const MetaDispatchFn& dispatch) {
  const MetaPlan plan = planMeta(cfg);
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(cfg.problem);
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  pgmorl::NetShape shape;
  shape.obs_dim = info.obs_dim;
  shape.act_dim = info.act_dim;
  shape.obj_dim = info.obj_dim;
  shape.hidden = cfg.hidden;
  const MetaDispatchFn run_specs = dispatch ? dispatch : inProcessDispatch(cfg.problem, cfg.num_threads);
  // a spec with the run's settings; the caller fills kind, indices, weight, policy and seeds
  const auto baseSpec = [&](MetaTaskSpec::Kind kind, int steps) {
    MetaTaskSpec sp;
    sp.kind = kind;
    sp.problem = info.name;
    sp.fast_batch = cfg.fast_batch;
    sp.rollout_steps = plan.rollout_steps;
    sp.steps = steps;
    sp.fast_lr = cfg.fast_lr;
    sp.gamma = cfg.gamma;
    sp.gae_lambda = cfg.gae_lambda;
    sp.eval_episodes = plan.eval_episodes;
    sp.eval_seed = cfg.seed;
    return sp;
  };
  const auto checked = [&](const std::vector<MetaTaskSpec>& specs) {
    std::vector<MetaTaskOutcome> out = run_specs(specs);
    if (out.size() != specs.size())
      throw std::runtime_error("runMeta: " + std::to_string(out.size()) + " outcomes for " +
                               std::to_string(specs.size()) + " tasks");
    for (size_t i = 0; i < specs.size(); ++i) {
      const std::string why = out[i].check(specs[i]);
      if (!why.empty()) throw std::runtime_error("runMeta: outcome of task " + std::to_string(i) + ": " + why);
    }
    return out;
  };
  const int m = info.obj_dim;

  MetaResult res;
  res.plan = plan;
  res.meta_policy = pgmorl::PolicyState::fresh(shape, streamSeed(cfg.seed, kInit));
  const std::string ckpt_dir = out_dir.empty() ? "" : out_dir + "/meta_checkpoint";
  Checkpoint ck;
  ck.identity = cfg.identity();
  int start = 0;
  checkMetaFolder(out_dir, resume);
  if (resume && !ckpt_dir.empty() && fs::exists(ckpt_dir + "/state.txt")) {
    Checkpoint c = loadCheckpoint(ckpt_dir);
    if (c.identity != ck.identity)
      throw std::invalid_argument("runMeta: checkpoint in " + ckpt_dir + " is of another run:\n  checkpoint: " +
                                  c.identity + "\n  this run:   " + ck.identity);
    if (c.iterations > plan.meta_iterations)
      throw std::invalid_argument("runMeta: checkpoint has " + std::to_string(c.iterations) +
                                  " iterations, the plan only " + std::to_string(plan.meta_iterations));
    pgmorl::PolicyState p = pgmorl::PolicyState::load(ckpt_dir + "/" + c.policy_file);
    if (!(p.shape == shape)) throw std::invalid_argument("runMeta: checkpoint policy shape does not fit " + cfg.problem);
    res.meta_policy = std::move(p);
    start = c.iterations;
    res.env_steps = c.env_steps;
    ck = c;
    res.resumed_iterations = start;
    say("resumed after meta-iteration " + std::to_string(start) + " (" + std::to_string(c.env_steps) + " env steps)");
  }
  pgmorl_sim::ThreadPool pool(cfg.num_threads);
  std::ostringstream head;
  head << "META on " << cfg.problem << ": " << plan.meta_iterations << " meta-iterations x " << plan.iteration_steps
       << " steps (" << plan.meta_steps << "), " << plan.adapt_weights << " preferences x " << cfg.adapt_steps
       << " adaptation steps (" << plan.adapt_steps << "), budget " << cfg.env_steps;
  say(head.str());

  // ---------------- meta-training ----------------
  for (int it = start; it < plan.meta_iterations; ++it) {
    const auto t0 = std::chrono::steady_clock::now();
    const Vec theta = meta::fromFloat(res.meta_policy.actor);
    pgmorl::Rng wrng(streamSeed(cfg.seed, kTaskWeights, static_cast<uint64_t>(it)));
    std::vector<TaskData> tasks(static_cast<size_t>(cfg.meta_batch));
    MetaIterationLog lg;
    // The tasks run in parallel, each from the meta-policy's normaliser; what each one's rollouts
    // add to it is merged into the meta-policy's normaliser afterwards, in task order.
    std::vector<MetaTaskSpec> specs;
    for (int t = 0; t < cfg.meta_batch; ++t) {
      TaskData& td = tasks[static_cast<size_t>(t)];
      td.w = meta::uniformSimplex(m, [&] { return wrng.uniform(); });
      MetaTaskSpec sp = baseSpec(MetaTaskSpec::Kind::kTrain, cfg.inner_steps);
      sp.iteration = it + 1;
      sp.index = t;
      sp.weight = td.w;
      sp.policy = res.meta_policy;
      for (int k = 0; k <= cfg.inner_steps; ++k) {
        sp.noise_seeds.push_back(streamSeed(cfg.seed, kTrainNoise, static_cast<uint64_t>(it), static_cast<uint64_t>(t),
                                            static_cast<uint64_t>(k)));
        sp.env_seeds.push_back(streamSeed(cfg.seed, kEnv, static_cast<uint64_t>(it), static_cast<uint64_t>(t),
                                          static_cast<uint64_t>(k)));
      }
      specs.push_back(std::move(sp));
    }
    const std::vector<MetaTaskOutcome> outs = checked(specs);
    const pgmorl::RunningMeanStd rms_start = res.meta_policy.obs_rms;
    for (int t = 0; t < cfg.meta_batch; ++t) {
      TaskData& td = tasks[static_cast<size_t>(t)];
      const MetaTaskOutcome& o = outs[static_cast<size_t>(t)];
      res.env_steps += o.env_steps;
      mergeDelta(res.meta_policy.obs_rms, rms_start, o.obs_rms);
      for (int k = 0; k < cfg.inner_steps; ++k)
        td.inner.push_back(toSamples(o.batches[static_cast<size_t>(k)], shape.obs_dim, shape.act_dim));
      td.outer = toSamples(o.batches.back(), shape.obs_dim, shape.act_dim);
      td.pre_return = o.batches.front().mean_return;
      td.post_return = o.batches.back().mean_return;
    }
    // the adaptation paths again, from the returned inner batches (the same arithmetic as the task's)
    pool.parallelFor(cfg.meta_batch, [&](int t) {
      TaskData& td = tasks[static_cast<size_t>(t)];
      td.path = meta::adaptPath(shape, theta, td.inner, cfg.fast_lr);
      td.old = meta::snapshot(shape, td.path.back(), td.outer);
    });
    lg.rollout_seconds = secondsSince(t0);
    const double inv_t = 1.0 / cfg.meta_batch;
    const auto meanOverTasks = [&](const std::function<Vec(const TaskData&)>& f) {
      std::vector<Vec> parts(tasks.size());
      pool.parallelFor(static_cast<int>(tasks.size()), [&](int t) { parts[static_cast<size_t>(t)] = f(tasks[static_cast<size_t>(t)]); });
      Vec sum = Vec::Zero(theta.size());
      for (const Vec& p : parts) sum += p;  // fixed order: independent of the thread count
      return Vec(sum * inv_t);
    };
    // loss and meta-gradient at the current meta-parameters
    std::vector<double> loss_parts(tasks.size());
    const Vec grad = meanOverTasks([&](const TaskData& td) {
      Vec g;
      const double l = meta::surrogateLoss(shape, td.path.back(), td.outer, td.old, &g);
      loss_parts[static_cast<size_t>(&td - tasks.data())] = l;
      return meta::adaptJacobianT(shape, td.path, td.inner, cfg.fast_lr, cfg.first_order, g);
    });
    double loss0 = 0.0;
    for (double l : loss_parts) loss0 += l * inv_t;
    const auto fvp = [&](const Vec& v) {
      return Vec(meanOverTasks([&](const TaskData& td) {
                   return meta::metaKlHvp(shape, td.path, td.inner, td.outer, td.old, cfg.fast_lr, cfg.first_order, v);
                 }) +
                 cfg.cg_damping * v);
    };
    lg.iteration = it + 1;
    lg.loss_before = loss0;
    lg.loss_after = loss0;
    const Vec stepdir = meta::conjugateGradient(fvp, grad, cfg.cg_iters);
    const double shs = 0.5 * stepdir.dot(fvp(stepdir));
    Vec theta_new = theta;
    if (shs > 0 && std::isfinite(shs)) {
      const Vec step = stepdir / std::sqrt(shs / cfg.max_kl);
      const auto eval = [&](const Vec& cand) {
        std::vector<std::pair<double, double>> lk(tasks.size());
        pool.parallelFor(static_cast<int>(tasks.size()), [&](int t) {
          const TaskData& td = tasks[static_cast<size_t>(t)];
          double kl = 0.0;
          const double l = meta::metaSurrogate(shape, cand, td.inner, td.outer, td.old, cfg.fast_lr, true, nullptr, &kl);
          lk[static_cast<size_t>(t)] = {l, kl};
        });
        std::pair<double, double> mean{0.0, 0.0};
        for (const auto& p : lk) mean.first += p.first * inv_t, mean.second += p.second * inv_t;
        return mean;
      };
      const meta::LineSearchResult ls = meta::backtrackingLineSearch(eval, theta, step, loss0, cfg.max_kl,
                                                                     cfg.ls_max_steps, cfg.ls_backtrack, &theta_new);
      lg.ls_tries = ls.tries;
      lg.accepted = ls.accepted;
      if (ls.accepted) lg.loss_after = ls.loss, lg.kl_after = ls.kl;
    }
    if (!theta_new.allFinite()) throw std::runtime_error("runMeta: non-finite meta-parameters at iteration " + std::to_string(it + 1));
    res.meta_policy.actor = meta::toFloat(theta_new);
    for (const TaskData& td : tasks) lg.pre_return += td.pre_return * inv_t, lg.post_return += td.post_return * inv_t;
    lg.env_steps = res.env_steps;
    lg.seconds = secondsSince(t0);
    res.log.push_back(lg);
    ck.iterations = it + 1;
    ck.env_steps = res.env_steps;
    ck.log_rows.push_back(logRow(lg));
    if (!ckpt_dir.empty()) saveCheckpoint(ckpt_dir, ck, res.meta_policy);
    char line[320];
    std::snprintf(line, sizeof line,
                  "meta-iteration %d/%d | env steps %llu | return pre %.4g post %.4g | loss %.4g -> %.4g | kl %.3g | "
                  "line search %d%s | %.1f s (rollouts %.1f s)",
                  it + 1, plan.meta_iterations, static_cast<unsigned long long>(res.env_steps), lg.pre_return,
                  lg.post_return, lg.loss_before, lg.loss_after, lg.kl_after, lg.ls_tries,
                  lg.accepted ? "" : " (no step)", lg.seconds, lg.rollout_seconds);
    say(line);
  }

  // ---------------- adaptation ----------------
  const auto ta = std::chrono::steady_clock::now();
  pgmorl::Rng arng(streamSeed(cfg.seed, kAdaptWeights));
  res.adapted.resize(static_cast<size_t>(plan.adapt_weights));
  for (int i = 0; i < plan.adapt_weights; ++i) {
    AdaptedPolicy& a = res.adapted[static_cast<size_t>(i)];
    a.id = i;
    a.weight = meta::uniformSimplex(m, [&] { return arng.uniform(); });
  }
  // Each preference is independent (its own copy of the normaliser, its own streams).
  std::vector<MetaTaskSpec> aspecs;
  for (int i = 0; i < plan.adapt_weights; ++i) {
    MetaTaskSpec sp = baseSpec(MetaTaskSpec::Kind::kAdapt, cfg.adapt_steps);
    sp.index = i;
    sp.weight = res.adapted[static_cast<size_t>(i)].weight;
    sp.policy = res.meta_policy;
    for (int k = 0; k < cfg.adapt_steps; ++k) {
      sp.noise_seeds.push_back(streamSeed(cfg.seed, kAdaptNoise, static_cast<uint64_t>(i), static_cast<uint64_t>(k)));
      sp.env_seeds.push_back(streamSeed(cfg.seed, kEnv, 0xADA, static_cast<uint64_t>(i), static_cast<uint64_t>(k)));
    }
    aspecs.push_back(std::move(sp));
  }
  const std::vector<MetaTaskOutcome> aouts = checked(aspecs);
  for (int i = 0; i < plan.adapt_weights; ++i) {
    AdaptedPolicy& a = res.adapted[static_cast<size_t>(i)];
    const MetaTaskOutcome& o = aouts[static_cast<size_t>(i)];
    a.state = res.meta_policy;
    a.state.actor = o.actor;
    a.state.obs_rms = o.obs_rms;
    a.objectives = o.objectives;
  }
  res.env_steps += plan.adapt_steps;
  pgmorl::ParetoArchive front(m);
  for (const AdaptedPolicy& a : res.adapted) front.update({a.objectives}, {a.id});
  for (int64_t id : front.ids()) res.adapted[static_cast<size_t>(id)].on_front = true;
  {
    std::ostringstream o;
    o << "adapted " << plan.adapt_weights << " preferences in " << secondsSince(ta) << " s: " << front.size()
      << " on the front; " << res.env_steps << " env steps in all";
    say(o.str());
  }

  // ---------------- output ----------------
  if (!out_dir.empty()) {
    const std::string pol_dir = out_dir + "/policies";
    fs::create_directories(pol_dir);
    res.meta_policy.save(out_dir + "/meta.policy");
    std::ostringstream log;
    log << logHeader();
    for (const std::string& r : ck.log_rows) log << r;
    pgmorl::writeFileAtomic(out_dir + "/meta_log.csv", log.str());
    std::ostringstream ad;
    ad.precision(17);
    ad << pgmorl::manifestLeadingColumns(info.objective_names) << ",on_front\n";
    for (const AdaptedPolicy& a : res.adapted) {
      ad << a.id;
      for (double f : a.objectives) ad << ',' << f;
      for (double w : a.weight) ad << ',' << w;
      ad << ',' << (a.on_front ? 1 : 0) << '\n';
    }
    std::vector<pgmorl::ManifestEntry> rows;
    for (const pgmorl::ArchiveEntry& e : front.entries()) {  // archive order: objective 1 ascending
      const AdaptedPolicy& a = res.adapted[static_cast<size_t>(e.id)];
      const std::string file = std::to_string(a.id) + ".policy";
      a.state.save(pol_dir + "/" + file);  // PolicyState::save writes whole and renames
      rows.push_back(
          {static_cast<int64_t>(a.id), a.objectives, a.weight, static_cast<int64_t>(plan.meta_iterations), file});
    }
    pgmorl::writeFileAtomic(out_dir + "/adapted.csv", ad.str());
    std::ostringstream fr;
    pgmorl::writeFront(fr, front.objectives());
    pgmorl::writeFileAtomic(out_dir + "/front.txt", fr.str());
    // last: its presence marks a finished run
    pgmorl::writeFileAtomic(pol_dir + "/manifest.csv", pgmorl::formatManifest(info.objective_names, rows));
  }
  return res;
}

}  // namespace pgmorl_learner
