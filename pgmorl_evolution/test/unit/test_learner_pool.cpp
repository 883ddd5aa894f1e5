// LearnerPool without a roscore: the warm-up tasks of a tiny MO-Swimmer-v2 run, trained by learners
// in this process, each running the real MOPG learner (real MuJoCo) on its own thread as learner_node
// does for a goal, one feedback per iteration. Faults are real: a learner thread that stops
// mid-task and becomes unreachable (a killed learner), one that hangs without feedback, a task the
// learner refuses (a weight of the wrong length) and a learner of another problem. Checked against
// the same tasks trained one after another: results are bit-identical per task whichever learner ran
// them and in whatever order they finished; failed tasks are retried and dropped after
// task_attempts; a lost learner's task goes back to the front of the queue; learners join an empty
// pool mid-stage and take queued tasks, and one that leaves mid-task gives its task back.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "pgmorl_evolution/learner_pool.h"
#include "pgmorl_evolution/run.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

using namespace pgmorl_evolution;

namespace {

const char* kProblem = "MO-Swimmer-v2";
constexpr int kSteps = 64, kEnvs = 2;

RunSettings tinySettings() {
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  RunSettings s;
  s.problem = kProblem;
  s.evo = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml").evolution;
  s.evo.algorithm = Algorithm::kPgmorl;
  s.evo.seed = 3;
  s.evo.schedule = makeSchedule(6.0 * kSteps * kEnvs, kSteps, kEnvs, 2, 2);  // warm-up of 2 iterations
  s.shape = pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64};
  s.steps_per_env = kSteps;
  s.num_envs = kEnvs;
  s.objective_names = info.objective_names;
  return s;
}

using Parents = std::map<int64_t, pgmorl::PolicyState>;

// Trains `t` as learner_node does (a learner configured for `problem`); before iteration i,
// at_iteration(i) may stop the work (returns false: no result). Throws what MopgLearner throws.
std::optional<TaskResult> trainTask(const Parents& parents, const Task& t, const std::string& problem,
                                    const std::function<bool(int)>& at_iteration) {
  (void)pgmorl_sim::problemInfo(problem);  // an unknown problem name throws here, before any setup
  pgmorl_learner::MopgConfig cfg;
  cfg.total_iterations = 6;
  cfg.steps_per_env = kSteps;
  cfg.num_envs = kEnvs;
  const uint64_t env_seed = 3000 + static_cast<uint64_t>(t.index);
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(problem, kEnvs, env_seed);
  pgmorl_learner::MopgLearner learner(cfg, parents.at(t.parent_policy), t.weight, env_seed, sim.rollout,
                                      sim.evaluate);
  TaskResult r;
  for (int i = 0; i < t.iterations; ++i) {
    if (at_iteration && !at_iteration(i)) return std::nullopt;
    const auto rep = learner.iterate(static_cast<uint32_t>(i));
    r.objectives.push_back(rep.objectives);
    r.states.push_back(learner.state());
    r.env_steps += rep.env_steps;
  }
  return r;
}

// What the pool did, as the learners saw it (pool thread only).
struct Log {
  std::vector<std::pair<std::string, int>> sends;  // (learner, task) in send order
  std::vector<int> completed;                      // tasks in the order their success was reported
};

// A learner in this process. Its work runs on a thread; connected() is false once it "crashed".
class InProcessLearner : public LearnerClient {
 public:
  struct Behaviour {
    std::string problem = kProblem;  // configured problem (another one refuses every task)
    int crash_at = -1;               // first task: the learner dies before this iteration (unreachable)
    bool restarts = false;           // reachable again after reset() (a respawned learner)
    int stall_at = -1;               // first task: hangs before this iteration, reachable, until reset()
    std::size_t hold_until = 0;      // reports its results only once this many tasks completed elsewhere
    double delay = 0.0;              // sleeps this long before a task and each iteration (a slower machine) [s]
  };

  InProcessLearner(std::string name, const Parents& parents, Log& log, Behaviour b)
      : name_(std::move(name)), parents_(parents), log_(log), b_(std::move(b)) {}
  ~InProcessLearner() override { stop(); }

  std::string name() const override { return name_; }
  bool connected() override { return alive_.load(); }
  uint64_t heard() override { return heard_.load(); }

