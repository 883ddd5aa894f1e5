// TaskResult and FrontReport <-> pgmorl_msgs: bit-exact round trips (also through the wire format)
// on a real tiny MO-Swimmer-v2 run whose warm-up tasks are trained by the real MOPG learner; the
// reports checked against the run itself (archive and population, HV and sparsity recomputed);
// refusals of messages that do not fit.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <pgmorl/hypervolume.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_evolution/front_report.h>
#include <pgmorl_evolution/pick.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_evolution/schedule.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_learner/mopg.h>
#include <pgmorl_sim/env.h>
#include <pgmorl_sim/rollout.h>
#include <ros/serialization.h>

namespace
{
using namespace pgmorl_evolution;
const char* kProblem = "MO-Swimmer-v2";
constexpr int kSteps = 64, kEnvs = 2;

RunSettings tinySettings()
{
  const auto& info = pgmorl_sim::problemInfo(kProblem);
  RunSettings s;
  s.problem = kProblem;
  s.evo = loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/swimmer_v2.yaml").evolution;
  s.evo.algorithm = Algorithm::kPgmorl;
  s.evo.seed = 3;
  s.evo.schedule = makeSchedule(6.0 * kSteps * kEnvs, kSteps, kEnvs, 2, 2);
  s.shape = pgmorl::NetShape{ info.obs_dim, info.act_dim, info.obj_dim, 64 };
  s.steps_per_env = kSteps;
  s.num_envs = kEnvs;
  s.objective_names = info.objective_names;
  return s;
}

TaskResult train(const pgmorl_evolution::Run& run, const Task& t)
{
  pgmorl_learner::MopgConfig cfg;
  cfg.total_iterations = run.settings().evo.schedule.total_iters;
  cfg.steps_per_env = kSteps;
  cfg.num_envs = kEnvs;
  const uint64_t env_seed = 3000 + static_cast<uint64_t>(t.index);
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(kProblem, kEnvs, env_seed);
  pgmorl_learner::MopgLearner learner(cfg, run.policy(t.parent_policy).state, t.weight, env_seed, sim.rollout,
                                      sim.evaluate);
  TaskResult r;
  for (int i = 0; i < t.iterations; ++i)
  {
    const auto rep = learner.iterate(static_cast<uint32_t>(i));
    r.objectives.push_back(rep.objectives);
    r.states.push_back(learner.state());
    r.env_steps += rep.env_steps;
  }
  return r;
}

template <typename M>
M throughWire(const M& msg)
{
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream os(buf.data(), n);
  ros::serialization::serialize(os, msg);
  M back;
  ros::serialization::IStream is(buf.data(), n);
  ros::serialization::deserialize(is, back);
  return back;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expectSame(const FrontReport& a, const FrontReport& b)
{
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.num_generations, b.num_generations);
  EXPECT_EQ(a.total_env_steps, b.total_env_steps);
  EXPECT_EQ(a.budget_env_steps, b.budget_env_steps);
  EXPECT_EQ(a.problem, b.problem);
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.objective_names, b.objective_names);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
  {
    EXPECT_EQ(a.points[i].policy_id, b.points[i].policy_id);
    EXPECT_TRUE(sameBits(a.points[i].objectives, b.points[i].objectives));
    EXPECT_TRUE(sameBits(a.points[i].weight, b.points[i].weight));
    EXPECT_EQ(a.points[i].generation, b.points[i].generation);
  }
  EXPECT_EQ(a.hypervolume, b.hypervolume);
  EXPECT_EQ(a.sparsity, b.sparsity);
  EXPECT_EQ(a.reference_point, b.reference_point);
}

// The run after its warm-up stage, and the warm-up results.
struct Fixture
{
  pgmorl_evolution::Run run{ tinySettings() };
  std::vector<Task> tasks;
  std::vector<TaskResult> results;
  Fixture()
  {
    tasks = run.start([](const pgmorl::PolicyState& st) { return pgmorl_sim::evaluate(st, kProblem, 1, 3).mean_objectives; },
                      3);
    for (const Task& t : tasks)
      results.push_back(train(run, t));
    const auto base = run.reserveIds(tasks);
    std::vector<std::optional<TaskResult>> opt(results.begin(), results.end());
    run.finishStage(tasks, base, opt);
  }
};

const Fixture& fixture()
{
  static const Fixture f;
  return f;
}
}  // namespace

TEST(EvolutionConversions, TaskResultRoundTripIsBitExact)
{
  const TaskResult& r = fixture().results[2];
  ASSERT_EQ(r.states.size(), 2u);
  pgmorl_msgs::TaskResult msg;
  toMsg(r, msg, 40);
  ASSERT_EQ(msg.snapshots.size(), 2u);
  EXPECT_EQ(msg.snapshots[0].iteration, 1u);
  EXPECT_EQ(msg.snapshots[1].iteration, 2u);
  EXPECT_EQ(msg.snapshots[1].global_iteration, 41u);
  for (const auto& back : { fromMsg(msg), fromMsg(throughWire(msg)) })
  {
    ASSERT_EQ(back.objectives.size(), r.objectives.size());
    for (std::size_t i = 0; i < r.objectives.size(); ++i)
    {
      EXPECT_TRUE(sameBits(back.objectives[i], r.objectives[i]));
      EXPECT_TRUE(back.states[i] == r.states[i]);
    }
    EXPECT_EQ(back.env_steps, r.env_steps);
    EXPECT_EQ(back.eval_steps, r.eval_steps);
    // and it still fits its task
    EXPECT_EQ(fixture().run.checkResult(fixture().tasks[2], back), "");
  }
}

