// HyperNet and runHyper (hyper.h).
#include "pgmorl_learner/hyper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pgmorl/atomic_file.h"
#include "pgmorl/front_io.h"
#include "pgmorl/hypervolume.h"
#include "pgmorl/pareto.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/provenance.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace pgmorl_learner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

// The seeds of the run's random streams, one per purpose.
uint64_t streamSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream * 0xBF58476D1CE4E5B9ULL + 0x94D049BB133111EBULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
enum Stream : uint64_t { kInit = 1, kNet = 2, kPrefs = 3 };

}  // namespace

// ---------------- HyperNet ----------------
HyperNet::HyperNet(int pref_dim, int hidden, int embed, const std::vector<float>& bias, double out_init,
                   uint64_t seed)
    : pref_dim_(pref_dim), hidden_(hidden), embed_(embed), out_(bias.size()) {
  if (pref_dim < 1 || hidden < 1 || embed < 1 || bias.empty())
    bad("HyperNet::HyperNet", "sizes must be at least 1 (pref " + std::to_string(pref_dim) + ", hidden " +
                                  std::to_string(hidden) + ", embed " + std::to_string(embed) + ", out " +
                                  std::to_string(bias.size()) + ")");
  const size_t h = hidden, m = pref_dim, e = embed;
  params_.resize(h * m + h + h * h + h + e * h + e + out_ * e + out_);
  pgmorl::Rng rng(seed);
  float* p = params_.data();
  const auto layer = [&](size_t out, size_t in) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    for (size_t i = 0; i < out * in + out; ++i) *p++ = static_cast<float>((2.0 * rng.uniform() - 1.0) * bound);
  };
  layer(h, m);
  layer(h, h);
  layer(e, h);
  for (size_t i = 0; i < out_ * e; ++i) *p++ = static_cast<float>((2.0 * rng.uniform() - 1.0) * out_init);
  std::copy(bias.begin(), bias.end(), p);
}

void HyperNet::forward(const double* pref, float* theta, Cache& c) const {
  const size_t h = hidden_, m = pref_dim_, e = embed_;
  const float* p = params_.data();
  c.pref.assign(pref, pref + m);
  c.h1.assign(h, 0.0);
  c.h2.assign(h, 0.0);
  c.e.assign(e, 0.0);
  const auto dense = [&p](const std::vector<double>& x, std::vector<double>& y, bool relu) {
    const size_t in = x.size(), out = y.size();
    const float* W = p;
    const float* b = p + out * in;
    for (size_t o = 0; o < out; ++o) {
      double s = b[o];
      for (size_t i = 0; i < in; ++i) s += static_cast<double>(W[o * in + i]) * x[i];
      y[o] = relu ? std::max(0.0, s) : s;
    }
    p += out * in + out;
  };
  dense(c.pref, c.h1, true);
  dense(c.h1, c.h2, true);
  dense(c.h2, c.e, false);
  const float* W = p;
  const float* b = p + out_ * e;
  for (size_t o = 0; o < out_; ++o) {
    double s = b[o];
    for (size_t i = 0; i < e; ++i) s += static_cast<double>(W[o * e + i]) * c.e[i];
    theta[o] = static_cast<float>(s);
  }
}

