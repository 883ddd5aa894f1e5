// Generation schedules: the seven problems' paper budgets as config/*.yaml holds them, and makeSchedule itself.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/schedule.h"

using pgmorl_evolution::loadProblemConfig;
using pgmorl_evolution::makeSchedule;

namespace {
std::string config(const std::string& name) { return std::string(PGMORL_CONFIG_DIR) + "/" + name + ".yaml"; }
}  // namespace

// The paper profiles of config/*.yaml give the reference launchers' schedules (T_total, warm-up,
// update-iter, generations and the last one's length, n, delta), written here from the paper's
// Table 2 budgets by hand: T_total = floor(env_steps / (2048 * num_envs)).
TEST(Schedule, PaperProfilesOfTheConfigsGiveTheReferenceSchedules) {
  struct Row {
    const char* file;
    const char* name;
    int total, warmup, update, generations, last, n;
    double delta;
  };
  const Row rows[] = {
      {"half_cheetah_v2", "MO-HalfCheetah-v2", 610, 80, 20, 27, 10, 6, 0.2},
      {"walker2d_v2", "MO-Walker2d-v2", 610, 80, 20, 27, 10, 6, 0.2},
      {"hopper_v2", "MO-Hopper-v2", 976, 200, 40, 20, 16, 6, 0.2},
      {"ant_v2", "MO-Ant-v2", 976, 200, 40, 20, 16, 6, 0.2},
      {"swimmer_v2", "MO-Swimmer-v2", 244, 40, 10, 21, 4, 6, 0.2},
      {"humanoid_v2", "MO-Humanoid-v2", 1220, 200, 40, 26, 20, 6, 0.2},
      {"hopper_v3", "MO-Hopper-v3", 976, 200, 40, 20, 16, 15, 0.25},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.file);
    const auto c = loadProblemConfig(config(r.file));
    EXPECT_EQ(c.problem, r.name);
    const auto run = c.run("paper");
    const auto& s = run.evolution.schedule;
    EXPECT_EQ(s.total_iters, r.total);
    EXPECT_EQ(run.learner.total_iterations, r.total);
    EXPECT_EQ(s.warmup_iters, r.warmup);
    EXPECT_EQ(s.update_iter, r.update);
    EXPECT_EQ(s.numGenerations(), r.generations);
    ASSERT_FALSE(s.generation_lengths.empty());
    EXPECT_EQ(s.generation_lengths.back(), r.last);
    for (int g = 0; g + 1 < s.numGenerations(); ++g) EXPECT_EQ(s.generation_lengths[g], r.update);
    EXPECT_EQ(s.stageEnds().back(), r.total);
    EXPECT_EQ(run.evolution.num_tasks, r.n);
    EXPECT_EQ(run.evolution.delta_weight, r.delta);
    EXPECT_EQ(run.learner.steps_per_env, 2048);
  }
  // the problem-specific settings of the reference, now in the files
  const auto v3 = loadProblemConfig(config("hopper_v3")).run("paper");
  EXPECT_EQ(v3.evolution.obj_dim, 3);
  EXPECT_EQ(v3.evolution.pbuffer_num, 20);
  EXPECT_EQ(v3.evolution.sparsity_alpha, 1e6);
  const auto humanoid = loadProblemConfig(config("humanoid_v2")).run("paper");
  EXPECT_EQ(humanoid.learner.num_envs, 8);
  EXPECT_EQ(humanoid.learner.eval_episodes, 6);
  EXPECT_EQ(humanoid.learner.gamma, 0.99);
  for (const char* f : {"half_cheetah_v2", "walker2d_v2", "hopper_v2", "ant_v2", "swimmer_v2", "hopper_v3"}) {
    const auto r = loadProblemConfig(config(f)).run("paper");
    EXPECT_EQ(r.learner.num_envs, 4) << f;
    EXPECT_EQ(r.learner.eval_episodes, 1) << f;
    EXPECT_EQ(r.learner.gamma, 0.995) << f;
  }
}

TEST(Schedule, StageEndsAreTheOutputFolders) {
  const auto s = loadProblemConfig(config("half_cheetah_v2")).run("paper").evolution.schedule;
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
}

