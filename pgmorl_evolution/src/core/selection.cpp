// Candidate weights, prediction-guided greedy selection (implementation_facts §6) and the
// baselines' task rules (§9).
#include "pgmorl_evolution/selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "pgmorl/hypervolume.h"
#include "pgmorl_evolution/opt_graph.h"

namespace pgmorl_evolution {

namespace {

constexpr double kPi = 3.14159265358979323846;

double l2Distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d2 += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(d2);
}

bool nearAny(const std::vector<double>& w, const std::vector<std::vector<double>>& set,
             double tol) {
  return std::any_of(set.begin(), set.end(),
                     [&](const std::vector<double>& t) { return l2Distance(w, t) < tol; });
}

// Uniform integer in [0, n) from the 64-bit generator (deterministic across platforms).
uint64_t uniformIndex(std::mt19937_64& rng, uint64_t n) { return rng() % n; }

// Uniform double in [0, 1) with 53 random bits.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::vector<double>> candidateWeights2d(const std::vector<double>& w_c,
                                                    const std::vector<std::vector<double>>& tried,
                                                    int K) {
  if (w_c.size() != 2) {
    throw std::invalid_argument("candidateWeights2d: w_c has " + std::to_string(w_c.size()) +
                                " entries, need 2");
  }
  if (K < 2) throw std::invalid_argument("candidateWeights2d: K must be >= 2, got " + std::to_string(K));
  std::vector<std::vector<double>> tried_unit;
  for (const auto& t : tried) {
    if (t.size() != 2) throw std::invalid_argument("candidateWeights2d: a tried weight is not 2-D");
    tried_unit.push_back(l2Normalized(t));
  }
  const double theta_c = std::atan2(w_c[1], w_c[0]);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < K; ++i) {
    const double theta = theta_c - kPi / 4.0 + i * (kPi / 2.0) / (K - 1);
    const std::vector<double> u = {std::cos(theta), std::sin(theta)};
    if (u[0] < -1e-7 || u[1] < -1e-7) continue;
    if (nearAny(u, tried_unit, 1e-3)) continue;
    out.push_back(sumNormalized(u));
  }
  return out;
}

std::vector<std::vector<double>> candidateWeights3d(const std::vector<double>& w_c,
                                                    const std::vector<std::vector<double>>& tried,
                                                    int K, std::vector<std::vector<double>> grid,
                                                    std::mt19937_64& rng) {
  const std::size_t m = w_c.size();
  if (m < 3) throw std::invalid_argument("candidateWeights3d: w_c has " + std::to_string(m) + " entries, need >= 3");
  const std::vector<double> c = sumNormalized(w_c);
  std::vector<std::vector<double>> tried_sum;
  for (const auto& t : tried) {
    if (t.size() != m) throw std::invalid_argument("candidateWeights3d: a tried weight has the wrong size");
    tried_sum.push_back(sumNormalized(t));
  }
  for (const auto& g : grid) {
    if (g.size() != m) throw std::invalid_argument("candidateWeights3d: a grid weight has the wrong size");
  }
  std::vector<std::vector<double>> out;
  if (!nearAny(c, tried_sum, 1e-3)) out.push_back(c);
  for (std::size_t i = grid.size(); i > 1; --i) {  // Fisher-Yates, always performed
    std::swap(grid[i - 1], grid[uniformIndex(rng, i)]);
  }
  double cn = 0.0;
  for (double v : c) cn += v * v;
  cn = std::sqrt(cn);
  for (const auto& g : grid) {
    if (static_cast<int>(out.size()) >= K) break;
    const std::vector<double> w = sumNormalized(g);
    if (l2Distance(w, c) < 1e-3) continue;
    double dot = 0.0, wn = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      dot += w[k] * c[k];
      wn += w[k] * w[k];
    }
    const double angle = std::acos(std::clamp(dot / (std::sqrt(wn) * cn), -1.0, 1.0));
    if (angle >= kPi / 4.0) continue;
    if (nearAny(w, tried_sum, 1e-3)) continue;
    out.push_back(w);
  }
  return out;
}

double frontQuality(const pgmorl::Front& front, double alpha) {
  double hv = pgmorl::hypervolume(front);
  if (!front.empty() && front.front().size() >= 3) hv = std::round(hv * 1e4) / 1e4;
  return hv - alpha * pgmorl::sparsity(front);
}

