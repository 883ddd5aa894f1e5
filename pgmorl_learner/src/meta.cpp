// GCC 12 reports false -Wmaybe-uninitialized positives inside Eigen's vectorised kernels.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "pgmorl_learner/meta.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pgmorl/front_io.h"
#include "pgmorl/pareto.h"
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

// What every batch collection needs.
struct Collector {
  const pgmorl_sim::ProblemInfo* info = nullptr;
  std::shared_ptr<const mjModel> model;
  pgmorl::NetShape shape;
  int envs = 0, steps = 0, threads = 1;
  double gamma = 0.99, lambda = 1.0;

  // fast_batch trajectories of `steps` steps with the Gaussian policy theta (rounded to float, as
  // the policy runs), the observation normaliser updated as in every project rollout; returns,
  // the fitted linear baseline and GAE on w . r, normalised advantages.
  Batch collect(const Vec& theta, pgmorl::RunningMeanStd& rms, const std::vector<double>& w, uint64_t noise_seed,
                uint64_t env_seed, int session_threads) const {
    pgmorl_sim::RolloutSession session(info->name, envs, env_seed, session_threads, model);
    pgmorl_sim::Trajectory tr;
    const std::vector<float> pf = meta::toFloat(theta);
    session.collect(shape, pf.data(), rms, steps, noise_seed, tr);
    const int n = envs * steps, od = shape.obs_dim, ad = shape.act_dim, md = shape.obj_dim;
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
};

// One task of a meta-batch: its preference, inner batches, adaptation path and outer batch.
struct TaskData {
  std::vector<double> w;
  std::vector<Samples> inner;
  std::vector<Vec> path;
  Samples outer;
  meta::OldPolicy old;
  double pre_return = 0.0, post_return = 0.0;
};

std::string csvName(std::string n) {
  for (char& ch : n) ch = ch == ' ' ? '_' : ch;
  return n;
}

void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("runMeta: cannot write " + tmp);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("runMeta: write error on " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("runMeta: cannot rename " + tmp);
}

void savePolicyAtomically(const pgmorl::PolicyState& p, const std::string& path) {
  p.save(path + ".tmp");
  if (std::rename((path + ".tmp").c_str(), path.c_str()) != 0)
    throw std::runtime_error("runMeta: cannot rename " + path + ".tmp");
}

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
  savePolicyAtomically(p, dir + "/" + file);
  std::ostringstream o;
  o << "identity " << c.identity << "\niterations " << c.iterations << "\nenv_steps " << c.env_steps << "\npolicy "
    << file << "\n";
  for (const std::string& r : c.log_rows) o << "log " << r;
  writeAtomically(dir + "/state.txt", o.str());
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

void MetaConfig::validate() const {
  if (problem.empty()) bad("problem is empty");
  if (env_steps == 0) bad("env_steps must be > 0");
  if (hidden < 1 || hidden > 4096) bad("hidden must be in [1, 4096], got " + std::to_string(hidden));
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma must be in [0, 1]");
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) bad("gae_lambda must be in [0, 1]");
  if (fast_batch < 1) bad("fast_batch must be >= 1, got " + std::to_string(fast_batch));
  if (inner_steps < 1) bad("inner_steps must be >= 1, got " + std::to_string(inner_steps));
  if (!(fast_lr > 0) || !std::isfinite(fast_lr)) bad("fast_lr must be finite and > 0");
  if (meta_batch < 1) bad("meta_batch must be >= 1, got " + std::to_string(meta_batch));
  if (!(max_kl > 0) || !std::isfinite(max_kl)) bad("max_kl must be finite and > 0");
  if (cg_iters < 1) bad("cg_iters must be >= 1, got " + std::to_string(cg_iters));
  if (!(cg_damping >= 0) || !std::isfinite(cg_damping)) bad("cg_damping must be finite and >= 0");
  if (ls_max_steps < 1) bad("ls_max_steps must be >= 1, got " + std::to_string(ls_max_steps));
  if (!(ls_backtrack > 0 && ls_backtrack < 1)) bad("ls_backtrack must be in (0, 1)");
  if (!(adapt_fraction > 0 && adapt_fraction < 1)) bad("adapt_fraction must be in (0, 1)");
  if (adapt_weights < 0) bad("adapt_weights must be >= 0, got " + std::to_string(adapt_weights));
  if (adapt_steps < 1) bad("adapt_steps must be >= 1, got " + std::to_string(adapt_steps));
  if (eval_episodes < 0) bad("eval_episodes must be >= 0, got " + std::to_string(eval_episodes));
  if (num_threads < 1 || num_threads > 256) bad("num_threads must be in [1, 256], got " + std::to_string(num_threads));
  if (rollout_steps < 0) bad("rollout_steps must be >= 0, got " + std::to_string(rollout_steps));
}