// Several warm-up starts: the warm-up's tasks take starts x m_w iterations of the per-task budget
// and the generations the rest; a task's lineage (root to the last stage) is m_w shorter per extra start.
TEST(Schedule, SeveralWarmupStartsTakeTheirStepsFromTheGenerations) {
  // MO-Swimmer-v2's paper budget: T_total 244, m_w 40, m_t 10
  const auto one = makeSchedule(2e6, 2048, 4, 40, 10);
  const auto two = makeSchedule(2e6, 2048, 4, 40, 10, 2);
  EXPECT_EQ(one.warmup_starts, 1);
  EXPECT_EQ(one.lineageIters(), 244);
  EXPECT_EQ(two.warmup_starts, 2);
  EXPECT_EQ(two.total_iters, 244);
  EXPECT_EQ(two.warmup_iters, 40);
  // 244 - 2 x 40 = 164 iterations of generations: 16 of 10 and one of 4
  ASSERT_EQ(two.numGenerations(), 17);
  EXPECT_EQ(two.generation_lengths.back(), 4);
  int sum = 0;
  for (int len : two.generation_lengths) sum += len;
  EXPECT_EQ(sum, 164);
  EXPECT_EQ(two.lineageIters(), 204);
  EXPECT_EQ(two.stageEnds().front(), 40);
  EXPECT_EQ(two.stageEnds().back(), 204);
  // the budget covered exactly: 2 x 40 + 164 = 244 iterations per task
  EXPECT_EQ(2 * two.warmup_iters + sum, two.total_iters);
  // a warm-up that fills the budget leaves no generation; one beyond it is refused
  EXPECT_TRUE(makeSchedule(2048 * 4 * 80, 2048, 4, 40, 10, 2).generation_lengths.empty());
  try {
    makeSchedule(2048 * 4 * 79, 2048, 4, 40, 10, 2);
    ADD_FAILURE() << "a warm-up of 80 iterations in a budget of 79 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 starts x 40 iterations"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeSchedule(1e6, 2048, 4, 2, 1, 0), std::invalid_argument);
}

// Gap filling: its iterations come off the end of the generations (the budget, T_total, is the same);
// the learning rate's T_total stays that of the run without gap filling, so that the generations left
// are that run's own.
TEST(Schedule, GapFillingTakesItsIterationsFromTheEndOfTheGenerations) {
  // MO-Swimmer-v2's paper budget: T_total 244, m_w 40, m_t 10; PGMORL: 20 generations of 10 and one of 4
  const auto plain = makeSchedule(2e6, 2048, 4, 40, 10);
  ASSERT_EQ(plain.numGenerations(), 21);
  EXPECT_EQ(plain.gap_fill_iters, 0);
  const auto four = makeSchedule(2e6, 2048, 4, 40, 10, 1, 4);
  EXPECT_EQ(four.total_iters, 244);
  EXPECT_EQ(four.gap_fill_iters, 4);
  EXPECT_EQ(four.generation_lengths, std::vector<int>(20, 10));  // the short last generation is gone
  EXPECT_EQ(four.stageEnds().back(), 240);
  EXPECT_EQ(four.lineageIters(), 244);
  const auto nine = makeSchedule(2e6, 2048, 4, 40, 10, 1, 9);  // 195 iterations: 19 of 10 and one of 5
  ASSERT_EQ(nine.numGenerations(), 20);
  EXPECT_EQ(nine.generation_lengths.back(), 5);
  EXPECT_EQ(nine.stageEnds().back(), 235);
  EXPECT_EQ(nine.lineageIters(), 244);
  // with two warm-up starts: 244 - 80 - 4 = 160 iterations of generations
  const auto both = makeSchedule(2e6, 2048, 4, 40, 10, 2, 4);
  EXPECT_EQ(both.generation_lengths, std::vector<int>(16, 10));
  EXPECT_EQ(both.stageEnds().back(), 200);
  EXPECT_EQ(both.lineageIters(), 204);  // as with two starts alone
  // everything after the warm-up: no generations; one iteration more does not fit, nor does a negative count
  const auto all = makeSchedule(2e6, 2048, 4, 40, 10, 1, 204);
  EXPECT_TRUE(all.generation_lengths.empty());
  EXPECT_EQ(all.stageEnds().back(), 40);
  EXPECT_EQ(all.lineageIters(), 244);
  try {
    makeSchedule(2e6, 2048, 4, 40, 10, 1, 205);
    ADD_FAILURE() << "205 iterations of gap filling fit";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("205 iterations of gap filling"), std::string::npos) << what;
    EXPECT_NE(what.find("244 iterations per task"), std::string::npos) << what;
  }
  EXPECT_THROW(makeSchedule(2e6, 2048, 4, 40, 10, 1, -1), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
