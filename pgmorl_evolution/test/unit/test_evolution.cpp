// The run state machine end to end on a synthetic learner whose policies move towards the
// point of a known concave front (a sphere octant of radius 10) that maximises w . F, for every
// algorithm, m = 2 and 3; plus the stage bookkeeping and bad reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "pgmorl/hypervolume.h"
#include "pgmorl/weights.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/selector.h"

using namespace pgmorl_evolution;

namespace {

// Synthetic learner: a policy is its objective vector; one iteration with weight w moves it a
// quarter of the way towards 10 w/|w|.
class FakeLearner {
 public:
  int64_t fresh(const pgmorl::Objectives& f) {
    store_[next_] = f;
    return next_++;
  }
  std::vector<Snapshot> train(const Task& t) {
    pgmorl::Objectives f = store_.at(t.parent_policy);
    double n = 0;
    for (double w : t.weight) n += w * w;
    n = std::sqrt(n);
    std::vector<Snapshot> out;
    for (int i = 0; i < t.iterations; ++i) {
      for (std::size_t k = 0; k < f.size(); ++k) f[k] += 0.25 * (10.0 * t.weight[k] / n - f[k]);
      const int64_t id = fresh(f);
      out.push_back({id, f});
    }
    return out;
  }
  const pgmorl::Objectives& objectives(int64_t id) const { return store_.at(id); }

 private:
  std::map<int64_t, pgmorl::Objectives> store_;
  int64_t next_ = 0;
};

EvolutionConfig smallConfig(int m, Algorithm a, double total_iters) {
  EvolutionConfig c;
  c.obj_dim = m;
  c.num_tasks = m == 2 ? 6 : 15;
  c.delta_weight = m == 2 ? 0.2 : 0.25;
  c.pbuffer_num = m == 2 ? 100 : 20;
  c.sparsity_alpha = m == 2 ? 1.0 : 1e6;
  c.algorithm = a;
  c.seed = 7;
  c.schedule = makeSchedule(total_iters * 2048, 2048, 1, 4, 2);
  return c;
}

struct RunSummary {
  double hv_after_warmup = 0, hv_final = 0;
  int stages = 0;
};

RunSummary runAll(const EvolutionConfig& cfg) {
  FakeLearner learner;
  Evolution evo(cfg);
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<int64_t> roots;
  pgmorl::Front root_f;
  for (int k = 0; k < cfg.num_tasks; ++k) {
    pgmorl::Objectives f(cfg.obj_dim);
    for (auto& v : f) v = u(gen);
    roots.push_back(learner.fresh(f));
    root_f.push_back(f);
  }
  std::vector<Task> tasks = evo.start(roots, root_f);
  EXPECT_EQ(static_cast<int>(tasks.size()), cfg.num_tasks);
  RunSummary s;
  while (!tasks.empty()) {
    std::vector<std::vector<Snapshot>> results;
    std::set<int64_t> last_ids;
    for (const Task& t : tasks) {
      results.push_back(learner.train(t));
      last_ids.insert(results.back().back().policy_id);
    }
    const int nodes_before = evo.graph().size();
    const int expected_offspring =
        static_cast<int>(tasks.size()) * static_cast<int>(offspringIterations(tasks[0].iterations, 2).size());
    tasks = evo.finishStage(results);
    ++s.stages;
    EXPECT_EQ(evo.graph().size() - nodes_before, expected_offspring);
    EXPECT_EQ(static_cast<int>(evo.lastOffspring().size()), expected_offspring);
    // archive: non-dominated, sorted by objective 1, ids are snapshots with those objectives
    const auto& entries = evo.archive().entries();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      EXPECT_EQ(learner.objectives(entries[i].id), entries[i].objectives);
      if (i) {
        EXPECT_LE(entries[i - 1].objectives[0], entries[i].objectives[0]);
      }
      for (std::size_t j = 0; j < entries.size(); ++j) {
        EXPECT_FALSE(pgmorl::dominates(entries[j].objectives, entries[i].objectives));
      }
    }
    // population members are graph nodes with the member's objectives
    for (const Member& m : evo.population()) {
      EXPECT_EQ(evo.graph().node(m.node).objectives, m.objectives);
      EXPECT_EQ(learner.objectives(m.policy_id), m.objectives);
    }
    const double hv = pgmorl::hypervolume(evo.archive().objectives());
    if (s.stages == 1) s.hv_after_warmup = hv;
    s.hv_final = hv;
    // next tasks: right length, weights on the simplex, known parents
    const int g = s.stages - 1;
    for (const Task& t : tasks) {
      EXPECT_EQ(t.iterations, cfg.schedule.generation_lengths[g]);
      double sum = 0;
      for (double w : t.weight) sum += w;
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_EQ(learner.objectives(t.parent_policy), evo.graph().node(t.parent_node).objectives);
      if (cfg.algorithm == Algorithm::kRa || cfg.algorithm == Algorithm::kPfa) {
        EXPECT_TRUE(last_ids.count(t.parent_policy)) << "RA/PFA continue each task's last policy";
      } else {
        bool in_pop = false;
        for (const Member& m : evo.population()) in_pop = in_pop || m.policy_id == t.parent_policy;
        EXPECT_TRUE(in_pop);
      }
      EXPECT_EQ(t.prediction.empty(), cfg.algorithm != Algorithm::kPgmorl);
    }
  }
  EXPECT_TRUE(evo.done());
  EXPECT_EQ(evo.iterationsDone(), cfg.schedule.total_iters);
  return s;
}

}  // namespace

