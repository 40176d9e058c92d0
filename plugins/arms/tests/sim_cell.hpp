// Helpers of the scripted-grasp tests: a cell's world with its arm on the sim backend, a simple
// numeric IK (damped least squares) for the WAM and the RT100, and the grasp_outcome node fed
// with the physics' object poses (no rendering: the tests stay fast).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "graspflow/testing.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "ik.hpp"
#include "sim_backend.hpp"

namespace graspflow::arms::test {

inline std::string cell_scene(const std::string& name) {
  return std::string(GRASPFLOW_SOURCE_DIR) + "/plugins/sim/scenes/" + name;
}

// One cell: its world, the arm's DH model with the MJCF's TCP as tool, the arm's base pose in the
// world (its attach body) and the sim backend.
struct Cell {
  std::shared_ptr<sim::World> world;
  RobotModel model;
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  std::unique_ptr<SimArmBackend> arm;

  Cell(const std::string& scene, const std::string& robot, const std::string& attach_body);
  Eigen::Isometry3d object_pose(const std::string& id);  // world frame, now
  // TCP pose (world frame) -> tool pose in the arm's base frame.
  Eigen::Isometry3d in_base(const Eigen::Isometry3d& world_pose) const { return world_T_base.inverse() * world_pose; }
  void move(const JointVector& q, double speed = 0.5);
  void grip(double width, double force);
  // grasp_success of the grasp_outcome node over the object's poses from t = 0 to now, every
  // 0.1 s of simulation time (from the world's history).
  double outcome(const std::string& object);
};

// Damped least squares on the TCP pose from `seed` (and restarts around it); joints clamped to
// the limits. Returns ok = false when no solution within 1e-5 m / rad was found.
IkResult numeric_ik(const RobotModel& model, const Eigen::Isometry3d& tcp, const JointVector& seed);

// A tool pose: position p, tool z along `z`, tool x along `x` (orthogonalised).
Eigen::Isometry3d tool_pose(const Eigen::Vector3d& p, const Eigen::Vector3d& z, const Eigen::Vector3d& x);

}  // namespace graspflow::arms::test
