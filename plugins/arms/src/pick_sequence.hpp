// The top-grasp pick of seed 001 (UR5 + Robotiq 2F-85): ready -> open -> straight line to the
// pre-grasp pose pregrasp_height above the target (the thesis' z + 0.27) -> straight descent to
// the grasp -> close -> straight retreat to the pre-grasp pose -> back to ready.
//
// The whole sequence is planned and every trajectory checked by the guard before the first
// motion, so an unreachable or out-of-workspace target moves nothing.
#pragma once

#include <string>
#include <vector>

#include "arm_backend.hpp"
#include "ik.hpp"

namespace graspflow::arms {

struct PickConfig {
  JointVector ready;              // named pose "ready" (thesis SRDF)
  double pregrasp_height = 0.27;  // m above the target along -approach
  double open_width = 0.085;      // m
  double grasp_width = 0.0;       // m commanded when closing (the fingers stop on the object)
  double open_margin = 0.01;      // m wider than the target's width, at least
  double gripper_speed = 0.1;     // m/s
  double gripper_force = 50;      // N
  double speed_scale = 0.25;      // of the guard's joint velocity limits
  double acceleration_scale = 0.25;
  double period = 0.008;          // s between trajectory samples (UR servo rate, 125 Hz)
  double motion_timeout = 60;     // s per motion
  double gripper_timeout = 5;     // s per gripper motion
  bool keep_ready_orientation = true;  // the thesis keeps the ready pose's tool orientation
  CartesianPathOptions path;
};

struct PickOutcome {
  bool done = false;      // the sequence ran
  std::string message;    // why not (rejected), or a summary
  bool holding = false;   // the gripper reports an object after closing
  double motion_time = 0; // s of planned arm motion
  std::vector<std::string> steps;  // what ran, in order
};

class PickSequence {
 public:
  PickSequence(ArmBackend& arm, const IkSolver& ik, PickConfig config);
  // Plans and runs one pick at the tool pose `grasp` (base frame) with `approach` and object
  // width `width`. A target that cannot be planned is rejected (done = false, nothing moved);
  // a robot or link failure throws BackendError (the backend has stopped the arm).
  PickOutcome run(const Eigen::Isometry3d& grasp, const Eigen::Vector3d& approach, double width);

 private:
  ArmBackend& arm_;
  const IkSolver& ik_;
  PickConfig cfg_;
};

}  // namespace graspflow::arms
