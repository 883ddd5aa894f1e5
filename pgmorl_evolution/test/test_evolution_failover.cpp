// rostest client of evolution_failover.test: a learner_node killed (SIGKILL) in the middle of a
// task loses that task to the other learner and the run completes with its full budget; and the
// evolution_node ~pick service: empty archive, nearest objectives (raw and range-normalised) and
// best-for-preference picks equal a brute-force search over the final published front, interpolated
// picks lie between two neighbours of the front with the coefficients that place them there, bad
// requests (length mismatch, NaN, both or neither given) are refused with a message.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/PickPolicy.h>
#include <pgmorl_msgs/TaskActionFeedback.h>

#include "pgmorl/test_support/wait_for.h"

namespace
{
using pgmorl::test_support::waitFor;

pgmorl_msgs::PickPolicy::Response callPick(const std::vector<double>& obj, const std::vector<double>& w,
                                           bool normalized = false, bool interpolate = false)
{
  pgmorl_msgs::PickPolicy srv;
  srv.request.objectives = obj;
  srv.request.weight = w;
  srv.request.normalized = normalized;
  srv.request.interpolate = interpolate;
  EXPECT_TRUE(ros::service::call("/evolution_node/pick", srv));
  return srv.response;
}

std::mutex mtx;
std::vector<pgmorl_msgs::ParetoFront> fronts;
std::vector<std::string> warnings;
std::atomic<int> feedbacks{ 0 };
}  // namespace

