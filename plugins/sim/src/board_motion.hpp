// BoardMotion (resource `sim_board_motion`): moves a mocap body of the scene — a calibration board
// — through seeded random poses in front of the cameras, holding each for `hold` seconds of
// simulation time, the way a person waves a board in front of a fixed camera rig. The poses are a
// function of simulation time (a World controller sets the body's mocap pose before each physics
// step), so every sensor sees the board where it was at its own timestamp.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "world.hpp"

namespace graspflow::sim {

struct BoardMotionOptions {
  std::string body = "calibration_board";
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world frame: where the board's centre hovers
  Eigen::Vector3d facing = Eigen::Vector3d::UnitX();  // world point the board's front looks at (the cameras)
  double spread = 0.1;      // m, uniform +- around the centre per axis
  double max_tilt = 30;     // deg, turn away from facing the cameras
  double hold = 1.0;        // s per pose
  int count = 40;           // poses, then the first again
  unsigned seed = 1;
};

class BoardMotion {
 public:
  // std::invalid_argument when the body is missing or not a mocap body.
  BoardMotion(std::shared_ptr<World> world, const BoardMotionOptions& options);
  ~BoardMotion();
  BoardMotion(const BoardMotion&) = delete;
  BoardMotion& operator=(const BoardMotion&) = delete;

  // The board's pose in the world at simulation time t (s).
  Eigen::Isometry3d pose_at(double t) const;

 private:
  std::shared_ptr<World> world_;
  BoardMotionOptions options_;
  int mocap_ = -1, controller_ = -1;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace graspflow::sim
