// LearnerPool without a roscore: the warm-up tasks of a tiny MO-Swimmer-v2 run, trained by learners
// in this process, each running the real MOPG learner (real MuJoCo) on its own thread as learner_node
// does for a goal, one feedback per iteration. Faults are real: a learner thread that stops
// mid-task and becomes unreachable (a killed learner), one that hangs without feedback, a task the
// learner refuses (a weight of the wrong length) and a learner of another problem. Checked against
// the same tasks trained one after another: results are bit-identical per task whichever learner ran
// them and in whatever order they finished; failed tasks are retried and dropped after
// task_attempts; a lost learner's task goes back to the front of the queue; learners join an empty
// pool mid-stage and take queued tasks, and one that leaves mid-task gives its task back.
// Every time the pool reads comes from a clock the test advances (per round of the pool, or per
// feedback of a healthy learner), so no check depends on how fast this machine runs.
// Then the dispatcher alone, with scripted learners on that clock (a task is an int, its result an
// int: the pool is generic): the hang deadline that follows from the measured gaps between
// feedback, learners set aside after failing tasks in a row and what that costs the tasks, and a
// stage whose learners are all set aside.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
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

// Seconds that pass only when the test says so (from any thread).
class TestClock {
 public:
  std::function<double()> fn() const {
    auto st = st_;
    return [st] {
      std::lock_guard<std::mutex> lock(st->m);
      return st->t;
    };
  }
  void advance(double dt) const {
    std::lock_guard<std::mutex> lock(st_->m);
    st_->t += dt;
  }
  double now() const { return fn()(); }

 private:
  struct State {
    std::mutex m;
    double t = 0.0;
  };
  std::shared_ptr<State> st_ = std::make_shared<State>();
};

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
    std::function<void()> on_feedback;  // called after each feedback it sends (e.g. advances a test clock)
    std::function<bool()> ready;        // reports results only while this says true (pool thread)
  };

  InProcessLearner(std::string name, const Parents& parents, Log& log, Behaviour b)
      : name_(std::move(name)), parents_(parents), log_(log), b_(std::move(b)) {}
  ~InProcessLearner() override { stop(); }

  std::string name() const override { return name_; }
  bool connected() override { return alive_.load(); }
  // set before the first task is sent
  void onFeedback(std::function<void()> fn) { b_.on_feedback = std::move(fn); }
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
          if (i > 0) feedback();  // for the iteration before
          if (b_.delay > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(b_.delay));
          std::lock_guard<std::mutex> lock(job->m);
          return !job->cancel;
        });
        if (r) feedback();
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
    if (b_.ready && !b_.ready()) return p;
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
  void feedback() {
    ++heard_;
    if (b_.on_feedback) b_.on_feedback();
  }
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

// Settings on a clock of their own (frozen unless advanced): a healthy learner is never lost to
// silence; a learner unreachable for 0.2 s of the clock is.
PoolSettings fast(const TestClock& clock = TestClock()) {
  PoolSettings s;
  s.lost_timeout = 0.2;
  s.heartbeat_timeout = 1e6;
  s.hang_floor = 1e6;
  s.server_timeout = 1e4;
  s.poll_interval = 0.002;
  s.clock = clock.fn();
  return s;
}

