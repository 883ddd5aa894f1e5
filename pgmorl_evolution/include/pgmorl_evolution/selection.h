#pragma once
// Task selection of PGMORL and the baselines' rules. A task is
// (population member or previous task's policy, weight summing to 1). ROS-free; functions are
// thread-safe on distinct arguments.
#include <cstdint>
#include <random>
#include <vector>

#include "pgmorl/pareto.h"

namespace pgmorl_evolution {

// One chosen task: `member` indexes the caller's policy list (population order for PGMORL,
// MOEA/D, RANDOM; task order of the last generation for RA, PFA); weight sums to 1.
struct TaskChoice {
  int member = -1;
  std::vector<double> weight;
};

// m = 2 candidate weights around w_c (any positive scale): K unit vectors at angles
// atan2(w_c2, w_c1) - pi/4 + i (pi/2)/(K-1), i = 0..K-1; drops those with a component < -1e-7
// and those within 1e-3 (L2, unit vectors) of a weight in `tried` (the node's children, any
// scale). Returned sum-normalised, in angle order. Throws std::invalid_argument if K < 2 or
// w_c is not 2-D.
std::vector<std::vector<double>> candidateWeights2d(const std::vector<double>& w_c,
                                                    const std::vector<std::vector<double>>& tried,
                                                    int K = 7);

// m >= 3 candidate weights: w_c (sum-normalised) unless it duplicates a tried weight (L2 < 1e-3,
// both sum-normalised); then `grid` (e.g. the step-delta/2 simplex grid) shuffled once with
// `rng` (Fisher-Yates, always done) and taken in that order while fewer than K are collected,
// skipping weights equal to w_c (L2 < 1e-3), at an angle >= pi/4 from w_c, or duplicating a
// tried weight. Throws std::invalid_argument on dimension mismatches.
std::vector<std::vector<double>> candidateWeights3d(const std::vector<double>& w_c,
                                                    const std::vector<std::vector<double>>& tried,
                                                    int K, std::vector<std::vector<double>> grid,
                                                    std::mt19937_64& rng);

// Quality of a front for the greedy selection: HV(front) - alpha * S(front) with reference the
// origin; for m >= 3 the HV is rounded to 4 decimals first (the reference's 3-D path).
double frontQuality(const pgmorl::Front& front, double alpha);

// One candidate task of the greedy selection.
struct Candidate {
  int member = -1;                // population index of the policy
  std::vector<double> weight;     // sum 1
  pgmorl::Objectives prediction;  // predicted objectives of the offspring
};

// Counters of one greedySelect call (what its fast path did), for benchmarks and tests.
struct GreedyStats {
  int rounds = 0;           // picks made
  long scored = 0;          // candidate scores formed (as bounds or exactly)
  long contributions = 0;   // hypervolume contributions computed (cache misses)
  long exact = 0;           // scores computed by the reference formula (near ties, rare cases)
  bool reference = false;   // the whole call ran greedySelectReference (m not 2 or 3, extremes)
};

// Greedy selection of up to n candidates maximising frontQuality of the virtual archive EP'
// (starting as `archive`) with the candidate's prediction inserted (m = 2: non-dominated,
// non-negative union; m >= 3: pgmorl::virtualArchiveInsert with tolerance 1e-5); after each pick
// its prediction is inserted into EP'. Each candidate at most once; ties go to the first; NaN
// scores are never picked. Returns candidate indices in pick order (fewer than n if they run
// out); scores (optional) receives the winning score of each pick. Candidates are scored on
// num_threads threads (<= 0: all hardware threads); the result does not depend on it.
// Fast path (m = 2, 3): each candidate's score is bounded from its cached exclusive hypervolume
// contribution and the sparsity change on per-objective sorted arrays, with rigorous rounding
// error bounds around the reference's floating-point score; candidates whose bounds reach the
// best lower bound are rescored exactly as greedySelectReference does, so picks and scores are
// identical to it. stats (optional) receives the counters.
std::vector<int> greedySelect(const pgmorl::Front& archive, const std::vector<Candidate>& candidates,
                              int n, double alpha, std::vector<double>* scores = nullptr,
                              int num_threads = 1, GreedyStats* stats = nullptr);

// How many candidates' predictions would raise the hypervolume of `archive` (reference the
// origin) if inserted alone: every component > 0 and no archive point >= it in all objectives.
// When none does, every greedy score differs from the archive's own by its sparsity change only,
// and where no prediction changes the archive at all the picks are simply the first candidates,
// in population order. Throws std::invalid_argument on inconsistent lengths.
int countHypervolumeRaisingPredictions(const pgmorl::Front& archive, const std::vector<Candidate>& candidates);

// The straightforward greedy selection (same contract): every score inserts the prediction into
// a copy of EP' and recomputes frontQuality of the whole front. O(candidates x n x N log N).
std::vector<int> greedySelectReference(const pgmorl::Front& archive,
                                       const std::vector<Candidate>& candidates, int n, double alpha,
                                       std::vector<double>* scores = nullptr, int num_threads = 1);

// RA: task k continues the last policy of task k with the fixed grid weight k (k < grid size).
std::vector<TaskChoice> selectRa(const std::vector<std::vector<double>>& grid);

// PFA (m = 2 only): task k continues policy k with w_1 = clip(g_k + r delta, 0, 1), w_2 = 1 - w_1,
// g_k = grid[k][0], r = clip((iterations_done + update_iter - warmup_iters) /
// (total_iters - warmup_iters), 0, 1). Throws std::invalid_argument for m != 2.
std::vector<TaskChoice> selectPfa(const std::vector<std::vector<double>>& grid, double delta,
                                  int iterations_done, int update_iter, int warmup_iters,
                                  int total_iters);

// MOEA/D: for every grid weight, the population member maximising w . F (first on ties).
// Throws std::invalid_argument on an empty population or dimension mismatch.
std::vector<TaskChoice> selectMoead(const pgmorl::Front& population,
                                    const std::vector<std::vector<double>>& grid);

// RANDOM: n times a uniformly random member of a population of population_size and a weight
// uniform in [min_weight, max_weight]^m normalised to sum 1 (draws from rng). Throws
// std::invalid_argument on an empty population, n < 0, m < 1 or a bad weight range.
std::vector<TaskChoice> selectRandom(int population_size, int n, int m, double min_weight,
                                     double max_weight, std::mt19937_64& rng);

}  // namespace pgmorl_evolution