TEST(Evolution, EveryAlgorithmRunsToTheBudgetAndImprovesTheFront) {
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kPfa, Algorithm::kMoead,
                      Algorithm::kRandom}) {
    const auto cfg = smallConfig(2, a, 12);  // warm-up 4, generations 2, 2, 2, 2
    ASSERT_EQ(cfg.schedule.numGenerations(), 4);
    const RunSummary s = runAll(cfg);
    EXPECT_EQ(s.stages, 5) << algorithmName(a);
    EXPECT_GT(s.hv_final, s.hv_after_warmup) << algorithmName(a);
    EXPECT_LT(s.hv_final, M_PI / 4 * 100.0) << algorithmName(a);  // inside the quarter disc
  }
}

TEST(Evolution, ThreeObjectivesAndATruncatedLastGeneration) {
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kMoead}) {
    const auto cfg = smallConfig(3, a, 9);  // warm-up 4, generations 2, 2, 1 (no offspring)
    ASSERT_EQ(cfg.schedule.generation_lengths, (std::vector<int>{2, 2, 1}));
    const RunSummary s = runAll(cfg);
    EXPECT_EQ(s.stages, 4);
    EXPECT_GT(s.hv_final, s.hv_after_warmup);
  }
  EXPECT_THROW(Evolution(smallConfig(3, Algorithm::kPfa, 9)), std::invalid_argument);
}

TEST(Evolution, WarmUpBookkeepingAndBadReports) {
  FakeLearner learner;
  Evolution evo(smallConfig(2, Algorithm::kPgmorl, 12));
  std::vector<int64_t> roots;
  pgmorl::Front rf;
  for (int k = 0; k < 6; ++k) {
    rf.push_back({1.0, 1.0});
    roots.push_back(learner.fresh(rf.back()));
  }
  EXPECT_THROW(evo.start({1, 2}, rf), std::invalid_argument);
  const auto tasks = evo.start(roots, rf);
  EXPECT_THROW(evo.start(roots, rf), std::invalid_argument);
  ASSERT_EQ(tasks.size(), 6u);
  EXPECT_EQ(tasks[3].weight, (std::vector<double>{0.6000000000000001, 0.3999999999999999}));
  EXPECT_EQ(tasks[0].iterations, 4);
  EXPECT_EQ(evo.graph().size(), 6);  // roots only
  EXPECT_EQ(evo.archive().size(), 0u);
  std::vector<std::vector<Snapshot>> res;
  for (const Task& t : tasks) res.push_back(learner.train(t));
  auto bad = res;
  bad[2].pop_back();
  EXPECT_THROW(evo.finishStage(bad), std::invalid_argument);
  bad = res;
  bad[0][1].objectives = {1.0};
  EXPECT_THROW(evo.finishStage(bad), std::invalid_argument);
  bad = res;
  bad.pop_back();
  EXPECT_THROW(evo.finishStage(bad), std::invalid_argument);
  EXPECT_EQ(evo.stage(), 0);  // unchanged by the rejected reports
  const auto next = evo.finishStage(res);
  EXPECT_EQ(evo.stage(), 1);
  EXPECT_EQ(evo.iterationsDone(), 4);
  EXPECT_EQ(evo.graph().size(), 6 + 12);  // 2 offspring per task (iterations 2 and 4)
  // offspring chain: the first offspring's parent is the root, the second's the first
  const GraphNode& second = evo.graph().node(evo.graph().size() - 1);
  EXPECT_EQ(evo.graph().node(second.parent).parent, 5);
  EXPECT_FALSE(next.empty());
  EXPECT_THROW(parseAlgorithm("nsga"), std::invalid_argument);
  EXPECT_EQ(parseAlgorithm("prediction-guided"), Algorithm::kPgmorl);
}

