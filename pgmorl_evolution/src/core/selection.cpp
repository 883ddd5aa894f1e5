// Candidate weights, prediction-guided greedy selection and the
// baselines' task rules.
#include "pgmorl_evolution/selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "pgmorl/hypervolume.h"
#include "pgmorl/pareto.h"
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

// Validates greedySelect's arguments; returns m (from the archive, else the first candidate).
std::size_t checkedGreedyDim(const pgmorl::Front& archive, const std::vector<Candidate>& candidates,
                             int n, const char* where) {
  if (n < 0) throw std::invalid_argument(std::string(where) + ": n must be >= 0, got " + std::to_string(n));
  std::size_t m = 0;
  if (!archive.empty()) m = archive.front().size();
  else if (!candidates.empty()) m = candidates.front().prediction.size();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].prediction.size() != m) {
      throw std::invalid_argument(std::string(where) + ": candidate " + std::to_string(i) + " predicts " +
                                  std::to_string(candidates[i].prediction.size()) +
                                  " objectives, expected " + std::to_string(m));
    }
  }
  return m;
}

// EP' with p inserted by the selection's rule for m objectives (a copy).
pgmorl::Front insertedCopy(const pgmorl::Front& front, const pgmorl::Objectives& p, std::size_t m) {
  pgmorl::Front f = front;
  if (m >= 3) {
    pgmorl::virtualArchiveInsert(f, p, 1e-5);
  } else {
    pgmorl::archiveInsert(f, p);
  }
  return f;
}

int threadCount(int requested, std::size_t items) {
  if (requested <= 0) requested = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(requested, static_cast<int>(std::max<std::size_t>(items, 1))));
}

// Runs body(begin, end, thread) over [0, items) in num_threads contiguous chunks.
template <class Body>
void parallelChunks(std::size_t items, int num_threads, const Body& body) {
  if (num_threads <= 1 || items < 2) {
    body(std::size_t{0}, items, 0);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t chunk = (items + num_threads - 1) / num_threads;
  for (int t = 0; t < num_threads; ++t) {
    const std::size_t b = t * chunk, e = std::min(items, b + chunk);
    if (b < e) pool.emplace_back(body, b, e, t);
  }
  for (auto& th : pool) th.join();
}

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
    // The filter admits directions a round-off below an axis (cos(pi/2) of a rotated angle can be
    // -6e-17); the task must carry a true preference weight, so those entries become exactly 0.
    const std::vector<double> clamped = {std::max(0.0, u[0]), std::max(0.0, u[1])};
    out.push_back(sumNormalized(clamped));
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
    // A grid's last entry is 1 minus the others and can land a round-off below zero (-2.2e-16 for
    // steps of 1/20); the filters above see the weight as the reference does, the task gets a true
    // preference weight.
    std::vector<double> clamped(m);
    for (std::size_t k = 0; k < m; ++k) clamped[k] = std::max(0.0, w[k]);
    out.push_back(sumNormalized(clamped));
  }
  return out;
}

double frontQuality(const pgmorl::Front& front, double alpha) {
  double hv = pgmorl::hypervolume(front);
  if (!front.empty() && front.front().size() >= 3) hv = std::round(hv * 1e4) / 1e4;
  return hv - alpha * pgmorl::sparsity(front);
}

