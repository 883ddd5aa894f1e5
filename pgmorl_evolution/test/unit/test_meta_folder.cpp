// META's ROS-free parts of meta_node (meta_run.h) on real files and the real learner: the run
// folder's protocol (what is refused, kept, removed and locked), the front report and the summary
// against hand computation, and runMeta dispatching through the generic learner pool to learners in
// this process (each running the real META task on MuJoCo) giving byte-identical outputs to the
// in-process dispatch, also when one of the learners fails every task and is set aside, and ending
// with the task's last failure when no learner can run it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../meta_test_support.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl/build_info.h"
#include "pgmorl_evolution/meta_run.h"
#include "pgmorl_evolution/provenance.h"
#include "pgmorl_learner/meta.h"
#include "pgmorl_sim/env.h"

using namespace pgmorl_evolution;
namespace fs = std::filesystem;

namespace {

std::string tmpDir(const std::string& name) {
  const std::string d = "/tmp/pgmorl_meta_folder_" + std::to_string(getpid()) + "/" + name;
  fs::remove_all(d);
  return d;
}

void writeFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

template <class E>
std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(MetaRunFolder, RefusesKeepsRemovesAndLocksAsDocumented) {
  // a new folder: made and locked by prepare, nothing replaced; a second run on it is refused
  const std::string fresh = tmpDir("fresh");
  {
    MetaRunFolder f(fresh, false, false);
    EXPECT_FALSE(fs::exists(fresh));  // nothing is made before prepare
    EXPECT_FALSE(f.prepare());
    EXPECT_TRUE(fs::is_directory(fresh));
    EXPECT_NE(errorOf<std::runtime_error>([&] { MetaRunFolder g(fresh, false, false); }).find(fresh),
              std::string::npos);
  }
  MetaRunFolder again(fresh, false, false);  // the lock went with the first
  // a finished run is neither replaced nor touched without overwrite
  const std::string done = tmpDir("done");
  writeFile(done + "/run_summary.txt", "algorithm meta\n");
  const std::string e = errorOf<std::invalid_argument>([&] { MetaRunFolder f(done, false, false); });
  EXPECT_NE(e.find("already holds a run"), std::string::npos) << e;
  EXPECT_NE(e.find("overwrite:=true"), std::string::npos) << e;
  EXPECT_EQ(readFile(done + "/run_summary.txt"), "algorithm meta\n");
  // nor is a folder with only a checkpoint or only a manifest
  const std::string ckpt = tmpDir("ckpt");
  writeFile(ckpt + "/meta_checkpoint/state.txt", "x");
  EXPECT_THROW(MetaRunFolder(ckpt, false, false), std::invalid_argument);
  const std::string man = tmpDir("manifest");
  writeFile(man + "/policies/manifest.csv", "x");
  EXPECT_THROW(MetaRunFolder(man, false, false), std::invalid_argument);
  // resume needs a checkpoint; resume and overwrite together are refused
  EXPECT_NE(errorOf<std::runtime_error>([&] {
              MetaRunFolder f(done, true, false);
            }).find("resume:=true but there is no checkpoint " + done + "/meta_checkpoint/state.txt"),
            std::string::npos);
  EXPECT_THROW(MetaRunFolder(done, true, true), std::invalid_argument);
  EXPECT_THROW(MetaRunFolder("", false, false), std::invalid_argument);
  // overwrite: the run's files go, anything else stays
  const std::string old = tmpDir("old");
  for (const char* f : {"meta_checkpoint/state.txt", "policies/manifest.csv", "run_summary.txt", "front.txt",
                        "adapted.csv", "meta_log.csv", "meta.policy", "notes.txt"}) {
    writeFile(old + "/" + f, "x");
  }
  {
    MetaRunFolder f(old, false, true);
    EXPECT_TRUE(f.hasRun());
    EXPECT_TRUE(f.prepare());
  }
  std::vector<std::string> left;
  for (const auto& d : fs::directory_iterator(old)) left.push_back(d.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{".lock", "notes.txt"}));
  // resume: the checkpoint stays, the summary of the interrupted run goes
  const std::string res = tmpDir("resume");
  writeFile(res + "/meta_checkpoint/state.txt", "x");
  writeFile(res + "/run_summary.txt", "x");
  {
    MetaRunFolder f(res, true, false);
    EXPECT_FALSE(f.prepare());
  }
  EXPECT_TRUE(fs::exists(res + "/meta_checkpoint/state.txt"));
  EXPECT_FALSE(fs::exists(res + "/run_summary.txt"));
}

