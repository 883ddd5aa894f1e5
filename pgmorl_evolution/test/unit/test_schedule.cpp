// Generation schedule of implementation_facts §4 for all seven problems (the facts' table).
#include <gtest/gtest.h>

#include <stdexcept>

#include "pgmorl_evolution/schedule.h"

using pgmorl_evolution::makeSchedule;
using pgmorl_evolution::problemSettings;

TEST(Schedule, TableOfTheFactsForAllSevenProblems) {
  struct Row {
    const char* name;
    int total, warmup, update, generations, last, n;
    double delta;
  };
  // §4 table: T_total, warm-up, update-iter, evolutionary generations (last length), n, delta
  const Row rows[] = {
      {"MO-HalfCheetah-v2", 610, 80, 20, 27, 10, 6, 0.2},
      {"MO-Walker2d-v2", 610, 80, 20, 27, 10, 6, 0.2},
      {"MO-Hopper-v2", 976, 200, 40, 20, 16, 6, 0.2},
      {"MO-Ant-v2", 976, 200, 40, 20, 16, 6, 0.2},
      {"MO-Swimmer-v2", 244, 40, 10, 21, 4, 6, 0.2},
      {"MO-Humanoid-v2", 1220, 200, 40, 26, 20, 6, 0.2},
      {"MO-Hopper-v3", 976, 200, 40, 20, 16, 15, 0.25},
  };
  EXPECT_EQ(problemSettings().size(), 7u);
  for (const Row& r : rows) {
    const auto& p = problemSettings(r.name);
    const auto s = makeSchedule(p);
    EXPECT_EQ(s.total_iters, r.total) << r.name;
    EXPECT_EQ(s.warmup_iters, r.warmup) << r.name;
    EXPECT_EQ(s.update_iter, r.update) << r.name;
    EXPECT_EQ(s.numGenerations(), r.generations) << r.name;
    ASSERT_FALSE(s.generation_lengths.empty());
    EXPECT_EQ(s.generation_lengths.back(), r.last) << r.name;
    for (int g = 0; g + 1 < s.numGenerations(); ++g) EXPECT_EQ(s.generation_lengths[g], r.update);
    EXPECT_EQ(s.stageEnds().back(), r.total) << r.name;
    EXPECT_EQ(p.num_tasks, r.n) << r.name;
    EXPECT_EQ(p.delta_weight, r.delta) << r.name;
  }
  // per-problem settings of §11.3
  EXPECT_EQ(problemSettings("MO-Hopper-v3").obj_dim, 3);
  EXPECT_EQ(problemSettings("MO-Hopper-v3").pbuffer_num, 20);
  EXPECT_EQ(problemSettings("MO-Hopper-v3").sparsity_alpha, 1e6);
  EXPECT_EQ(problemSettings("MO-Humanoid-v2").num_processes, 8);
  EXPECT_EQ(problemSettings("MO-Humanoid-v2").eval_num, 6);
  EXPECT_EQ(problemSettings("MO-Humanoid-v2").gamma, 0.99);
  EXPECT_EQ(problemSettings("MO-Swimmer-v2").seed_base, 2000);
  EXPECT_EQ(problemSettings("MO-Walker2d-v2").seed_base, 1000);
}

TEST(Schedule, StageEndsAreTheOutputFolders) {
  const auto s = makeSchedule(problemSettings("MO-HalfCheetah-v2"));
  const auto ends = s.stageEnds();
  ASSERT_EQ(ends.size(), 28u);
  EXPECT_EQ(ends[0], 80);
  EXPECT_EQ(ends[1], 100);
  EXPECT_EQ(ends[26], 600);
  EXPECT_EQ(ends[27], 610);
}

TEST(Schedule, OffspringIterations) {
  using pgmorl_evolution::offspringIterations;
  EXPECT_EQ(offspringIterations(80, 20), (std::vector<int>{20, 40, 60, 80}));
  EXPECT_EQ(offspringIterations(200, 40), (std::vector<int>{40, 80, 120, 160, 200}));
  EXPECT_EQ(offspringIterations(40, 10), (std::vector<int>{10, 20, 30, 40}));
  EXPECT_EQ(offspringIterations(40, 40), (std::vector<int>{40}));
  EXPECT_TRUE(offspringIterations(16, 40).empty());  // truncated last generation: none
  EXPECT_THROW(offspringIterations(16, 0), std::invalid_argument);
}

TEST(Schedule, SmallBudgetsAndBadInput) {
  // quick profile: 3 iterations of 2048 x 4 steps, warm-up 2, generations of 1
  const auto s = makeSchedule(3 * 2048 * 4, 2048, 4, 2, 1);
  EXPECT_EQ(s.total_iters, 3);
  EXPECT_EQ(s.generation_lengths, (std::vector<int>{1}));
  // warm-up longer than the budget: capped, no generations
  const auto t = makeSchedule(2048 * 4 * 5, 2048, 4, 10, 2);
  EXPECT_EQ(t.warmup_iters, 5);
  EXPECT_TRUE(t.generation_lengths.empty());
  EXPECT_THROW(makeSchedule(100, 2048, 4, 2, 1), std::invalid_argument);
  EXPECT_THROW(makeSchedule(1e6, 2048, 0, 2, 1), std::invalid_argument);
  EXPECT_THROW(makeSchedule(1e6, 2048, 4, 2, 0), std::invalid_argument);
  try {
    problemSettings("MO-Nope-v0");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'MO-Nope-v0'"), std::string::npos);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
