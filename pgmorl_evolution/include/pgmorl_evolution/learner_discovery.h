#pragma once
// Learners that join and leave a running evolution, found through the ROS master's registry;
// ROS-free (evolution_node passes the master's list of published topics and reads parameters).
//
// Why the master and not an announce topic: every Task action server already registers
// `<ns>/feedback` (type pgmorl_msgs/TaskActionFeedback) with the master, so learners started by any
// launch file on any host are found without a line of their own, a learner that stops cleanly
// unregisters (and leaves the pool), and the one list every host shares is the master's. A learner
// killed outright stays registered (ROS 1 keeps a dead node's registrations), but its server is
// disconnected, which the LearnerPool already treats as a lost learner; a learner respawned under the
// same name connects again.
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace pgmorl_evolution {

struct PublishedTopic {
  std::string name;  // e.g. /host_a/learner_3/task/feedback
  std::string type;  // e.g. pgmorl_msgs/TaskActionFeedback
};

// The action namespaces of the Task action servers among `topics` (a topic `<ns>/feedback` of type
// pgmorl_msgs/TaskActionFeedback), sorted, each once.
std::vector<std::string> taskServers(const std::vector<PublishedTopic>& topics);

// Whether `action_ns` lies in the namespace `under` ("/" or "" take everything; "/host_a" takes
// /host_a/learner_0/task, not /host_ab/learner_0/task).
bool inNamespace(const std::string& action_ns, const std::string& under);

// The namespace of the learner_node that serves `action_ns` (it serves its action at ~task, so its
// parameters, ~problem included, are next to the action): /host_a/learner_3/task -> /host_a/learner_3.
std::string learnerNodeOf(const std::string& action_ns);

// "" if a learner configured with `learner_problem` (registry or file name) trains `run_problem`
// (a registry name), else why not; an unknown name is named as such.
std::string learnerProblemMismatch(const std::string& learner_problem, const std::string& run_problem);

class LearnerDiscovery {
 public:
  // "" to take the server `action_ns`, else why not (e.g. a learner of another problem).
  using Accept = std::function<std::string(const std::string& action_ns)>;

  struct Change {
    std::vector<std::string> joined;                            // to add to the pool
    std::vector<std::string> left;                              // to remove from it
    std::vector<std::pair<std::string, std::string>> refused;   // (server, why): newly refused ones
  };

  // fixed: the learners named at start (never reported as joined or left); under: only servers in
  // this namespace are considered; accept may be empty (take every server).
  LearnerDiscovery(std::vector<std::string> fixed, std::string under, Accept accept);

  // `servers`: the Task action servers the master lists now (taskServers). A listed server that is
  // neither fixed nor a member and is accepted joins; a member no longer listed leaves; a refused
  // one is reported once and asked again only after it was gone from the list (a restart).
  Change update(const std::vector<std::string>& servers);

  const std::set<std::string>& members() const { return joined_; }

 private:
  std::set<std::string> fixed_;
  std::string under_;
  Accept accept_;
  std::set<std::string> joined_;
  std::set<std::string> refused_;
};

}  // namespace pgmorl_evolution
