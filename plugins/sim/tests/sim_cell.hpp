// Helpers of the scripted-grasp tests: a cell's world with its arm on the sim backend, a simple
// numeric IK (damped least squares) for the WAM and the RT100, and the grasp_outcome node fed
// with the physics' object poses (no rendering: the tests stay fast).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graspflow/testing.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "ik.hpp"
#include "sim_arm.hpp"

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
  std::unique_ptr<sim::SimArm> arm;
  std::unique_ptr<sim::SimGripper> hand;

  Cell(const std::string& scene, const std::string& robot, const std::string& attach_body);
  Eigen::Isometry3d object_pose(const std::string& id);  // world frame, now
  // TCP pose (world frame) -> tool pose in the arm's base frame.
  Eigen::Isometry3d in_base(const Eigen::Isometry3d& world_pose) const { return world_T_base.inverse() * world_pose; }
  void move(const JointVector& q, double speed = 0.5);
  void grip(double width, double force);
  // grasp_success of the grasp_outcome node over the object's poses from t = 0 to now, every
  // 0.1 s of simulation time (from the world's history); `params` are more node parameters
  // ("lift_height: 0.08").
  double outcome(const std::string& object, const std::string& params = "");
  // Where the TCP site is now (world frame), from the physics.
  Eigen::Vector3d tcp_now();
};

using Solver = std::function<IkResult(const RobotModel&, const Eigen::Isometry3d&, const JointVector&)>;

inline IkResult ur_ik(const RobotModel& m, const Eigen::Isometry3d& tcp, const JointVector& seed) {
  return UrIkSolver(m).nearest(tcp, seed);
}

// One scripted pick: open, 10 cm above the grasp, descend, close, lift 15 cm, hold 1.5 s.
struct Pick {
  std::string object;
  Eigen::Isometry3d grasp;  // TCP at the grasp, world frame
  double open_width = 0.08, force = 40, speed = 0.3;
  std::string outcome_params;  // more grasp_outcome parameters
};

// Runs the script with joint targets from `solve`; returns grasp_success (-1 when the IK failed).
// `height` gets the object's lift at the end (m).
double scripted_pick(Cell& c, const Pick& p, const Solver& solve, double* height = nullptr);

// The same pick with the grasp moved by `offset` (world frame): a scripted miss.
inline Pick beside(Pick p, const Eigen::Vector3d& offset) {
  p.grasp.translation() += offset;
  return p;
}

// The numeric IK of the arms library (damped least squares with restarts), nearest the seed.
inline IkResult numeric_ik(const RobotModel& model, const Eigen::Isometry3d& tcp, const JointVector& seed) {
  return DlsIkSolver(model).nearest(tcp, seed);
}

}  // namespace graspflow::arms::test