TEST(Evolution, MembersWithAFailedPredictionAreNotScored) {
  // Task 5 (weight (1,0)) ends the warm-up at F = (6, 1e-6): it enters the population (its own
  // angle bucket) but no node with children lies within tau = 1.6 of it in objective 2, so its
  // prediction fit fails (noted); the 6 tasks come from the other members. The reference's m = 2
  // relaxation would double tau until everything is a neighbour, so the cap is set to 4 doublings
  // here to reach the failed-fit path.
  EvolutionConfig cfg = smallConfig(2, Algorithm::kPgmorl, 12);
  cfg.prediction.max_doublings_two_objectives = 4;
  Evolution evo(cfg);
  std::vector<int64_t> roots = {0, 1, 2, 3, 4, 5};
  const pgmorl::Front rf(6, {1.0, 1.0});
  const auto tasks = evo.start(roots, rf);
  std::vector<std::vector<Snapshot>> res;
  int64_t id = 100;
  int64_t failed_policy = -1;
  for (const Task& t : tasks) {
    std::vector<Snapshot> s;
    for (int i = 1; i <= t.iterations; ++i) {
      pgmorl::Objectives f = {1.0 + t.weight[0] * i, 1.0 + t.weight[1] * i};
      if (t.index == 5) f = i <= 2 ? pgmorl::Objectives{5.0, 1e-3} : pgmorl::Objectives{6.0, 1e-6};
      s.push_back({id++, f});
    }
    if (t.index == 5) failed_policy = s.back().policy_id;
    res.push_back(s);
  }
  const auto next = evo.finishStage(res);
  bool member = false;
  for (const Member& m : evo.population()) member = member || m.policy_id == failed_policy;
  ASSERT_TRUE(member);
  bool noted = false;
  for (const auto& n : evo.notes()) noted = noted || n.find("only used to fill up") != std::string::npos;
  EXPECT_TRUE(noted);
  ASSERT_EQ(next.size(), 6u);
  for (const Task& t : next) EXPECT_NE(t.parent_policy, failed_policy);
}

TEST(Evolution, AFailedTaskIsSkippedAndTheRunGoesOn) {
  // Task 2 of every stage fails (no snapshots): the run still reaches its budget, nothing of the
  // failed task enters the graph or the archive, notes() names it; RA continues it from its parent.
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kMoead}) {
    FakeLearner learner;
    const auto cfg = smallConfig(2, a, 12);
    Evolution evo(cfg);
    std::vector<int64_t> roots;
    pgmorl::Front rf;
    for (int k = 0; k < cfg.num_tasks; ++k) {
      rf.push_back({1.0 + 0.1 * k, 1.5 - 0.1 * k});
      roots.push_back(learner.fresh(rf.back()));
    }
    auto tasks = evo.start(roots, rf);
    int stages = 0;
    while (!tasks.empty()) {
      std::vector<std::vector<Snapshot>> res;
      for (const Task& t : tasks) res.push_back(learner.train(t));
      const int64_t failed_parent = tasks.size() > 2 ? tasks[2].parent_policy : -1;
      std::set<int64_t> failed_ids;
      if (tasks.size() > 2) {
        for (const Snapshot& sn : res[2]) failed_ids.insert(sn.policy_id);
        res[2].clear();
      }
      const int nodes_before = evo.graph().size();
      const int per_task = static_cast<int>(offspringIterations(tasks[0].iterations, 2).size());
      const int ran = static_cast<int>(tasks.size()) - (tasks.size() > 2 ? 1 : 0);
      tasks = evo.finishStage(res);
      ++stages;
      EXPECT_EQ(evo.graph().size() - nodes_before, ran * per_task) << algorithmName(a);
      for (int64_t id : evo.archive().ids()) EXPECT_FALSE(failed_ids.count(id)) << algorithmName(a);
      if (failed_parent >= 0) {
        bool noted = false;
        for (const auto& n : evo.notes()) noted = noted || n.find("task 2 of stage") != std::string::npos;
        EXPECT_TRUE(noted) << algorithmName(a);
        if (a == Algorithm::kRa && !tasks.empty()) {
          EXPECT_EQ(tasks[2].parent_policy, failed_parent);
        }
      }
    }
    EXPECT_EQ(stages, 5) << algorithmName(a);
    EXPECT_EQ(evo.iterationsDone(), cfg.schedule.total_iters) << algorithmName(a);
    EXPECT_GT(evo.archive().size(), 0u);
  }
}