void HyperNet::backward(const Cache& c, const float* g, float* grad) const {
  const size_t h = hidden_, m = pref_dim_, e = embed_;
  // offsets of the layers in the flat layout
  const size_t o1 = 0, o2 = o1 + h * m + h, o3 = o2 + h * h + h, oo = o3 + e * h + e;
  const float* Wout = params_.data() + oo;
  float* gWout = grad + oo;
  float* gbout = gWout + out_ * e;
  std::vector<double> de(e, 0.0);
  for (size_t o = 0; o < out_; ++o) {
    const double go = g[o];
    if (go == 0.0) continue;
    gbout[o] += static_cast<float>(go);
    for (size_t i = 0; i < e; ++i) {
      gWout[o * e + i] += static_cast<float>(go * c.e[i]);
      de[i] += go * Wout[o * e + i];
    }
  }
  // dense layer backward: given dy (out), input x (in), weights at offset off; returns dx
  const auto back = [&](size_t off, const std::vector<double>& x, const std::vector<double>& dy,
                        std::vector<double>* dx) {
    const size_t in = x.size(), out = dy.size();
    const float* W = params_.data() + off;
    float* gW = grad + off;
    float* gb = gW + out * in;
    if (dx) dx->assign(in, 0.0);
    for (size_t o = 0; o < out; ++o) {
      const double d = dy[o];
      if (d == 0.0) continue;
      gb[o] += static_cast<float>(d);
      for (size_t i = 0; i < in; ++i) {
        gW[o * in + i] += static_cast<float>(d * x[i]);
        if (dx) (*dx)[i] += d * W[o * in + i];
      }
    }
  };
  std::vector<double> d2, d1;
  back(o3, c.h2, de, &d2);
  for (size_t i = 0; i < h; ++i)
    if (c.h2[i] <= 0.0) d2[i] = 0.0;
  back(o2, c.h1, d2, &d1);
  for (size_t i = 0; i < h; ++i)
    if (c.h1[i] <= 0.0) d1[i] = 0.0;
  back(o1, c.pref, d1, nullptr);
}

// ---------------- helpers ----------------
void HyperConfig::validate() const {
  const std::string w = "HyperConfig::validate";
  if (problem.empty()) bad(w, "problem is empty");
  if (env_steps == 0) bad(w, "env_steps must be positive");
  if (num_threads < 1 || num_threads > 64) bad(w, "num_threads must be in [1, 64], got " + std::to_string(num_threads));
  if (tasks < 1 || tasks > 1024) bad(w, "tasks must be in [1, 1024], got " + std::to_string(tasks));
  if (!(warmup_fraction >= 0.0 && warmup_fraction < 1.0))
    bad(w, "warmup_fraction must be in [0, 1), got " + std::to_string(warmup_fraction));
  if (hidden < 1 || hidden > 4096) bad(w, "hidden must be in [1, 4096], got " + std::to_string(hidden));
  if (embed < 1 || embed > 1024) bad(w, "embed must be in [1, 1024], got " + std::to_string(embed));
  if (!(out_init >= 0.0 && out_init < 1.0)) bad(w, "out_init must be in [0, 1), got " + std::to_string(out_init));
  if (warmup != "single" && warmup != "grid") bad(w, "warmup must be single or grid, got '" + warmup + "'");
  if (init_fit_steps < 0 || init_fit_steps > 1000000)
    bad(w, "init_fit_steps must be in [0, 1000000], got " + std::to_string(init_fit_steps));
  if (fit != "gradient" && fit != "distill") bad(w, "fit must be gradient or distill, got '" + fit + "'");
  if (!(hyper_lr > 0.0 && hyper_lr <= 1.0)) bad(w, "hyper_lr must be in (0, 1], got " + std::to_string(hyper_lr));
  if (!(fit_lr > 0.0 && fit_lr <= 1.0)) bad(w, "fit_lr must be in (0, 1], got " + std::to_string(fit_lr));
  if (fit_steps < 0 || fit_steps > 100000) bad(w, "fit_steps must be in [0, 100000], got " + std::to_string(fit_steps));
  if (final_prefs < 0 || final_prefs > 100000)
    bad(w, "final_prefs must be in [0, 100000], got " + std::to_string(final_prefs));
  learner.validate();
}

std::vector<std::vector<double>> drawPreferences(int obj_dim, int k, pgmorl::Rng& rng) {
  std::vector<std::vector<double>> out(static_cast<size_t>(k), std::vector<double>(obj_dim, 0.0));
  for (int i = 0; i < k; ++i) {
    std::vector<double>& w = out[static_cast<size_t>(i)];
    if (obj_dim == 1) {
      w[0] = 1.0;
    } else if (obj_dim == 2) {
      w[0] = (i + rng.uniform()) / k;
      w[1] = 1.0 - w[0];
    } else {
      double s = 0.0;
      for (double& x : w) s += (x = -std::log(1.0 - rng.uniform()));
      for (double& x : w) x /= s;
    }
  }
  return out;
}