std::string MetaConfig::identity() const {
  std::ostringstream o;
  o.precision(17);
  o << "problem=" << problem << " env_steps=" << env_steps << " seed=" << seed << " hidden=" << hidden
    << " gamma=" << gamma << " gae_lambda=" << gae_lambda << " fast_batch=" << fast_batch
    << " inner_steps=" << inner_steps << " fast_lr=" << fast_lr << " first_order=" << first_order
    << " meta_batch=" << meta_batch << " max_kl=" << max_kl << " cg_iters=" << cg_iters
    << " cg_damping=" << cg_damping << " ls_max_steps=" << ls_max_steps << " ls_backtrack=" << ls_backtrack
    << " adapt_fraction=" << adapt_fraction << " adapt_weights=" << adapt_weights << " adapt_steps=" << adapt_steps
    << " eval_episodes=" << eval_episodes << " rollout_steps=" << rollout_steps;
  return o.str();  // num_threads is left out: results do not depend on it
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

MetaResult runMeta(const MetaConfig& cfg, const std::string& out_dir, bool resume,
                   const std::function<void(const std::string&)>& progress) {
  const MetaPlan plan = planMeta(cfg);
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(cfg.problem);
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  Collector col;
  col.info = &info;
  col.model = pgmorl_sim::loadModel(info);
  col.shape.obs_dim = info.obs_dim;
  col.shape.act_dim = info.act_dim;
  col.shape.obj_dim = info.obj_dim;
  col.shape.hidden = cfg.hidden;
  col.envs = cfg.fast_batch;
  col.steps = plan.rollout_steps;
  col.threads = cfg.num_threads;
  col.gamma = cfg.gamma;
  col.lambda = cfg.gae_lambda;
  const pgmorl::NetShape& shape = col.shape;
  const int m = info.obj_dim;

  MetaResult res;
  res.plan = plan;
  res.meta_policy = pgmorl::PolicyState::fresh(shape, streamSeed(cfg.seed, kInit));
  const std::string ckpt_dir = out_dir.empty() ? "" : out_dir + "/meta_checkpoint";
  Checkpoint ck;
  ck.identity = cfg.identity();
  int start = 0;
  if (!resume && !out_dir.empty() &&
      (fs::exists(ckpt_dir + "/state.txt") || fs::exists(out_dir + "/policies/manifest.csv")))
    throw std::invalid_argument("runMeta: " + out_dir +
                                " already holds a META run (checkpoint or manifest): resume it or use another folder");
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
    // Rollouts task by task: they share (and update) the meta-policy's observation normaliser.
    for (int t = 0; t < cfg.meta_batch; ++t) {
      TaskData& td = tasks[static_cast<size_t>(t)];
      td.w = meta::uniformSimplex(m, [&] { return wrng.uniform(); });
      td.path.push_back(theta);
      for (int k = 0; k <= cfg.inner_steps; ++k) {
        Batch b = col.collect(td.path.back(), res.meta_policy.obs_rms, td.w,
                              streamSeed(cfg.seed, kTrainNoise, static_cast<uint64_t>(it), static_cast<uint64_t>(t),
                                         static_cast<uint64_t>(k)),
                              streamSeed(cfg.seed, kEnv, static_cast<uint64_t>(it), static_cast<uint64_t>(t), k),
                              cfg.num_threads);
        res.env_steps += plan.batch_steps;
        if (k == 0) td.pre_return = b.mean_return;
        if (k < cfg.inner_steps) {
          Vec g;
          meta::reinforceLoss(shape, td.path.back(), b.s, &g);
          td.path.push_back(td.path.back() - cfg.fast_lr * g);
          td.inner.push_back(std::move(b.s));
        } else {
          td.post_return = b.mean_return;
          td.outer = std::move(b.s);
        }
      }
      td.old = meta::snapshot(shape, td.path.back(), td.outer);
    }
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
  const Vec theta = meta::fromFloat(res.meta_policy.actor);
  pgmorl::Rng arng(streamSeed(cfg.seed, kAdaptWeights));
  res.adapted.resize(static_cast<size_t>(plan.adapt_weights));
  for (int i = 0; i < plan.adapt_weights; ++i) {
    AdaptedPolicy& a = res.adapted[static_cast<size_t>(i)];
    a.id = i;
    a.weight = meta::uniformSimplex(m, [&] { return arng.uniform(); });
  }
  // Each preference is independent (its own copy of the normaliser, its own streams), so they run
  // in parallel with identical results for any thread count.
  pool.parallelFor(plan.adapt_weights, [&](int i) {
    AdaptedPolicy& a = res.adapted[static_cast<size_t>(i)];
    pgmorl::RunningMeanStd rms = res.meta_policy.obs_rms;
    Vec th = theta;
    for (int k = 0; k < cfg.adapt_steps; ++k) {
      const Batch b = col.collect(th, rms, a.weight,
                                  streamSeed(cfg.seed, kAdaptNoise, static_cast<uint64_t>(i), static_cast<uint64_t>(k)),
                                  streamSeed(cfg.seed, kEnv, 0xADA, static_cast<uint64_t>(i), k), 1);
      Vec g;
      meta::reinforceLoss(shape, th, b.s, &g);
      th -= cfg.fast_lr * g;
    }
    a.state = res.meta_policy;
    a.state.actor = meta::toFloat(th);
    a.state.obs_rms = rms;
    a.objectives = pgmorl_sim::evaluate(a.state, cfg.problem, plan.eval_episodes, cfg.seed, col.model).mean_objectives;
  });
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
    savePolicyAtomically(res.meta_policy, out_dir + "/meta.policy");
    std::ostringstream log;
    log << logHeader();
    for (const std::string& r : ck.log_rows) log << r;
    writeAtomically(out_dir + "/meta_log.csv", log.str());
    std::ostringstream ad, mf;
    ad.precision(17);
    mf.precision(17);
    ad << "policy_id";
    mf << "policy_id";
    for (const std::string& n : info.objective_names) ad << ",obj_" << csvName(n), mf << ",obj_" << csvName(n);
    for (int k = 0; k < m; ++k) ad << ",w" << k + 1, mf << ",w" << k + 1;
    ad << ",on_front\n";
    mf << ",generation,file\n";
    for (const AdaptedPolicy& a : res.adapted) {
      ad << a.id;
      for (double f : a.objectives) ad << ',' << f;
      for (double w : a.weight) ad << ',' << w;
      ad << ',' << (a.on_front ? 1 : 0) << '\n';
    }
    for (const pgmorl::ArchiveEntry& e : front.entries()) {  // archive order: objective 1 ascending
      const AdaptedPolicy& a = res.adapted[static_cast<size_t>(e.id)];
      const std::string file = std::to_string(a.id) + ".policy";
      savePolicyAtomically(a.state, pol_dir + "/" + file);
      mf << a.id;
      for (double f : a.objectives) mf << ',' << f;
      for (double w : a.weight) mf << ',' << w;
      mf << ',' << plan.meta_iterations << ',' << file << '\n';
    }
    writeAtomically(out_dir + "/adapted.csv", ad.str());
    std::ostringstream fr;
    pgmorl::writeFront(fr, front.objectives());
    writeAtomically(out_dir + "/front.txt", fr.str());
    writeAtomically(pol_dir + "/manifest.csv", mf.str());  // last: its presence marks a finished run
  }
  return res;
}

}  // namespace pgmorl_learner
