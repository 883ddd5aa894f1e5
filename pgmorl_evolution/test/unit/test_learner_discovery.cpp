// LearnerDiscovery without a master: the Task servers among published topics (as the master lists
// them), the namespace filter, the learner's node namespace, the problem check against the
// simulator's registry, and the join/leave changes over a sequence of listings (a learner host
// started, a second one, one stopped cleanly, a learner of another problem, a restart).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pgmorl_evolution/learner_discovery.h"

using namespace pgmorl_evolution;

namespace {
using Names = std::vector<std::string>;

// what the master lists for one learner_node serving <ns>/task and its sim_node
std::vector<PublishedTopic> learnerTopics(const std::string& node) {
  const std::string a = node + "/task";
  return {{a + "/feedback", "pgmorl_msgs/TaskActionFeedback"},
          {a + "/status", "actionlib_msgs/GoalStatusArray"},
          {a + "/result", "pgmorl_msgs/TaskActionResult"},
          {node + "/rosout_agg_dummy", "rosgraph_msgs/Log"}};
}
}  // namespace

TEST(LearnerDiscovery, TaskServersAreTheNamespacesOfTaskFeedbackTopics) {
  std::vector<PublishedTopic> topics = {{"/rosout", "rosgraph_msgs/Log"},
                                        {"/pgmorl/pareto_front", "pgmorl_msgs/ParetoFront"},
                                        // another action's feedback, and a Task feedback under another name
                                        {"/other/feedback", "actionlib_tutorials/FibonacciActionFeedback"},
                                        {"/odd/feedback_copy", "pgmorl_msgs/TaskActionFeedback"},
                                        {"/feedback", "pgmorl_msgs/TaskActionFeedback"}};
  for (const auto& node : {"/hb/learner_1", "/learner_0", "/hb/learner_0"}) {
    for (const auto& t : learnerTopics(node)) topics.push_back(t);
  }
  topics.push_back({"/learner_0/task/feedback", "pgmorl_msgs/TaskActionFeedback"});  // listed twice
  EXPECT_EQ(taskServers(topics), (Names{"/hb/learner_0/task", "/hb/learner_1/task", "/learner_0/task"}));
  EXPECT_TRUE(taskServers({}).empty());
}

TEST(LearnerDiscovery, NamespaceAndNodeOfALearner) {
  EXPECT_TRUE(inNamespace("/hb/learner_0/task", "/"));
  EXPECT_TRUE(inNamespace("/hb/learner_0/task", ""));
  EXPECT_TRUE(inNamespace("/hb/learner_0/task", "/hb"));
  EXPECT_TRUE(inNamespace("/hb/learner_0/task", "/hb/"));
  EXPECT_FALSE(inNamespace("/hbx/learner_0/task", "/hb"));
  EXPECT_FALSE(inNamespace("/hb", "/hb"));
  EXPECT_FALSE(inNamespace("/learner_0/task", "/hb"));
  EXPECT_EQ(learnerNodeOf("/hb/learner_3/task"), "/hb/learner_3");
  EXPECT_EQ(learnerNodeOf("/learner_0/task"), "/learner_0");
  EXPECT_EQ(learnerNodeOf("/task"), "/");
}

TEST(LearnerDiscovery, ProblemOfALearnerAgainstTheRun) {
  EXPECT_EQ(learnerProblemMismatch("MO-Hopper-v3", "MO-Hopper-v3"), "");
  EXPECT_EQ(learnerProblemMismatch("hopper_v3", "MO-Hopper-v3"), "");  // the launch files' file names
  EXPECT_EQ(learnerProblemMismatch("hopper_v2", "MO-Hopper-v3"), "it trains MO-Hopper-v2, this run MO-Hopper-v3");
  EXPECT_NE(learnerProblemMismatch("hoppr_v3", "MO-Hopper-v3").find("'hoppr_v3', which is not a known problem"),
            std::string::npos);
}

TEST(LearnerDiscovery, LearnersJoinLeaveAndAreRefusedOnce) {
  int asked = 0;
  LearnerDiscovery d({"/learner_0/task", "/learner_1/task"}, "/", [&](const std::string& ns) -> std::string {
    ++asked;
    return ns.rfind("/wrong", 0) == 0 ? "it trains MO-Hopper-v2" : "";
  });
  // only the fixed learners: nothing changes
  auto c = d.update({"/learner_0/task", "/learner_1/task"});
  EXPECT_TRUE(c.joined.empty() && c.left.empty() && c.refused.empty());
  EXPECT_EQ(asked, 0);
  // host b starts two learners, and a learner of another problem appears
  c = d.update({"/hb/learner_0/task", "/hb/learner_1/task", "/learner_0/task", "/learner_1/task", "/wrong/learner_0/task"});
  EXPECT_EQ(c.joined, (Names{"/hb/learner_0/task", "/hb/learner_1/task"}));
  EXPECT_TRUE(c.left.empty());
  ASSERT_EQ(c.refused.size(), 1u);
  EXPECT_EQ(c.refused[0].first, "/wrong/learner_0/task");
  EXPECT_EQ(c.refused[0].second, "it trains MO-Hopper-v2");
  EXPECT_EQ(asked, 3);
  // the same listing again: no change, nobody asked again (the refused one is not reported twice)
  c = d.update({"/hb/learner_0/task", "/hb/learner_1/task", "/learner_0/task", "/learner_1/task", "/wrong/learner_0/task"});
  EXPECT_TRUE(c.joined.empty() && c.left.empty() && c.refused.empty());
  EXPECT_EQ(asked, 3);
  EXPECT_EQ(d.members(), (std::set<std::string>{"/hb/learner_0/task", "/hb/learner_1/task"}));
  // hb/learner_1 stops cleanly and the wrong one goes; a fixed learner missing is not "left"
  c = d.update({"/hb/learner_0/task", "/learner_1/task"});
  EXPECT_TRUE(c.joined.empty());
  EXPECT_EQ(c.left, (Names{"/hb/learner_1/task"}));
  EXPECT_TRUE(c.refused.empty());
  // both come back (restarted): hb/learner_1 joins again, the wrong one is asked (and refused) again
  c = d.update({"/hb/learner_0/task", "/hb/learner_1/task", "/learner_1/task", "/wrong/learner_0/task"});
  EXPECT_EQ(c.joined, (Names{"/hb/learner_1/task"}));
  EXPECT_EQ(c.refused.size(), 1u);
  EXPECT_EQ(asked, 5);
}

TEST(LearnerDiscovery, OnlyServersInTheGivenNamespace) {
  LearnerDiscovery d({}, "/run_a", nullptr);  // no check: every server in /run_a is taken
  const auto c = d.update({"/run_a/hb/learner_0/task", "/run_b/learner_0/task", "/learner_0/task", "/run_ab/l/task"});
  EXPECT_EQ(c.joined, (Names{"/run_a/hb/learner_0/task"}));
  EXPECT_TRUE(c.refused.empty());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