TEST(MetaRunOutputs, FrontReportAndSummaryEqualHandComputation) {
  const pgmorl_sim::ProblemDescription& info = pgmorl_sim::describe("MO-Swimmer-v2");
  pgmorl_learner::MetaResult r;
  r.plan.meta_iterations = 2;
  r.plan.adapt_weights = 4;
  r.plan.meta_steps = 1200;
  r.plan.adapt_steps = 400;
  r.env_steps = 1600;
  const std::vector<std::vector<double>> objs = {{1, 4}, {2, 2}, {3, 3}, {4, 1}};
  for (int i = 0; i < 4; ++i) {
    pgmorl_learner::AdaptedPolicy a;
    a.id = i;
    a.weight = {0.1 + 0.2 * i, 0.9 - 0.2 * i};
    a.objectives = objs[static_cast<std::size_t>(i)];
    r.adapted.push_back(a);
  }
  const FrontReport rep = metaFrontReport(r, info, 2000);
  // (2, 2) is dominated by (3, 3); the others in the order of objective 1
  ASSERT_EQ(rep.points.size(), 3u);
  const std::vector<int64_t> ids = {0, 2, 3};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(rep.points[k].policy_id, ids[k]);
    EXPECT_EQ(rep.points[k].objectives, objs[static_cast<std::size_t>(ids[k])]);
    EXPECT_EQ(rep.points[k].weight, r.adapted[static_cast<std::size_t>(ids[k])].weight);
    EXPECT_EQ(rep.points[k].generation, 2u);
  }
  // HV from the origin: 1 x 4 + (3 - 1) x 3 + (4 - 3) x 1 = 11; sparsity: per objective the sorted
  // values 1, 3, 4 give 2^2 + 1^2 = 5, two objectives over n - 1 = 2 gaps: 5
  EXPECT_DOUBLE_EQ(rep.hypervolume, 11.0);
  EXPECT_DOUBLE_EQ(rep.sparsity, 5.0);
  EXPECT_EQ(rep.reference_point, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(rep.algorithm, "meta");
  EXPECT_EQ(rep.problem, "MO-Swimmer-v2");
  EXPECT_EQ(rep.total_env_steps, 1600u);
  EXPECT_EQ(rep.budget_env_steps, 2000u);
  EXPECT_EQ(rep.num_generations, 2u);
  const std::string text = metaSummaryText(rep, r.plan, {3, "quick", 12.5, 1});
  EXPECT_EQ(text,
            "problem MO-Swimmer-v2\nalgorithm meta\nseed 3\nprofile quick\nenv_steps 1600\nbudget_env_steps 2000\n"
            "meta_iterations 2\nmeta_env_steps 1200\nadapt_weights 4\nadapt_env_steps 400\nwall_seconds 12.5\n"
            "archive_size 3\nhypervolume 11\nsparsity 5\nfailed_tasks 0\nlost_learners 1\n");
  const std::string dir = tmpDir("summary");
  fs::create_directories(dir);
  writeMetaSummary(dir, text);
  EXPECT_EQ(readFile(dir + "/run_summary.txt"), text);
  EXPECT_FALSE(fs::exists(dir + "/run_summary.txt.tmp"));
  const std::string e = errorOf<std::runtime_error>([&] { writeMetaSummary(dir + "/missing", text); });
  EXPECT_NE(e.find(dir + "/missing/run_summary.txt.tmp"), std::string::npos) << e;
}

