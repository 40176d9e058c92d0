// Grasps for an arm, and the arm's state.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace graspflow {

struct GraspTarget {
  std::string object_id;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // tool pose at the grasp, robot base frame
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();    // unit direction of the final approach
  double width = 0;  // gripper opening for the object, metres
  double score = 0;
};

struct GraspTargets {
  std::vector<GraspTarget> targets;  // best first
  std::string frame_id;              // the robot base frame
};

struct ArmState {
  std::vector<double> q, qd;  // joint positions (rad, or m for prismatic) and velocities
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  double gripper_width = 0;
  bool moving = false;
  bool holding = false;
  std::string frame_id;
};

}  // namespace graspflow