struct Pool {
  Log log;
  std::vector<PoolEvent> events;
  std::vector<double> event_times;        // per event: the clock
  std::vector<std::size_t> sends_before;  // per event: how many tasks had been sent by then
  TestClock clock;
  double step = 0.125;  // the clock's advance per round of the pool (run) [s]
  std::unique_ptr<LearnerPool> pool;
  // `s`'s clock is replaced by this pool's
  Pool(const std::vector<InProcessLearner::Behaviour>& behaviours, PoolSettings s) {
    s.clock = clock.fn();
    std::vector<std::unique_ptr<LearnerClient>> clients;
    for (std::size_t i = 0; i < behaviours.size(); ++i) {
      clients.push_back(
          std::make_unique<InProcessLearner>("learner_" + std::to_string(i), stage().parents, log, behaviours[i]));
    }
    pool = std::make_unique<LearnerPool>(std::move(clients), s);
    pool->onEvent([this](const PoolEvent& e) {
      events.push_back(e);
      event_times.push_back(clock.now());
      sends_before.push_back(log.sends.size());
    });
  }
  // runStage with Run::checkResult; the clock advances by `step` per round
  std::vector<std::optional<TaskResult>> run(const std::vector<Task>& tasks, uint32_t stage_number = 0) {
    const pgmorl_evolution::Run& r = stage().run;
    return pool->runStage(
        tasks, stage_number, [&r](const Task& t, const TaskResult& res) { return r.checkResult(t, res); },
        [this] {
          clock.advance(step);
          return true;
        });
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
    InProcessLearner::Behaviour holds;
    holds.hold_until = 3;
    Pool p({holds, {}, {}}, fast());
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
  EXPECT_EQ(p.count(PoolEvent::Kind::kSetAside), 0);  // a bad task is not a bad learner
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

TEST(LearnerPool, LearnerOfAnotherProblemIsSetAsideAndCostsOneAttemptOnly) {
  // MO-Hopper-v2 has other observation sizes: that learner refuses every Swimmer policy. learner_1
  // reports its first result only once learner_0 has been set aside, so learner_0 fails tasks 0, 2
  // and 3 in a row (learner_failures = 3); only the first of those uses up an attempt, so with
  // task_attempts = 2 no task is dropped
  PoolSettings s = fast();
  s.task_attempts = 2;
  InProcessLearner::Behaviour wrong, good;
  wrong.problem = "MO-Hopper-v2";
  const Pool* pp = nullptr;
  good.ready = [&pp] { return pp && pp->pool->isSetAside("learner_0"); };
  Pool p({wrong, good}, s);
  pp = &p;
  const auto out = p.run(stage().tasks);
  expectReference(out);
  EXPECT_EQ(p.count(PoolEvent::Kind::kDropped), 0);
  for (const auto& r : p.pool->lastStage()) EXPECT_EQ(r.finished_by, "learner_1");
  for (const auto& e : p.events) EXPECT_EQ(e.learner, "learner_0");
  ASSERT_EQ(p.count(PoolEvent::Kind::kRetry), 3);
  EXPECT_EQ(p.events[0].task, 0);
  EXPECT_TRUE(p.events[0].counted);
  EXPECT_EQ(p.events[0].attempt, 1);
  for (int k : {1, 2}) {
    EXPECT_EQ(p.events[k].task, k + 1);
    EXPECT_FALSE(p.events[k].counted);
    EXPECT_EQ(p.events[k].attempt, 0);
  }
  ASSERT_EQ(p.count(PoolEvent::Kind::kSetAside), 1);
  const PoolEvent& aside = p.events[3];
  EXPECT_EQ(aside.kind, PoolEvent::Kind::kSetAside);
  EXPECT_EQ(aside.attempt, 3);
  EXPECT_EQ(aside.message, p.events[2].message);  // its last failure
  EXPECT_FALSE(aside.message.empty());
  EXPECT_EQ(p.pool->setAsideLearners(), 1);
  EXPECT_TRUE(p.pool->isSetAside("learner_0"));
  EXPECT_FALSE(p.pool->isSetAside("learner_1"));
  const auto& rec = p.pool->lastStage();
  EXPECT_EQ(rec[0].failures, 1);
  EXPECT_EQ(rec[2].uncounted, 1);
  EXPECT_EQ(rec[3].uncounted, 1);
  EXPECT_EQ(rec[2].failures + rec[3].failures, 0);
  // learner_0 got its three tasks and none after
  EXPECT_EQ(std::count_if(p.log.sends.begin(), p.log.sends.end(),
                          [](const std::pair<std::string, int>& x) { return x.first == "learner_0"; }),
            3);
  EXPECT_EQ(p.log.sends.size(), 9u);
  // a later stage does not use it either
  const std::size_t before = p.log.sends.size();
  expectReference(p.run(stage().tasks, 1));
  for (std::size_t k = before; k < p.log.sends.size(); ++k) EXPECT_EQ(p.log.sends[k].first, "learner_1");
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
  // learner_0 hangs (reachable, no feedback) before the second iteration of its first task; the
  // clock advances 0.5 s per feedback of the healthy learner_1 only, so learner_0 is silent for
  // more than heartbeat_timeout (3 s: the hang floor is far above) after learner_1's 7th feedback
  InProcessLearner::Behaviour hangs, healthy;
  hangs.stall_at = 1;
  PoolSettings s = fast();
  s.heartbeat_timeout = 3.0;
  Pool p({hangs, healthy}, s);
  p.step = 0.0;
  std::atomic<int> feedbacks{0};
  // the learner reads `clock` only through its callback, which runs while the pool lives
  static_cast<InProcessLearner&>(p.pool->client(1)).onFeedback([&] {
    ++feedbacks;
    p.clock.advance(0.5);
  });
  const auto out = p.run(stage().tasks);
  expectReference(out);
  ASSERT_EQ(p.count(PoolEvent::Kind::kLost), 1);
  EXPECT_EQ(p.events[0].learner, "learner_0");
  EXPECT_EQ(p.events[0].task, 0);
  EXPECT_NE(p.events[0].message.find("no feedback for 3 s"), std::string::npos) << p.events[0].message;
  EXPECT_GT(p.event_times[0], 3.0);
  EXPECT_EQ(p.pool->lastStage()[0].losses, 1);
  EXPECT_EQ(p.pool->lastStage()[0].failures, 0);  // a loss uses up no attempt
  EXPECT_EQ(p.pool->setAsideLearners(), 0);       // one loss is not a row
  EXPECT_GE(feedbacks.load(), 7);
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
  TestClock clock;
  PoolSettings s2 = fast(clock);
  s2.server_timeout = 0.3;
  LearnerPool empty({}, s2);
  EXPECT_EQ(empty.size(), 0u);
  try {
    empty.runStage(stage().tasks, 2, nullptr, [&clock] {
      clock.advance(0.125);
      return true;
    });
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
  TestClock clock;   // advanced a round at a time, past the membership interval
  LearnerPool pool({}, fast(clock));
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
  const auto out = pool.runStage(
      stage().tasks, 1, [&r](const Task& t, const TaskResult& res) { return r.checkResult(t, res); },
      [&clock] {
        clock.advance(0.125);
        return true;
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

// ---- the dispatcher alone: scripted learners on a test clock ----

namespace {

// A task is its number; its result is 10 x the number.
using IntPool = BasicLearnerPool<int, int>;
using IntClient = BasicLearnerClient<int, int>;

// What a scripted learner does with the k-th task it is sent (the last entry repeats).
struct Act {
  double every = 1.0;     // feedback every this many s after the send [s]
  int feedbacks = 3;      // feedback messages before the result
  double finish = 0.5;    // result this long after the last feedback [s]
  int hang_after = -1;    // >= 0: stops after this many feedbacks and never finishes (reachable)
  double drop_at = -1.0;  // >= 0: unreachable from this long after the send on, until reset [s]
  bool fail = false;      // reports a failure instead of a result
};

class ScriptedLearner : public IntClient {
 public:
  ScriptedLearner(std::string name, const TestClock& clock, std::vector<Act> acts,
                  std::vector<std::pair<std::string, int>>& sends)
      : name_(std::move(name)), clock_(clock), acts_(std::move(acts)), sends_(sends) {}
  std::string name() const override { return name_; }
  bool connected() override {
    return !(task_ >= 0 && act().drop_at >= 0.0 && clock_.now() - sent_at_ >= act().drop_at);
  }
  void send(const int& task) override {
    task_ = task;
    sent_at_ = clock_.now();
    sends_.emplace_back(name_, task);
  }
  BasicTaskPoll<int> poll() override {
    BasicTaskPoll<int> p;
    const Act& a = act();
    // an unreachable learner delivers nothing
    if (!connected() || a.hang_after >= 0 || clock_.now() - sent_at_ < a.every * a.feedbacks + a.finish) return p;
    base_ += static_cast<uint64_t>(a.feedbacks);
    next();
    if (a.fail) {
      p.state = TaskPollState::kFailed;
      p.message = name_ + " cannot run task " + std::to_string(done_task_);
    } else {
      p.state = TaskPollState::kSucceeded;
      p.result = 10 * done_task_;
    }
    return p;
  }
  uint64_t heard() override {
    if (task_ < 0) return base_;
    const Act& a = act();
    auto n = static_cast<int>(std::floor((clock_.now() - sent_at_) / a.every));
    n = std::min(n, a.hang_after >= 0 ? a.hang_after : a.feedbacks);
    return base_ + static_cast<uint64_t>(std::max(n, 0));
  }
  void reset() override {
    if (task_ >= 0) {
      base_ = heard();
      next();
    }
  }

 private:
  const Act& act() const { return acts_[std::min(used_, acts_.size() - 1)]; }
  void next() {
    done_task_ = task_;
    task_ = -1;
    ++used_;
  }
  std::string name_;
  TestClock clock_;
  std::vector<Act> acts_;
  std::vector<std::pair<std::string, int>>& sends_;
  std::size_t used_ = 0;
  int task_ = -1, done_task_ = -1;
  double sent_at_ = 0.0;
  uint64_t base_ = 0;
};

// The clock advances 0.125 s (a power of two: every time below is exact) per round; no sleep.
struct Scripted {
  TestClock clock;
  std::vector<std::pair<std::string, int>> sends;
  std::vector<PoolEvent> events;
  std::vector<double> times;  // clock at each event
  std::unique_ptr<IntPool> pool;
  explicit Scripted(const std::vector<std::pair<std::string, std::vector<Act>>>& learners, PoolSettings s = {}) {
    s.clock = clock.fn();
    s.poll_interval = 0.0;
    std::vector<std::unique_ptr<IntClient>> clients;
    for (const auto& l : learners)
      clients.push_back(std::make_unique<ScriptedLearner>(l.first, clock, l.second, sends));
    pool = std::make_unique<IntPool>(std::move(clients), s);
    pool->onEvent([this](const PoolEvent& e) {
      events.push_back(e);
      times.push_back(clock.now());
    });
  }
  std::vector<std::optional<int>> run(int n, uint32_t stage = 0) {
    std::vector<int> tasks(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) tasks[static_cast<std::size_t>(t)] = t;
    return pool->runStage(tasks, stage, nullptr, [this] {
      clock.advance(0.125);
      return true;
    });
  }
  std::vector<PoolEvent> of(PoolEvent::Kind k) const {
    std::vector<PoolEvent> r;
    for (const auto& e : events)
      if (e.kind == k) r.push_back(e);
    return r;
  }
  std::size_t timeOf(PoolEvent::Kind k) const {
    for (std::size_t i = 0; i < events.size(); ++i)
      if (events[i].kind == k) return i;
    return events.size();
  }
};

void expectAll(const std::vector<std::optional<int>>& out, const std::set<int>& dropped = {}) {
  for (std::size_t t = 0; t < out.size(); ++t) {
    if (dropped.count(static_cast<int>(t))) {
      EXPECT_FALSE(out[t].has_value()) << "task " << t;
    } else {
      ASSERT_TRUE(out[t].has_value()) << "task " << t;
      EXPECT_EQ(*out[t], 10 * static_cast<int>(t)) << "task " << t;
    }
  }
}

}  // namespace

TEST(LearnerPoolScripted, HangDeadlineIsAFewTimesTheSlowestGapBetweenFeedback) {
  // healthy: feedback every 1 s, 3 of them, the result 0.5 s after the last; hangs: its first task
  // as healthy's, then silent after one feedback on its second. The slowest gap measured is 1 s,
  // so with hang_factor 4 and hang_floor 2 s the hang is seen 4 s after its last feedback, not at
  // heartbeat_timeout (100 s)
  PoolSettings s;
  s.heartbeat_timeout = 100.0;
  s.hang_factor = 4.0;
  s.hang_floor = 2.0;
  Act healthy;
  Act hang = healthy;
  hang.hang_after = 1;
  Scripted p({{"healthy", {healthy}}, {"hangs", {healthy, hang, healthy}}}, s);
  EXPECT_DOUBLE_EQ(p.pool->hangDeadline(), 100.0);  // nothing measured yet
  const auto out = p.run(6);
  expectAll(out);
  EXPECT_DOUBLE_EQ(p.pool->slowestGap(), 1.0);
  EXPECT_DOUBLE_EQ(p.pool->hangDeadline(), 4.0);
  const auto lost = p.of(PoolEvent::Kind::kLost);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].learner, "hangs");
  EXPECT_EQ(lost[0].task, 3);  // its second task: tasks 0 and 1 went out first, healthy took 2
  EXPECT_NE(lost[0].message.find("no feedback for 4 s (4 x the slowest gap between feedback, 1 s"), std::string::npos)
      << lost[0].message;
  // its first task went out at 0.125 s and ended at 3.625 (3 x 1 s + 0.5); the second went out a
  // round later, at 3.75, its only feedback 1 s later: lost at the first round more than 4 s after
  // that feedback
  const double t_lost = p.times[p.timeOf(PoolEvent::Kind::kLost)];
  EXPECT_DOUBLE_EQ(t_lost, 3.75 + 1.0 + 4.0 + 0.125);
  EXPECT_EQ(p.pool->lastStage()[3].losses, 1);
  EXPECT_EQ(p.pool->lastStage()[3].failures, 0);
}

TEST(LearnerPoolScripted, HangBeforeAnyMeasuredGapWaitsHeartbeatTimeoutAndTheCapHolds) {
  // the only learner is silent from its first task on: no gap is measured, so heartbeat_timeout
  // (10 s) applies; afterwards gaps of 5 s would give 4 x 5 = 20 s, capped at heartbeat_timeout
  PoolSettings s;
  s.heartbeat_timeout = 10.0;
  s.hang_floor = 1.0;
  Act silent;
  silent.hang_after = 0;
  Act slow;
  slow.every = 5.0;
  slow.feedbacks = 1;
  Scripted p({{"only", {silent, slow}}}, s);
  const auto out = p.run(2);
  expectAll(out);
  const auto lost = p.of(PoolEvent::Kind::kLost);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NE(lost[0].message.find("no feedback for 10 s (heartbeat_timeout, no gap measured yet)"), std::string::npos)
      << lost[0].message;
  // sent in the first round (clock 0.125), lost at the first round past 10.125
  EXPECT_DOUBLE_EQ(p.times[p.timeOf(PoolEvent::Kind::kLost)], 10.25);
  EXPECT_DOUBLE_EQ(p.pool->slowestGap(), 5.0);
  EXPECT_DOUBLE_EQ(p.pool->hangDeadline(), 10.0);
  // and the floor: gaps of 0.25 s give 4 x 0.25 = 1 s, raised to hang_floor (3 s)
  PoolSettings f;
  f.hang_floor = 3.0;
  Act quick;
  quick.every = 0.25;
  quick.finish = 0.25;
  Scripted q({{"quick", {quick}}}, f);
  expectAll(q.run(3));
  EXPECT_DOUBLE_EQ(q.pool->slowestGap(), 0.25);
  EXPECT_DOUBLE_EQ(q.pool->hangDeadline(), 3.0);
}

TEST(LearnerPoolScripted, LearnerThatHangsOnEveryTaskIsSetAsideAfterLearnerFailuresLosses) {
  // "hangs" goes silent on every task; "healthy" is slow enough (6.5 s a task) that tasks remain
  // for three hangs of 3 s. A lost task goes back to the front of the queue, but "hangs" leaves it
  // to "healthy" and takes the next one: it loses tasks 0, 2 and 3
  PoolSettings s;
  s.heartbeat_timeout = 3.0;
  Act hang;
  hang.hang_after = 0;
  Act slow;
  slow.every = 2.0;
  slow.feedbacks = 3;
  Scripted p({{"hangs", {hang}}, {"healthy", {slow}}}, s);
  const auto out = p.run(5);
  expectAll(out);
  const auto lost = p.of(PoolEvent::Kind::kLost);
  ASSERT_EQ(lost.size(), 3u);
  const auto aside = p.of(PoolEvent::Kind::kSetAside);
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(aside[0].learner, "hangs");
  EXPECT_EQ(aside[0].attempt, 3);
  EXPECT_NE(aside[0].message.find("lost: no feedback"), std::string::npos) << aside[0].message;
  EXPECT_EQ(p.timeOf(PoolEvent::Kind::kSetAside), 3u);  // right after the third loss
  EXPECT_EQ(lost[0].task, 0);
  EXPECT_EQ(lost[1].task, 2);
  EXPECT_EQ(lost[2].task, 3);
  EXPECT_DOUBLE_EQ(p.times[p.timeOf(PoolEvent::Kind::kSetAside)], 9.75);  // sent at 6.625, silent > 3 s
  for (const auto& r : p.pool->lastStage()) {
    EXPECT_EQ(r.failures, 0);
    EXPECT_EQ(r.finished_by, "healthy");
  }
  EXPECT_EQ(p.pool->lostLearners(), 3);
}

TEST(LearnerPoolScripted, FailuresOfABadLearnerCostEachTaskOneAttemptAtMost) {
  // "bad" fails every task 0.25 s after it gets it; "good" takes 3.5 s a task. task_attempts = 1:
  // bad's first failure drops that task (the first failure of a row is counted: nobody can tell a
  // bad task from a bad learner yet); its next two are charged to it, and it is set aside
  PoolSettings s;
  s.task_attempts = 1;
  Act fails;
  fails.every = 0.125;
  fails.feedbacks = 1;
  fails.finish = 0.125;
  fails.fail = true;
  Scripted p({{"bad", {fails}}, {"good", {Act{}}}}, s);
  const auto out = p.run(5);
  expectAll(out, {0});
  const auto dropped = p.of(PoolEvent::Kind::kDropped);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].task, 0);
  EXPECT_TRUE(dropped[0].counted);
  const auto retry = p.of(PoolEvent::Kind::kRetry);
  ASSERT_EQ(retry.size(), 2u);
  for (const auto& e : retry) EXPECT_FALSE(e.counted);
  EXPECT_EQ(retry[0].task, 2);
  EXPECT_EQ(retry[1].task, 3);
  const auto aside = p.of(PoolEvent::Kind::kSetAside);
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(aside[0].learner, "bad");
  EXPECT_EQ(aside[0].message, "bad cannot run task 3");
  EXPECT_EQ(p.pool->lastStage()[2].uncounted, 1);
  EXPECT_EQ(p.pool->lastStage()[2].finished_by, "good");
}

TEST(LearnerPoolScripted, BadTaskIsDroppedWithoutSettingItsLearnerAside) {
  // one learner; task 1 fails wherever it runs (the learner's 2nd, 5th and 6th acts): it is
  // dropped after task_attempts = 3 counted failures (a repeat of a task in the row counts), and
  // the learner, which failed only that one task, stays
  PoolSettings s;
  Act ok;
  Act bad = ok;
  bad.fail = true;
  Scripted p({{"only", {ok, bad, ok, ok, bad, bad, ok}}}, s);
  const auto out = p.run(4);
  expectAll(out, {1});
  EXPECT_EQ(p.of(PoolEvent::Kind::kSetAside).size(), 0u);
  ASSERT_EQ(p.of(PoolEvent::Kind::kDropped).size(), 1u);
  EXPECT_EQ(p.pool->lastStage()[1].failures, 3);
  EXPECT_EQ(p.pool->lastStage()[1].uncounted, 0);
  const std::vector<std::pair<std::string, int>> sends = {{"only", 0}, {"only", 1}, {"only", 2},
                                                          {"only", 3}, {"only", 1}, {"only", 1}};
  EXPECT_EQ(p.sends, sends);
}

TEST(LearnerPoolScripted, EveryLearnerSetAsideEndsTheStageWithTheReason) {
  Act fails;
  fails.every = 0.125;
  fails.feedbacks = 1;
  fails.fail = true;
  PoolSettings s;
  s.learner_failures = 2;
  Scripted p({{"a", {fails}}, {"b", {fails}}}, s);
  try {
    p.run(6, 5);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("every learner has been set aside during stage 5"), std::string::npos) << w;
    EXPECT_NE(w.find("a (2 tasks failed in a row, last: a cannot run task"), std::string::npos) << w;
    EXPECT_NE(w.find("b (2 tasks failed in a row, last: b cannot run task"), std::string::npos) << w;
  }
  EXPECT_EQ(p.pool->setAsideLearners(), 2);
  // removed and added again, a learner starts with a clean record
  EXPECT_TRUE(p.pool->remove("a"));
  p.pool->add(std::make_unique<ScriptedLearner>("a", p.clock, std::vector<Act>{Act{}}, p.sends));
  EXPECT_FALSE(p.pool->isSetAside("a"));
}

TEST(LearnerPoolScripted, UnreachableLearnerIsLostAfterLostTimeoutOnTheClock) {
  // "drops" becomes unreachable 1.5 s into its first task; seen gone at the next round, lost at
  // the first round more than lost_timeout (2 s) after that; then the other learner runs the task
  PoolSettings s;
  s.lost_timeout = 2.0;
  Act drop;
  drop.drop_at = 1.5;
  Scripted p({{"drops", {drop, Act{}}}, {"other", {Act{}}}}, s);
  expectAll(p.run(2));
  const auto lost = p.of(PoolEvent::Kind::kLost);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].learner, "drops");
  EXPECT_NE(lost[0].message.find("gone for 2 s"), std::string::npos) << lost[0].message;
  // sent at 0.125; unreachable from 1.625 on (seen in that round); lost at the first round > 3.625
  EXPECT_DOUBLE_EQ(p.times[p.timeOf(PoolEvent::Kind::kLost)], 3.75);
}

TEST(LearnerPoolScripted, NoLearnerConnectedForServerTimeoutOnTheClock) {
  PoolSettings s;
  s.server_timeout = 1.0;
  Act drop;
  drop.drop_at = 0.0;
  Scripted p({{"gone", {drop}}}, s);
  try {
    p.run(1);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no learner has been connected for 1 s during stage 0"), std::string::npos)
        << e.what();
  }
  // the stage started at 0; sent at 0.125 and unreachable from then on: the last round at which a
  // learner was connected is 0.125, so the stage ends at the first round past 1.125
  EXPECT_DOUBLE_EQ(p.clock.now(), 1.25);
}

TEST(LearnerPoolScripted, NewSettingsAreChecked) {
  for (int which = 0; which < 4; ++which) {
    PoolSettings s;
    const char* field = "";
    if (which == 0) s.learner_failures = 0, field = "learner_failures";
    if (which == 1) s.hang_factor = 0.5, field = "hang_factor";
    if (which == 2) s.hang_factor = std::nan(""), field = "hang_factor";
    if (which == 3) s.hang_floor = 0.0, field = "hang_floor";
    try {
      IntPool pool({}, s);
      FAIL() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
