// Checkpoint file and replay: a synthetic run (policies move a quarter of the way towards the
// point 10 w/|w| of a sphere octant per iteration) is checkpointed after stage k, loaded and
// replayed into a fresh Evolution, then continued; the final archive must equal the one of the
// uninterrupted run bit for bit (m = 2 and m = 3, whose selection uses the RNG). Also: file round
// trip of every field, corrupt / truncated / foreign files, identity mismatches, atomic write.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "pgmorl_evolution/checkpoint.h"

using namespace pgmorl_evolution;

namespace {

std::string tmpPath(const std::string& name) {
  return "/tmp/pgmorl_test_checkpoint_" + std::to_string(::getpid()) + "_" + name;
}

EvolutionConfig smallConfig(int m) {
  EvolutionConfig c;
  c.obj_dim = m;
  c.num_tasks = m == 2 ? 6 : 15;
  c.delta_weight = m == 2 ? 0.2 : 0.25;
  c.pbuffer_num = m == 2 ? 100 : 20;
  c.sparsity_alpha = m == 2 ? 1.0 : 1e6;
  c.seed = 11;
  c.schedule = makeSchedule(14 * 2048, 2048, 1, 4, 2);  // warm-up 4 + 5 generations of 2
  return c;
}

std::vector<Snapshot> train(std::map<int64_t, pgmorl::Objectives>& store, int64_t& next, const Task& t) {
  pgmorl::Objectives f = store.at(t.parent_policy);
  double n = 0;
  for (double w : t.weight) n += w * w;
  n = std::sqrt(n);
  std::vector<Snapshot> out;
  for (int i = 0; i < t.iterations; ++i) {
    for (std::size_t k = 0; k < f.size(); ++k) f[k] += 0.25 * (10.0 * t.weight[k] / n - f[k]);
    store[next] = f;
    out.push_back({ next++, f });
  }
  return out;
}

// Runs cfg to the end; if stop_after >= 0, checkpoints after that stage, reloads the file into a
// fresh Evolution and continues from there. Returns the final archive.
std::vector<pgmorl::ArchiveEntry> run(const EvolutionConfig& cfg, int stop_after, const std::string& path) {
  std::map<int64_t, pgmorl::Objectives> store;
  int64_t next = 0;
  Checkpoint ck;
  ck.identity = RunIdentity::of(cfg, "synthetic", 2048, 1, 1);
  for (int k = 0; k < cfg.num_tasks; ++k) {
    pgmorl::Objectives f(cfg.obj_dim, 0.5 + 0.1 * k);
    store[next] = f;
    ck.root_ids.push_back(next++);
    ck.root_objectives.push_back(f);
  }
  auto evo = std::make_unique<Evolution>(cfg);
  std::vector<Task> tasks = evo->start(ck.root_ids, ck.root_objectives);
  int stage = 0;
  while (!tasks.empty()) {
    std::vector<std::vector<Snapshot>> snaps;
    for (const Task& t : tasks) snaps.push_back(train(store, next, t));
    tasks = evo->finishStage(snaps);
    ck.stages.push_back(snaps);
    if (stage == stop_after) {
      ck.next_id = next;
      ck.captureVerification(*evo);
      saveCheckpoint(ck, path);
      const Checkpoint back = loadCheckpoint(path);
      evo = std::make_unique<Evolution>(cfg);  // the "restarted process"
      tasks = replayCheckpoint(back, *evo);
      EXPECT_EQ(back.next_id, next);
    }
    ++stage;
  }
  return evo->archive().entries();
}

pgmorl::PolicyState somePolicy(uint64_t seed) {
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(pgmorl::NetShape{ 3, 2, 2, 8 }, seed);
  p.adam_step = 17;
  p.learning_rate = 1.25e-4;
  p.adam_m[3] = 0.5f;
  p.obs_rms.count = 42.5;
  p.obj_rms.var[1] = 3.0;
  return p;
}

}  // namespace