TEST(MetaRunConfig, BudgetOfTheRunConfigAndUnknownParameters) {
  RunConfig rc;
  rc.problem = "MO-Swimmer-v2";
  rc.evolution.num_tasks = 6;
  rc.learner.steps_per_env = 500;
  rc.learner.num_envs = 4;
  rc.evolution.schedule.total_iters = 20;
  rc.learner.eval_episodes = 2;
  const pgmorl_learner::MetaConfig m = metaConfigOf(rc);
  EXPECT_EQ(m.problem, "MO-Swimmer-v2");
  EXPECT_EQ(m.env_steps, 6u * 500u * 4u * 20u);
  EXPECT_EQ(m.eval_episodes, 2);
  EXPECT_EQ(m.meta_batch, pgmorl_learner::MetaConfig{}.meta_batch);  // META's own settings untouched
  EXPECT_EQ(metaConfigOf(rc, 3).env_steps, 3u * 500u * 4u * 20u);
  const std::set<std::string> known = {"a", "b"};
  EXPECT_EQ(unknownParam({"/n/a", "/n/b/x", "/other/c", "/nn/c"}, "/n", known), "");
  EXPECT_EQ(unknownParam({"/n/a", "/n/c/d"}, "/n", known), "/n/c (known: a, b)");
}

// What meta_node runs at default settings (metaConfigOf, then fitMetaToBudget with nothing fixed) for
// every shipped config: the paper profiles exactly as before the fit existed (the committed
// paper-budget META runs stay reproducible), the quick ones fitted to at least 10 meta-iterations.
// A META run folder records what made it, as the other algorithms' folders do: the code, build and
// machine (provenance.txt) and the config as loaded with every META setting of the run (config.yaml).
TEST(MetaRunProvenance, TheFolderRecordsTheCodeAndEverySettingOfTheRun) {
  const std::string path = std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml";
  const ConfigValue root = readYamlFile(path);
  pgmorl_learner::MetaConfig m = metaConfigOf(loadProblemConfig(path).run("quick"));
  m.seed = 7;
  m.rollout_steps = 100;
  m = pgmorl_learner::fitMetaToBudget(m, {}, nullptr);
  const std::string yaml = metaConfigYaml(root, m);
  // the config part is the file's tree, the meta part every setting of identity() with its type
  const ConfigValue back = parseYaml(yaml, "config.yaml");
  ConfigValue without = back;
  without.map.pop_back();
  EXPECT_EQ(flattenConfig(without), flattenConfig(root));
  const ConfigValue* meta = back.find("meta");
  ASSERT_NE(meta, nullptr);
  ASSERT_EQ(meta->type, ConfigValue::Type::kMap);
  EXPECT_EQ(meta->find("problem")->s, "MO-Swimmer-v2");
  EXPECT_EQ(meta->find("seed")->i, 7);
  EXPECT_EQ(meta->find("rollout_steps")->i, 100);
  EXPECT_EQ(meta->find("meta_batch")->i, m.meta_batch);
  EXPECT_EQ(meta->find("fast_batch")->i, m.fast_batch);
  EXPECT_EQ(static_cast<uint64_t>(meta->find("env_steps")->i), m.env_steps);
  EXPECT_DOUBLE_EQ(meta->find("fast_lr")->d, m.fast_lr);
  std::string rebuilt;
  for (const auto& kv : meta->map) {
    rebuilt += (rebuilt.empty() ? "" : " ") + kv.first + "=";
    std::ostringstream o;
    o.precision(17);
    if (kv.second.type == ConfigValue::Type::kDouble) o << kv.second.d; else if (kv.second.type == ConfigValue::Type::kInt) o << kv.second.i;
    else if (kv.second.type == ConfigValue::Type::kBool) o << kv.second.b; else o << kv.second.s;
    rebuilt += o.str();
  }
  EXPECT_EQ(rebuilt, m.identity());
  ConfigValue clash = root;
  clash.map.push_back({"meta", ConfigValue{}});
  EXPECT_NE(errorOf<std::invalid_argument>([&] { metaConfigYaml(clash, m); }).find("already has a 'meta' entry"),
            std::string::npos);

  // a new run writes both files; the same code resuming it leaves them as they are
  const std::string dir = tmpDir("provenance");
  fs::create_directories(dir);
  recordProvenance(dir, yaml, false);
  EXPECT_EQ(readFile(dir + "/config.yaml"), yaml);
  const auto prov = readProvenance(dir);
  ASSERT_TRUE(prov.count("code_version"));
  EXPECT_EQ(prov.at("code_version"), pgmorl::buildInfo().codeVersion());
  EXPECT_EQ(prov.at("commit"), pgmorl::buildInfo().commit);
  EXPECT_EQ(prov.count("resumed_by"), 0u);
  const std::string before = readFile(dir + "/provenance.txt");
  recordProvenance(dir, yaml, true);
  EXPECT_EQ(readFile(dir + "/provenance.txt"), before);
  // a resumed run of a folder made before folders recorded provenance gets both files
  const std::string old = tmpDir("provenance_old");
  fs::create_directories(old);
  recordProvenance(old, yaml, true);
  EXPECT_EQ(readFile(old + "/config.yaml"), yaml);
  EXPECT_EQ(readProvenance(old).at("code_version"), pgmorl::buildInfo().codeVersion());
}