  void send(const Task& task) override {
    stop();
    log_.sends.emplace_back(name_, task.index);
    job_ = std::make_shared<Job>();
    job_->task = task.index;
    const bool first = !used_;
    used_ = true;
    auto job = job_;
    worker_ = std::thread([this, job, task, first] {
      std::optional<TaskResult> r;
      std::string error;
      try {
        if (b_.delay > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(b_.delay));
        r = trainTask(parents_, task, b_.problem, [&](int i) {
          if (first && i == b_.crash_at) {
            alive_ = false;  // the process is gone: no result, no more feedback
            return false;
          }
          if (first && i == b_.stall_at) {
            std::unique_lock<std::mutex> lock(job->m);
            job->cv.wait(lock, [&] { return job->cancel; });
            return false;
          }
          if (i > 0) ++heard_;  // feedback for the iteration before
          if (b_.delay > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(b_.delay));
          std::lock_guard<std::mutex> lock(job->m);
          return !job->cancel;
        });
        if (r) ++heard_;
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard<std::mutex> lock(job->m);
      job->result = std::move(r);
      job->error = error;
      job->finished = job->result.has_value() || !error.empty();
    });
  }

  TaskPoll poll() override {
    TaskPoll p;
    std::lock_guard<std::mutex> lock(job_->m);
    if (!job_->finished) return p;
    if (!job_->error.empty()) {
      p.state = TaskPoll::State::kFailed;
      p.message = job_->error;
      return p;
    }
    if (log_.completed.size() < b_.hold_until) return p;
    p.state = TaskPoll::State::kSucceeded;
    p.result = job_->result;
    log_.completed.push_back(job_->task);
    return p;
  }

  void reset() override {
    stop();
    if (b_.restarts) alive_ = true;
  }

 private:
  struct Job {
    std::mutex m;
    std::condition_variable cv;
    bool cancel = false, finished = false;
    int task = -1;
    std::optional<TaskResult> result;
    std::string error;
  };
  void stop() {
    if (job_) {
      std::lock_guard<std::mutex> lock(job_->m);
      job_->cancel = true;
      job_->cv.notify_all();
    }
    if (worker_.joinable()) worker_.join();
  }

  std::string name_;
  const Parents& parents_;
  Log& log_;
  Behaviour b_;
  std::atomic<bool> alive_{true};
  std::atomic<uint64_t> heard_{0};
  bool used_ = false;
  std::shared_ptr<Job> job_;
  std::thread worker_;
};

// The warm-up tasks of the tiny run, their parents, and each task trained alone.
struct Stage {
  pgmorl_evolution::Run run{tinySettings()};
  std::vector<Task> tasks;
  Parents parents;
  std::vector<TaskResult> reference;
  Stage() {
    tasks = run.start(
        [](const pgmorl::PolicyState& st) { return pgmorl_sim::evaluate(st, kProblem, 1, 3).mean_objectives; }, 3);
    for (const Task& t : tasks) parents[t.parent_policy] = run.policy(t.parent_policy).state;
    for (const Task& t : tasks) reference.push_back(*trainTask(parents, t, kProblem, nullptr));
  }
};

const Stage& stage() {
  static const Stage s;
  return s;
}

PoolSettings fast() {
  PoolSettings s;
  s.lost_timeout = 0.2;
  s.heartbeat_timeout = 60.0;
  s.server_timeout = 30.0;
  s.poll_interval = 0.002;
  return s;
}

struct Pool {
  Log log;
  std::vector<PoolEvent> events;
  std::vector<std::size_t> sends_before;  // per event: how many tasks had been sent by then
  std::unique_ptr<LearnerPool> pool;
  Pool(const std::vector<InProcessLearner::Behaviour>& behaviours, PoolSettings s) {
    std::vector<std::unique_ptr<LearnerClient>> clients;
    for (std::size_t i = 0; i < behaviours.size(); ++i) {
      clients.push_back(
          std::make_unique<InProcessLearner>("learner_" + std::to_string(i), stage().parents, log, behaviours[i]));
    }
    pool = std::make_unique<LearnerPool>(std::move(clients), s);
    pool->onEvent([this](const PoolEvent& e) {
      events.push_back(e);
      sends_before.push_back(log.sends.size());
    });
  }
  std::vector<std::optional<TaskResult>> run(const std::vector<Task>& tasks) {
    const pgmorl_evolution::Run& r = stage().run;
    return pool->runStage(tasks, 0, [&r](const Task& t, const TaskResult& res) { return r.checkResult(t, res); });
  }
  int count(PoolEvent::Kind k, int task = -1) const {
    return static_cast<int>(std::count_if(
        events.begin(), events.end(), [&](const PoolEvent& e) { return e.kind == k && (task < 0 || e.task == task); }));
  }
};

void expectSame(const TaskResult& a, const TaskResult& b, std::size_t t) {
  EXPECT_EQ(a.objectives, b.objectives) << "task " << t;
  ASSERT_EQ(a.states.size(), b.states.size()) << "task " << t;
  for (std::size_t i = 0; i < a.states.size(); ++i) EXPECT_TRUE(a.states[i] == b.states[i]) << "task " << t;
  EXPECT_EQ(a.env_steps, b.env_steps) << "task " << t;
}

void expectReference(const std::vector<std::optional<TaskResult>>& out, const std::set<std::size_t>& dropped = {}) {
  const auto& ref = stage().reference;
  ASSERT_EQ(out.size(), ref.size());
  for (std::size_t t = 0; t < out.size(); ++t) {
    if (dropped.count(t)) {
      EXPECT_FALSE(out[t].has_value()) << "task " << t;
    } else {
      ASSERT_TRUE(out[t].has_value()) << "task " << t;
      expectSame(*out[t], ref[t], t);
    }
  }
}

}  // namespace