std::vector<int> greedySelect(const pgmorl::Front& archive, const std::vector<Candidate>& candidates,
                              int n, double alpha, std::vector<double>* scores, int num_threads) {
  if (n < 0) throw std::invalid_argument("greedySelect: n must be >= 0, got " + std::to_string(n));
  std::size_t m = 0;
  if (!archive.empty()) m = archive.front().size();
  else if (!candidates.empty()) m = candidates.front().prediction.size();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].prediction.size() != m) {
      throw std::invalid_argument("greedySelect: candidate " + std::to_string(i) + " predicts " +
                                  std::to_string(candidates[i].prediction.size()) +
                                  " objectives, expected " + std::to_string(m));
    }
  }
  pgmorl::Front ep = archive;
  std::vector<char> used(candidates.size(), 0);
  std::vector<int> picks;
  if (scores) scores->clear();
  auto inserted = [&](const pgmorl::Front& front, const pgmorl::Objectives& p) {
    pgmorl::Front f = front;
    if (m >= 3) {
      pgmorl::virtualArchiveInsert(f, p, 1e-5);
    } else {
      pgmorl::archiveInsert(f, p);
    }
    return f;
  };
  if (num_threads <= 0) num_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  num_threads = std::max(1, std::min<int>(num_threads, static_cast<int>(candidates.size())));
  std::vector<double> score(candidates.size());
  for (int round = 0; round < n; ++round) {
    // score every unused candidate (in parallel chunks; each writes only its own entries)
    auto scoreRange = [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        score[i] = std::numeric_limits<double>::quiet_NaN();
        if (used[i]) continue;
        const auto& pred = candidates[i].prediction;
        if (!std::all_of(pred.begin(), pred.end(), [](double v) { return std::isfinite(v); })) {
          continue;  // a NaN/inf prediction has a NaN score: never picked
        }
        score[i] = frontQuality(inserted(ep, pred), alpha);
      }
    };
    if (num_threads == 1) {
      scoreRange(0, candidates.size());
    } else {
      std::vector<std::thread> pool;
      const std::size_t chunk = (candidates.size() + num_threads - 1) / num_threads;
      for (int t = 0; t < num_threads; ++t) {
        const std::size_t b = t * chunk, e = std::min(candidates.size(), b + chunk);
        if (b < e) pool.emplace_back(scoreRange, b, e);
      }
      for (auto& th : pool) th.join();
    }
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (std::isnan(score[i])) continue;
      if (best < 0 || score[i] > best_score) {  // ties: the first candidate wins
        best = static_cast<int>(i);
        best_score = score[i];
      }
    }
    if (best < 0) break;
    used[best] = 1;
    picks.push_back(best);
    if (scores) scores->push_back(best_score);
    ep = inserted(ep, candidates[best].prediction);
  }
  return picks;
}

std::vector<TaskChoice> selectRa(const std::vector<std::vector<double>>& grid) {
  std::vector<TaskChoice> out;
  for (std::size_t k = 0; k < grid.size(); ++k) out.push_back({static_cast<int>(k), grid[k]});
  return out;
}

std::vector<TaskChoice> selectPfa(const std::vector<std::vector<double>>& grid, double delta,
                                  int iterations_done, int update_iter, int warmup_iters,
                                  int total_iters) {
  for (const auto& g : grid) {
    if (g.size() != 2) throw std::invalid_argument("selectPfa: PFA is defined for 2 objectives only");
  }
  if (total_iters <= warmup_iters) {
    throw std::invalid_argument("selectPfa: total_iters (" + std::to_string(total_iters) +
                                ") must exceed warmup_iters (" + std::to_string(warmup_iters) + ")");
  }
  const double r = std::clamp(double(iterations_done + update_iter - warmup_iters) /
                                  double(total_iters - warmup_iters),
                              0.0, 1.0);
  std::vector<TaskChoice> out;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double w = std::clamp(grid[k][0] + r * delta, 0.0, 1.0);
    out.push_back({static_cast<int>(k), {w, 1.0 - w}});
  }
  return out;
}

std::vector<TaskChoice> selectMoead(const pgmorl::Front& population,
                                    const std::vector<std::vector<double>>& grid) {
  if (population.empty()) throw std::invalid_argument("selectMoead: empty population");
  std::vector<TaskChoice> out;
  for (const auto& w : grid) {
    int best = -1;
    double best_v = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < population.size(); ++i) {
      if (population[i].size() != w.size()) {
        throw std::invalid_argument("selectMoead: member " + std::to_string(i) + " has " +
                                    std::to_string(population[i].size()) +
                                    " objectives, the weight " + std::to_string(w.size()));
      }
      double v = 0.0;
      for (std::size_t k = 0; k < w.size(); ++k) v += w[k] * population[i][k];
      if (best < 0 || v > best_v) {
        best = static_cast<int>(i);
        best_v = v;
      }
    }
    out.push_back({best, w});
  }
  return out;
}

std::vector<TaskChoice> selectRandom(int population_size, int n, int m, double min_weight,
                                     double max_weight, std::mt19937_64& rng) {
  if (population_size < 1 || n < 0 || m < 1 || !(min_weight <= max_weight) || max_weight <= 0.0) {
    throw std::invalid_argument(
        "selectRandom: need population_size >= 1, n >= 0, m >= 1 and 0 < max_weight >= "
        "min_weight (got " + std::to_string(population_size) + ", " + std::to_string(n) + ", " +
        std::to_string(m) + ", [" + std::to_string(min_weight) + ", " + std::to_string(max_weight) + "])");
  }
  std::vector<TaskChoice> out;
  for (int t = 0; t < n; ++t) {
    TaskChoice c;
    c.member = static_cast<int>(uniformIndex(rng, static_cast<uint64_t>(population_size)));
    std::vector<double> w(m);
    double s = 0.0;
    do {
      s = 0.0;
      for (auto& v : w) {
        v = min_weight + (max_weight - min_weight) * uniform01(rng);
        s += v;
      }
    } while (s <= 0.0);
    for (auto& v : w) v /= s;
    c.weight = w;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace pgmorl_evolution