std::vector<int> greedySelectReference(const pgmorl::Front& archive,
                                       const std::vector<Candidate>& candidates, int n, double alpha,
                                       std::vector<double>* scores, int num_threads) {
  const std::size_t m = checkedGreedyDim(archive, candidates, n, "greedySelectReference");
  pgmorl::Front ep = archive;
  std::vector<char> used(candidates.size(), 0);
  std::vector<int> picks;
  if (scores) scores->clear();
  auto inserted = [m](const pgmorl::Front& front, const pgmorl::Objectives& p) {
    return insertedCopy(front, p, m);
  };
  num_threads = threadCount(num_threads, candidates.size());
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

namespace {

constexpr double kUnit = 0x1.0p-53;  // unit roundoff of double

// EP' as the fast path scores against it: the front the reference inserts into (m = 3: EP';
// m = 2: its non-dominated, non-negative, sorted form, which archiveInsert returns for a point it
// rejects), flat, with per-objective sorted columns for the sparsity updates.
struct FastFront {
  std::size_t m = 0, n = 0;
  std::vector<double> flat;                  // n x m row-major
  std::vector<std::vector<double>> col;      // col[k]: objective k of the n points, ascending
  std::vector<std::vector<uint32_t>> rank;   // rank[k][i]: position of point i in col[k]
  double gap_sum = 0.0;                      // sum over k and i of (col[k][i+1] - col[k][i])^2
  double hv = 0.0;                           // pgmorl::hypervolume of the front
  double unchanged_score = 0.0;              // frontQuality of the front (exactly the reference's)

  void build(const pgmorl::Front& front, double alpha) {
    n = front.size();
    flat.resize(n * m);
    for (std::size_t i = 0; i < n; ++i) std::copy(front[i].begin(), front[i].end(), flat.begin() + i * m);
    col.assign(m, std::vector<double>(n));
    rank.assign(m, std::vector<uint32_t>(n));
    std::vector<uint32_t> order(n);
    gap_sum = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      std::iota(order.begin(), order.end(), 0u);
      std::sort(order.begin(), order.end(),
                [&](uint32_t a, uint32_t b) { return flat[a * m + k] < flat[b * m + k]; });
      for (std::size_t r = 0; r < n; ++r) {
        col[k][r] = flat[order[r] * m + k];
        rank[k][order[r]] = static_cast<uint32_t>(r);
      }
      for (std::size_t r = 0; r + 1 < n; ++r) gap_sum += (col[k][r + 1] - col[k][r]) * (col[k][r + 1] - col[k][r]);
    }
    hv = pgmorl::hypervolume(front);
    unchanged_score = frontQuality(front, alpha);
  }
};

// What inserting a prediction does to the front.
enum class Effect : uint8_t {
  kUnchanged,  // ignored or rejected, nothing removed: the front's own score
  kInserted,   // p enters, the points in `removed` (inside p's box) leave
  kOther,      // 3-D rejected but removing points: scored by the reference formula
};

// Per-candidate state kept across rounds.
struct CandidateCache {
  bool valid = false;     // contribution below is that of the current front's union
  double contribution = 0.0;
  double contribution_err = 0.0;
};

// Score of one candidate in one round: [lo, hi] contains the reference's score; exact when set.
struct ScoreBound {
  double lo = 0.0, hi = 0.0;
  bool valid = false;  // false: NaN score (never picked)
  bool exact = false;
  Effect effect = Effect::kUnchanged;
};

// Thread-local buffers of the scoring loop.
struct ScoreScratch {
  pgmorl::ContributionWorkspace ws;
  std::vector<uint32_t> removed;  // indices of removed points
  std::vector<uint32_t> pos;      // their ranks in one column, ascending
  long contributions = 0;
};

// Classifies inserting p (finite) into the front by the reference's rule.
Effect classify(const FastFront& f, const double* p, std::vector<uint32_t>& removed) {
  const std::size_t m = f.m;
  removed.clear();
  for (std::size_t k = 0; k < m; ++k) {
    if (p[k] < 0.0) return Effect::kUnchanged;
  }
  bool rejected = false;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double* q = &f.flat[i * m];
    if (m == 2) {
      // archiveInsert: p survives unless strictly dominated; it removes what it strictly dominates
      const bool q_ge = q[0] >= p[0] && q[1] >= p[1];
      const bool p_ge = p[0] >= q[0] && p[1] >= q[1];
      if (q_ge && !p_ge) return Effect::kUnchanged;
      if (p_ge && !q_ge) removed.push_back(static_cast<uint32_t>(i));
      continue;
    }
    // virtualArchiveInsert (tolerance 1e-5), the reference's exact comparisons
    bool all_ge = true, some_gt = false, p_weak = true;
    for (std::size_t k = 0; k < m; ++k) {
      all_ge = all_ge && q[k] >= p[k] - 1e-5;
      some_gt = some_gt || q[k] > p[k] + 1e-5;
      p_weak = p_weak && p[k] >= q[k];
    }
    rejected = rejected || (all_ge && some_gt);
    if (p_weak) removed.push_back(static_cast<uint32_t>(i));
  }
  if (!rejected) return Effect::kInserted;
  return removed.empty() ? Effect::kUnchanged : Effect::kOther;
}