// A learner's snapshots carry their evaluation episodes' lengths: the result's eval_steps is their sum
// (gap filling counts them against the budget), and a length that is no step count is refused.
TEST(EvolutionConversions, EvaluationStepsAreTheSnapshotsEpisodeLengths)
{
  pgmorl_msgs::TaskResult msg;
  toMsg(fixture().results[0], msg);
  ASSERT_EQ(msg.snapshots.size(), 2u);
  msg.snapshots[0].episode_lengths = { 500, 123 };
  msg.snapshots[1].episode_lengths = { 77 };
  for (const auto& back : { fromMsg(msg), fromMsg(throughWire(msg)) })
    EXPECT_EQ(back.eval_steps, 700u);
  TaskResult r = fixture().results[0];
  r.eval_steps = 1234;
  pgmorl_msgs::TaskResult again;
  toMsg(r, again);
  EXPECT_EQ(fromMsg(again).eval_steps, 1234u);
  for (double bad_len : { 0.0, -3.0, 2.5, std::nan("") })
  {
    auto bad = msg;
    bad.snapshots[1].episode_lengths = { bad_len };
    try
    {
      fromMsg(bad);
      ADD_FAILURE() << "accepted an episode length of " << bad_len;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("iteration 2: episode_lengths[0]"), std::string::npos) << e.what();
    }
  }
}

TEST(EvolutionConversions, TaskResultRefusals)
{
  pgmorl_msgs::TaskResult msg;
  toMsg(fixture().results[0], msg);
  auto bad = msg;
  bad.snapshots[1].policy = pgmorl_msgs::PolicyState();  // the learner did not return this state
  try
  {
    fromMsg(bad);
    ADD_FAILURE() << "accepted a snapshot without state";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("iteration 2 lacks its policy state"), std::string::npos) << e.what();
  }
  bad = msg;
  bad.snapshots[0].policy.critic_params.pop_back();
  EXPECT_THROW(fromMsg(bad), std::invalid_argument);
  TaskResult uneven = fixture().results[0];
  uneven.states.pop_back();
  EXPECT_THROW(toMsg(uneven, msg), std::invalid_argument);
}

TEST(EvolutionConversions, FrontReportsOfTheRunAndTheirRoundTrip)
{
  const auto& run = fixture().run;
  const FrontReport a = archiveReport(run, 0);
  // the archive in archive order, weights and generations from the store, metrics recomputed
  const auto& entries = run.evolution().archive().entries();
  ASSERT_EQ(a.points.size(), entries.size());
  ASSERT_GT(a.points.size(), 0u);
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    EXPECT_EQ(a.points[i].policy_id, entries[i].id);
    EXPECT_EQ(a.points[i].objectives, entries[i].objectives);
    EXPECT_EQ(a.points[i].weight, run.policy(entries[i].id).weight);
    EXPECT_EQ(a.points[i].generation, 0u);
  }
  EXPECT_EQ(a.hypervolume, pgmorl::hypervolume(run.evolution().archive().objectives()));
  EXPECT_EQ(a.sparsity, pgmorl::sparsity(run.evolution().archive().objectives()));
  EXPECT_EQ(a.problem, kProblem);
  EXPECT_EQ(a.algorithm, "pgmorl");
  EXPECT_EQ(a.objective_names, run.settings().objective_names);
  EXPECT_EQ(a.total_env_steps, run.envSteps());
  EXPECT_EQ(a.budget_env_steps, run.budgetEnvSteps());
  EXPECT_EQ(a.num_generations, 2u);
  EXPECT_EQ(a.reference_point, (std::vector<double>{ 0.0, 0.0 }));
  // the population sorted by objective 1, as a multiset the population itself
  const FrontReport p = populationReport(run, 0);
  ASSERT_EQ(p.points.size(), run.evolution().population().size());
  for (std::size_t i = 1; i < p.points.size(); ++i)
    EXPECT_LE(p.points[i - 1].objectives[0], p.points[i].objectives[0]);
  std::vector<int64_t> ids, pop_ids;
  for (const auto& pt : p.points)
    ids.push_back(pt.policy_id);
  for (const auto& m : run.evolution().population())
    pop_ids.push_back(m.policy_id);
  std::sort(ids.begin(), ids.end());
  std::sort(pop_ids.begin(), pop_ids.end());
  EXPECT_EQ(ids, pop_ids);

  for (const FrontReport* r : { &a, &p })
  {
    pgmorl_msgs::ParetoFront msg;
    toMsg(*r, msg);
    expectSame(fromMsg(msg), *r);
    expectSame(fromMsg(throughWire(msg)), *r);
  }
}