pgmorl::RunningMeanStd mergeIncrements(const pgmorl::RunningMeanStd& base,
                                       const std::vector<pgmorl::RunningMeanStd>& after) {
  pgmorl::RunningMeanStd out = base;
  const size_t d = base.mean.size();
  for (const pgmorl::RunningMeanStd& a : after) {
    if (a.mean.size() != d) bad("mergeIncrements", "statistics of different sizes");
    const double na = base.count, nc = a.count, nb = nc - na;
    if (!(nb > 0.0)) continue;  // nothing was added
    // the increment's own moments, from c = base (+) increment (Chan's merge, inverted)
    double& no = out.count;
    const double ntot = no + nb;
    for (size_t i = 0; i < d; ++i) {
      const double mb = (nc * a.mean[i] - na * base.mean[i]) / nb;
      const double delta_ab = mb - base.mean[i];
      const double m2b = std::max(0.0, a.var[i] * nc - base.var[i] * na - delta_ab * delta_ab * na * nb / nc);
      // merge the increment into out
      const double delta = mb - out.mean[i];
      const double m2 = out.var[i] * no + m2b + delta * delta * no * nb / ntot;
      out.mean[i] += delta * nb / ntot;
      out.var[i] = m2 / ntot;
    }
    no = ntot;
  }
  return out;
}