// Sparsity of the front with `removed` taken out and p added, by updating the neighbouring gaps
// in each sorted column; err bounds |result - exact| + |reference's floating sparsity - exact|.
double updatedSparsity(const FastFront& f, const double* p, const std::vector<uint32_t>& removed,
                       std::vector<uint32_t>& pos, double& err) {
  const std::size_t n = f.n, m = f.m;
  const std::size_t n_new = n - removed.size() + 1;
  err = 0.0;
  if (n_new < 2) return 0.0;
  double delta = 0.0, magnitude = 0.0;
  std::size_t terms = 0;
  auto add = [&](double a, double b, double sign) {  // +- (b - a)^2
    const double d = (b - a) * (b - a);
    delta += sign * d;
    magnitude += d;
    ++terms;
  };
  for (std::size_t k = 0; k < m; ++k) {
    const std::vector<double>& c = f.col[k];
    pos.clear();
    for (uint32_t i : removed) pos.push_back(f.rank[k][i]);
    std::sort(pos.begin(), pos.end());
    // each run [a, b] of removed ranks: its gaps go, one gap bridges it
    for (std::size_t j = 0; j < pos.size();) {
      std::size_t e = j;
      while (e + 1 < pos.size() && pos[e + 1] == pos[e] + 1) ++e;
      const std::size_t a = pos[j], b = pos[e];
      for (std::size_t g = a > 0 ? a - 1 : 0; g <= b && g + 1 < n; ++g) add(c[g], c[g + 1], -1.0);
      if (a >= 1 && b + 1 < n) add(c[a - 1], c[b + 1], +1.0);
      j = e + 1;
    }
    // p's value splits the gap between its nearest remaining neighbours
    auto gone = [&](std::size_t r) { return std::binary_search(pos.begin(), pos.end(), static_cast<uint32_t>(r)); };
    const double v = p[k];
    const std::size_t ip = static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), v) - c.begin());
    std::ptrdiff_t left = static_cast<std::ptrdiff_t>(ip) - 1;
    while (left >= 0 && gone(static_cast<std::size_t>(left))) --left;
    std::size_t right = ip;
    while (right < n && gone(right)) ++right;
    if (left >= 0) add(c[left], v, +1.0);
    if (right < n) add(v, c[right], +1.0);
    if (left >= 0 && right < n) add(c[left], c[right], -1.0);
  }
  const double denom = static_cast<double>(n_new - 1);
  // recursive sums of squares: <= (terms in the sum + 3) u relative to the sum of magnitudes, on
  // both sides (ours: gap_sum + delta; the reference: m (n_new - 1) squares); 16x margin
  err = 16.0 * static_cast<double>(m * (n + 2) + terms + 20) * kUnit * (f.gap_sum + magnitude) / denom;
  return (f.gap_sum + delta) / denom;
}

// Bounds of the reference's score of candidate p given hypervolume hv_new +- hv_err and sparsity
// s +- s_err (the reference: round-to-4-decimals for m = 3, then HV - alpha S; every step is
// monotone in IEEE arithmetic, so the interval ends map to bounds).
void scoreBounds(std::size_t m, double alpha, double hv_new, double hv_err, double s, double s_err,
                 ScoreBound& out) {
  double h_lo = hv_new - hv_err, h_hi = hv_new + hv_err;
  if (m >= 3) {
    h_lo = std::round(h_lo * 1e4) / 1e4;
    h_hi = std::round(h_hi * 1e4) / 1e4;
  }
  const double a1 = alpha * (s - s_err), a2 = alpha * (s + s_err);
  out.lo = h_lo - std::max(a1, a2);
  out.hi = h_hi - std::min(a1, a2);
}

