#pragma once
// What evolution_node's ~pick service answers, ROS-free: a copy of the run's archive (as of the
// last finished stage) and the pick over it. Either the archived policy nearest an objective
// vector or best for a preference (pgmorl/policy_pick.h, as pgmorl_pick does), or, with
// `interpolate`, a policy anywhere on the continuous front of the archive's policy families
// (pgmorl/analysis: families by t-SNE + k-means over the actors' parameters, computed from the
// current archive at the first such request after each stage; segments or triangles per family;
// the corners' parameters blended), as `pgmorl_pick --interpolate` does from a run's folder.
// Thread-safe: update() (the main thread) swaps in a new copy under a short lock; pick() (the
// service thread) works on the copy it found, so a long family computation never holds up update().
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/analysis/families.h"
#include "pgmorl/policy_pick.h"
#include "pgmorl/policy_state.h"

namespace pgmorl_evolution {

class Run;

struct PickRequest {
  std::vector<double> objectives;  // target F (obj_dim entries); empty = pick by weight
  std::vector<double> weight;      // preference (obj_dim entries, >= 0, sum > 0)
  bool normalized = false;         // nearest archived policy: divide each objective by its range first
  bool interpolate = false;        // a policy on the continuous front instead of an archived one
  bool blend_across = false;       // interpolate: blend across families where the target falls between them
  double tolerance = 0.05;         // interpolate by objectives: largest normalised distance off the front [-]
};

struct PickResult {
  bool success = false;
  std::string message;             // why it failed, or what was picked
  int64_t policy_id = -1;          // the archived policy; interpolated: the corner of largest coefficient
  std::vector<double> objectives;  // its F; interpolated: the front point sum_k c_k F(corner_k)
  std::vector<double> weight;      // its task's weight; interpolated: sum_k c_k w(corner_k)
  uint32_t generation = 0;         // its stage; interpolated: the top corner's
  double score = 0.0;              // distance / utility; interpolated by objectives: offset off the front
  pgmorl::PolicyState policy;      // its full state; interpolated: the blended state
  // interpolated only
  bool interpolated = false;
  bool between_families = false;   // the target lies on a boundary between families (a hard switch)
  std::vector<int64_t> corner_ids;        // the element's archived policies
  std::vector<double> coefficients;       // their barycentric coefficients
  std::vector<int> corner_families;       // their families
  int num_families = 0;                   // families of the archive
};

class PickArchive {
 public:
  // obj_dim and the problem's name are for the request checks and their messages. Families:
  // `families` (the paper's Table 6 t-SNE defaults unless given); an archive of fewer policies
  // than the t-SNE perplexity needs (n - 1 <= perplexity) is one family.
  PickArchive(std::string problem, int obj_dim,
              pgmorl::analysis::FamilyOptions families = pgmorl::analysis::FamilyOptions());

  // Replaces the copy: the archive as a manifest (files empty) and the states in the same order.
  // Throws std::invalid_argument when the sizes differ.
  void update(pgmorl::Manifest archive, std::vector<pgmorl::PolicyState> states);
  void update(const Run& run);
  // Same with the family of each entry given (e.g. pgmorl_analyze's families.csv: labels >= 0, one
  // per entry) instead of computed at the first interpolated request.
  void update(pgmorl::Manifest archive, std::vector<pgmorl::PolicyState> states, std::vector<int> families);

  // Never throws for a bad request: success false and a message that names the problem.
  PickResult pick(const PickRequest& request) const;

  std::size_t size() const;

 private:
  struct Data {
    pgmorl::Manifest archive;
    std::vector<pgmorl::PolicyState> states;
    // computed at the first interpolated request (guarded by mu)
    mutable std::mutex mu;
    mutable std::vector<int> family;
    mutable int num_families = 0;
    mutable std::optional<pgmorl::analysis::ContinuousFront> front;
  };
  std::shared_ptr<const Data> current() const;
  PickResult interpolated(const Data& d, const PickRequest& r, bool by_obj) const;  // d.mu held
  void computeFamilies(const Data& d) const;                                        // d.mu held

  std::string problem_;
  std::size_t obj_dim_;
  pgmorl::analysis::FamilyOptions family_options_;
  mutable std::mutex mu_;             // guards data_ (the pointer only)
  std::shared_ptr<const Data> data_;  // never null
};

}  // namespace pgmorl_evolution