TEST(LearnerPool, ResultsPerTaskWhateverLearnerRanThemAndInWhateverOrderTheyFinished) {
  ASSERT_EQ(stage().tasks.size(), 6u);
  {  // one learner: tasks in order
    Pool p({{}}, fast());
    expectReference(p.run(stage().tasks));
    EXPECT_EQ(p.log.completed, (std::vector<int>{0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(p.events.empty());
  }
  {  // three learners; learner_0 reports only after three tasks completed on the others, so the
     // completion order is not the task order
    Pool p({{kProblem, -1, false, -1, 3}, {}, {}}, fast());
    const auto out = p.run(stage().tasks);
    expectReference(out);
    ASSERT_EQ(p.log.completed.size(), 6u);
    EXPECT_NE(p.log.completed.front(), 0);
    EXPECT_FALSE(std::is_sorted(p.log.completed.begin(), p.log.completed.end()));
    std::set<std::string> ran;
    for (const auto& r : p.pool->lastStage()) ran.insert(r.finished_by);
    EXPECT_EQ(ran.size(), 3u);
    EXPECT_EQ(p.pool->lastStage()[0].finished_by, "learner_0");
    EXPECT_EQ(p.pool->lostLearners(), 0);
  }
}

TEST(LearnerPool, FailedTaskIsRetriedThenDroppedAndTheRunGoesOn) {
  // task 3 carries a weight of three entries for a two-objective problem: every learner refuses it
  std::vector<Task> tasks = stage().tasks;
  tasks[3].weight = {0.2, 0.3, 0.5};
  Pool p({{}, {}}, fast());
  const auto out = p.run(tasks);
  expectReference(out, {3});
  EXPECT_EQ(p.count(PoolEvent::Kind::kRetry, 3), 2);
  EXPECT_EQ(p.count(PoolEvent::Kind::kDropped, 3), 1);
  EXPECT_EQ(p.count(PoolEvent::Kind::kRetry), 2);  // no other task failed
  EXPECT_EQ(p.pool->lastStage()[3].failures, 3);
  EXPECT_EQ(p.pool->lastStage()[3].finished_by, "");
  for (const auto& e : p.events) {
    EXPECT_NE(e.message.find("weight"), std::string::npos) << e.message;
    if (e.kind == PoolEvent::Kind::kDropped) {
      EXPECT_EQ(e.attempt, 3);
    }
  }
  // the tasks sent: 6 first tries and 2 retries of task 3
  EXPECT_EQ(p.log.sends.size(), 8u);
  // the run takes the dropped task as a failed one
  pgmorl_evolution::Run run(tinySettings());
  const auto tasks0 = run.start(
      [](const pgmorl::PolicyState& st) { return pgmorl_sim::evaluate(st, kProblem, 1, 3).mean_objectives; }, 3);
  const auto base = run.reserveIds(tasks0);
  run.finishStage(tasks0, base, out);
  EXPECT_EQ(run.failedTasks(), 1);

  // task_attempts = 1: dropped at the first failure
  PoolSettings once = fast();
  once.task_attempts = 1;
  Pool q({{}}, once);
  expectReference(q.run(tasks), {3});
  EXPECT_EQ(q.count(PoolEvent::Kind::kRetry), 0);
  EXPECT_EQ(q.count(PoolEvent::Kind::kDropped, 3), 1);
  EXPECT_EQ(q.log.sends.size(), 6u);
}

TEST(LearnerPool, ResultsThatFailTheCheckAreRetried) {
  // the check refuses task 2's first result (as Run::checkResult refuses a result that does not fit):
  // retried, and the second result is taken
  Pool p({{}, {}}, fast());
  int refused = 0;
  const pgmorl_evolution::Run& r = stage().run;
  const auto out = p.pool->runStage(stage().tasks, 7, [&](const Task& t, const TaskResult& res) -> std::string {
    if (t.index == 2 && refused++ == 0) return "refused once";
    return r.checkResult(t, res);
  });
  expectReference(out);
  ASSERT_EQ(p.count(PoolEvent::Kind::kRetry), 1);
  EXPECT_EQ(p.events[0].task, 2);
  EXPECT_EQ(p.events[0].stage, 7u);
  EXPECT_EQ(p.events[0].message, "refused once");
  EXPECT_EQ(p.pool->lastStage()[2].failures, 1);
}

TEST(LearnerPool, LearnerOfAnotherProblemLosesEveryTaskToTheOthers) {
  // MO-Hopper-v2 has other observation sizes: that learner refuses every Swimmer policy
  PoolSettings s = fast();
  s.task_attempts = 100;
  InProcessLearner::Behaviour wrong;
  wrong.problem = "MO-Hopper-v2";
  wrong.delay = 0.2;  // fails a task every 0.2 s: far fewer than task_attempts failures per task
  Pool p({wrong, {}}, s);
  const auto out = p.run(stage().tasks);
  expectReference(out);
  EXPECT_GE(p.count(PoolEvent::Kind::kRetry), 1);
  EXPECT_EQ(p.count(PoolEvent::Kind::kDropped), 0);
  for (const auto& r : p.pool->lastStage()) EXPECT_EQ(r.finished_by, "learner_1");
  for (const auto& e : p.events) EXPECT_EQ(e.learner, "learner_0");
}

TEST(LearnerPool, LostLearnerGivesItsTaskBackToTheFrontOfTheQueue) {
  // learner_1 dies at the second iteration of its first task (task 1) and stays dead; learner_0 is
  // slow enough that tasks are still queued when the loss is seen
  InProcessLearner::Behaviour dies, slow;
  dies.crash_at = 1;
  slow.delay = 0.15;
  Pool p({slow, dies}, fast());
  const auto out = p.run(stage().tasks);
  expectReference(out);
  EXPECT_EQ(p.pool->lostLearners(), 1);
  ASSERT_EQ(p.count(PoolEvent::Kind::kLost), 1);
  const PoolEvent& e = p.events.front();
  EXPECT_EQ(e.learner, "learner_1");
  EXPECT_EQ(e.task, 1);
  EXPECT_NE(e.message.find("gone"), std::string::npos) << e.message;
  EXPECT_EQ(p.pool->lastStage()[1].losses, 1);
  EXPECT_EQ(p.pool->lastStage()[1].finished_by, "learner_0");
  // the sends: 0 and 1 first, then only learner_0, every other task once and in order; the lost
  // task is the next one sent after the loss (the front of the queue), however many are queued
  ASSERT_EQ(p.log.sends.size(), 7u);
  EXPECT_EQ(p.log.sends[0], std::make_pair(std::string("learner_0"), 0));
  EXPECT_EQ(p.log.sends[1], std::make_pair(std::string("learner_1"), 1));
  std::vector<int> rest;
  for (std::size_t i = 2; i < p.log.sends.size(); ++i) {
    EXPECT_EQ(p.log.sends[i].first, "learner_0");
    if (p.log.sends[i].second != 1) rest.push_back(p.log.sends[i].second);
  }
  EXPECT_EQ(rest, (std::vector<int>{2, 3, 4, 5}));
  ASSERT_LT(p.sends_before[0], 6u);  // tasks besides the lost one were still queued
  EXPECT_EQ(p.log.sends[p.sends_before[0]].second, 1);
}

TEST(LearnerPool, HungLearnerIsLostAfterTheHeartbeatTimeout) {
  // learner_0 hangs (reachable, no feedback) before the second iteration of its first task
  InProcessLearner::Behaviour hangs;
  hangs.stall_at = 1;
  PoolSettings s = fast();
  s.heartbeat_timeout = 3.0;  // well above one iteration of the healthy learner on a busy machine
  Pool p({hangs, {}}, s);
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = p.run(stage().tasks);
  expectReference(out);
  ASSERT_EQ(p.count(PoolEvent::Kind::kLost), 1);
  EXPECT_EQ(p.events[0].learner, "learner_0");
  EXPECT_EQ(p.events[0].task, 0);
  EXPECT_NE(p.events[0].message.find("no feedback"), std::string::npos) << p.events[0].message;
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
  EXPECT_EQ(p.pool->lastStage()[0].losses, 1);
}

TEST(LearnerPool, RestartedLearnerFinishesTheStageAlone) {
  // the only learner dies mid-task and is respawned (reachable again after the reset)
  InProcessLearner::Behaviour respawns;
  respawns.crash_at = 1;
  respawns.restarts = true;
  Pool p({respawns}, fast());
  expectReference(p.run(stage().tasks));
  EXPECT_EQ(p.pool->lostLearners(), 1);
  ASSERT_GE(p.log.sends.size(), 2u);
  EXPECT_EQ(p.log.sends[1].second, 0);  // the lost task first
  EXPECT_EQ(p.log.sends.size(), 7u);
}

TEST(LearnerPool, NoLearnerReachableOrStopEndsTheStage) {
  InProcessLearner::Behaviour dies;
  dies.crash_at = 0;
  PoolSettings s = fast();
  s.server_timeout = 0.3;
  Pool p({dies}, s);
  try {
    p.run(stage().tasks);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no learner has been connected for 0.3 s during stage 0"), std::string::npos)
        << e.what();
  }
  Pool q({{}}, fast());
  int rounds = 0;
  try {
    q.pool->runStage(stage().tasks, 4, nullptr, [&] { return ++rounds < 3; });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("stopped during stage 4"), std::string::npos) << e.what();
  }
}

TEST(LearnerPool, BadSettingsAndClientsAreRefused) {
  Log log;
  auto one = [&] {
    std::vector<std::unique_ptr<LearnerClient>> c;
    c.push_back(std::make_unique<InProcessLearner>("l", stage().parents, log, InProcessLearner::Behaviour{}));
    return c;
  };
  PoolSettings s;
  s.task_attempts = 0;
  EXPECT_THROW(LearnerPool(one(), s), std::invalid_argument);
  s = PoolSettings{};
  s.lost_timeout = -1.0;
  EXPECT_THROW(LearnerPool(one(), s), std::invalid_argument);
  s = PoolSettings{};
  s.heartbeat_timeout = std::nan("");
  EXPECT_THROW(LearnerPool(one(), s), std::invalid_argument);
  std::vector<std::unique_ptr<LearnerClient>> with_null = one();
  with_null.push_back(nullptr);
  EXPECT_THROW(LearnerPool(std::move(with_null), PoolSettings{}), std::invalid_argument);
  std::vector<std::unique_ptr<LearnerClient>> twice = one();
  twice.push_back(std::make_unique<InProcessLearner>("l", stage().parents, log, InProcessLearner::Behaviour{}));
  try {
    LearnerPool bad(std::move(twice), PoolSettings{});
    FAIL() << "two learners of one name accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("two learners are named l"), std::string::npos) << e.what();
  }
  // an empty stage needs no learner
  LearnerPool pool(one(), PoolSettings{});
  EXPECT_TRUE(pool.runStage({}, 0).empty());
  EXPECT_EQ(pool.size(), 1u);
  // joining and leaving: a null client, a name already there, an unknown name, a bad interval
  EXPECT_THROW(pool.add(nullptr), std::invalid_argument);
  EXPECT_THROW(pool.add(std::make_unique<InProcessLearner>("l", stage().parents, log, InProcessLearner::Behaviour{})),
               std::invalid_argument);
  EXPECT_FALSE(pool.remove("m"));
  EXPECT_THROW(pool.onMembership([](LearnerPool&) {}, -1.0), std::invalid_argument);
  EXPECT_THROW(pool.onMembership([](LearnerPool&) {}, std::nan("")), std::invalid_argument);
  EXPECT_EQ(pool.size(), 1u);
  EXPECT_EQ(pool.joinedLearners(), 0);
  EXPECT_TRUE(pool.remove("l"));
  EXPECT_EQ(pool.size(), 0u);
  EXPECT_FALSE(pool.contains("l"));
  EXPECT_EQ(pool.leftLearners(), 1);
  // no learner at all (none given, none joined): the stage waits server_timeout for one
  PoolSettings s2 = fast();
  s2.server_timeout = 0.3;
  LearnerPool empty({}, s2);
  EXPECT_EQ(empty.size(), 0u);
  try {
    empty.runStage(stage().tasks, 2);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no learner has been connected for 0.3 s during stage 2"), std::string::npos)
        << e.what();
  }
}

TEST(LearnerPool, LearnersThatJoinAnEmptyPoolMidStageTakeTheQueuedTasks) {
  // the pool starts without learners (an evolution node waiting for learners of other hosts); the
  // membership callback brings learner_a at the stage's start and learner_b once learner_a is at work
  Log log;
  std::vector<PoolEvent> events;
  InProcessLearner::Behaviour slow;
  slow.delay = 0.1;  // tasks are still queued when learner_b joins
  LearnerPool pool({}, fast());
  pool.onEvent([&](const PoolEvent& e) { events.push_back(e); });
  int calls = 0;
  pool.onMembership(
      [&](LearnerPool& p) {
        ++calls;
        if (!p.contains("learner_a")) p.add(std::make_unique<InProcessLearner>("learner_a", stage().parents, log, slow));
        if (!log.sends.empty() && !p.contains("learner_b")) {
          p.add(std::make_unique<InProcessLearner>("learner_b", stage().parents, log, slow));
        }
      },
      0.01);
  const pgmorl_evolution::Run& r = stage().run;
  const auto out = pool.runStage(stage().tasks, 1, [&r](const Task& t, const TaskResult& res) {
    return r.checkResult(t, res);
  });
  expectReference(out);
  EXPECT_GT(calls, 2);
  EXPECT_EQ(pool.size(), 2u);
  EXPECT_EQ(pool.joinedLearners(), 2);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, PoolEvent::Kind::kJoined);
  EXPECT_EQ(events[0].learner, "learner_a");
  EXPECT_EQ(events[1].learner, "learner_b");
  EXPECT_EQ(events[1].stage, 1u);
  // every task sent once, task 0 to learner_a; learner_b, joined mid-stage, ran some of the others
  ASSERT_EQ(log.sends.size(), 6u);
  EXPECT_EQ(log.sends[0], std::make_pair(std::string("learner_a"), 0));
  int on_b = 0;
  for (const auto& rec : pool.lastStage()) on_b += rec.finished_by == "learner_b";
  EXPECT_GE(on_b, 1);
  EXPECT_EQ(pool.lastStage()[0].finished_by, "learner_a");
}

TEST(LearnerPool, LearnerThatLeavesMidTaskGivesItsTaskBackToTheFront) {
  // learner_1 leaves (its launch file stopped) while it runs its first task: the task goes to the
  // front of the queue and learner_0 finishes the stage; results as if nothing had happened
  InProcessLearner::Behaviour slow;
  slow.delay = 0.1;
  Pool p({slow, slow}, fast());
  std::size_t removed_after = 0;
  p.pool->onMembership(
      [&](LearnerPool& pool) {
        if (pool.contains("learner_1") && p.log.sends.size() >= 2) {
          removed_after = p.log.sends.size();
          EXPECT_TRUE(pool.remove("learner_1"));
        }
      },
      0.0);
  const auto out = p.run(stage().tasks);
  expectReference(out);
  EXPECT_EQ(p.pool->size(), 1u);
  EXPECT_EQ(p.pool->leftLearners(), 1);
  EXPECT_EQ(p.pool->lostLearners(), 0);
  ASSERT_EQ(p.count(PoolEvent::Kind::kLeft), 1);
  const PoolEvent& e = p.events.front();
  EXPECT_EQ(e.learner, "learner_1");
  EXPECT_EQ(e.task, 1);
  EXPECT_EQ(p.pool->lastStage()[1].losses, 1);
  EXPECT_EQ(p.pool->lastStage()[1].finished_by, "learner_0");
  // task 1 is the next one sent after the removal, to learner_0; every task is finished by it but 0
  ASSERT_GT(p.log.sends.size(), removed_after);
  EXPECT_EQ(p.log.sends[removed_after], std::make_pair(std::string("learner_0"), 1));
  EXPECT_EQ(p.log.sends.size(), 7u);
  for (const auto& rec : p.pool->lastStage()) EXPECT_EQ(rec.finished_by, "learner_0");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
