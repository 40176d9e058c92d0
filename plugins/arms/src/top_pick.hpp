// top_pick: the top grasp of the UR5-Kinect cell ([UR5-Kinect] §3.5): ready -> open -> straight
// line (or one joint motion: approach_path joint) to the pre-grasp pose pregrasp_height above the target ([UR5-Kinect]: z + 0.27) -> straight
// descent to the grasp -> close -> straight retreat to the pre-grasp pose -> back to ready.
//
// The whole sequence is planned and every trajectory checked by the guard before the first
// motion, so an unreachable or out-of-workspace target moves nothing.
#pragma once

#include "pick_strategy.hpp"

namespace graspflow::arms {

struct TopPickConfig {
  JointVector ready;              // named pose "ready"; empty: the arm model's "ready" pose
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
  bool keep_ready_orientation = true;  // [UR5-Kinect] keeps the ready pose's tool orientation
  // Ready -> pre-grasp as one joint motion instead of a straight line ([UR5-Kinect]'s); the descent
  // and the retreat stay straight.
  bool joint_to_pregrasp = false;
  CartesianPathOptions path;
};

class TopPick : public PickStrategy {
 public:
  explicit TopPick(TopPickConfig config) : cfg_(std::move(config)) {}
  std::string name() const override { return "top_pick"; }
  void prepare(PickCell& cell) override;
  PickResult on_target(PickCell& cell, const PickTarget& target) override;
  const TopPickConfig& config() const { return cfg_; }

 private:
  JointVector ready_pose(const RobotModel& model) const;  // throws std::invalid_argument
  TopPickConfig cfg_;
};

}  // namespace graspflow::arms
