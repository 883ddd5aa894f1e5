// A problem's state as standard robot messages carry it, and back (robot_io.h).
#include "pgmorl_sim/robot_io.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace pgmorl_sim {

RobotLayout robotLayout(const ProblemInfo& info, const mjModel* m) {
  RobotLayout l;
  for (int j = 0; j < m->njnt; ++j) {
    const char* nm = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string name = nm ? nm : "joint" + std::to_string(j);
    switch (m->jnt_type[j]) {
      case mjJNT_HINGE:
      case mjJNT_SLIDE:
        l.joint_names.push_back(name);
        l.joint_qpos.push_back(m->jnt_qposadr[j]);
        l.joint_dof.push_back(m->jnt_dofadr[j]);
        break;
      case mjJNT_FREE: {
        const int b = m->jnt_bodyid[j];
        if (m->body_parentid[b] != 0 || l.has_root)
          throw std::invalid_argument("robotLayout: " + info.name + ": free joint " + name +
                                      " is not the root of the robot (only one free joint on a body of the world is supported)");
        l.has_root = true;
        const char* bn = mj_id2name(m, mjOBJ_BODY, b);
        l.root_body = bn ? bn : "body" + std::to_string(b);
        l.root_qpos = m->jnt_qposadr[j];
        l.root_dof = m->jnt_dofadr[j];
        break;
      }
      default:
        throw std::invalid_argument("robotLayout: " + info.name + ": joint " + name +
                                    " is a ball joint, which JointState cannot carry");
    }
  }
  mjData* d = mj_makeData(m);
  try {
    for (const std::string& f : info.extra_obs_fields) {
      int n = 0;
      dataField(m, d, f, &n);
      l.extra_fields.push_back(f);
      l.extra_sizes.push_back(n);
    }
  } catch (...) {
    mj_deleteData(d);
    throw;
  }
  mj_deleteData(d);
  return l;
}

void readJoints(const RobotLayout& l, const mjData* d, std::vector<double>& pos, std::vector<double>& vel) {
  const size_t n = l.joint_names.size();
  pos.resize(n);
  vel.resize(n);
  for (size_t k = 0; k < n; ++k) {
    pos[k] = d->qpos[l.joint_qpos[k]];
    vel[k] = d->qvel[l.joint_dof[k]];
  }
}

RootState readRoot(const RobotLayout& l, const mjData* d) {
  RootState r;
  if (!l.has_root) return r;
  const double* q = d->qpos + l.root_qpos;
  const double* v = d->qvel + l.root_dof;
  std::copy(q, q + 3, r.position);
  std::copy(q + 3, q + 7, r.quat);
  double R[9];
  mju_quat2Mat(R, r.quat);
  mju_mulMatTVec(r.linear, R, v, 3, 3);  // world -> body
  std::copy(v + 3, v + 6, r.angular);    // MuJoCo's angular velocity is already in the body frame
  return r;
}

std::vector<std::vector<double>> readExtras(const RobotLayout& l, const mjModel* m, mjData* d) {
  std::vector<std::vector<double>> out;
  for (const std::string& f : l.extra_fields) {
    int n = 0;
    const double* p = dataField(m, d, f, &n);
    out.emplace_back(p, p + n);
  }
  return out;
}

ObservationBuilder::ObservationBuilder(const std::string& problem, std::shared_ptr<const mjModel> model)
    : env_(makeEnv(problem, std::move(model))) {
  layout_ = robotLayout(env_->info(), env_->model());
  const mjModel* m = env_->model();
  qpos_.assign(m->qpos0, m->qpos0 + m->nq);
  qvel_.assign(m->nv, 0.0);
  for (int n : layout_.extra_sizes) extras_.emplace_back(n, 0.0);
  have_root_ = !layout_.has_root;
  have_extras_ = layout_.extra_fields.empty();
}

void ObservationBuilder::setJoints(const std::vector<std::string>& names, const std::vector<double>& pos,
                                   const std::vector<double>& vel) {
  const std::string& p = info().name;
  const size_t n = layout_.joint_names.size();
  if (names.size() != n || pos.size() != n || vel.size() != n)
    throw std::invalid_argument("joint state has " + std::to_string(names.size()) + " names, " +
                                std::to_string(pos.size()) + " positions and " + std::to_string(vel.size()) +
                                " velocities but " + p + " has " + std::to_string(n) + " joints");
  if (names != last_names_) {
    std::unordered_map<std::string, int> index;
    for (size_t k = 0; k < n; ++k) index[layout_.joint_names[k]] = static_cast<int>(k);
    std::vector<int> order(n, -1);
    std::vector<bool> seen(n, false);
    for (size_t i = 0; i < n; ++i) {
      const auto it = index.find(names[i]);
      if (it == index.end()) {
        std::string known;
        for (const auto& j : layout_.joint_names) known += (known.empty() ? "" : ", ") + j;
        throw std::invalid_argument("joint state names a joint '" + names[i] + "' that " + p +
                                    " does not have (its joints: " + known + ")");
      }
      if (seen[it->second]) throw std::invalid_argument("joint state names joint '" + names[i] + "' twice");
      seen[it->second] = true;
      order[i] = it->second;
    }
    last_names_ = names;
    order_ = order;
  }
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(pos[i]) || !std::isfinite(vel[i]))
      throw std::invalid_argument("joint state of joint '" + names[i] + "' is not finite");
  for (size_t i = 0; i < n; ++i) {
    const int k = order_[i];
    qpos_[layout_.joint_qpos[k]] = pos[i];
    qvel_[layout_.joint_dof[k]] = vel[i];
  }
  have_joints_ = true;
}

