// station_pick: the bin-picking cell's cycle ([UR10e-binpick] §2.4, §6): shot pose over the bin ->
// pick the part perception found -> release it on an intermediate station -> shot over the
// station (the part again, now alone: a clean picking point and where its head is) -> pick it
// there, turned 180° about the tool axis when the head lies on the wrong side -> place it in the
// next free slot of a pattern "in vertical position with the head on the ground" -> back to the
// bin shot pose.
//
// A state machine over the sink's targets: each phase expects the target of a frame taken at the
// pose the phase started from, and a target from a frame taken before the end of the last motion
// is refused (stale) with nothing sent.
//
//   Start    the arm is moved to the bin shot pose (unless it is there)            -> Running
//   Bin      [two_shot: a second shot two_shot_offset_m along base y -> Running; SecondShot]
//            the part in the bin: pick, carry to the station, release, station shot -> Running
//            (mode one_shot: pick, place in the next slot, back to the bin shot     -> Done)
//   Station  the part on the station: pick (turned if its head is below), place in
//            the next slot, back to the bin shot pose                               -> Done
//            (a part of flat_labels: laid down in the next lane of the tray instead)
//            no target for station_timeout s (on_idle): the part taken where it was
//            released, dropped back into the bin, back to the bin shot pose        -> Done
//
// A grasp that closes on nothing goes back to the shot pose it was seen from; one that closes
// wider than the part (held_width_tolerance) drops what it holds back into the bin from above.
// With contact_force set, every descent onto a part is a guarded move: where the fingers meet
// something on the way down (a neighbouring part under a jaw) the arm stops there, backs off along
// the approach, closes nothing and goes back to the shot pose; in the bin, targets within
// blocked_radius of that spot are refused for the next blocked_picks picks or blocked_time s,
// whichever ends first (the arm sink then takes its next candidate), as the bin changes with every
// pick. On the station (one part on a flat
// plate: something is wrong there) the next frame tries again; a second stop there ends the cycle
// (Stopped: the station needs a look, the graph a restart).
// The lowering onto the station, a slot or a lane is guarded as well: where the held part meets
// something above the place (a part left there, a plate higher than configured) the arm stops, the
// gripper lets go there, and the rise is planned from where it stopped; the message says how high.
//
// Each call plans its whole sequence (every motion through the guard, from the state the previous
// one leaves; the branches for a missed or lost part too) before the first motion: a target it
// cannot plan is rejected and nothing moves. Transfers between poses are joint motions (to the IK
// solution nearest the joints, or, over the station and the slots, to configurations prepare()
// fixed; no Cartesian corners to slow the time law, no wrist flip half-way along a line); every
// motion near a part (descend, lift, lower, rise, the 180° turn) is a straight
// Cartesian path with IK per waypoint and the joint-jump check.
//
// Placing: the tool is tilted 90° about its closing axis (tool y), so the part, held across its
// axis (the target's x), hangs vertical: at the slots the tool z points horizontally along
// place_yaw, the tool x straight down. The side of the part that the tilt turns down is the one
// at the tool's x in the top-down grasp whose x points along down_side() = -(cos, sin)(place_yaw);
// the part is released on the station with that orientation, so it lies there along down_side().
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "pick_steps.hpp"
#include "pick_strategy.hpp"

namespace graspflow::arms {

struct StationPickConfig {
  enum class Mode { Station, OneShot };
  Mode mode = Mode::Station;      // one_shot: [UR10e-binpick] §2.4's first approach, bin -> pattern
  bool two_shot = false;          // [UR10e-binpick] §6: a second shot for the depth, before the pick
  double two_shot_offset = 0.06;  // m along base y ([UR10e-binpick] §4.1.1's 6 cm baseline)
  // The shot poses: joints when given; else a TCP pose [x, y, z, yaw_deg] (tool z down, tool x at
  // yaw about base z); the bin's else the arm model's "shot" pose.
  JointVector bin_shot;
  std::vector<double> bin_shot_tcp;
  JointVector station_shot;
  std::vector<double> station_shot_tcp = {0.6, 0.12, 0.635, 0};
  Eigen::Vector3d station_place{0.6, 0.12, 0.01};     // point on the station's surface, base frame
  double station_release_height = 0.015;              // m of the TCP above station_place at release
  Eigen::Vector3d pattern_origin{0.305, 0.37, 0.02};  // slot 0 on the pattern's surface
  double pitch_x = 0.03, pitch_y = 0.03;              // m between columns (base x) and rows (base y)
  int rows = 3, cols = 4;
  int first_slot = 0;                   // slots before it are taken
  double place_height = 0.036;          // m of the TCP above the slot at release
  double place_approach_height = 0.15;  // m above the release pose, lowered vertically (clears standing parts)
  double place_yaw = M_PI;              // rad about base z: the tool z at the slots
  double approach_height = 0.12;        // m above the picks (along -approach) and the station release
  double grasp_depth_offset = 0;        // m beyond the target along the approach
  double place_grasp_offset = 0;        // m from the picking point towards the tail, picks for the pattern
  double open_width = 0.04, grasp_width = 0.0, open_margin = 0.01;  // m
  // After closing, a width more than this above the target's width is not the part that was
  // seen (two parts side by side, or one held across): it is dropped back into the bin from
  // bin_drop_height, and the next frame decides again. 0: not checked.
  double held_width_tolerance = 0.0;  // m
  // Parts laid down flat instead of stood in the pattern (a lighter, a pen: no socket takes them):
  // by label (the target's object_id without its "_N"). From the station they go to the next lane
  // of a tray, lying with the head towards tray_head_yaw (about base z), released at the height
  // they were held at on the station (+ 1 mm).
  std::vector<std::string> flat_labels;
  Eigen::Vector3d tray_origin{0.55, 0.35, 0.02};  // lane 0's centre on the tray's surface, base frame
  double tray_pitch = 0.05;                       // m between lanes along base y
  int tray_lanes = 3;
  double tray_head_yaw = 0;                       // rad
  // Seconds (arm clock) at the station shot pose without a target before the strategy gives up on
  // the part there: it takes it where it released it and drops it back into the bin from
  // bin_drop_height (m, base z) under the bin shot's TCP. 0: waits for ever.
  double station_timeout = 0.0;
  double bin_drop_height = 0.15;
  double gripper_speed = 0.1, gripper_force = 40;                   // m/s, N
  // Guarded descents (see above): N of contact at the fingers, held contact_time s, that stops a
  // descent; 0: ordinary descents (a stall is then a fault of the backend, which ends the run).
  double contact_force = 0;
  double contact_time = 0.02;
  double blocked_radius = 0.02;  // m (base x-y) around a blocked descent's target
  int blocked_picks = 3;         // picks (of any outcome) for which the spot is refused,
  double blocked_time = 30;      // and at most this long (s, the arm's clock; when every part left is refused, no pick comes)
  double speed_scale = 0.25, acceleration_scale = 0.25;
  double period = 0.008;
  double motion_timeout = 60, gripper_timeout = 5;
  CartesianPathOptions path;
};

class StationPick : public PickStrategy {
 public:
  enum class Phase { Start, Bin, SecondShot, Station, Interrupted };

