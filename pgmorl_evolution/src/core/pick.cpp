// The ~pick service's archive copy and picks (pick.h).
#include "pgmorl_evolution/pick.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

namespace an = pgmorl::analysis;

PickArchive::PickArchive(std::string problem, int obj_dim, an::FamilyOptions families)
    : problem_(std::move(problem)),
      obj_dim_(static_cast<std::size_t>(obj_dim)),
      family_options_(std::move(families)),
      data_(std::make_shared<Data>()) {}

void PickArchive::update(pgmorl::Manifest archive, std::vector<pgmorl::PolicyState> states) {
  if (archive.entries.size() != states.size()) {
    throw std::invalid_argument("PickArchive::update: " + std::to_string(archive.entries.size()) + " entries but " +
                                std::to_string(states.size()) + " states");
  }
  auto d = std::make_shared<Data>();
  d->archive = std::move(archive);
  d->states = std::move(states);
  std::lock_guard<std::mutex> lock(mu_);
  data_ = std::move(d);
}

void PickArchive::update(pgmorl::Manifest archive, std::vector<pgmorl::PolicyState> states, std::vector<int> families) {
  if (families.size() != states.size())
    throw std::invalid_argument("PickArchive::update: " + std::to_string(families.size()) + " family labels for " +
                                std::to_string(states.size()) + " states");
  int k = 0;
  for (int f : families) {
    if (f < 0) throw std::invalid_argument("PickArchive::update: family label " + std::to_string(f) + " is negative");
    k = std::max(k, f + 1);
  }
  update(std::move(archive), std::move(states));
  std::shared_ptr<const Data> d = current();
  std::lock_guard<std::mutex> lock(d->mu);
  d->family = std::move(families);
  d->num_families = k;
}

void PickArchive::update(const Run& run) {
  std::vector<pgmorl::PolicyState> states;
  pgmorl::Manifest m = run.pickArchive(&states);
  update(std::move(m), std::move(states));
}

std::shared_ptr<const PickArchive::Data> PickArchive::current() const {
  std::lock_guard<std::mutex> lock(mu_);
  return data_;
}

std::size_t PickArchive::size() const { return current()->archive.entries.size(); }