bool finiteVector(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// The fast path's error model assumes no overflow or underflow (|values| in [1e-50, 1e50] or 0).
bool moderate(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) {
    const double a = std::fabs(x);
    return a == 0.0 || (a >= 1e-50 && a <= 1e50);
  });
}

}  // namespace

std::vector<int> greedySelect(const pgmorl::Front& archive, const std::vector<Candidate>& candidates,
                              int n, double alpha, std::vector<double>* scores, int num_threads,
                              GreedyStats* stats) {
  const std::size_t m = checkedGreedyDim(archive, candidates, n, "greedySelect");
  if (stats) *stats = GreedyStats{};
  bool fast = (m == 2 || m == 3) && std::isfinite(alpha) && moderate({alpha});
  for (const auto& q : archive) fast = fast && q.size() == m && finiteVector(q) && moderate(q);
  for (const auto& c : candidates) fast = fast && (!finiteVector(c.prediction) || moderate(c.prediction));
  if (!fast) {
    if (stats) stats->reference = true;
    auto picks = greedySelectReference(archive, candidates, n, alpha, scores, num_threads);
    if (stats) stats->rounds = static_cast<int>(picks.size());
    return picks;
  }
  num_threads = threadCount(num_threads, candidates.size());
  pgmorl::Front ep = archive;  // evolves exactly as in the reference
  FastFront f;
  f.m = m;
  auto rebuild = [&]() {
    if (m == 2) {
      pgmorl::Front canonical = ep;
      pgmorl::archiveInsert(canonical, pgmorl::Objectives(m, -1.0));  // rejected point: EP' filtered
      f.build(canonical, alpha);
    } else {
      f.build(ep, alpha);
    }
  };
  rebuild();
  std::vector<char> used(candidates.size(), 0);
  std::vector<CandidateCache> cache(candidates.size());
  std::vector<ScoreBound> bound(candidates.size());
  std::vector<ScoreScratch> scratch(num_threads);
  std::vector<int> picks;
  if (scores) scores->clear();
  auto exactScore = [&](std::size_t i) {
    return frontQuality(insertedCopy(ep, candidates[i].prediction, m), alpha);
  };
  for (int round = 0; round < n; ++round) {
    parallelChunks(candidates.size(), num_threads, [&](std::size_t begin, std::size_t end, int t) {
      ScoreScratch& sc = scratch[t];
      for (std::size_t i = begin; i < end; ++i) {
        ScoreBound& b = bound[i];
        b = ScoreBound{};
        if (used[i] || !finiteVector(candidates[i].prediction)) continue;
        const double* p = candidates[i].prediction.data();
        b.valid = true;
        b.effect = classify(f, p, sc.removed);
        if (b.effect == Effect::kUnchanged) {
          b.lo = b.hi = f.unchanged_score;
          b.exact = true;
          continue;
        }
        if (b.effect == Effect::kOther) continue;  // scored exactly below
        double vol = 1.0;
        for (std::size_t k = 0; k < m; ++k) vol *= std::max(0.0, p[k]);
        CandidateCache& c = cache[i];
        if (!c.valid) {
          c.contribution = sc.ws.contribution(p, f.flat.data(), f.n, static_cast<int>(m));
          // the workspace's sweep: <= (3n + 12) u prod(p); 16x margin
          c.contribution_err = 16.0 * static_cast<double>(f.n + 20) * kUnit * vol;
          c.valid = true;
          ++sc.contributions;
        }
        // the reference's HV of the new front and our hv + contribution each carry sums of
        // non-negative terms: <= (3N + 9) u (hv + vol) apiece; 16x margin over both
        const double hv_new = f.hv + c.contribution;
        const double hv_err = c.contribution_err + 32.0 * static_cast<double>(f.n + 21) * kUnit * (f.hv + vol);
        double s_err = 0.0;
        const double s = updatedSparsity(f, p, sc.removed, sc.pos, s_err);
        scoreBounds(m, alpha, hv_new, hv_err, s, s_err, b);
      }
    });
    // kOther (rare): the reference formula
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (bound[i].valid && bound[i].effect == Effect::kOther) {
        bound[i].lo = bound[i].hi = exactScore(i);
        bound[i].exact = true;
        bound[i].valid = !std::isnan(bound[i].lo);
        if (stats) ++stats->exact;
      }
    }
    if (stats) stats->scored += std::count_if(bound.begin(), bound.end(), [](const ScoreBound& b) { return b.valid; });
    // every candidate whose upper bound reaches the best lower bound may be the reference's pick
    double best_lo = -std::numeric_limits<double>::infinity();
    bool any = false;
    for (const auto& b : bound) {
      if (b.valid && (!any || b.lo > best_lo)) best_lo = b.lo, any = true;
    }
    if (!any) break;
    std::vector<std::size_t> contenders;
    for (std::size_t i = 0; i < bound.size(); ++i) {
      if (bound[i].valid && bound[i].hi >= best_lo) contenders.push_back(i);
    }
    int best = -1;
    double best_score = 0.0;
    bool best_known = false;
    if (contenders.size() == 1) {
      best = static_cast<int>(contenders.front());
      best_known = bound[best].exact;
      best_score = bound[best].lo;
    } else {
      for (std::size_t i : contenders) {  // ascending: ties go to the first, as in the reference
        double sc = bound[i].lo;
        if (!bound[i].exact) {
          sc = exactScore(i);
          if (stats) ++stats->exact;
        }
        if (std::isnan(sc)) continue;
        if (best < 0 || sc > best_score) {
          best = static_cast<int>(i);
          best_score = sc;
        }
      }
      best_known = true;
      if (best < 0) break;
    }
    if (scores && !best_known) {
      best_score = exactScore(best);
      if (stats) ++stats->exact;
    }
    used[best] = 1;
    picks.push_back(best);
    if (scores) scores->push_back(best_score);
    const Effect effect = bound[best].effect;
    ep = insertedCopy(ep, candidates[best].prediction, m);
    if (effect == Effect::kUnchanged) continue;  // same front, same union: everything stays
    if (effect == Effect::kInserted) {
      // the union grows by box(p*): p's contribution changes only where box(min(p, p*)) is not
      // already covered by the old front (then min(p, p*) is weakly dominated by some point)
      const double* ps = candidates[best].prediction.data();
      parallelChunks(candidates.size(), num_threads, [&](std::size_t begin, std::size_t end, int) {
        double lim[3];
        for (std::size_t i = begin; i < end; ++i) {
          if (used[i] || !cache[i].valid) continue;
          const double* p = candidates[i].prediction.data();
          bool positive = true;
          for (std::size_t k = 0; k < m; ++k) {
            lim[k] = std::min(p[k], ps[k]);
            positive = positive && lim[k] > 0.0;
          }
          if (!positive) continue;
          bool covered = false;
          for (std::size_t j = 0; j < f.n && !covered; ++j) {
            covered = pgmorl::weaklyDominates(&f.flat[j * m], lim, static_cast<int>(m));
          }
          if (!covered) cache[i].valid = false;
        }
      });
    } else {
      for (auto& c : cache) c.valid = false;  // points removed: the union shrank
    }
    rebuild();
  }
  if (stats) {
    stats->rounds = static_cast<int>(picks.size());
    for (const auto& sc : scratch) stats->contributions += sc.contributions;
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

int countHypervolumeRaisingPredictions(const pgmorl::Front& archive, const std::vector<Candidate>& candidates) {
  int count = 0;
  for (const Candidate& c : candidates) {
    const auto& p = c.prediction;
    const int m = static_cast<int>(p.size());
    bool positive = m > 0;
    for (double v : p) positive = positive && v > 0.0;  // NaN fails too
    if (!positive) continue;
    bool covered = false;
    for (const auto& a : archive) {
      if (a.size() != p.size())
        throw std::invalid_argument("countHypervolumeRaisingPredictions: archive point of " + std::to_string(a.size()) +
                                    " objectives, prediction of " + std::to_string(p.size()));
      if (pgmorl::weaklyDominates(a.data(), p.data(), m)) {
        covered = true;
        break;
      }
    }
    if (!covered) ++count;
  }
  return count;
}

}  // namespace pgmorl_evolution