  explicit StationPick(StationPickConfig config) : cfg_(std::move(config)) {}
  std::string name() const override { return "station_pick"; }
  // Resolves the shot poses and checks that they, the station and every free slot are reachable
  // (std::invalid_argument naming the parameter); starts the cycle over (Start, first_slot).
  void prepare(PickCell& cell) override;
  PickResult on_target(PickCell& cell, const PickTarget& target) override;
  // At the station shot pose, station_timeout after the part was set down there: clears the station.
  PickResult on_idle(PickCell& cell, std::optional<std::int64_t> stamp_ns) override;

  const StationPickConfig& config() const { return cfg_; }
  Phase phase() const { return phase_; }
  int next_slot() const { return slot_; }
  int next_lane() const { return lane_; }
  // Where lane k's centre is (on the tray's surface).
  Eigen::Vector3d lane_position(int k) const;
  bool is_flat(const std::string& object_id) const;
  int slot_count() const { return cfg_.rows * cfg_.cols; }
  // Where slot k's release TCP is (on the pattern's surface + place_height), and its tool pose.
  Eigen::Vector3d slot_position(int k) const;
  Eigen::Isometry3d place_pose(int k) const;
  // The horizontal direction the placing tilt turns down (see above).
  Eigen::Vector3d down_side() const;
  const JointVector& bin_shot_joints() const { return bin_shot_q_; }
  const JointVector& station_shot_joints() const { return station_shot_q_; }

 private:
  enum class Source { Bin, Station };
  enum class Dest { Station, Slot, Lane };
  PickResult move_to_bin_shot(PickCell& cell);
  PickResult move_to_second_shot(PickCell& cell);
  PickResult clear_station(PickCell& cell);
  JointVector drop_joints(const ArmBackend& arm) const;
  PickResult pick_and_carry(PickCell& cell, const PickTarget& target, Source from, Dest to);
  bool run_plan(PickCell& cell, PickResult& out, const StepPlanner& plan);
  bool run_steps(PickCell& cell, StepRunner& run, const std::vector<PickStep>& steps, std::size_t from, std::size_t to);
  PickResult station_blocked(PickResult& out, const std::string& message);
  // After a guarded descent stopped at contact: straight back up to `over`, then to `shot`.
  bool back_off(PickCell& cell, StepRunner& run, PickResult& out, const Eigen::Isometry3d& over, const JointVector& shot,
                const char* shot_name);
  Eigen::Isometry3d station_release_pose() const;
  JointVector resolve_shot(const ArmBackend& arm, const JointVector& joints, const std::vector<double>& tcp,
                           const JointVector& seed, const std::string& name) const;

  StationPickConfig cfg_;
  bool prepared_ = false;
  Phase phase_ = Phase::Start;
  int slot_ = 0;
  int lane_ = 0;
  double station_width_ = 0;  // the width of the part set down on the station
  std::string station_object_;  // its object id when it was picked from the bin (its class decides slot or tray)
  JointVector bin_shot_q_, station_shot_q_;
  JointVector station_over_q_;              // over the station's release pose
  std::vector<JointVector> slot_over_q_;    // over each slot's release pose
  std::vector<JointVector> lane_over_q_;    // over each tray lane
  std::optional<std::int64_t> motion_end_;  // arm clock at the end of the last motion
  struct BlockedSpot {
    Eigen::Vector3d at;
    int until;                             // refused while picks_ < until
    std::optional<std::int64_t> until_ns;  // ... and while the arm's clock is before this
  };
  bool expired(const BlockedSpot& b, const std::optional<std::int64_t>& now) const {
    return picks_ >= b.until || (b.until_ns && now && *now >= *b.until_ns);
  }
  std::vector<BlockedSpot> blocked_;
  int picks_ = 0;           // picks that ended (Done)
  int station_blocks_ = 0;  // descents onto the part on the station stopped at contact, since it was set down

 public:
  // The spots refused now (for tests and logs; `now_ns`: the arm's clock, nullopt: picks only).
  std::vector<Eigen::Vector3d> blocked_spots(std::optional<std::int64_t> now_ns = std::nullopt) const;
};

}  // namespace graspflow::arms