TEST(MetaRunConfig, DefaultsOfThePaperProfilesAreUnchangedAndTheQuickOnesFit) {
  const char* problems[] = {"swimmer_v2",  "half_cheetah_v2", "hopper_v2",  "hopper_v3",
                            "walker2d_v2", "ant_v2",          "humanoid_v2"};
  for (const char* name : problems) {
    const ProblemConfig pc = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/" + name + ".yaml");
    const pgmorl_learner::MetaConfig paper = metaConfigOf(pc.run("paper"));
    std::string note = "stale";
    const pgmorl_learner::MetaConfig kept = pgmorl_learner::fitMetaToBudget(paper, {}, &note);
    EXPECT_EQ(kept.identity(), paper.identity()) << name;
    EXPECT_EQ(note, "") << name;
    EXPECT_EQ(kept.meta_batch, 40) << name;
    EXPECT_EQ(kept.fast_batch, 20) << name;
    const pgmorl_learner::MetaConfig quick = metaConfigOf(pc.run("quick"));
    const pgmorl_learner::MetaConfig fitted = pgmorl_learner::fitMetaToBudget(quick, {}, &note);
    EXPECT_GE(pgmorl_learner::planMeta(fitted).meta_iterations, pgmorl_learner::kMetaMinIterations) << name;
    EXPECT_FALSE(note.empty()) << name;  // no quick budget holds 10 meta-iterations of 40 x 20
  }
  // MO-Swimmer-v2 by hand. Paper: 6 tasks x 2048 x 4 steps x 244 iterations = 11993088; 40 tasks x 2
  // batches x 20 x 500 = 800000 per meta-iteration; floor(0.25 x 11993088 / 20000) = 149 preferences
  // (2980000 steps); (11993088 - 2980000) / 800000 = 11 meta-iterations (8800000), as the committed runs'
  // run_summary.txt says.
  const ProblemConfig sw = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml");
  const pgmorl_learner::MetaConfig paper = pgmorl_learner::fitMetaToBudget(metaConfigOf(sw.run("paper")), {});
  EXPECT_EQ(paper.env_steps, 11993088u);
  pgmorl_learner::MetaPlan p = pgmorl_learner::planMeta(paper);
  EXPECT_EQ(p.iteration_steps, 800000u);
  EXPECT_EQ(p.meta_iterations, 11);
  EXPECT_EQ(p.meta_steps, 8800000u);
  EXPECT_EQ(p.adapt_weights, 149);
  EXPECT_EQ(p.adapt_steps, 2980000u);
  // Quick: 6 x 512 x 4 x 60 = 737280; fitted to 10 tasks x 5 trajectories: 10 x 2 x 5 x 500 = 50000 per
  // meta-iteration, floor(0.25 x 737280 / 5000) = 36 preferences, (737280 - 180000) / 50000 = 11.
  const pgmorl_learner::MetaConfig quick = pgmorl_learner::fitMetaToBudget(metaConfigOf(sw.run("quick")), {});
  EXPECT_EQ(quick.env_steps, 737280u);
  EXPECT_EQ(quick.meta_batch, 10);
  EXPECT_EQ(quick.fast_batch, 5);
  p = pgmorl_learner::planMeta(quick);
  EXPECT_EQ(p.iteration_steps, 50000u);
  EXPECT_EQ(p.meta_iterations, 11);
  EXPECT_EQ(p.adapt_weights, 36);
  EXPECT_EQ(p.meta_steps + p.adapt_steps, 730000u);
}