TEST(Checkpoint, ResumedRunEqualsUninterruptedRunBitForBit) {
  for (int m : { 2, 3 }) {
    const EvolutionConfig cfg = smallConfig(m);
    const auto ref = run(cfg, -1, "");
    ASSERT_GT(ref.size(), 3u);
    for (int stop : { 0, 2, 5 }) {  // after warm-up, mid-run, after the last stage
      const std::string path = tmpPath("resume.ck");
      const auto res = run(cfg, stop, path);
      ASSERT_EQ(res.size(), ref.size()) << "m " << m << " stop " << stop;
      for (std::size_t i = 0; i < ref.size(); ++i) {
        EXPECT_EQ(res[i].id, ref[i].id);
        EXPECT_EQ(res[i].objectives, ref[i].objectives);  // exact double equality
      }
      std::remove(path.c_str());
    }
  }
}

TEST(Checkpoint, FileRoundTripKeepsEveryField) {
  Checkpoint c;
  c.identity = RunIdentity::of(smallConfig(2), "MO-Swimmer-v2", 128, 2, 3);
  c.root_ids = { 0, 1 };
  c.root_objectives = { { 1.0, 2.0 }, { 0.1, 1e-300 } };
  c.stages = { { { { 5, { 1.5, -2.0 } }, { 6, { 3.0, 4.0 } } }, {} } };
  c.policies.push_back({ 6, somePolicy(1), { 0.3, 0.7 }, 4 });
  c.policies.push_back({ 9, somePolicy(2), { 1.0, 0.0 }, 0 });
  c.next_id = 10;
  c.env_steps = 123456789012ULL;
  c.elapsed_seconds = 12.5;
  c.archive = { { 6, { 3.0, 4.0 } } };
  c.population = { { 6, 3, { 3.0, 4.0 } } };
  Task t;
  t.index = 0;
  t.parent_policy = 6;
  t.parent_node = 3;
  t.weight = { 0.25, 0.75 };
  t.iterations = 2;
  t.prediction = { 3.5, 4.5 };
  c.next_tasks = { t };
  c.graph_size = 8;
  const std::string path = tmpPath("roundtrip.ck");
  saveCheckpoint(c, path);
  struct stat st;
  EXPECT_NE(stat((path + ".tmp").c_str(), &st), 0) << "temp file left behind";
  const Checkpoint b = loadCheckpoint(path);
  EXPECT_EQ(b.identity.mismatch(c.identity), "");
  EXPECT_EQ(b.root_ids, c.root_ids);
  EXPECT_EQ(b.root_objectives, c.root_objectives);
  ASSERT_EQ(b.stages.size(), 1u);
  ASSERT_EQ(b.stages[0].size(), 2u);
  ASSERT_EQ(b.stages[0][0].size(), 2u);
  EXPECT_TRUE(b.stages[0][1].empty());
  EXPECT_EQ(b.stages[0][0][1].policy_id, 6);
  EXPECT_EQ(b.stages[0][0][0].objectives, c.stages[0][0][0].objectives);
  ASSERT_EQ(b.policies.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(b.policies[i].id, c.policies[i].id);
    EXPECT_TRUE(b.policies[i].state == c.policies[i].state);
    EXPECT_EQ(b.policies[i].weight, c.policies[i].weight);
    EXPECT_EQ(b.policies[i].generation, c.policies[i].generation);
  }
  EXPECT_EQ(b.next_id, 10);
  EXPECT_EQ(b.env_steps, 123456789012ULL);
  EXPECT_EQ(b.elapsed_seconds, 12.5);
  ASSERT_EQ(b.archive.size(), 1u);
  EXPECT_EQ(b.archive[0].first, 6);
  ASSERT_EQ(b.population.size(), 1u);
  EXPECT_EQ(b.population[0].node, 3);
  ASSERT_EQ(b.next_tasks.size(), 1u);
  EXPECT_EQ(b.next_tasks[0].weight, t.weight);
  EXPECT_EQ(b.next_tasks[0].prediction, t.prediction);
  EXPECT_EQ(b.next_tasks[0].parent_node, 3);
  EXPECT_EQ(b.graph_size, 8);

  // every single flipped byte is detected (magic, version, payload or checksum)
  std::ifstream in(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string bad_path = tmpPath("bad.ck");
  for (std::size_t pos = 0; pos < good.size(); pos += 7) {
    std::string bad = good;
    bad[pos] = static_cast<char>(bad[pos] ^ 0x5a);
    std::ofstream(bad_path, std::ios::binary) << bad;
    EXPECT_THROW(loadCheckpoint(bad_path), std::invalid_argument) << "flipped byte " << pos;
  }
  // truncated files of every length class
  for (std::size_t len : { std::size_t(0), std::size_t(5), std::size_t(20), good.size() / 2, good.size() - 1 }) {
    std::ofstream(bad_path, std::ios::binary) << good.substr(0, len);
    try {
      loadCheckpoint(bad_path);
      ADD_FAILURE() << "truncated to " << len << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad_path), std::string::npos) << e.what();
    }
  }
  std::ofstream(bad_path) << "policy_id,obj_a\n1,2\n";
  try {
    loadCheckpoint(bad_path);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not an evolution checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadCheckpoint(tmpPath("missing.ck")), std::runtime_error);
  std::remove(bad_path.c_str());
  std::remove(path.c_str());
}

