// servo_pick: the closed-loop approach of the handover cell ([ToF-handover] §II.D steps 1-7): the
// arm starts at a fixed pose (the paper's "pointing directly up"); every loop takes the newest
// object position, solves the IK for the hover pose `above` the grasp point palm down (the joint
// solution nearest the current one, step 4; first for a pose approach_height higher, until the
// hand is there, then for the hover pose itself), and moves a fixed fraction of the way there in
// joint space (step 5); once the hand is at the hover pose and the object has stayed within
// stable_tolerance of one place for stable_loops loops (step 6), the fingers close (step 7) and
// the arm lifts.
//
// A target from a frame taken before the last motion ended is not acted on (it shows the object
// where it was, not where it is); loops further apart than max_gap restart the stability count
// (the object was lost: the arm held still meanwhile, since it only moves when a target comes).
// Every motion goes through the arm's guard; an unreachable target moves nothing.
#pragma once

#include <optional>

#include "pick_strategy.hpp"

namespace graspflow::arms {

struct ServoPickConfig {
  JointVector start;              // the pose the loop starts from; empty: the arm's pose at prepare()
  double above = 0.05;            // m: hover pose above the grasp point along -approach ([ToF-handover]: 5 cm)
  // m further up: the loop first steers to this height over the hover pose and only then down to
  // it, so the fingers come from above rather than sweep sideways through the object or the
  // user's hand on a joint-space path (the paper approaches "from the top ... to reduce the
  // likelihood of collision with the user"). 0: straight to the hover pose.
  double approach_height = 0.1;
  double fraction = 0.3;          // of the joint-space way to the hover solution per loop
  int stable_loops = 5;           // T: loops the object must stay put before the grasp
  double stable_tolerance = 0.01;  // m: the object stays within this of where the count began
  double arrive_tolerance = 0.015; // m: TCP within this of the hover pose counts as "above the object"
  double max_gap = 0.5;           // s between loops before the stability count restarts
  double lift = 0.15;             // m lifted after closing
  // The tool axis the fingers close along: y for a parallel gripper (top_grasp's targets), x for
  // the BarrettHand (the thumb F3 on +x, F1 and F2 on -x).
  char closing_axis = 'y';
  // nullopt: the closing direction comes from the target's pose; else this yaw (rad, about the
  // base z axis) for every target (a side camera sees no reliable yaw of the object).
  std::optional<double> closing_yaw;
  double open_width = 0.17;       // m opened at the start
  double grasp_width = 0.0;       // m commanded when closing (the fingers stop on the object)
  double gripper_speed = 0.3;
  double gripper_force = 40;
  double speed_scale = 0.5;
  double acceleration_scale = 0.5;
  // s between trajectory samples: wam_arm streams at 125 Hz; and the guard's check of the first
  // step against the arm's state then (a settling arm drifts a few mrad) scales with 1 / period.
  double period = 0.008;
  double motion_timeout = 30;
  double gripper_timeout = 5;
  CartesianPathOptions path;      // the lift
};

class ServoPick : public PickStrategy {
 public:
  explicit ServoPick(ServoPickConfig config) : cfg_(std::move(config)) {}
  std::string name() const override { return "servo_pick"; }
  void prepare(PickCell& cell) override;
  PickResult on_target(PickCell& cell, const PickTarget& target) override;
  const ServoPickConfig& config() const { return cfg_; }
  // The tool pose the loop steers to for a target (hover pose; `above` = 0 gives the grasp pose).
  Eigen::Isometry3d hover_pose(const PickTarget& target, double above) const;

 private:
  enum class Phase { Start, Approach, Descend, Done };
  PickResult move_to(PickCell& cell, const JointVector& goal, const std::string& step, PickResult out);
  ServoPickConfig cfg_;
  Phase phase_ = Phase::Start;
  int stable_ = 0;
  std::optional<Eigen::Vector3d> anchor_;  // where the object was when the stability count began
  std::optional<std::int64_t> last_stamp_;
  std::optional<std::int64_t> motion_end_;  // arm clock at the end of the last motion
};

}  // namespace graspflow::arms