void ObservationBuilder::setRoot(const RootState& r) {
  if (!layout_.has_root)
    throw std::invalid_argument(info().name + " has no free root; it takes no odometry");
  const double* all[] = {r.position, r.quat, r.linear, r.angular};
  const int sizes[] = {3, 4, 3, 3};
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < sizes[a]; ++i)
      if (!std::isfinite(all[a][i])) throw std::invalid_argument("odometry of " + info().name + " is not finite");
  const double norm = std::sqrt(r.quat[0] * r.quat[0] + r.quat[1] * r.quat[1] + r.quat[2] * r.quat[2] +
                                r.quat[3] * r.quat[3]);
  if (!(std::abs(norm - 1.0) < 1e-6))
    throw std::invalid_argument("odometry orientation of " + info().name + " is not a unit quaternion (norm " +
                                std::to_string(norm) + ")");
  double* q = qpos_.data() + layout_.root_qpos;
  double* v = qvel_.data() + layout_.root_dof;
  std::copy(r.position, r.position + 3, q);
  std::copy(r.quat, r.quat + 4, q + 3);
  double R[9];
  mju_quat2Mat(R, r.quat);
  mju_mulMatVec(v, R, r.linear, 3, 3);  // body -> world, as MuJoCo's free joint keeps it
  std::copy(r.angular, r.angular + 3, v + 3);
  have_root_ = true;
}

void ObservationBuilder::setExtras(const std::vector<std::string>& fields, const std::vector<unsigned>& sizes,
                                   const std::vector<double>& data) {
  const std::string& p = info().name;
  const size_t n = layout_.extra_fields.size();
  if (fields.size() != n || sizes.size() != n)
    throw std::invalid_argument("extra observation has " + std::to_string(fields.size()) + " fields and " +
                                std::to_string(sizes.size()) + " sizes but " + p + " observes " + std::to_string(n) +
                                " extra fields");
  std::vector<size_t> offset(n), slot(n);
  std::vector<bool> seen(n, false);
  size_t total = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto it = std::find(layout_.extra_fields.begin(), layout_.extra_fields.end(), fields[i]);
    if (it == layout_.extra_fields.end())
      throw std::invalid_argument("extra observation field '" + fields[i] + "' is not one that " + p + " observes");
    const size_t k = static_cast<size_t>(it - layout_.extra_fields.begin());
    if (seen[k]) throw std::invalid_argument("extra observation gives field '" + fields[i] + "' twice");
    seen[k] = true;
    if (static_cast<int>(sizes[i]) != layout_.extra_sizes[k])
      throw std::invalid_argument("extra observation field '" + fields[i] + "' has " + std::to_string(sizes[i]) +
                                  " values but " + p + " needs " + std::to_string(layout_.extra_sizes[k]));
    slot[i] = k;
    offset[i] = total;
    total += sizes[i];
  }
  if (data.size() != total)
    throw std::invalid_argument("extra observation has " + std::to_string(data.size()) + " values, its sizes add up to " +
                                std::to_string(total));
  for (double x : data)
    if (!std::isfinite(x)) throw std::invalid_argument("extra observation of " + p + " is not finite");
  for (size_t i = 0; i < n; ++i)
    std::copy(data.begin() + offset[i], data.begin() + offset[i] + sizes[i], extras_[slot[i]].begin());
  have_extras_ = true;
}

bool ObservationBuilder::complete() const { return have_joints_ && have_root_ && have_extras_; }

void ObservationBuilder::observe(double* obs) {
  if (!have_joints_) throw std::logic_error("no joint state received yet for " + info().name);
  if (!have_root_) throw std::logic_error("no odometry of the root received yet for " + info().name);
  if (!have_extras_) throw std::logic_error("no extra observation received yet for " + info().name);
  env_->observeFrom(qpos_.data(), qvel_.data(), extras_, obs);
}

std::vector<GeomPose> geomPoses(const mjModel* m, mjData* d, const std::vector<double>& qpos) {
  if (static_cast<int>(qpos.size()) != m->nq)
    throw std::invalid_argument("geomPoses: " + std::to_string(qpos.size()) + " positions for nq " + std::to_string(m->nq));
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  mj_kinematics(m, d);
  std::vector<GeomPose> out(m->ngeom);
  for (int g = 0; g < m->ngeom; ++g) {
    GeomPose& p = out[g];
    p.type = m->geom_type[g];
    std::copy(d->geom_xpos + 3 * g, d->geom_xpos + 3 * g + 3, p.pos);
    mju_mat2Quat(p.quat, d->geom_xmat + 9 * g);
    std::copy(m->geom_size + 3 * g, m->geom_size + 3 * g + 3, p.size);
    std::copy(m->geom_rgba + 4 * g, m->geom_rgba + 4 * g + 4, p.rgba);
  }
  return out;
}

}  // namespace pgmorl_sim