// ---------------- runHyper ----------------
HyperResult runHyper(const HyperConfig& cfg_in, const std::string& out_dir,
                     const std::function<void(const std::string&)>& progress) {
  const auto t0 = Clock::now();
  HyperConfig cfg = cfg_in;
  cfg.validate();
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(cfg.problem);
  if (!out_dir.empty() && fs::exists(out_dir + "/policies/manifest.csv"))
    bad("runHyper", out_dir + " already holds a finished run (policies/manifest.csv): use another folder");
  pgmorl::NetShape shape;
  shape.obs_dim = info.obs_dim;
  shape.act_dim = info.act_dim;
  shape.obj_dim = info.obj_dim;
  const int m = info.obj_dim, K = cfg.tasks;
  const uint64_t N = static_cast<uint64_t>(cfg.learner.steps_per_env) * cfg.learner.num_envs;
  // an iteration's steps at most: its rollout and the evaluation's episodes at the time limit
  const uint64_t per_iter = N + static_cast<uint64_t>(cfg.learner.eval_episodes) * info.horizon;
  const uint64_t final_reserve = static_cast<uint64_t>(cfg.final_prefs) * cfg.learner.eval_episodes * info.horizon;
  HyperResult res;
  res.warmup_iterations = static_cast<int>(cfg.warmup_fraction * static_cast<double>(cfg.env_steps) / per_iter);
  const uint64_t warm_steps = static_cast<uint64_t>(res.warmup_iterations) * per_iter;
  if (warm_steps + final_reserve + K * per_iter > cfg.env_steps)
    bad("runHyper", "a budget of " + std::to_string(cfg.env_steps) + " env steps holds no hypernetwork iteration (" +
                        std::to_string(warm_steps) + " for the warm-up, " + std::to_string(K * per_iter) +
                        " per iteration, " + std::to_string(final_reserve) + " for the final evaluation)");
  res.iterations = static_cast<int>((cfg.env_steps - warm_steps - final_reserve) / (K * per_iter));
  {
    std::ostringstream o;
    o << info.name << ": " << res.warmup_iterations << " warm-up iterations, then " << res.iterations << " x " << K
      << " policies, then " << cfg.final_prefs << " preferences of the last hypernetwork";
    say(o.str());
  }

  // the code, build, machine and settings of the run, recorded before it computes anything (the
  // build's record can change while a long run goes on)
  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    std::ostringstream cy;
    cy.precision(17);
    cy << "method: hyper\nproblem: " << info.name << "\nenv_steps: " << cfg.env_steps << "\nseed: " << cfg.seed
       << "\ntasks: " << cfg.tasks << "\nwarmup: " << cfg.warmup << "\nwarmup_fraction: " << cfg.warmup_fraction
       << "\ninit_fit_steps: " << cfg.init_fit_steps << "\nhidden: " << cfg.hidden
       << "\nembed: " << cfg.embed << "\nout_init: " << cfg.out_init << "\nfit: " << cfg.fit
       << "\nhyper_lr: " << cfg.hyper_lr << "\nfit_lr: " << cfg.fit_lr
       << "\nfit_steps: " << cfg.fit_steps << "\nfinal_prefs: " << cfg.final_prefs << "\nlearner:\n";
#define PGMORL_HYPER_YAML(name, ...) cy << "  " #name ": " << cfg.learner.name << '\n';
    PGMORL_LEARNER_SETTINGS(PGMORL_HYPER_YAML)
#undef PGMORL_HYPER_YAML
    pgmorl::writeProvenance(out_dir, cy.str());
  }

  // one simulator per task slot; slot 0 also runs the warm-up
  std::vector<pgmorl_sim::InProcessSim> sims;
  for (int k = 0; k < K; ++k)
    sims.push_back(pgmorl_sim::inProcessSim(info.name, cfg.learner.num_envs,
                                            cfg.seed * 100003ULL + 1000ULL * static_cast<uint64_t>(k + 1)));
  pgmorl_sim::ThreadPool pool(cfg.num_threads);
  pgmorl::ParetoArchive archive(m);
  std::vector<HyperPolicy> kept;  // every archive member's policy, by position in `kept`
  const auto offer = [&](HyperPolicy p) {
    p.id = static_cast<int64_t>(kept.size());
    const bool in = archive.insert(p.objectives, p.id);
    if (!in) p.state = pgmorl::PolicyState();  // only the archive's policies are kept whole
    kept.push_back(std::move(p));
    return in;
  };
  const auto drop_dominated = [&]() {
    std::vector<char> member(kept.size(), 0);
    for (int64_t id : archive.ids()) member[static_cast<size_t>(id)] = 1;
    for (size_t i = 0; i < kept.size(); ++i)
      if (!member[i]) kept[i].state = pgmorl::PolicyState();
  };
  std::ostringstream log;
  log << "iteration,env_steps,archive,hypervolume,before,after\n";  // gradient: PPO gradient norms; distill: fit losses

  // 1. warm-up: one PPO policy at equal weights ("single"), or one per preference of an even grid
  // ("grid"), all from the same initial network so that the hypernetwork can pass between them
  const pgmorl::PolicyState fresh = pgmorl::PolicyState::fresh(shape, streamSeed(cfg.seed, kInit));
  std::vector<std::vector<double>> root_prefs;
  if (cfg.warmup == "single") {
    root_prefs.push_back(std::vector<double>(m, 1.0 / m));
  } else if (m == 2) {
    for (int k = 0; k < K; ++k) {
      const double w = K == 1 ? 0.5 : static_cast<double>(k) / (K - 1);
      root_prefs.push_back({w, 1.0 - w});
    }
  } else {
    pgmorl::Rng root_rng(streamSeed(cfg.seed, kPrefs + 100));
    root_prefs = drawPreferences(m, K, root_rng);
  }
  const int R = static_cast<int>(root_prefs.size());
  const int root_iters = res.warmup_iterations / R;
  cfg.learner.total_iterations = std::max(1, root_iters + res.iterations);
  std::vector<pgmorl::PolicyState> roots(R);
  std::vector<IterationReport> root_reps(R);
  pool.parallelFor(R, [&](int r) {
    MopgLearner learner(cfg.learner, fresh, root_prefs[r], cfg.seed, sims[r].rollout, sims[r].evaluate);
    for (int j = 0; j < root_iters; ++j) {
      const IterationReport rep = learner.iterate(static_cast<uint32_t>(j));
      root_reps[r].env_steps += rep.env_steps + rep.eval_steps;
      root_reps[r].eval_steps += rep.eval_steps;
      root_reps[r].objectives = rep.objectives;
    }
    roots[r] = learner.state();
  });
  std::vector<pgmorl::RunningMeanStd> root_obs, root_obj;
  for (int r = 0; r < R; ++r) {
    res.env_steps += root_reps[r].env_steps;
    res.eval_steps += root_reps[r].eval_steps;
    root_obs.push_back(roots[r].obs_rms);
    root_obj.push_back(roots[r].obj_rms);
    if (root_iters > 0) {
      HyperPolicy p;
      p.iteration = 0;
      p.preference = root_prefs[r];
      p.objectives = root_reps[r].objectives;
      p.state = roots[r];
      offer(std::move(p));
    }
  }
  drop_dominated();
  pgmorl::PolicyState warm = roots[0];
  const size_t na = warm.actor.size(), nc = warm.critic.size();
  const auto params_of = [na, nc](const pgmorl::PolicyState& st) {
    std::vector<float> t(na + nc);
    std::copy(st.actor.begin(), st.actor.end(), t.begin());
    std::copy(st.critic.begin(), st.critic.end(), t.begin() + na);
    return t;
  };
  std::vector<std::vector<float>> root_params;
  std::vector<float> theta0(na + nc, 0.0f);
  for (const pgmorl::PolicyState& st : roots) {
    root_params.push_back(params_of(st));
    for (size_t i = 0; i < theta0.size(); ++i) theta0[i] += root_params.back()[i] / static_cast<float>(R);
  }
  HyperNet net(m, cfg.hidden, cfg.embed, theta0, cfg.out_init, streamSeed(cfg.seed, kNet));
  std::vector<float> adam_m(net.numParams(), 0.0f), adam_v(net.numParams(), 0.0f), grad(net.numParams());
  uint64_t adam_step = 0;
  pgmorl::RunningMeanStd obs_rms = mergeIncrements(fresh.obs_rms, root_obs),
                         obj_rms = mergeIncrements(fresh.obj_rms, root_obj);
  // Adam on 1/(2n) sum_i |H(pref_i) - target_i|^2 with its own moments; returns the loss before and after
  const auto fit_to = [&](const std::vector<std::vector<double>>& prefs, const std::vector<std::vector<float>>& target,
                          int steps, double lr, std::vector<float>& am, std::vector<float>& av, uint64_t& step) {
    const size_t n = prefs.size();
    std::vector<float> theta(na + nc), g(na + nc);
    HyperNet::Cache cache;
    double before = 0, after = 0;
    for (int s = 0; s <= steps; ++s) {
      std::fill(grad.begin(), grad.end(), 0.0f);
      double loss = 0;
      for (size_t k = 0; k < n; ++k) {
        net.forward(prefs[k].data(), theta.data(), cache);
        for (size_t i = 0; i < theta.size(); ++i) {
          const double d = static_cast<double>(theta[i]) - target[k][i];
          loss += 0.5 * d * d / n;
          g[i] = static_cast<float>(d / n);
        }
        net.backward(cache, g.data(), grad.data());
      }
      if (s == 0) before = loss;
      after = loss;
      if (s == steps) break;  // the last pass only measures
      ++step;
      adamStep(net.params().data(), grad.data(), am.data(), av.data(), grad.size(), step, lr, 0.9, 0.999, 1e-8);
    }
    return std::make_pair(before, after);
  };
  {
    std::ostringstream o;
    o << "warm-up done: " << res.env_steps << " env steps, " << R << " polic" << (R == 1 ? "y" : "ies") << " of "
      << root_iters << " iterations";
    for (int r = 0; r < R && root_iters > 0; ++r) {
      o << (r ? "; " : ", objectives");
      for (double x : root_reps[r].objectives) o << ' ' << x;
    }
    if (R > 1) {
      std::vector<float> im(net.numParams(), 0.0f), iv(net.numParams(), 0.0f);
      uint64_t is = 0;
      const auto l = fit_to(root_prefs, root_params, cfg.init_fit_steps, cfg.fit_lr, im, iv, is);
      o << "; hypernetwork fitted to them: loss " << l.first << " -> " << l.second;
    }
    say(o.str());
  }
  pgmorl::Rng pref_rng(streamSeed(cfg.seed, kPrefs));
  // the policy H(pref) with the shared normalisers and fresh Adam moments
  const auto generate = [&](const std::vector<double>& pref, HyperNet::Cache& cache) {
    std::vector<float> theta(na + nc);
    net.forward(pref.data(), theta.data(), cache);
    pgmorl::PolicyState s = warm;
    std::copy(theta.begin(), theta.begin() + na, s.actor.begin());
    std::copy(theta.begin() + na, theta.end(), s.critic.begin());
    std::fill(s.adam_m.begin(), s.adam_m.end(), 0.0f);
    std::fill(s.adam_v.begin(), s.adam_v.end(), 0.0f);
    s.adam_step = 0;
    s.obs_rms = obs_rms;
    s.obj_rms = obj_rms;
    return s;
  };

  // an iteration's K evaluated policies into the archive, their rollouts' statistics into the shared normalisers
  const auto record = [&](int it, const std::vector<std::vector<double>>& prefs,
                          const std::vector<pgmorl::PolicyState>& states,
                          const std::vector<std::vector<double>>& objectives) {
    std::vector<pgmorl::RunningMeanStd> obs_after, obj_after;
    for (size_t k = 0; k < states.size(); ++k) {
      obs_after.push_back(states[k].obs_rms);
      obj_after.push_back(states[k].obj_rms);
      HyperPolicy p;
      p.iteration = it;
      p.preference = prefs[k];
      p.objectives = objectives[k];
      p.state = states[k];
      offer(std::move(p));
    }
    drop_dominated();
    obs_rms = mergeIncrements(obs_rms, obs_after);
    obj_rms = mergeIncrements(obj_rms, obj_after);
  };

  // 2. hypernetwork iterations
  for (int it = 1; it <= res.iterations; ++it) {
    const uint32_t j = static_cast<uint32_t>(root_iters + it - 1);
    const std::vector<std::vector<double>> prefs = drawPreferences(m, K, pref_rng);
    double loss_before = 0, loss_after = 0;
    if (cfg.fit == "gradient") {
      const double lr = cfg.hyper_lr * (1.0 - static_cast<double>(j) * cfg.learner.lr_decay_ratio /
                                                   cfg.learner.total_iterations);
      std::vector<std::unique_ptr<MopgLearner>> learners(K);
      std::vector<IterationReport> reps(K);
      std::vector<HyperNet::Cache> caches(K);
      pool.parallelFor(K, [&](int k) {
        learners[k] = std::make_unique<MopgLearner>(cfg.learner, generate(prefs[k], caches[k]), prefs[k], cfg.seed,
                                                    sims[k].rollout, sims[k].evaluate);
        reps[k] = learners[k]->collect(j);
      });
      std::vector<std::vector<float>> g(K, std::vector<float>(na + nc)), hg(K, std::vector<float>(net.numParams()));
      // sets learner k's parameters to H(pref_k) of the hypernetwork as it is now
      const auto regenerate = [&](int k) {
        pgmorl::PolicyState& st = learners[k]->mutableState();
        std::vector<float> theta(na + nc);
        net.forward(prefs[k].data(), theta.data(), caches[k]);
        std::copy(theta.begin(), theta.begin() + na, st.actor.begin());
        std::copy(theta.begin() + na, theta.end(), st.critic.begin());
      };
      double gn_first = 0, gn_last = 0;
      for (int ep = 0; ep < cfg.learner.epochs; ++ep) {
        for (int k = 0; k < K; ++k) learners[k]->beginEpoch();
        for (int b = 0; b < cfg.learner.minibatches; ++b) {
          std::vector<double> gn(K, 0.0);
          pool.parallelFor(K, [&](int k) {
            regenerate(k);
            gn[k] = learners[k]->minibatchGradient(b, g[k].data());
            std::fill(hg[k].begin(), hg[k].end(), 0.0f);
            net.backward(caches[k], g[k].data(), hg[k].data());
          });
          std::fill(grad.begin(), grad.end(), 0.0f);
          for (int k = 0; k < K; ++k)
            for (size_t i = 0; i < grad.size(); ++i) grad[i] += hg[k][i] / static_cast<float>(K);
          ++adam_step;
          adamStep(net.params().data(), grad.data(), adam_m.data(), adam_v.data(), grad.size(), adam_step, lr,
                   cfg.learner.adam_beta1, cfg.learner.adam_beta2, cfg.learner.adam_eps);
          double mean_gn = 0;
          for (double x : gn) mean_gn += x / K;
          if (ep == 0 && b == 0) gn_first = mean_gn;
          gn_last = mean_gn;
        }
      }
      loss_before = gn_first;  // the log's columns: the PPO gradient norm at the first and last minibatch
      loss_after = gn_last;
      // the K policies of the hypernetwork as it is now, evaluated
      std::vector<pgmorl_sim::EvalResult> evs(K);
      pool.parallelFor(K, [&](int k) {
        regenerate(k);
        evs[k] = learners[k]->evaluate();
      });
      std::vector<pgmorl::PolicyState> states;
      std::vector<std::vector<double>> objectives;
      for (int k = 0; k < K; ++k) {
        uint64_t steps = 0;
        for (uint32_t len : evs[k].episode_lengths) steps += len;
        res.env_steps += reps[k].env_steps + steps;
        res.eval_steps += steps;
        states.push_back(learners[k]->state());
        objectives.push_back(evs[k].mean_objectives);
      }
      record(it, prefs, states, objectives);
    } else {
      std::vector<pgmorl::PolicyState> improved(K);
      std::vector<IterationReport> reps(K);
      pool.parallelFor(K, [&](int k) {
        HyperNet::Cache cache;
        MopgLearner learner(cfg.learner, generate(prefs[k], cache), prefs[k], cfg.seed, sims[k].rollout,
                            sims[k].evaluate);
        reps[k] = learner.iterate(j);
        improved[k] = learner.state();
      });
      std::vector<std::vector<double>> objectives;
      for (int k = 0; k < K; ++k) {
        res.env_steps += reps[k].env_steps + reps[k].eval_steps;
        res.eval_steps += reps[k].eval_steps;
        objectives.push_back(reps[k].objectives);
      }
      record(it, prefs, improved, objectives);
      // fit H to the improved parameters
      std::vector<std::vector<float>> target;
      for (int k = 0; k < K; ++k) target.push_back(params_of(improved[k]));
      const auto l = fit_to(prefs, target, cfg.fit_steps, cfg.fit_lr, adam_m, adam_v, adam_step);
      loss_before = l.first;
      loss_after = l.second;
    }
    const double hv = pgmorl::hypervolume(archive.objectives());
    log << it << ',' << res.env_steps << ',' << archive.size() << ',' << hv << ',' << loss_before << ','
        << loss_after << '\n';
    if (it % 10 == 0 || it == res.iterations) {
      std::ostringstream o;
      o << "iteration " << it << "/" << res.iterations << ": " << res.env_steps << " env steps, archive "
        << archive.size() << ", HV " << hv << ", best";
      for (int i = 0; i < m; ++i) {
        double best = 0;
        for (const pgmorl::ArchiveEntry& e : archive.entries()) best = std::max(best, e.objectives[i]);
        o << ' ' << best;
      }
      o << (cfg.fit == "gradient" ? ", PPO gradient norm " : ", fit loss ")
        << loss_before << " -> " << loss_after << " ("
        << std::chrono::duration<double>(Clock::now() - t0).count() << " s)";
      say(o.str());
    }
  }

  // 3. the last hypernetwork over a preference grid (2 objectives) or draws
  if (cfg.final_prefs > 0) {
    std::vector<std::vector<double>> prefs;
    if (m == 2) {
      for (int i = 0; i < cfg.final_prefs; ++i) {
        const double w = cfg.final_prefs == 1 ? 0.5 : static_cast<double>(i) / (cfg.final_prefs - 1);
        prefs.push_back({w, 1.0 - w});
      }
    } else {
      prefs = drawPreferences(m, cfg.final_prefs, pref_rng);
    }
    std::vector<HyperPolicy> fin(prefs.size());
    std::vector<uint64_t> steps(prefs.size(), 0);
    pool.parallelFor(static_cast<int>(prefs.size()), [&](int i) {
      HyperNet::Cache cache;
      fin[i].state = generate(prefs[i], cache);
      const pgmorl_sim::EvalResult ev = pgmorl_sim::evaluate(fin[i].state, info.name, cfg.learner.eval_episodes, cfg.seed);
      fin[i].objectives = ev.mean_objectives;
      fin[i].preference = prefs[i];
      fin[i].iteration = res.iterations + 1;
      for (uint32_t len : ev.episode_lengths) steps[i] += len;
    });
    for (size_t i = 0; i < fin.size(); ++i) {
      res.env_steps += steps[i];
      res.eval_steps += steps[i];
      offer(std::move(fin[i]));
    }
    drop_dominated();
  }
  for (int64_t id : archive.ids()) res.front.push_back(kept[static_cast<size_t>(id)]);
  res.hypervolume = pgmorl::hypervolume(archive.objectives());
  res.sparsity = pgmorl::sparsity(archive.objectives());
  {
    std::ostringstream o;
    o << "done: " << res.front.size() << " front points, HV " << res.hypervolume << ", sparsity " << res.sparsity
      << ", " << res.env_steps << " env steps (" << res.eval_steps << " in evaluations)";
    say(o.str());
  }
  if (out_dir.empty()) return res;

  // 4. outputs
  const std::string pol_dir = out_dir + "/policies";
  fs::create_directories(pol_dir);
  pgmorl::writeFileAtomic(out_dir + "/log.csv", log.str());
  {
    std::ostringstream nf;
    nf.precision(9);
    for (float x : net.params()) nf << x << '\n';
    pgmorl::writeFileAtomic(out_dir + "/hyper.net", nf.str());
  }
  std::vector<pgmorl::ManifestEntry> rows;
  for (const HyperPolicy& p : res.front) {
    const std::string file = std::to_string(p.id) + ".policy";
    p.state.save(pol_dir + "/" + file);
    rows.push_back({static_cast<int64_t>(p.id), p.objectives, p.preference, static_cast<int64_t>(p.iteration), file});
  }
  std::ostringstream fr;
  pgmorl::writeFront(fr, archive.objectives());
  pgmorl::writeFileAtomic(out_dir + "/front.txt", fr.str());
  std::ostringstream su;
  su.precision(10);
  su << "algorithm hyper\nproblem " << info.name << "\nseed " << cfg.seed << "\nbudget_env_steps " << cfg.env_steps
     << "\nenv_steps " << res.env_steps << "\neval_steps " << res.eval_steps << "\nwarmup_iterations "
     << res.warmup_iterations << "\niterations " << res.iterations << "\narchive_size " << res.front.size()
     << "\nhypervolume " << res.hypervolume << "\nsparsity " << res.sparsity << "\nwall_seconds "
     << std::chrono::duration<double>(Clock::now() - t0).count() << '\n';
  pgmorl::writeFileAtomic(out_dir + "/run_summary.txt", su.str());
  // last: it marks a finished run
  pgmorl::writeFileAtomic(pol_dir + "/manifest.csv", pgmorl::formatManifest(info.objective_names, rows));
  return res;
}

}  // namespace pgmorl_learner
