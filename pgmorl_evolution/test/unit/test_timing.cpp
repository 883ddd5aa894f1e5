// timing.csv: rows written and read back unchanged, bad files refused by line, and the run summary
// checked against sums worked out by hand for a small two-stage, two-learner run.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "pgmorl_evolution/timing.h"

namespace pe = pgmorl_evolution;

namespace {
std::string tmpPath(const std::string& name) {
  const std::string p = ::testing::TempDir() + "/timing_" + name + ".csv";
  std::remove(p.c_str());
  return p;
}

pe::StageTiming::TaskRow row(int task, const std::string& learner, double sent, double returned, pe::TaskTiming t) {
  pe::StageTiming::TaskRow r;
  r.task = task;
  r.learner = learner;
  r.sent_at = sent;
  r.returned_at = returned;
  r.env_steps = 1000;
  r.t = t;
  return r;
}

// wall, setup, rollout, sim_rollout, physics, policy, update, eval, sim_eval, feedback, eval_steps
const pe::TaskTiming kA{9.0, 0.5, 6.0, 5.5, 5.0, 0.25, 1.5, 0.5, 0.4, 0.25, 100, 3};
const pe::TaskTiming kB{4.0, 0.0, 3.0, 3.0, 2.5, 0.5, 0.5, 0.25, 0.25, 0.25, 50, 1};

std::vector<pe::StageTiming> twoStages() {
  pe::StageTiming s0;
  s0.stage = 0;
  s0.start = 1.0;
  s0.seconds = 10.0;
  s0.selection = 0.5;
  s0.checkpoint = 0.25;
  s0.end = 1.0;
  s0.tasks = {row(0, "/l0", 0.0, 10.0, kA), row(1, "/l1", 0.0, 4.5, kB)};
  pe::StageTiming s1;
  s1.stage = 1;
  s1.start = 12.0;
  s1.seconds = 5.0;
  s1.selection = 0.125;
  s1.checkpoint = 0.125;
  s1.end = 0.5;
  // one task dropped (no learner): not counted as anyone's time
  s1.tasks = {row(0, "/l1", 0.0, 5.0, kB), row(1, "", -1.0, -1.0, pe::TaskTiming{})};
  return {s0, s1};
}
}  // namespace

TEST(Timing, RoundTripKeepsEveryField) {
  const std::string p = tmpPath("round");
  for (const auto& s : twoStages()) pe::appendStageTiming(p, s);
  const auto back = pe::readStageTimings(p);
  const auto want = twoStages();
  ASSERT_EQ(back.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(back[i].stage, want[i].stage);
    EXPECT_DOUBLE_EQ(back[i].start, want[i].start);
    EXPECT_DOUBLE_EQ(back[i].seconds, want[i].seconds);
    EXPECT_DOUBLE_EQ(back[i].selection, want[i].selection);
    EXPECT_DOUBLE_EQ(back[i].checkpoint, want[i].checkpoint);
    EXPECT_DOUBLE_EQ(back[i].end, want[i].end);
    ASSERT_EQ(back[i].tasks.size(), want[i].tasks.size());
    for (std::size_t t = 0; t < want[i].tasks.size(); ++t) {
      const auto& a = back[i].tasks[t];
      const auto& b = want[i].tasks[t];
      EXPECT_EQ(a.task, b.task);
      EXPECT_EQ(a.learner, b.learner);
      EXPECT_DOUBLE_EQ(a.sent_at, b.sent_at);
      EXPECT_DOUBLE_EQ(a.returned_at, b.returned_at);
      EXPECT_EQ(a.env_steps, b.env_steps);
      EXPECT_DOUBLE_EQ(a.t.wall, b.t.wall);
      EXPECT_DOUBLE_EQ(a.t.physics, b.t.physics);
      EXPECT_DOUBLE_EQ(a.t.sim_eval, b.t.sim_eval);
      EXPECT_DOUBLE_EQ(a.t.feedback, b.t.feedback);
      EXPECT_EQ(a.t.eval_steps, b.t.eval_steps);
      EXPECT_EQ(a.t.wide_rollouts, b.t.wide_rollouts);
    }
  }
  // the header is written once: a third append to the same file adds rows only
  pe::appendStageTiming(p, twoStages()[0]);
  EXPECT_EQ(pe::readStageTimings(p).size(), 3u);
}

