#pragma once
// A problem's MuJoCo state as a robot's standard messages carry it, and back (ROS-free).
//
// Joints: every hinge and slide joint of the model, by its MuJoCo name, one position (qpos) and
// one velocity (qvel) each (sensor_msgs/JointState). A free joint on a body of the world is the
// robot's root and travels as odometry (nav_msgs/Odometry): position and orientation in the world
// frame, and - ROS's convention, twist in the child (body) frame - linear and angular velocity in
// the body frame. MuJoCo keeps a free joint's linear velocity in the world frame and its angular
// velocity in the body frame, so only the linear part is rotated: v_body = R^T v_world out,
// v_world = R v_body back, R the root's orientation matrix. That round trip costs at most a few
// ulps, which is why only problems without a free root (the planar ones) reproduce their
// observations bit for bit; Ant and Humanoid agree to about 1e-15 relative in the root velocity.
// Extra fields (ProblemInfo::extra_obs_fields, e.g. Humanoid's cinert) travel whole, by name.
// Ball joints (none in the shipped problems) are refused.
#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "pgmorl_sim/env.h"

namespace pgmorl_sim {

struct RobotLayout {
  std::vector<std::string> joint_names;  // hinge and slide joints in model order
  std::vector<int> joint_qpos, joint_dof;  // their qpos and qvel addresses
  bool has_root = false;                 // the model has a free root joint (odometry needed)
  std::string root_body;                 // its body's name (odometry child_frame_id)
  int root_qpos = 0, root_dof = 0;       // its qpos (7) and qvel (6) addresses
  std::vector<std::string> extra_fields; // the problem's extra observed mjData fields
  std::vector<int> extra_sizes;          // their sizes [values]
};
// Throws std::invalid_argument naming the problem and joint for a ball joint or a free joint that
// is not the root.
RobotLayout robotLayout(const ProblemInfo& info, const mjModel* m);

// The root in ROS's convention: position [m] and orientation (w, x, y, z) in the world frame,
// linear [m/s] and angular [rad/s] velocity in the body frame.
struct RootState {
  double position[3] = {0, 0, 0};
  double quat[4] = {1, 0, 0, 0};
  double linear[3] = {0, 0, 0};
  double angular[3] = {0, 0, 0};
};

// Robot side (what a driver publishes): joint positions and velocities in layout order, the
// root, the extra fields (each whole, in layout order).
void readJoints(const RobotLayout& l, const mjData* d, std::vector<double>& pos, std::vector<double>& vel);
RootState readRoot(const RobotLayout& l, const mjData* d);
std::vector<std::vector<double>> readExtras(const RobotLayout& l, const mjModel* m, mjData* d);

// Controller side: collects the parts of one observation and has the problem make it
// (Env::observeFrom on an env kept for observing). Each set* call checks its input completely
// before it changes anything, so a bad message leaves the previous state in place; errors are
// std::invalid_argument naming the problem and what is wrong. Not thread-safe.
class ObservationBuilder {
 public:
  // model: nullptr loads the problem's registry model.
  explicit ObservationBuilder(const std::string& problem, std::shared_ptr<const mjModel> model = nullptr);
  const ProblemInfo& info() const { return env_->info(); }
  const RobotLayout& layout() const { return layout_; }
  // names: every joint of the layout exactly once, any order; positions and velocities alike.
  void setJoints(const std::vector<std::string>& names, const std::vector<double>& pos,
                 const std::vector<double>& vel);
  void setRoot(const RootState& r);  // refused (invalid_argument) when the problem has no free root
  // fields: the layout's extra fields in any order, with sizes; data their values concatenated.
  void setExtras(const std::vector<std::string>& fields, const std::vector<unsigned>& sizes,
                 const std::vector<double>& data);
  // Whether every part the problem needs has been given at least once.
  bool complete() const;
  // obs[obs_dim] from the parts last given; std::logic_error naming the missing part when incomplete.
  void observe(double* obs);
  // The positions last given, as MuJoCo's qpos[nq] (the model's qpos0 where nothing was given yet).
  const std::vector<double>& qpos() const { return qpos_; }

 private:
  std::unique_ptr<Env> env_;
  RobotLayout layout_;
  std::vector<double> qpos_, qvel_;
  std::vector<std::vector<double>> extras_;
  std::vector<std::string> last_names_;  // the joint order of the last message
  std::vector<int> order_;               // its permutation onto the layout
  bool have_joints_ = false, have_root_ = false, have_extras_ = false;
};

// One geom of the model placed by forward kinematics, for drawing (robot_markers).
struct GeomPose {
  int type = 0;                 // mjtGeom
  double pos[3] = {0, 0, 0};    // world position [m]
  double quat[4] = {1, 0, 0, 0};  // world orientation (w, x, y, z)
  double size[3] = {0, 0, 0};   // MuJoCo's geom_size
  float rgba[4] = {1, 1, 1, 1};
};
// Every geom at positions qpos[nq] (mj_kinematics on d, which it overwrites).
std::vector<GeomPose> geomPoses(const mjModel* m, mjData* d, const std::vector<double>& qpos);

}  // namespace pgmorl_sim
