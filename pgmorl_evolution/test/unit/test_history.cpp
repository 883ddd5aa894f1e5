// pgmorl_history: a short synthetic MO-Swimmer-v2-sized run (policies move a quarter of the way
// towards 10 w/|w| per iteration) is checkpointed; the tool must rebuild every stage's archive,
// population, graph size and chosen tasks exactly as the live Evolution had them, list one
// candidate per (member, candidate weight), and refuse bad input with exit status 2. With three
// objectives (MO-Hopper-v3's settings) the candidates it lists are the ones the run's selection drew
// from its random stream: the straightforward greedy selection over them, from the listed archive,
// must pick exactly the run's tasks. A run with several warm-up starts per weight is rebuilt the same way.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/test_support/run_command.h"
#include "pgmorl_evolution/checkpoint.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/selection.h"

using namespace pgmorl_evolution;

namespace {

std::vector<std::vector<double>> readCsv(const std::string& path, std::string* header = nullptr) {
  std::ifstream f(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  if (!std::getline(f, line)) return rows;
  if (header) *header = line;
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(cell.empty() ? NAN : std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

struct Seen {
  std::vector<pgmorl::ArchiveEntry> archive;
  std::vector<Member> population;
  int graph = 0;
  std::vector<Task> tasks;
  std::size_t candidates = 0;
};

// The synthetic run of `cfg` (two objectives): warmup_starts roots per grid weight, and policies that
// move a quarter of the way towards 10 w/|w| per iteration. Fills `ck` (identity, roots, stages, ids,
// verification) and returns what every stage left.
std::vector<Seen> synthesise(const EvolutionConfig& cfg, Checkpoint& ck) {
  std::map<int64_t, pgmorl::Objectives> store;
  int64_t next = 0;
  ck.identity = RunIdentity::of(cfg, "MO-Swimmer-v2", 2048, 4, 1);
  for (int k = 0; k < cfg.num_tasks * cfg.schedule.warmup_starts; ++k) {
    // a further start's root lies a little further out on the first objective
    pgmorl::Objectives f = {0.5 + 0.1 * (k % cfg.num_tasks) + 0.01 * (k / cfg.num_tasks), 0.9 - 0.1 * (k % cfg.num_tasks)};
    store[next] = f;
    ck.root_ids.push_back(next++);
    ck.root_objectives.push_back(f);
  }
  Evolution evo(cfg);
  std::vector<Task> tasks = evo.start(ck.root_ids, ck.root_objectives);
  std::vector<Seen> seen;
  while (!tasks.empty()) {
    std::vector<std::vector<Snapshot>> snaps;
    for (const Task& t : tasks) {
      pgmorl::Objectives f = store.at(t.parent_policy);
      const double n = std::hypot(t.weight[0], t.weight[1]);
      std::vector<Snapshot> out;
      for (int i = 0; i < t.iterations; ++i) {
        for (int k = 0; k < 2; ++k) f[k] += 0.25 * (10.0 * t.weight[k] / n - f[k]);
        store[next] = f;
        out.push_back({next++, f});
      }
      snaps.push_back(out);
    }
    tasks = evo.finishStage(snaps);
    ck.stages.push_back(snaps);
    Seen s{evo.archive().entries(), evo.population(), evo.graph().size(), tasks, 0};
    for (const Member& m : evo.population()) {
      std::vector<std::vector<double>> tried;
      for (int ch : evo.graph().node(m.node).children) tried.push_back(evo.graph().node(ch).weight);
      s.candidates += candidateWeights2d(evo.graph().node(m.node).weight, tried, cfg.num_weight_candidates).size();
    }
    seen.push_back(s);
  }
  ck.next_id = next;
  ck.captureVerification(evo);
  return seen;
}

}  // namespace

TEST(History, RebuildsEveryStageOfARun) {
  EvolutionConfig cfg = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml").evolution;
  cfg.algorithm = Algorithm::kPgmorl;
  cfg.seed = 3;
  cfg.schedule = makeSchedule(12 * 2048 * 4, 2048, 4, 4, 2);  // warm-up 4 + 4 generations of 2
  Checkpoint ck;
  const std::vector<Seen> seen = synthesise(cfg, ck);
  ASSERT_EQ(seen.size(), 5u);
  const std::string dir = "/tmp/pgmorl_test_history_" + std::to_string(::getpid());
  saveCheckpoint(ck, dir + ".bin");
  const std::string fit =
      cfg.prediction.fit == FitMethod::kReferenceTrf ? " --fit=reference_trf" : " --fit=multistart";
  const auto r = pgmorl::test_support::runCommand(std::string(PGMORL_HISTORY_BIN) + " " + dir + ".bin " + dir + fit);
  ASSERT_EQ(r.status, 0) << r.output;
  for (std::size_t s = 0; s < seen.size(); ++s) {
    const std::string d = dir + "/" + std::to_string(s);
    const auto arch = readCsv(d + "/archive.csv");
    ASSERT_EQ(arch.size(), seen[s].archive.size()) << "stage " << s;
    for (std::size_t i = 0; i < arch.size(); ++i) {
      EXPECT_EQ(static_cast<int64_t>(arch[i][0]), seen[s].archive[i].id);
      EXPECT_EQ(arch[i][1], seen[s].archive[i].objectives[0]);  // 17 digits: exact round trip
      EXPECT_EQ(arch[i][2], seen[s].archive[i].objectives[1]);
    }
    const auto pop = readCsv(d + "/population.csv");
    ASSERT_EQ(pop.size(), seen[s].population.size());
    for (std::size_t i = 0; i < pop.size(); ++i) {
      EXPECT_EQ(static_cast<int64_t>(pop[i][0]), seen[s].population[i].policy_id);
      EXPECT_EQ(static_cast<int>(pop[i][1]), seen[s].population[i].node);
    }
    EXPECT_EQ(static_cast<int>(readCsv(d + "/graph.csv").size()), seen[s].graph);
    const auto tk = readCsv(d + "/tasks.csv");
    ASSERT_EQ(tk.size(), seen[s].tasks.size());
    for (std::size_t i = 0; i < tk.size(); ++i) {
      EXPECT_EQ(static_cast<int64_t>(tk[i][1]), seen[s].tasks[i].parent_policy);
      EXPECT_EQ(tk[i][4], seen[s].tasks[i].weight[0]);
      EXPECT_EQ(tk[i][6], seen[s].tasks[i].prediction[0]);
    }
    if (!seen[s].tasks.empty()) {
      EXPECT_EQ(readCsv(d + "/candidates.csv").size(), seen[s].candidates) << "stage " << s;
    }
  }
  // stages.csv: one row per stage; its count of hypervolume-raising predictions is the one the
  // stage's own candidates.csv and archive.csv give (failed fits, status 2, do not compete)
  const auto st = readCsv(dir + "/stages.csv");
  ASSERT_EQ(st.size(), seen.size());
  int stalled = 0;
  for (std::size_t s = 0; s < seen.size(); ++s) {
    const std::string d = dir + "/" + std::to_string(s);
    EXPECT_EQ(st[s][0], static_cast<double>(s));
    EXPECT_EQ(st[s][1], static_cast<double>(seen[s].archive.size()));
    EXPECT_EQ(st[s][2], static_cast<double>(seen[s].population.size()));
    EXPECT_EQ(st[s][5], static_cast<double>(seen[s].tasks.size()));
    if (seen[s].tasks.empty()) {
      EXPECT_TRUE(std::isnan(st[s][4])) << "the last stage selects nothing";
      continue;
    }
    pgmorl::Front arch;
    for (const auto& r : readCsv(d + "/archive.csv")) arch.push_back({r[1], r[2]});
    std::vector<Candidate> cands;
    for (const auto& r : readCsv(d + "/candidates.csv"))
      if (r[2] != 2) cands.push_back({static_cast<int>(r[0]), {r[3], r[4]}, {r[5], r[6]}});
    EXPECT_EQ(st[s][4], static_cast<double>(countHypervolumeRaisingPredictions(arch, cands))) << "stage " << s;
    if (st[s][4] == 0) ++stalled;
  }
  EXPECT_EQ(r.output.find("no prediction would raise") != std::string::npos, stalled > 0) << r.output;
  // bad input: a missing checkpoint, a corrupt one; nothing is written for either
  EXPECT_EQ(pgmorl::test_support::runCommand(std::string(PGMORL_HISTORY_BIN) + " /nonexistent.bin " + dir + "_x").status,
            2);
  {
    std::ofstream f(dir + "_bad.bin");
    f << "not a checkpoint";
  }
  const auto bad = pgmorl::test_support::runCommand(std::string(PGMORL_HISTORY_BIN) + " " + dir + "_bad.bin " + dir + "_y");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("loadCheckpoint"), std::string::npos) << bad.output;
  EXPECT_NE(::access((dir + "_y").c_str(), F_OK), 0);
  pgmorl::test_support::runCommand("rm -rf " + dir + " " + dir + "_w " + dir + ".bin " + dir + "_bad.bin");
}

// A run whose warm-up has two starts per weight (pgmorl_plus/warmup_starts): the tool takes the starts
// from the checkpoint's roots (12 for 6 weights), rebuilds the schedule that leaves the generations the
// rest of the budget, and writes every stage as the run had it.
TEST(History, RebuildsARunWithSeveralWarmupStarts) {
  EvolutionConfig cfg = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml").evolution;
  cfg.algorithm = Algorithm::kPgmorlPlus;
  cfg.seed = 3;
  cfg.schedule = makeSchedule(12 * 2048 * 4, 2048, 4, 4, 2, 2);  // warm-up 2 x 4 + 2 generations of 2
  Checkpoint ck;
  const std::vector<Seen> seen = synthesise(cfg, ck);
  ASSERT_EQ(seen.size(), 3u);
  ASSERT_EQ(ck.root_ids.size(), 12u);
  ASSERT_EQ(ck.stages.front().size(), 12u);  // the warm-up ran 12 tasks, each generation 6
  EXPECT_EQ(seen.front().tasks.size(), 6u);
  const std::string dir = "/tmp/pgmorl_test_history_starts_" + std::to_string(::getpid());
  saveCheckpoint(ck, dir + ".bin");
  const std::string fit =
      cfg.prediction.fit == FitMethod::kReferenceTrf ? " --fit=reference_trf" : " --fit=multistart";
  const auto r = pgmorl::test_support::runCommand(std::string(PGMORL_HISTORY_BIN) + " " + dir + ".bin " + dir + fit);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 stages of MO-Swimmer-v2 / pgmorl_plus seed 3"), std::string::npos) << r.output;
  for (std::size_t s = 0; s < seen.size(); ++s) {
    const auto arch = readCsv(dir + "/" + std::to_string(s) + "/archive.csv");
    ASSERT_EQ(arch.size(), seen[s].archive.size()) << "stage " << s;
    for (std::size_t i = 0; i < arch.size(); ++i) EXPECT_EQ(static_cast<int64_t>(arch[i][0]), seen[s].archive[i].id);
    const auto tk = readCsv(dir + "/" + std::to_string(s) + "/tasks.csv");
    ASSERT_EQ(tk.size(), seen[s].tasks.size()) << "stage " << s;
    for (std::size_t i = 0; i < tk.size(); ++i) EXPECT_EQ(static_cast<int64_t>(tk[i][1]), seen[s].tasks[i].parent_policy);
  }
  std::filesystem::remove_all(dir);
  std::remove((dir + ".bin").c_str());
}

TEST(History, ThreeObjectiveCandidatesAreTheOnesTheRunChoseFrom) {
  EvolutionConfig cfg = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/hopper_v3.yaml").evolution;
  cfg.algorithm = Algorithm::kPgmorl;
  cfg.seed = 5;
  cfg.schedule = makeSchedule(6 * 512 * 4, 512, 4, 2, 2);  // warm-up 2 + 2 generations of 2
  const int m = 3;
  std::map<int64_t, pgmorl::Objectives> store;
  int64_t next = 0;
  Checkpoint ck;
  ck.identity = RunIdentity::of(cfg, "MO-Hopper-v3", 512, 4, 1);
  for (int k = 0; k < cfg.num_tasks; ++k) {
    pgmorl::Objectives f = {1.0 + 0.1 * k, 2.0 - 0.1 * k, 1.5 + 0.05 * k};
    store[next] = f;
    ck.root_ids.push_back(next++);
    ck.root_objectives.push_back(f);
  }
  Evolution evo(cfg);
  std::vector<Task> tasks = evo.start(ck.root_ids, ck.root_objectives);
  std::vector<std::vector<Task>> chosen;
  std::vector<std::vector<Member>> pops;
  while (!tasks.empty()) {
    std::vector<std::vector<Snapshot>> snaps;
    for (const Task& t : tasks) {
      pgmorl::Objectives f = store.at(t.parent_policy);
      const double n = std::sqrt(t.weight[0] * t.weight[0] + t.weight[1] * t.weight[1] + t.weight[2] * t.weight[2]);
      std::vector<Snapshot> out;
      for (int i = 0; i < t.iterations; ++i) {
        for (int k = 0; k < m; ++k) f[k] += 0.25 * (10.0 * t.weight[k] / n - f[k]);
        store[next] = f;
        out.push_back({next++, f});
      }
      snaps.push_back(out);
    }
    tasks = evo.finishStage(snaps);
    ck.stages.push_back(snaps);
    chosen.push_back(tasks);
    pops.push_back(evo.population());
  }
  ASSERT_EQ(chosen.size(), 3u);
  ck.next_id = next;
  ck.captureVerification(evo);
  const std::string dir = "/tmp/pgmorl_test_history3_" + std::to_string(::getpid());
  saveCheckpoint(ck, dir + ".bin");
  const auto r = pgmorl::test_support::runCommand(std::string(PGMORL_HISTORY_BIN) + " " + dir + ".bin " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  int stages_with_tasks = 0;
  for (std::size_t s = 0; s < chosen.size(); ++s) {
    const std::string d = dir + "/" + std::to_string(s);
    if (chosen[s].empty()) {
      EXPECT_NE(::access((d + "/candidates.csv").c_str(), F_OK), 0) << "stage " << s;
      continue;
    }
    ++stages_with_tasks;
    std::string header;
    const auto cand = readCsv(d + "/candidates.csv", &header);
    EXPECT_EQ(header, "member,node,status,w_1,w_2,w_3,p_1,p_2,p_3");
    ASSERT_FALSE(cand.empty()) << "stage " << s;
    pgmorl::Front archive;
    for (const auto& a : readCsv(d + "/archive.csv")) archive.push_back({a[1], a[2], a[3]});
    std::vector<Candidate> scored;
    std::map<int, int> per_member;
    for (const auto& c : cand) {
      const int member = static_cast<int>(c[0]);
      ASSERT_LT(static_cast<std::size_t>(member), pops[s].size());
      EXPECT_EQ(static_cast<int>(c[1]), pops[s][member].node);
      EXPECT_NEAR(c[3] + c[4] + c[5], 1.0, 1e-12);
      ++per_member[member];
      if (static_cast<int>(c[2]) != 2) scored.push_back({member, {c[3], c[4], c[5]}, {c[6], c[7], c[8]}});
    }
    for (const auto& [member, count] : per_member) EXPECT_LE(count, cfg.num_weight_candidates) << "member " << member;
    const auto picks = greedySelectReference(archive, scored, cfg.num_tasks, cfg.sparsity_alpha, nullptr, 1);
    ASSERT_EQ(picks.size(), chosen[s].size()) << "stage " << s;
    for (std::size_t i = 0; i < picks.size(); ++i) {
      const Candidate& c = scored[static_cast<std::size_t>(picks[i])];
      const Task& t = chosen[s][i];
      EXPECT_EQ(pops[s][c.member].node, t.parent_node) << "stage " << s << " task " << i;
      for (int k = 0; k < m; ++k) {
        EXPECT_EQ(c.weight[k], t.weight[k]) << "stage " << s << " task " << i;  // 17 digits: exact
        EXPECT_EQ(c.prediction[k], t.prediction[k]) << "stage " << s << " task " << i;
      }
    }
  }
  EXPECT_EQ(stages_with_tasks, 2);
  pgmorl::test_support::runCommand("rm -rf " + dir + " " + dir + ".bin");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
