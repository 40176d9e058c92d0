// Closed-form inverse kinematics of the UMI RT100 (robot_model.hpp, umi_rt100()): a cylindrical
// column robot. The prismatic "zed" column sets the height, shoulder and elbow turn about vertical
// axes (a planar two-link arm), and the wrist yaw, pitch and roll set the orientation.
//
// Why it is closed form: the wrist axes meet in one point (the DH frames 3 and 4 have no offsets),
// so the wrist centre, found from the TCP pose alone (back along the flange z by the roll link d
// and the tool), fixes zed (its height) and shoulder/elbow (its horizontal position; two elbow
// branches). The flange orientation in the base is Rz(shoulder + elbow + yaw) * Rx(-pi/2) *
// Rz(pitch) * Rx(-pi/2) * Rz(roll): the tool axis gives cos(pitch) (its vertical part, two signs
// of sin(pitch)) and the sum of the vertical angles, the rest of the rotation gives roll.
//
// Tool pointing straight down (sin(pitch) = 0, every top grasp) is the wrist singularity: only
// roll - (shoulder + elbow + yaw) is fixed. Then the yaw is the seed's (so the wrist does not
// spin) and a second candidate has the yaw at 0; nearest() picks between them.
#pragma once

#include "ik.hpp"

namespace graspflow::arms {

class Rt100IkSolver : public IkSolver {
 public:
  // Throws std::invalid_argument when `model` does not have the RT100 DH structure (prismatic
  // joint 1; joints 2 and 3 with parallel vertical axes; yaw and pitch twisted by -pi/2 without
  // offsets; roll with its link length along its axis).
  explicit Rt100IkSolver(RobotModel model);
  std::vector<JointVector> solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                     std::string* why = nullptr) const override;

 private:
  double a1_, a2_;      // shoulder and elbow link lengths
  double d_fixed_;      // the constant heights of the chain (zed's offset and the revolute d's)
  double d_roll_;       // wrist centre to flange, along the flange z
  Eigen::Isometry3d base_inv_, tool_inv_;
};

}  // namespace graspflow::arms