TEST(Timing, SummaryMatchesHandSums) {
  const pe::TimingSummary m = pe::summarizeTiming(twoStages());
  EXPECT_EQ(m.stages, 2);
  EXPECT_EQ(m.tasks, 3);
  EXPECT_EQ(m.learners, 2);
  EXPECT_EQ(m.env_steps, 3000u);
  EXPECT_EQ(m.eval_steps, 200u);
  EXPECT_EQ(m.wide_rollouts, 5u);
  EXPECT_DOUBLE_EQ(m.run_seconds, 12.0 + 5.0 + 0.5 - 1.0);
  // task A once, task B twice
  EXPECT_DOUBLE_EQ(m.physics, 5.0 + 2 * 2.5);
  EXPECT_DOUBLE_EQ(m.policy, 0.25 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(m.sim_other, (5.5 - 5.0 - 0.25) + 2 * 0.0);
  EXPECT_DOUBLE_EQ(m.rollout_transport, 0.5 + 0.0);
  EXPECT_DOUBLE_EQ(m.update, 1.5 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(m.sim_eval, 0.4 + 2 * 0.25);
  EXPECT_NEAR(m.eval_transport, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(m.setup, 0.5);
  // wall minus its parts: A 9 - (0.5 + 6 + 1.5 + 0.5 + 0.25) = 0.25; B 4 - (3 + 0.5 + 0.25 + 0.25) = 0
  EXPECT_DOUBLE_EQ(m.learner_other, 0.25);
  // span minus wall: A 10 - 9 = 1; B 4.5 - 4 = 0.5, then 5 - 4 = 1
  EXPECT_DOUBLE_EQ(m.dispatch, 2.5);
  // stage 0: /l0 busy 10 of 10, /l1 4.5 of 10; stage 1: /l0 idle 5, /l1 busy 5
  EXPECT_DOUBLE_EQ(m.idle_in_stage, 5.5 + 5.0);
  EXPECT_DOUBLE_EQ(m.stage_end, 2 * 1.0 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(m.learner_seconds, 2 * 11.0 + 2 * 5.5);
  EXPECT_DOUBLE_EQ(m.selection, 0.625);
  EXPECT_DOUBLE_EQ(m.checkpoint, 0.375);
  // the parts add up to the learners' time
  const double parts = m.physics + m.policy + m.sim_other + m.rollout_transport + m.update + m.sim_eval +
                       m.eval_transport + m.feedback + m.setup + m.learner_other + m.dispatch + m.idle_in_stage +
                       m.stage_end;
  EXPECT_NEAR(parts, m.learner_seconds, 1e-9);
}

TEST(Timing, BadFilesAreRefusedByLine) {
  EXPECT_THROW(pe::readStageTimings(tmpPath("missing")), std::runtime_error);
  const std::string p = tmpPath("bad");
  pe::appendStageTiming(p, twoStages()[0]);
  {
    std::ofstream out(p, std::ios::app);
    out << "1,2,3\n";
  }
  try {
    pe::readStageTimings(p);
    FAIL() << "a short line was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 fields"), std::string::npos) << e.what();
  }
  const std::string q = tmpPath("nan");
  pe::appendStageTiming(q, twoStages()[0]);
  {
    std::ofstream out(q, std::ios::app);
    out << "1,x,3,0,0,0,0,/l0,0,1,5,1,0,0,0,0,0,0,0,0,0,0,0\n";
  }
  try {
    pe::readStageTimings(q);
    FAIL() << "a non-number was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
  const std::string h = tmpPath("header");
  {
    std::ofstream out(h);
    out << "not,a,timing,file\n";
  }
  EXPECT_THROW(pe::readStageTimings(h), std::runtime_error);
  // a learner name with a comma would shift every column after it
  pe::StageTiming s = twoStages()[0];
  s.tasks[0].learner = "/a,b";
  EXPECT_THROW(pe::appendStageTiming(tmpPath("comma"), s), std::runtime_error);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