TEST(EvolutionFailover, KilledLearnerLosesItsTaskAndRunCompletesAndPickWorks)
{
  ros::NodeHandle nh;
  std::string out_dir;
  ASSERT_TRUE(ros::param::get("~output_dir", out_dir));

  // learner_1: a real learner_node process, started here so that its pid is known
  const pid_t learner = fork();
  if (learner == 0)
  {
    execlp("rosrun", "rosrun", "pgmorl_learner", "learner_node", "__name:=learner_1", "_problem:=MO-Swimmer-v2",
           "_in_process:=true", "_num_threads:=1", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(learner, 0);

  // the archive is empty until the gtest subscribes to the front (evolution_node waits for it)
  ASSERT_TRUE(ros::service::waitForService("/evolution_node/pick", ros::Duration(60.0)));
  {
    const auto r = callPick({ 1.0, 1.0 }, {});
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("archive is empty"), std::string::npos) << r.message;
  }

  auto log_sub = nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::LogConstPtr& m) {
    if (m->name == "/evolution_node" && m->level >= rosgraph_msgs::Log::WARN)
    {
      std::lock_guard<std::mutex> l(mtx);
      warnings.push_back(m->msg);
    }
  });
  auto fb_sub = nh.subscribe<pgmorl_msgs::TaskActionFeedback>(
      "/learner_1/task/feedback", 10, [learner](const pgmorl_msgs::TaskActionFeedbackConstPtr&) {
        if (feedbacks++ == 0)
          kill(learner, SIGKILL);  // in the middle of its first task (1 of its 2 iterations done)
      });
  // learner_1 is up (evolution_node connected to it before waiting for us): feedback connected first
  ASSERT_TRUE(waitFor([&fb_sub] { return fb_sub.getNumPublishers() > 0; }, 60.0));
  auto front_sub = nh.subscribe<pgmorl_msgs::ParetoFront>("/pgmorl/pareto_front", 10,
                                                          [&](const pgmorl_msgs::ParetoFrontConstPtr& m) {
                                                            std::lock_guard<std::mutex> l(mtx);
                                                            fronts.push_back(*m);
                                                          });
  const bool done = waitFor(
      [] {
        std::lock_guard<std::mutex> l(mtx);
        return !fronts.empty() && fronts.back().generation == fronts.back().num_generations;
      },
      250.0);
  int st = 0;
  EXPECT_EQ(waitpid(learner, &st, WNOHANG), learner);
  ASSERT_TRUE(done) << "the run did not complete";
  EXPECT_GE(feedbacks.load(), 1) << "learner_1 never ran a task";
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);

  pgmorl_msgs::ParetoFront last;
  {
    std::lock_guard<std::mutex> l(mtx);
    last = fronts.back();
    // the full budget: 6 tasks x 6 iterations x 128 steps x 2 envs, counted from results only
    EXPECT_EQ(last.total_env_steps, last.budget_env_steps);
    EXPECT_EQ(last.budget_env_steps, 6u * 6u * 128u * 2u);
    bool lost = false;
    for (const auto& w : warnings)
      lost = lost || (w.find("learner /learner_1/task lost") != std::string::npos);
    EXPECT_TRUE(lost) << "no 'lost' warning from evolution_node";
  }
  ASSERT_GT(last.points.size(), 1u);

  // ~pick against brute force over the final front
  const std::size_t m = 2;
  std::vector<double> lo(m, std::numeric_limits<double>::infinity()), hi(m, -lo[0]);
  for (const auto& p : last.points)
    for (std::size_t i = 0; i < m; ++i)
    {
      lo[i] = std::min(lo[i], p.objectives[i]);
      hi[i] = std::max(hi[i], p.objectives[i]);
    }
  auto range = [&](std::size_t i) { return hi[i] > lo[i] ? hi[i] - lo[i] : 1.0; };
  const std::vector<std::vector<double>> targets = { { 0.0, 0.0 }, { hi[0], hi[1] }, last.points[1].objectives,
                                                     { lo[0] + 0.3 * range(0), hi[1] + 5.0 } };
  for (bool normalized : { false, true })
    for (const auto& t : targets)
    {
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < last.points.size(); ++k)
      {
        double d = 0;
        for (std::size_t i = 0; i < m; ++i)
        {
          const double e = (last.points[k].objectives[i] - t[i]) / (normalized ? range(i) : 1.0);
          d += e * e;
        }
        if (std::sqrt(d) < best_d)
        {
          best_d = std::sqrt(d);
          best = k;
        }
      }
      const auto r = callPick(t, {}, normalized);
      ASSERT_TRUE(r.success) << r.message;
      EXPECT_EQ(r.policy_id, last.points[best].policy_id);
      EXPECT_EQ(r.objectives, last.points[best].objectives);
      EXPECT_NEAR(r.score, best_d, 1e-9 * (1 + best_d));
      EXPECT_EQ(r.weight, last.points[best].weight);
      EXPECT_EQ(r.generation, last.points[best].generation);
      EXPECT_NO_THROW(pgmorl::fromMsg(r.policy).validate());
      EXPECT_EQ(r.policy.obs_dim, 8u);
    }
  {
    const auto r = callPick(last.points[1].objectives, {});
    EXPECT_EQ(r.score, 0.0);
  }
  for (const std::vector<double>& w : std::vector<std::vector<double>>{ { 1, 0 }, { 0, 1 }, { 0.5, 0.5 }, { 2, 6 } })
  {
    const double sum = w[0] + w[1];
    std::size_t best = 0;
    double best_u = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < last.points.size(); ++k)
    {
      double u = 0;
      for (std::size_t i = 0; i < m; ++i)
        u += w[i] / sum * (last.points[k].objectives[i] - lo[i]) / range(i);
      if (u > best_u)
      {
        best_u = u;
        best = k;
      }
    }
    const auto r = callPick({}, w);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.policy_id, last.points[best].policy_id) << "weight " << w[0] << "," << w[1];
    EXPECT_NEAR(r.score, best_u, 1e-12);
  }

  // interpolated: the midpoint of two neighbours on the front (sorted by the first objective; the
  // small archive is one family) comes back as their half-and-half blend, and the front point of a
  // preference is the coefficient-weighted sum of its two corners, which are neighbours
  {
    std::vector<pgmorl_msgs::ObjectiveVector> sorted = last.points;
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.objectives[0] < b.objectives[0]; });
    const std::size_t k = sorted.size() / 2 - 1;  // sorted has >= 2 points
    const auto& a = sorted[k];
    const auto& b = sorted[k + 1];
    const std::vector<double> mid = { 0.5 * (a.objectives[0] + b.objectives[0]),
                                      0.5 * (a.objectives[1] + b.objectives[1]) };
    const auto r = callPick(mid, {}, false, true);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_TRUE(r.interpolated);
    EXPECT_FALSE(r.between_families);
    ASSERT_EQ(r.corner_ids.size(), 2u);
    EXPECT_TRUE((r.corner_ids[0] == a.policy_id && r.corner_ids[1] == b.policy_id) ||
                (r.corner_ids[0] == b.policy_id && r.corner_ids[1] == a.policy_id));
    EXPECT_NEAR(r.coefficients[0], 0.5, 1e-9);
    EXPECT_NEAR(r.objectives[0], mid[0], 1e-9 * (1 + std::fabs(mid[0])));
    EXPECT_NEAR(r.objectives[1], mid[1], 1e-9 * (1 + std::fabs(mid[1])));
    EXPECT_NEAR(r.score, 0.0, 1e-9);
    EXPECT_NO_THROW(pgmorl::fromMsg(r.policy).validate());
    EXPECT_EQ(r.policy.obs_dim, 8u);

    const auto p = callPick({}, { 0.5, 0.5 }, false, true);
    ASSERT_TRUE(p.success) << p.message;
    ASSERT_EQ(p.corner_ids.size(), 2u);
    std::vector<double> sum(2, 0.0), f0;
    for (std::size_t c = 0; c < 2; ++c)
      for (const auto& q : sorted)
        if (q.policy_id == p.corner_ids[c])
        {
          for (std::size_t i = 0; i < 2; ++i)
            sum[i] += p.coefficients[c] * q.objectives[i];
          f0.push_back(q.objectives[0]);
        }
    ASSERT_EQ(f0.size(), 2u);
    EXPECT_NEAR(p.objectives[0], sum[0], 1e-9 * (1 + std::fabs(sum[0])));
    EXPECT_NEAR(p.objectives[1], sum[1], 1e-9 * (1 + std::fabs(sum[1])));
    EXPECT_NEAR(p.coefficients[0] + p.coefficients[1], 1.0, 1e-12);
    for (const auto& q : sorted)  // no archived point lies between the two corners
      EXPECT_FALSE(q.objectives[0] > std::min(f0[0], f0[1]) && q.objectives[0] < std::max(f0[0], f0[1]));
  }

  // bad requests: refused with a message, the service keeps working
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad
  {
    std::vector<double> obj, w;
    std::string must;
  };
  for (const Bad& b : std::vector<Bad>{ { { 1, 2, 3 }, {}, "objectives has 3 entries but MO-Swimmer-v2 has 2" },
                                        { {}, { 1 }, "weight has 1 entries" },
                                        { { nan, 1 }, {}, "objectives[0] is not finite" },
                                        { {}, { 0.5, nan }, "weight[1] is not finite" },
                                        { {}, { 0, 0 }, "pickForPreference" },
                                        { {}, { -1, 2 }, "pickForPreference" },
                                        { { 1, 1 }, { 0.5, 0.5 }, "not both" },
                                        { {}, {}, "both are empty" } })
  {
    const auto r = callPick(b.obj, b.w);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find(b.must), std::string::npos) << "message lacks '" << b.must << "': " << r.message;
  }
  EXPECT_TRUE(callPick({ 1.0, 1.0 }, {}).success);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_evolution_failover");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