// ~pick's request and answer: the defaults the service documents, and an answer of the run's own
// archive whose every field (the policy state bit for bit) survives the wire.
TEST(EvolutionConversions, PickRequestAndAnswer)
{
  pgmorl_msgs::PickPolicy::Request req;
  req.weight = { 0.25, 0.75 };
  req.normalized = true;
  req.blend_across = true;
  PickRequest q = fromMsg(throughWire(req));
  EXPECT_EQ(q.weight, req.weight);
  EXPECT_TRUE(q.objectives.empty());
  EXPECT_TRUE(q.normalized);
  EXPECT_FALSE(q.interpolate);
  EXPECT_TRUE(q.blend_across);
  EXPECT_EQ(q.tolerance, 0.05);  // "0 = 0.05"
  req.tolerance = 0.2;
  req.objectives = { 1.5, -2.0 };
  req.interpolate = true;
  q = fromMsg(req);
  EXPECT_EQ(q.tolerance, 0.2);
  EXPECT_EQ(q.objectives, req.objectives);
  EXPECT_TRUE(q.interpolate);

  const auto& run = fixture().run;
  PickArchive archive(kProblem, 2);
  archive.update(run);
  PickRequest by_weight;
  by_weight.weight = { 0.5, 0.5 };
  const PickResult r = archive.pick(by_weight);
  ASSERT_TRUE(r.success) << r.message;
  // the answer is the archived policy of largest utility, the weighted sum of the min-max
  // normalised objectives (brute force over the archive; the first of equals)
  const auto& entries = run.evolution().archive().entries();
  double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
  for (const auto& e : entries)
    for (int i = 0; i < 2; ++i)
      lo[i] = std::min(lo[i], e.objectives[i]), hi[i] = std::max(hi[i], e.objectives[i]);
  int64_t best = -1;
  double best_u = -1e300;
  for (const auto& e : entries)
  {
    double u = 0.0;
    for (int i = 0; i < 2; ++i)
      u += 0.5 * (e.objectives[i] - lo[i]) / (hi[i] > lo[i] ? hi[i] - lo[i] : 1.0);
    if (u > best_u)
      best_u = u, best = e.id;
  }
  EXPECT_EQ(r.policy_id, best);
  pgmorl_msgs::PickPolicy::Response res;
  toMsg(r, res);
  const pgmorl_msgs::PickPolicy::Response back = throughWire(res);
  EXPECT_TRUE(back.success);
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.policy_id, static_cast<uint64_t>(best));
  EXPECT_TRUE(sameBits(back.objectives, r.objectives));
  EXPECT_TRUE(sameBits(back.weight, run.policy(best).weight));
  EXPECT_EQ(back.generation, r.generation);
  EXPECT_EQ(back.score, r.score);
  EXPECT_EQ(back.interpolated, r.interpolated);
  EXPECT_EQ(back.num_families, static_cast<uint32_t>(r.num_families));
  const pgmorl::PolicyState st = pgmorl::fromMsg(back.policy);
  const pgmorl::PolicyState& want = run.policy(best).state;
  EXPECT_EQ(st.actor, want.actor);
  EXPECT_EQ(st.critic, want.critic);
  EXPECT_EQ(st.adam_step, want.adam_step);

  // an interpolated answer: corners, coefficients and families element by element
  PickRequest blend = by_weight;
  blend.interpolate = true;
  const PickResult b = archive.pick(blend);
  if (b.success && b.interpolated)
  {
    toMsg(b, res);
    const auto bb = throughWire(res);
    ASSERT_EQ(bb.corner_ids.size(), b.corner_ids.size());
    for (std::size_t i = 0; i < b.corner_ids.size(); ++i)
      EXPECT_EQ(bb.corner_ids[i], static_cast<uint64_t>(b.corner_ids[i]));
    EXPECT_TRUE(sameBits(bb.coefficients, b.coefficients));
    EXPECT_EQ(std::vector<int>(bb.corner_families.begin(), bb.corner_families.end()), b.corner_families);
    EXPECT_EQ(bb.between_families, b.between_families);
    EXPECT_TRUE(bb.interpolated);
  }
}

TEST(EvolutionConversions, FrontRefusals)
{
  pgmorl_msgs::ParetoFront good;
  toMsg(archiveReport(fixture().run, 0), good);
  auto expectReject = [&](const pgmorl_msgs::ParetoFront& bad, const char* field) {
    try
    {
      fromMsg(bad);
      ADD_FAILURE() << "accepted a bad " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto bad = good;
  bad.points[0].objectives.push_back(1.0);
  expectReject(bad, "points[0].objectives has 3 values, expected 2");
  bad = good;
  bad.points.back().weight.pop_back();
  expectReject(bad, "weight has 1 values");
  bad = good;
  bad.reference_point.clear();
  expectReject(bad, "reference_point has 0 values");
  bad = good;
  bad.points.back().weight.clear();  // a point whose policy is no longer held: no weight
  EXPECT_NO_THROW(fromMsg(bad));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
