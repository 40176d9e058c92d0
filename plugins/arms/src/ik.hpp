// Inverse kinematics: the solver interface, the nearest-solution choice, and the closed-form
// solver for Universal Robots arms (all 8 solutions).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "robot_model.hpp"

namespace graspflow::arms {

struct IkResult {
  bool ok = false;
  JointVector q;      // the chosen solution (when ok)
  std::string error;  // why there is none (when not ok)
};

class IkSolver {
 public:
  explicit IkSolver(RobotModel model) : model_(std::move(model)) {}
  virtual ~IkSolver() = default;
  const RobotModel& model() const { return model_; }

  // Every solution found for the TCP pose `tcp` (base frame), each joint in (-pi, pi] for revolute
  // joints, not yet checked against joint limits. `seed` steers redundant or singular joints.
  // Empty when the pose is unreachable; then `why` (if given) says why.
  virtual std::vector<JointVector> solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                             std::string* why = nullptr) const = 0;

  // The solution nearest to `reference` (sum of squared joint differences) after moving each
  // revolute joint by multiples of 2 pi to the value closest to the reference within its limits;
  // solutions with a joint that fits nowhere within the limits are dropped. The result is checked
  // against forward kinematics (position_tol metres, rotation_tol radians).
  IkResult nearest(const Eigen::Isometry3d& tcp, const JointVector& reference, double position_tol = 1e-6,
                   double rotation_tol = 1e-6) const;

 protected:
  RobotModel model_;
};

// Unwraps each revolute joint of q to the 2 pi multiple nearest `reference` within the model's
// limits. False when some joint has no such value.
bool unwrap_near(const RobotModel& model, const JointVector& reference, JointVector& q);

// An angle wrapped to (-pi, pi].
double wrap_angle(double a);
// A number with 4 significant digits, for the solvers' messages.
std::string ik_number(double v);

// Position (m) and rotation (rad) error between two poses.
// A tool pose: position p, tool z along `z`, tool x along `x` (orthogonalised against z).
Eigen::Isometry3d tool_pose(const Eigen::Vector3d& p, const Eigen::Vector3d& z, const Eigen::Vector3d& x);
// The TCP at (x, y, z) pointing down, its x axis turned by yaw_deg about the base z: the
// [x, y, z, yaw_deg] of station_pick's shot poses. Needs 4 values.
Eigen::Isometry3d downward_tool_pose(const std::vector<double>& xyz_yaw_deg);

double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// Closed-form IK of the UR family (three parallel middle axes, spherical-free wrist), derived as
// in K. P. Hawkins, "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms"
// (Georgia Tech, 2013): shoulder pan from the wrist-centre offset d4, wrist 2 from the z1 axis
// seen in the flange frame, wrist 3 from the same vector, then a planar two-link problem for
// shoulder lift and elbow, and wrist 1 from the remaining rotation. Up to 2 x 2 x 2 = 8 solutions.
class UrIkSolver : public IkSolver {
 public:
  // Throws std::invalid_argument when `model` does not have the UR DH structure.
  explicit UrIkSolver(RobotModel model);
  std::vector<JointVector> solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                     std::string* why = nullptr) const override;
  // Allocation-free core: writes up to 8 solutions (6 values each) into `out`, returns how many.
  // `flange` is the flange pose in DH frame 0; `q6_seed` is used at the wrist singularity.
  int solve_flange(const Eigen::Matrix4d& flange, double q6_seed, double out[8][6], std::string* why) const;

 private:
  double d1_, a2_, a3_, d4_, d5_, d6_;
  Eigen::Isometry3d base_inv_, tool_inv_;
};

// Numeric IK for any chain: damped least squares on the TCP pose error with a central-difference
// Jacobian, from the seed and then from seeded random restarts around it, joints clamped to their
// limits. One solution (the first that converges to 1e-7), none when no start converges.
class DlsIkSolver : public IkSolver {
 public:
  explicit DlsIkSolver(RobotModel model, int restarts = 20, int iterations = 300);
  std::vector<JointVector> solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                     std::string* why = nullptr) const override;

 private:
  int restarts_, iterations_;
};

// The solver for a model: closed form for the UR family (UrIkSolver) and the RT100
// (Rt100IkSolver, rt100_ik.hpp), KDL's LMA with the nearest member of the self-motion family for
// the WAM (name "wam": KdlIkSolver, kdl_ik.hpp), damped least squares (DlsIkSolver) otherwise.
std::shared_ptr<const IkSolver> make_ik_solver(const RobotModel& model);

}  // namespace graspflow::arms