PickResult PickArchive::pick(const PickRequest& req) const {
  const std::shared_ptr<const Data> data = current();
  const Data& d = *data;
  const pgmorl::Manifest& archive = d.archive;
  PickResult res;
  auto fail = [&](const std::string& why) {
    res = PickResult();
    res.message = why;
    return res;
  };
  const bool by_obj = !req.objectives.empty(), by_weight = !req.weight.empty();
  if (by_obj == by_weight)
    return fail(by_obj ? "give either objectives or weight, not both" : "give objectives or weight (both are empty)");
  const auto& v = by_obj ? req.objectives : req.weight;
  const char* what = by_obj ? "objectives" : "weight";
  if (v.size() != obj_dim_)
    return fail(std::string(what) + " has " + std::to_string(v.size()) + " entries but " + problem_ + " has " +
                std::to_string(obj_dim_) + " objectives");
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return fail(std::string(what) + "[" + std::to_string(i) + "] is not finite");
  if (archive.entries.empty()) return fail("the archive is empty (no generation has finished yet)");
  try {
    if (req.interpolate) {
      std::lock_guard<std::mutex> lock(d.mu);
      return interpolated(d, req, by_obj);
    }
    double score = 0.0;
    const std::size_t k = by_obj ? pgmorl::pickNearestObjectives(archive, v, req.normalized, &score)
                                 : pgmorl::pickForPreference(archive, v, &score);
    const auto& e = archive.entries[k];
    res.success = true;
    res.policy_id = e.policy_id;
    res.objectives = e.objectives;
    res.weight = e.weight;
    res.generation = static_cast<uint32_t>(e.generation);
    res.score = score;
    res.policy = d.states[k];
    std::ostringstream msg;
    msg << "policy " << e.policy_id << " of " << archive.entries.size() << " archived, "
        << (by_obj ? (req.normalized ? "normalised distance " : "distance ") : "utility ") << score;
    res.message = msg.str();
    return res;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

void PickArchive::computeFamilies(const Data& d) const {
  if (d.front) return;
  const std::size_t n = d.archive.entries.size();
  if (obj_dim_ != 2 && obj_dim_ != 3)
    throw std::invalid_argument("interpolation needs 2 or 3 objectives, " + problem_ + " has " +
                                std::to_string(obj_dim_));
  if (n < 2)
    throw std::invalid_argument("interpolation needs at least 2 archived policies, the archive has " +
                                std::to_string(n));
  std::vector<std::vector<double>> objectives;
  for (const auto& e : d.archive.entries) objectives.push_back(e.objectives);
  const bool tsne = family_options_.method == "tsne";
  if (d.family.size() == n) {
    // given with the archive (update with families)
  } else if (n < 3 || (tsne && !(static_cast<double>(n) - 1.0 > family_options_.tsne.perplexity))) {
    // too few policies to embed: one family
    d.family.assign(n, 0);
    d.num_families = 1;
  } else {
    const an::FamilyResult r = an::findFamilies(an::actorParameters(d.states), objectives, family_options_);
    d.family = r.family;
    d.num_families = r.k;
  }
  d.front.emplace(objectives, d.family);
}

PickResult PickArchive::interpolated(const Data& d, const PickRequest& req, bool by_obj) const {
  if (!(req.tolerance >= 0.0) || !std::isfinite(req.tolerance))
    throw std::invalid_argument("tolerance must be finite and >= 0, got " + std::to_string(req.tolerance));
  computeFamilies(d);
  const an::FrontLocation loc = by_obj ? d.front->locate(req.objectives) : d.front->locatePreference(req.weight);
  if (!loc.found)
    throw std::invalid_argument(by_obj ? "the target is off the continuous front (outside every family's "
                                         "segments/triangles and every boundary between families)"
                                       : "the preference direction misses the continuous front");
  if (by_obj && loc.offset > req.tolerance) {
    std::string near;
    for (double x : loc.on_front) near += (near.empty() ? "" : ",") + std::to_string(x);
    throw std::invalid_argument("the target lies " + std::to_string(loc.offset) +
                                " (normalised objectives) off the continuous front, more than the tolerance " +
                                std::to_string(req.tolerance) + "; the front point below it is " + near);
  }
  const an::FrontElement& el = *loc.element;
  PickResult res;
  res.interpolated = true;
  res.between_families = el.family < 0;
  res.num_families = d.num_families;
  res.coefficients = loc.coefficients;
  std::size_t top = 0;
  for (std::size_t k = 1; k < loc.coefficients.size(); ++k)
    if (loc.coefficients[k] > loc.coefficients[top]) top = k;
  std::vector<const pgmorl::PolicyState*> corners;
  res.weight.assign(obj_dim_, 0.0);
  for (std::size_t k = 0; k < el.vertices.size(); ++k) {
    const int v = el.vertices[k];
    corners.push_back(&d.states[v]);
    res.corner_ids.push_back(d.archive.entries[v].policy_id);
    res.corner_families.push_back(d.family[v]);
    for (std::size_t i = 0; i < obj_dim_; ++i) res.weight[i] += loc.coefficients[k] * d.archive.entries[v].weight[i];
  }
  const auto& top_entry = d.archive.entries[el.vertices[top]];
  res.policy_id = top_entry.policy_id;
  res.generation = static_cast<uint32_t>(top_entry.generation);
  res.objectives = loc.on_front;
  res.score = by_obj ? loc.offset : 0.0;
  const bool hard_switch = res.between_families && !req.blend_across;
  res.policy = hard_switch ? d.states[el.vertices[top]] : an::blendPolicies(corners, loc.coefficients);
  std::ostringstream msg;
  if (res.between_families) {
    msg << "the target falls between families (a hard switch between families is needed there); "
        << (req.blend_across ? "blended across families anyway (blend_across): expect large errors"
                             : "returned the corner policy of largest coefficient (blend_across blends instead)");
  } else {
    msg << "interpolated on the continuous front of family " << el.family << " of " << d.num_families;
  }
  msg << "; corners:";
  for (std::size_t k = 0; k < el.vertices.size(); ++k)
    msg << " policy " << res.corner_ids[k] << " x " << loc.coefficients[k];
  if (by_obj) msg << "; offset " << loc.offset << " (normalised)";
  res.message = msg.str();
  res.success = true;
  return res;
}

}  // namespace pgmorl_evolution