namespace {

using pgmorl_learner::MetaTaskOutcome;
using pgmorl_learner::MetaTaskSpec;

// A learner in this process: runs the real META task (MuJoCo) when it is sent one, so poll finds
// it done; `refuse` makes it fail every task instead (a learner whose simulator is broken).
class InProcessMetaLearner : public MetaLearnerClient {
 public:
  InProcessMetaLearner(std::string name, bool refuse, std::vector<std::string>& ran)
      : name_(std::move(name)), refuse_(refuse), ran_(ran) {}
  std::string name() const override { return name_; }
  bool connected() override { return true; }
  void send(const MetaTaskSpec& spec) override {
    ran_.push_back(name_);
    poll_ = MetaTaskPoll{};
    if (refuse_) {
      poll_.state = TaskPollState::kFailed;
      poll_.message = name_ + ": the simulator is not reachable";
      return;
    }
    poll_.result = pgmorl_learner::runMetaTask(spec, pgmorl_learner::inProcessMetaBatch(spec.problem),
                                               pgmorl_learner::inProcessMetaEval(spec.problem));
    poll_.state = TaskPollState::kSucceeded;
    ++heard_;
  }
  MetaTaskPoll poll() override { return poll_; }
  uint64_t heard() override { return heard_; }
  void reset() override {}

 private:
  std::string name_;
  bool refuse_;
  std::vector<std::string>& ran_;
  MetaTaskPoll poll_;
  uint64_t heard_ = 0;
};


}  // namespace

TEST(MetaPoolDispatch, RunThroughThePoolEqualsTheInProcessRunAndEndsOnATaskNoLearnerCanRun) {
  const pgmorl_learner::MetaConfig cfg = pgmorl::test_support::tinyMetaConfig();
  const std::string ref = tmpDir("in_process"), pooled = tmpDir("pooled");
  pgmorl_learner::runMeta(cfg, ref, false);
  // learner "broken" fails every task and is set aside after three; "a" and "b" do the rest
  std::vector<std::string> ran;
  std::vector<std::unique_ptr<MetaLearnerClient>> clients;
  clients.push_back(std::make_unique<InProcessMetaLearner>("broken", true, ran));
  clients.push_back(std::make_unique<InProcessMetaLearner>("a", false, ran));
  clients.push_back(std::make_unique<InProcessMetaLearner>("b", false, ran));
  PoolSettings s;
  s.poll_interval = 0.0;
  MetaPool pool(std::move(clients), s);
  std::vector<PoolEvent> events;
  pool.onEvent([&](const PoolEvent& e) { events.push_back(e); });
  const pgmorl_learner::MetaResult r = pgmorl_learner::runMeta(cfg, pooled, false, nullptr, poolDispatch(pool));
  // (meta_log.csv holds wall times besides the numbers)
  pgmorl::test_support::expectSameMetaResults(pooled, ref);
  EXPECT_TRUE(pool.isSetAside("broken"));
  EXPECT_EQ(std::count(ran.begin(), ran.end(), "broken"), 3);
  int counted = 0;
  for (const PoolEvent& e : events) counted += e.kind == PoolEvent::Kind::kRetry && e.counted;
  EXPECT_EQ(counted, 1);  // the broken learner cost one task one attempt
  // 2 meta-iterations of 3 tasks and the adaptation of 4: 10 tasks, and the 3 that failed again
  EXPECT_EQ(ran.size(), 13u);
  EXPECT_EQ(r.adapted.size(), 4u);

  // only the broken learner, which is never set aside here: every task is dropped after
  // task_attempts counted failures, and the run ends naming the first task and its failure
  std::vector<std::unique_ptr<MetaLearnerClient>> one;
  one.push_back(std::make_unique<InProcessMetaLearner>("broken", true, ran));
  PoolSettings never = s;
  never.learner_failures = 100;
  MetaPool bad(std::move(one), never);
  const std::string e = errorOf<std::runtime_error>(
      [&] { pgmorl_learner::runMeta(cfg, tmpDir("bad"), false, nullptr, poolDispatch(bad)); });
  EXPECT_NE(e.find("META task 0 of dispatch 0 failed 3 times, last: broken: the simulator is not reachable"),
            std::string::npos)
      << e;
  fs::remove_all(tmpDir(""));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