TEST(Checkpoint, IdentityMismatchNamesTheField) {
  const RunIdentity a = RunIdentity::of(smallConfig(2), "MO-Swimmer-v2", 128, 2, 1);
  RunIdentity b = a;
  EXPECT_EQ(a.mismatch(b), "");
  b.seed = 4;
  EXPECT_EQ(a.mismatch(b), "seed: checkpoint 11, this run 4");
  b = a;
  b.problem = "MO-Hopper-v2";
  EXPECT_EQ(a.mismatch(b), "problem: checkpoint MO-Swimmer-v2, this run MO-Hopper-v2");
  b = a;
  b.algorithm = "ra";
  EXPECT_EQ(a.mismatch(b), "algorithm: checkpoint pgmorl, this run ra");
  b = a;
  b.num_envs = 4;
  EXPECT_EQ(a.mismatch(b), "num_envs: checkpoint 2, this run 4");
}

TEST(Checkpoint, ReplayDetectsAnInconsistentCheckpoint) {
  const EvolutionConfig cfg = smallConfig(2);
  const std::string path = tmpPath("inconsistent.ck");
  std::map<int64_t, pgmorl::Objectives> store;
  int64_t next = 0;
  Checkpoint ck;
  for (int k = 0; k < cfg.num_tasks; ++k) {
    store[next] = pgmorl::Objectives(2, 1.0 + k);
    ck.root_ids.push_back(next++);
    ck.root_objectives.push_back(store[next - 1]);
  }
  Evolution evo(cfg);
  auto tasks = evo.start(ck.root_ids, ck.root_objectives);
  std::vector<std::vector<Snapshot>> snaps;
  for (const Task& t : tasks) snaps.push_back(train(store, next, t));
  evo.finishStage(snaps);
  ck.stages.push_back(snaps);
  ck.captureVerification(evo);
  {
    Evolution fresh(cfg);
    EXPECT_NO_THROW(replayCheckpoint(ck, fresh));
  }
  Checkpoint bad = ck;
  bad.archive[0].second[0] += 1e-9;
  Evolution e1(cfg);
  try {
    replayCheckpoint(bad, e1);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("archive point 0 differs"), std::string::npos) << e.what();
  }
  bad = ck;
  bad.next_tasks[1].parent_policy = 999;
  Evolution e2(cfg);
  EXPECT_THROW(replayCheckpoint(bad, e2), std::invalid_argument);
  bad = ck;
  bad.graph_size += 1;
  Evolution e3(cfg);
  EXPECT_THROW(replayCheckpoint(bad, e3), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