TEST(Evolution, PgmorlBeatsRandomWhereThePredictionTellsWhereToGo) {
  // The synthetic learner's policies converge to the point 10 w / |w| of a quarter circle. Its
  // improvements are exactly predictable, so PGMORL sends tasks to the gaps of the front, while
  // RANDOM draws weights and parents blindly. Over five seeds PGMORL must end with a denser front
  // (lower sparsity) and no less hypervolume, in every seed.
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    double hv[2], sp[2];
    for (int k = 0; k < 2; ++k) {
      EvolutionConfig cfg = smallConfig(2, k == 0 ? Algorithm::kPgmorl : Algorithm::kRandom, 24);
      cfg.seed = seed;
      FakeLearner learner;
      Evolution evo(cfg);
      std::mt19937_64 gen(seed);
      std::uniform_real_distribution<double> u(0.5, 1.5);
      std::vector<int64_t> roots;
      pgmorl::Front rf;
      for (int t = 0; t < cfg.num_tasks; ++t) {
        rf.push_back({u(gen), u(gen)});
        roots.push_back(learner.fresh(rf.back()));
      }
      auto tasks = evo.start(roots, rf);
      while (!tasks.empty()) {
        std::vector<std::vector<Snapshot>> res;
        for (const Task& t : tasks) res.push_back(learner.train(t));
        tasks = evo.finishStage(res);
      }
      hv[k] = pgmorl::hypervolume(evo.archive().objectives());
      sp[k] = pgmorl::sparsity(evo.archive().objectives());
    }
    std::printf("seed %lu: PGMORL HV %.4f S %.4f | RANDOM HV %.4f S %.4f\n", static_cast<unsigned long>(seed), hv[0],
                sp[0], hv[1], sp[1]);
    EXPECT_LT(sp[0], sp[1]) << "seed " << seed;
    EXPECT_GE(hv[0], hv[1] * (1 - 1e-3)) << "seed " << seed;
  }
}

TEST(Selector, EachAlgorithmAgainstItsRuleAndThePgmorlOracle) {
  for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kPfa, Algorithm::kMoead, Algorithm::kRandom}) {
    EXPECT_EQ(makeSelector(a)->algorithm(), a);
  }
  Evolution ra(smallConfig(2, Algorithm::kRa, 12));
  EXPECT_THROW(ra.setSelector(nullptr), std::invalid_argument);
  EXPECT_THROW(ra.setSelector(makeSelector(Algorithm::kMoead)), std::invalid_argument);
  EXPECT_THROW(ra.setSelector(makeReferencePgmorlSelector()), std::invalid_argument);

  for (int m : {2, 3}) {
    for (Algorithm a : {Algorithm::kPgmorl, Algorithm::kRa, Algorithm::kMoead}) {
      const EvolutionConfig cfg = smallConfig(m, a, 12);
      const auto grid = pgmorl::simplexWeightGrid(m, cfg.delta_weight, cfg.min_weight, cfg.max_weight);
      FakeLearner learner;
      Evolution evo(cfg);
      std::vector<int64_t> roots;
      pgmorl::Front rf;
      for (int k = 0; k < cfg.num_tasks; ++k) {
        rf.push_back(pgmorl::Objectives(m, 1.0 + 0.1 * k));
        roots.push_back(learner.fresh(rf.back()));
      }
      auto tasks = evo.start(roots, rf);
      int stages = 0;
      while (!tasks.empty()) {
        std::vector<std::vector<Snapshot>> res;
        for (const Task& t : tasks) res.push_back(learner.train(t));
        std::vector<Task> next;
        if (a == Algorithm::kPgmorl) {
          // the straightforward greedy step on a copy of the same state picks the same tasks
          Evolution oracle = evo;
          oracle.setSelector(makeReferencePgmorlSelector());
          const auto expected = oracle.finishStage(res);
          next = evo.finishStage(res);
          ASSERT_EQ(next.size(), expected.size());
          for (std::size_t i = 0; i < next.size(); ++i) {
            EXPECT_EQ(next[i].parent_policy, expected[i].parent_policy);
            EXPECT_EQ(next[i].weight, expected[i].weight);
            EXPECT_EQ(next[i].prediction, expected[i].prediction);
          }
          if (!next.empty()) {
            EXPECT_TRUE(oracle.lastGreedyStats().reference);
          }
        } else {
          next = evo.finishStage(res);
        }
        for (std::size_t k = 0; k < next.size(); ++k) {
          EXPECT_EQ(next[k].index, static_cast<int>(k));
          if (a == Algorithm::kRa) {  // task k continues task k's last policy with grid weight k
            EXPECT_EQ(next[k].parent_policy, res[k].back().policy_id);
            EXPECT_EQ(next[k].weight, grid[k]);
          }
          if (a == Algorithm::kMoead) {  // grid weight k goes to the member maximising w . F (first on ties)
            std::size_t best = 0;
            double best_v = -1e300;
            for (std::size_t i = 0; i < evo.population().size(); ++i) {
              double v = 0;
              for (int j = 0; j < m; ++j) v += grid[k][j] * evo.population()[i].objectives[j];
              if (v > best_v) {
                best_v = v;
                best = i;
              }
            }
            EXPECT_EQ(next[k].parent_policy, evo.population()[best].policy_id);
            EXPECT_EQ(next[k].weight, grid[k]);
          }
        }
        tasks = next;
        ++stages;
      }
      EXPECT_EQ(stages, 5) << algorithmName(a) << " m " << m;
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
