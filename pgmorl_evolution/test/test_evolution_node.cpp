// rostest client of evolution_node.test: a real tiny PGMORL run (MO-Swimmer-v2, warm-up + 2
// generations). Checks the latched fronts (one per stage, positive hypervolume equal to an
// independent recomputation from the points, mutually non-dominated points), that the bag
// written by `rosbag record` reads back with the same fronts, and the output folder (the
// reference's ep/objs.txt of the last stage, the manifest and loadable policy states).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <pgmorl/hypervolume.h>
#include <pgmorl/pareto.h>
#include <pgmorl/policy_state.h>
#include <pgmorl_msgs/GenerationStats.h>
#include <pgmorl_msgs/ParetoFront.h>

#include "pgmorl/test_support/wait_for.h"

namespace
{
bool fileExists(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

pgmorl::Front pointsOf(const pgmorl_msgs::ParetoFront& m)
{
  pgmorl::Front f;
  for (const auto& p : m.points)
    f.push_back(p.objectives);
  return f;
}

std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(item);
  return out;
}

// Waits for cond() up to `seconds`, spinning callbacks.
template <typename F>
bool waitFor(F cond, double seconds)
{
  return pgmorl::test_support::waitFor(cond, seconds, true, 20);
}
}  // namespace

TEST(EvolutionNode, TinyRunPublishesRecordsAndWrites)
{
  ros::NodeHandle nh, pnh("~");
  std::string out_dir, bag_path;
  ASSERT_TRUE(pnh.getParam("output_dir", out_dir));
  ASSERT_TRUE(pnh.getParam("bag", bag_path));

  std::vector<pgmorl_msgs::ParetoFront> fronts;
  std::vector<pgmorl_msgs::GenerationStats> stats;
  auto sub = nh.subscribe<pgmorl_msgs::ParetoFront>(
      "/pgmorl/pareto_front", 10, [&](const pgmorl_msgs::ParetoFront::ConstPtr& m) { fronts.push_back(*m); });
  auto sub2 = nh.subscribe<pgmorl_msgs::GenerationStats>(
      "/pgmorl/generation_stats", 10, [&](const pgmorl_msgs::GenerationStats::ConstPtr& m) { stats.push_back(*m); });

  // T_total 6 = warm-up 2 + generations of 2 and 2: stages 0, 1, 2
  ASSERT_TRUE(waitFor([&] { return !fronts.empty() && fronts.back().generation == 2; }, 150.0))
      << "no final front; got " << fronts.size() << " fronts";
  ASSERT_EQ(fronts.size(), 3u);
  for (std::size_t s = 0; s < fronts.size(); ++s)
  {
    const auto& f = fronts[s];
    EXPECT_EQ(f.generation, s);
    EXPECT_EQ(f.num_generations, 2u);
    EXPECT_EQ(f.problem, "MO-Swimmer-v2");
    EXPECT_EQ(f.algorithm, "pgmorl");
    ASSERT_FALSE(f.points.empty());
    const pgmorl::Front pts = pointsOf(f);
    // 6 tasks x 2 iterations x 128 x 2 env steps per stage
    EXPECT_EQ(f.total_env_steps, (s + 1) * 6u * 2u * 256u);
    EXPECT_EQ(f.budget_env_steps, 6u * 6u * 256u);
    EXPECT_GT(f.hypervolume, 0.0);
    EXPECT_NEAR(f.hypervolume, pgmorl::hypervolumeBruteForce(pts), 1e-9 * f.hypervolume);
    EXPECT_NEAR(f.sparsity, pgmorl::sparsity(pts), 1e-9 * (1.0 + f.sparsity));
    EXPECT_EQ(pgmorl::nonDominatedIndices(pts).size(), pts.size()) << "archive holds a dominated point";
    for (std::size_t i = 1; i < pts.size(); ++i)
      EXPECT_LE(pts[i - 1][0], pts[i][0]) << "points not sorted by objective 1";
    for (const auto& p : f.points)
    {
      ASSERT_EQ(p.weight.size(), 2u);
      EXPECT_NEAR(p.weight[0] + p.weight[1], 1.0, 1e-12);
      EXPECT_LE(p.generation, s);
      for (double v : p.objectives)
        EXPECT_GE(v, 0.0);
    }
    if (s > 0)  // the archive never loses hypervolume
    {
      EXPECT_GE(f.hypervolume, fronts[s - 1].hypervolume * (1.0 - 1e-12));
    }
  }
  ASSERT_TRUE(waitFor([&] { return stats.size() == 3; }, 60.0));
  EXPECT_EQ(stats.back().archive_size, fronts.back().points.size());
  EXPECT_DOUBLE_EQ(stats.back().hypervolume, fronts.back().hypervolume);

  // rosbag record -l 3 closes its bag after the third message per topic
  ASSERT_TRUE(waitFor([&] { return fileExists(bag_path); }, 60.0)) << bag_path << " was not closed";
  rosbag::Bag bag;
  bag.open(bag_path, rosbag::bagmode::Read);
  std::vector<pgmorl_msgs::ParetoFront> recorded;
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{ "/pgmorl/pareto_front" }));
  for (const rosbag::MessageInstance& mi : view)
  {
    auto m = mi.instantiate<pgmorl_msgs::ParetoFront>();
    ASSERT_TRUE(m != nullptr);
    recorded.push_back(*m);
  }
  bag.close();
  ASSERT_EQ(recorded.size(), fronts.size());
  for (std::size_t s = 0; s < fronts.size(); ++s)
  {
    EXPECT_EQ(recorded[s].generation, fronts[s].generation);
    EXPECT_EQ(recorded[s].hypervolume, fronts[s].hypervolume);
    ASSERT_EQ(recorded[s].points.size(), fronts[s].points.size());
    for (std::size_t i = 0; i < fronts[s].points.size(); ++i)
    {
      EXPECT_EQ(recorded[s].points[i].policy_id, fronts[s].points[i].policy_id);
      EXPECT_EQ(recorded[s].points[i].objectives, fronts[s].points[i].objectives);
    }
  }

  // reference text layout of the last stage (folder = cumulative iterations 6)
  const auto& last = fronts.back();
  std::ifstream ep(out_dir + "/6/ep/objs.txt");
  ASSERT_TRUE(ep.good()) << out_dir << "/6/ep/objs.txt missing";
  std::string line;
  std::size_t n = 0;
  while (std::getline(ep, line))
  {
    if (line.empty())
      continue;
    const auto cells = splitCsv(line);
    ASSERT_EQ(cells.size(), 2u);
    ASSERT_LT(n, last.points.size());
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(std::stod(cells[k]), last.points[n].objectives[k], 1e-6 * (1.0 + std::fabs(std::stod(cells[k]))));
    ++n;
  }
  EXPECT_EQ(n, last.points.size());

  // policies of the archive with a manifest, written after the last stage
  const std::string manifest = out_dir + "/policies/manifest.csv";
  // the manifest is renamed into place after every policy it names, so once it exists it is complete
  ASSERT_TRUE(waitFor([&] { return fileExists(manifest); }, 60.0));
  std::ifstream mf(manifest);
  ASSERT_TRUE(std::getline(mf, line));
  EXPECT_EQ(splitCsv(line).size(), 1u + 2u + 2u + 2u);
  n = 0;
  while (std::getline(mf, line))
  {
    const auto cells = splitCsv(line);
    ASSERT_EQ(cells.size(), 7u);
    ASSERT_LT(n, last.points.size());
    EXPECT_EQ(std::stoull(cells[0]), last.points[n].policy_id);
    EXPECT_NEAR(std::stod(cells[1]), last.points[n].objectives[0], 1e-9 * (1.0 + std::fabs(std::stod(cells[1]))));
    const pgmorl::PolicyState st = pgmorl::PolicyState::load(out_dir + "/policies/" + cells[6]);
    EXPECT_EQ(st.shape.obj_dim, 2);
    EXPECT_EQ(st.shape.obs_dim, 8);
    EXPECT_GT(st.adam_step, 0u) << "an archive member is a trained snapshot, not a fresh policy";
    ++n;
  }
  EXPECT_EQ(n, last.points.size());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_evolution_node");
  return RUN_ALL_TESTS();
}
