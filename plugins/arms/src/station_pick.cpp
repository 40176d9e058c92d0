#include "station_pick.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace graspflow::arms {

namespace {

// The arm counts as at a pose within this (rad / m per joint): a real arm settles to ~1e-4.
constexpr double kAtPose = 1e-3;

std::string xyz(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

Eigen::Isometry3d raised(Eigen::Isometry3d t, const Eigen::Vector3d& by) {
  t.translation() += by;
  return t;
}

// A plan that cannot be made: the target is rejected with this reason.
class Unplannable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every check of the guard for one configuration (joint limits; TCP, flange and links in the
// workspace), as for a trajectory that stays there.
void check_configuration(const MotionGuard& guard, const JointVector& q, const std::string& what) {
  try {
    guard.check_trajectory(JointTrajectory{{0.0}, {q}}, q);
  } catch (const GuardError& e) {
    throw std::invalid_argument("station_pick: " + what + ": " + e.what());
  }
}

// The IK solution nearest `seed` for a fixed pose of the cell, checked like a motion would be.
JointVector reachable(const ArmBackend& arm, const Eigen::Isometry3d& pose, const JointVector& seed,
                      const std::string& what) {
  const IkResult r = arm.ik().nearest(pose, seed);
  if (!r.ok)
    throw std::invalid_argument("station_pick: " + what + " at " + xyz(pose.translation()) +
                                " is not reachable: " + r.error);
  check_configuration(arm.guard(), r.q, what + " at " + xyz(pose.translation()));
  return r.q;
}

std::vector<JointVector> reversed(const std::vector<JointVector>& path) { return {path.rbegin(), path.rend()}; }

}  // namespace

Eigen::Vector3d StationPick::down_side() const {
  return -Eigen::Vector3d(std::cos(cfg_.place_yaw), std::sin(cfg_.place_yaw), 0);
}

Eigen::Vector3d StationPick::lane_position(int k) const {
  return cfg_.tray_origin + Eigen::Vector3d(0, k * cfg_.tray_pitch, 0);
}

namespace {
// An object id's label: "screw_3" -> "screw" (the index detections_to_grasps appends), else the id.
std::string label_of(const std::string& object_id) {
  const std::size_t cut = object_id.find_last_of('_');
  const bool indexed = cut != std::string::npos && cut + 1 < object_id.size() &&
                       object_id.find_first_not_of("0123456789", cut + 1) == std::string::npos;
  return indexed ? object_id.substr(0, cut) : object_id;
}
}  // namespace

bool StationPick::is_flat(const std::string& object_id) const {
  const std::string label = label_of(object_id);
  return std::find(cfg_.flat_labels.begin(), cfg_.flat_labels.end(), label) != cfg_.flat_labels.end();
}

Eigen::Vector3d StationPick::slot_position(int k) const {
  return cfg_.pattern_origin +
         Eigen::Vector3d((k % cfg_.cols) * cfg_.pitch_x, (k / cfg_.cols) * cfg_.pitch_y, cfg_.place_height);
}

// Tilted 90° about the closing axis from the top-down grasp whose x is down_side(): the x (the
// part's axis, the head at +x) straight down, the z horizontal along place_yaw.
Eigen::Isometry3d StationPick::place_pose(int k) const {
  return tool_pose(slot_position(k), Eigen::Vector3d(std::cos(cfg_.place_yaw), std::sin(cfg_.place_yaw), 0),
                   -Eigen::Vector3d::UnitZ());
}

JointVector StationPick::resolve_shot(const ArmBackend& arm, const JointVector& joints, const std::vector<double>& tcp,
                                      const JointVector& seed, const std::string& name) const {
  const RobotModel& m = arm.model();
  if (joints.size() != 0) {
    if (joints.size() != m.dof())
      throw std::invalid_argument("station_pick: '" + name + "' has " + std::to_string(joints.size()) +
                                  " joints, the " + m.name + " has " + std::to_string(m.dof()));
    check_configuration(arm.guard(), joints, "'" + name + "'");
    return joints;
  }
  if (tcp.size() != 4)
    throw std::invalid_argument("station_pick: '" + name + "_tcp' needs 4 values [x, y, z, yaw_deg], has " +
                                std::to_string(tcp.size()));
  return reachable(arm, downward_tool_pose(tcp), seed, "'" + name + "_tcp'");
}

void StationPick::prepare(PickCell& cell) {
  prepared_ = false;
  blocked_.clear();
  picks_ = 0;
  const ArmBackend& arm = cell.arm;
  const RobotModel& m = arm.model();
  const GripperLimits& gl = cell.gripper.limits();
  const std::string g = " the " + cell.gripper.name() + " gripper's ";
  if (cfg_.contact_force > 0 && !arm.can_stop_at_contact())
    throw std::invalid_argument("station_pick: 'contact_force' is set, but the " + arm.name() +
                                " arm cannot stop a motion at contact; set it to 0 for this arm");
  auto within = [&](const char* param, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo - 1e-12 && v <= hi + 1e-12)) {
      std::ostringstream s;
      s << "station_pick: '" << param << "' " << v << " " << unit << " is outside" << g << "range [" << lo << ", " << hi
        << "] " << unit;
      throw std::invalid_argument(s.str());
    }
  };
  within("open_width", cfg_.open_width, gl.min_width, gl.max_width, "m");
  within("grasp_width", cfg_.grasp_width, gl.min_width, gl.max_width, "m");
  within("gripper_speed", cfg_.gripper_speed, gl.min_speed, gl.max_speed, "m/s");
  within("gripper_force", cfg_.gripper_force, gl.min_force, gl.max_force, "N");
  if (cfg_.rows < 1 || cfg_.cols < 1 || !(cfg_.pitch_x > 0) || !(cfg_.pitch_y > 0))
    throw std::invalid_argument("station_pick: 'rows', 'cols' must be at least 1 and 'pitch_x', 'pitch_y' positive");
  if (cfg_.first_slot < 0 || cfg_.first_slot >= slot_count())
    throw std::invalid_argument("station_pick: 'first_slot' " + std::to_string(cfg_.first_slot) +
                                " is not a slot of the " + std::to_string(cfg_.rows) + " x " +
                                std::to_string(cfg_.cols) + " pattern (0.." + std::to_string(slot_count() - 1) + ")");
  const auto model_shot = m.poses.find("shot");
  if (cfg_.bin_shot.size() == 0 && cfg_.bin_shot_tcp.empty()) {
    if (model_shot == m.poses.end())
      throw std::invalid_argument("station_pick: the " + m.name +
                                  " model has no 'shot' pose; give 'bin_shot' (joints) or "
                                  "'bin_shot_tcp' ([x, y, z, yaw_deg])");
    bin_shot_q_ = model_shot->second;
    check_configuration(arm.guard(), bin_shot_q_, "the " + m.name + " model's 'shot' pose (bin_shot)");
  } else {
    const JointVector seed = model_shot != m.poses.end() ? model_shot->second : cell.arm.joint_state().q;
    bin_shot_q_ = resolve_shot(arm, cfg_.bin_shot, cfg_.bin_shot_tcp, seed, "bin_shot");
  }
  if (cfg_.two_shot) {
    const Eigen::Isometry3d second = raised(m.fk(bin_shot_q_), cfg_.two_shot_offset * Eigen::Vector3d::UnitY());
    const CartesianPath line = plan_cartesian(arm.ik(), bin_shot_q_, second, cfg_.path);
    if (!line.complete())
      throw std::invalid_argument("station_pick: 'two_shot_offset_m': the second shot pose " +
                                  xyz(second.translation()) +
                                  " is not reachable in a straight line from the bin shot pose: " + line.error);
    check_configuration(arm.guard(), line.q.back(), "'two_shot_offset_m': the second shot pose");
  }
  JointVector seed = bin_shot_q_;
  if (cfg_.mode == StationPickConfig::Mode::Station) {
    if (cfg_.station_shot.size() == 0 && cfg_.station_shot_tcp.empty())
      throw std::invalid_argument(
          "station_pick: give 'station_shot' (joints) or 'station_shot_tcp' ([x, y, z, yaw_deg])");
    station_shot_q_ = resolve_shot(arm, cfg_.station_shot, cfg_.station_shot_tcp, bin_shot_q_, "station_shot");
    const Eigen::Isometry3d release = station_release_pose();
    station_over_q_ = reachable(arm, raised(release, cfg_.approach_height * Eigen::Vector3d::UnitZ()), station_shot_q_,
                                "'station_place' + 'approach_height': the pose over the station");
    reachable(arm, release, station_over_q_, "'station_place' + 'station_release_height': the release pose");
    seed = station_shot_q_;
  }
  // The configurations over the slots are fixed here, each the one nearest the previous slot's:
  // the nearest solution from wherever a grasp leaves the wrist could be another branch, with the
  // elbow or the wrist down at the table.
  slot_over_q_.assign(slot_count(), JointVector());
  for (int k = cfg_.first_slot; k < slot_count(); ++k) {
    const std::string what =
        "slot " + std::to_string(k) + " (row " + std::to_string(k / cfg_.cols) + ", col " +
        std::to_string(k % cfg_.cols) +
        ") of the pattern ('pattern_origin', 'pitch_x', 'pitch_y', 'place_height', 'place_yaw_deg')";
    slot_over_q_[k] = reachable(arm, raised(place_pose(k), cfg_.place_approach_height * Eigen::Vector3d::UnitZ()), seed,
                                what + " + 'place_approach_height'");
    reachable(arm, place_pose(k), slot_over_q_[k], what);
    seed = slot_over_q_[k];
  }
  if (!cfg_.flat_labels.empty()) {
    if (cfg_.mode != StationPickConfig::Mode::Station)
      throw std::invalid_argument("station_pick: 'flat_labels' need mode station (they are laid down from the station)");
    if (cfg_.tray_lanes < 1) throw std::invalid_argument("station_pick: 'tray_lanes' must be at least 1");
    lane_over_q_.assign(cfg_.tray_lanes, JointVector());
    JointVector from = station_shot_q_;
    for (int k = 0; k < cfg_.tray_lanes; ++k) {
      const std::string what = "lane " + std::to_string(k) + " of the tray ('tray_origin', 'tray_pitch', 'tray_head_yaw_deg')";
      const Eigen::Isometry3d at = tool_pose(lane_position(k) + 0.01 * Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                             {std::cos(cfg_.tray_head_yaw), std::sin(cfg_.tray_head_yaw), 0});
      lane_over_q_[k] = reachable(arm, raised(at, cfg_.approach_height * Eigen::Vector3d::UnitZ()), from,
                                  what + " + 'approach_height'");
      reachable(arm, at, lane_over_q_[k], what);
      from = lane_over_q_[k];
    }
  }
  phase_ = Phase::Start;
  slot_ = cfg_.first_slot;
  lane_ = 0;
  motion_end_.reset();
  prepared_ = true;
}

// Released lying down, along down_side(): the placing tilt then turns the part's down_side() end
// down, so at the station only the head decides the 180° turn.
Eigen::Isometry3d StationPick::station_release_pose() const {
  return tool_pose(cfg_.station_place + cfg_.station_release_height * Eigen::Vector3d::UnitZ(),
                   -Eigen::Vector3d::UnitZ(), down_side());
}

std::vector<Eigen::Vector3d> StationPick::blocked_spots(std::optional<std::int64_t> now_ns) const {
  std::vector<Eigen::Vector3d> v;
  for (const auto& b : blocked_)
    if (!expired(b, now_ns)) v.push_back(b.at);
  return v;
}

PickResult StationPick::on_target(PickCell& cell, const PickTarget& target) {
  PickResult out;
  auto reject = [&out](const std::string& why) {
    out.status = PickResult::Status::Rejected;
    out.message = why + "; nothing was sent";
    return out;
  };
  if (!prepared_) {
    try {
      prepare(cell);
    } catch (const std::invalid_argument& e) {
      return reject(e.what());
    }
  }
  if (phase_ == Phase::Interrupted)
    return reject(
        "an earlier sequence was interrupted half-way: where the arm and the part are is unknown to the strategy; "
        "restart the graph");
  if (!target.pose.matrix().allFinite() || !target.approach.allFinite() || target.approach.norm() < 1e-9 ||
      !std::isfinite(target.width))
    return reject("target pose, approach or width is not finite");
  if (target.width > cell.gripper.limits().max_width) {
    std::ostringstream s;
    s << "object width " << target.width << " m exceeds the gripper's opening " << cell.gripper.limits().max_width
      << " m";
    return reject(s.str());
  }
  // The picture must be taken at the pose the phase expects ([UR10e-binpick] §6 steps 2, 5): a
  // frame from before the last motion ended shows the part where it was.
  if (target.stamp_ns && motion_end_ && *target.stamp_ns < *motion_end_) {
    std::ostringstream s;
    s.precision(3);
    s << std::fixed << "stale target: its frame was taken at t = " << *target.stamp_ns * 1e-9
      << " s, before the last motion ended at t = " << *motion_end_ * 1e-9 << " s; nothing was sent";
    // A camera that streams while the arm moves sends these after every motion: not an error.
    out.status = PickResult::Status::Ignored;
    out.message = s.str();
    return out;
  }
  // On the station the part is the one picked from the bin: a re-detection of another class is not
  // taken (the detector was trained on the bin; in the sim cell it took a screw on the dark station
  // plate for the pen in about one frame in three), the next frame decides; station_timeout still runs.
  if (phase_ == Phase::Station && !station_object_.empty() && label_of(target.object_id) != label_of(station_object_)) {
    PickResult waited = on_idle(cell, target.stamp_ns);  // as a frame without the part
    if (waited.status != PickResult::Status::Ignored) return waited;
    out.status = PickResult::Status::Ignored;
    out.message = "a '" + label_of(target.object_id) + "' on the station, where a '" + label_of(station_object_) +
                  "' was set down: not taken";
    return out;
  }
  // A spot where a descent was stopped at contact is not tried again for a while.
  const std::optional<std::int64_t> now = cell.arm.now_ns();
  blocked_.erase(std::remove_if(blocked_.begin(), blocked_.end(), [&](const BlockedSpot& b) { return expired(b, now); }),
                 blocked_.end());
  for (const auto& b : blocked_) {
    if ((b.at - target.pose.translation()).head<2>().norm() <= cfg_.blocked_radius) {
      std::ostringstream s;
      s.precision(3);
      s << "target at " << xyz(target.pose.translation()) << " is within " << cfg_.blocked_radius
        << " m of a descent that was stopped at contact; not tried again for " << b.until - picks_ << " more pick(s)";
      if (b.until_ns && now) s << " or " << (*b.until_ns - *now) * 1e-9 << " s";
      return reject(s.str());
    }
  }
  const bool flat = phase_ == Phase::Station && is_flat(target.object_id);
  if (flat && lane_ >= cfg_.tray_lanes)
    return reject("the tray is full: all " + std::to_string(cfg_.tray_lanes) + " lanes are taken");
  if (phase_ != Phase::Start && slot_ >= slot_count() && !flat)
    return reject("the pattern is full: all " + std::to_string(slot_count()) + " slots (" + std::to_string(cfg_.rows) +
                  " x " + std::to_string(cfg_.cols) + ") are taken");

  const bool station = cfg_.mode == StationPickConfig::Mode::Station;
  switch (phase_) {
    case Phase::Start:
      if ((cell.arm.joint_state().q - bin_shot_q_).cwiseAbs().maxCoeff() > kAtPose) return move_to_bin_shot(cell);
      phase_ = Phase::Bin;  // already there: this target is from a frame taken there
      [[fallthrough]];
    case Phase::Bin:
      if (cfg_.two_shot) return move_to_second_shot(cell);
      return pick_and_carry(cell, target, Source::Bin, station ? Dest::Station : Dest::Slot);
    case Phase::SecondShot:
      return pick_and_carry(cell, target, Source::Bin, station ? Dest::Station : Dest::Slot);
    case Phase::Station:
      return pick_and_carry(cell, target, Source::Station, flat ? Dest::Lane : Dest::Slot);
    case Phase::Interrupted:
      break;
  }
  return reject("no phase");
}

// Over the bin, bin_drop_height (base z) under the bin shot's TCP, the tool as at the bin shot.
JointVector StationPick::drop_joints(const ArmBackend& arm) const {
  Eigen::Isometry3d drop = arm.model().fk(bin_shot_q_);
  drop.translation().z() = cfg_.bin_drop_height;
  const IkResult over_bin = arm.ik().nearest(drop, bin_shot_q_);
  if (!over_bin.ok)
    throw GuardError("the drop pose over the bin at " + xyz(drop.translation()) +
                     " ('bin_drop_height') is not reachable: " + over_bin.error);
  return over_bin.q;
}

PickResult StationPick::on_idle(PickCell& cell, std::optional<std::int64_t> stamp_ns) {
  PickResult out;
  out.status = PickResult::Status::Ignored;
  if (!prepared_ || phase_ != Phase::Station || !(cfg_.station_timeout > 0) || !stamp_ns || !motion_end_) return out;
  const double waited = (*stamp_ns - *motion_end_) * 1e-9;
  if (waited < cfg_.station_timeout) return out;
  return clear_station(cell);
}

// No target of the part on the station (it is not seen, or seen without an axis): the part is
// taken blind where it was released (it lies within a millimetre or two of it), carried over the
// bin and dropped there; it comes out of the bin again later, lying another way.
PickResult StationPick::clear_station(PickCell& cell) {
  ArmBackend& arm = cell.arm;
  const GripperLimits& gl = cell.gripper.limits();
  const double waited = motion_end_ ? (arm.now_ns().value_or(*motion_end_) - *motion_end_) * 1e-9 : 0;
  PickResult out;
  StepPlanner plan(arm, arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
  try {
    // As wide as for the pick that brought it there.
    const double width = std::min(gl.max_width, std::max(cfg_.open_width, station_width_ + cfg_.open_margin));
    const GripperCommand open{width, cfg_.gripper_speed, cfg_.gripper_force};
    plan.move_to("to_station", station_over_q_);
    plan.grip("open", open, gl);
    const CartesianPath down = plan_cartesian(arm.ik(), plan.state(), station_release_pose(), cfg_.path);
    if (!down.complete()) throw GuardError("the station's release pose is not reachable in a straight line: " + down.error);
    plan.move_along("descend", down.q, ContactStop{cfg_.contact_force, cfg_.contact_time});
    plan.grip("close", {std::max(gl.min_width, cfg_.grasp_width), cfg_.gripper_speed, cfg_.gripper_force}, gl);
    plan.move_along("lift", reversed(down.q));
    JointVector q = drop_joints(arm);
    unwrap_near(arm.model(), plan.state(), q);
    plan.move_to("to_bin", q);
    plan.grip("drop", open, gl);
    plan.move_to("to_bin_shot", bin_shot_q_);
  } catch (const GuardError& e) {
    out.status = PickResult::Status::Rejected;
    out.message = "could not clear the station: " + std::string(e.what()) + "; nothing was sent";
    return out;
  }
  {
    StepRunner run(cell, out, cfg_.motion_timeout, cfg_.gripper_timeout);
    phase_ = Phase::Interrupted;  // until the plan ends where it was planned to
    const bool done = run_steps(cell, run, plan.steps(), 0, plan.steps().size());
    out.motion_time = run.executed_motion_time();
    if (!done) return out;
    if (!run.blocked().empty()) {
      if (!back_off(cell, run, out, arm.model().fk(station_over_q_), station_shot_q_, "to_station_shot")) {
        out.motion_time = run.executed_motion_time();
        return out;
      }
      out.motion_time = run.executed_motion_time();
      return station_blocked(out, "clearing the station: the descent onto where the part was released stopped at contact; "
                                  "backed off, back at the station shot pose");
    }
  }
  phase_ = Phase::Bin;
  out.status = PickResult::Status::Done;
  std::ostringstream s;
  s.precision(3);
  s << "no target of the part on the station for " << waited
    << " s (station_timeout): taken where it was released and dropped back into the bin; back at the bin shot pose";
  out.message = s.str();
  return out;
}

// A descent onto the part on the station stopped at contact (the arm is back at the station shot):
// the next frame tries again; a second stop there ends the cycle.
PickResult StationPick::station_blocked(PickResult& out, const std::string& message) {
  if (++station_blocks_ >= 2) {
    phase_ = Phase::Interrupted;
    out.status = PickResult::Status::Stopped;
    out.message = message + "; the second stop on the station: the cycle stops (look at the station, then restart the graph)";
    return out;
  }
  phase_ = Phase::Station;
  out.status = PickResult::Status::Running;
  out.message = message + "; the next frame tries again";
  return out;
}

// Runs a whole plan: Interrupted until it ends where it was planned to (a stop or an exception
// leaves it so); out's motion time is set either way.
bool StationPick::run_plan(PickCell& cell, PickResult& out, const StepPlanner& plan) {
  StepRunner run(cell, out, cfg_.motion_timeout, cfg_.gripper_timeout);
  phase_ = Phase::Interrupted;
  const bool done = run_steps(cell, run, plan.steps(), 0, plan.steps().size());
  out.motion_time = run.executed_motion_time();
  return done;
}

// Runs steps [from, to) of a planned sequence and notes when the arm stopped moving.
bool StationPick::run_steps(PickCell& cell, StepRunner& run, const std::vector<PickStep>& steps, std::size_t from,
                            std::size_t to) {
  const bool done = run.run(steps, from, to);
  motion_end_ = cell.arm.now_ns();
  return done;
}

PickResult StationPick::move_to_bin_shot(PickCell& cell) {
  PickResult out;
  StepPlanner plan(cell.arm, cell.arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
  try {
    plan.move_to("to_bin_shot", bin_shot_q_);
    plan.grip("open", {cfg_.open_width, cfg_.gripper_speed, cfg_.gripper_force}, cell.gripper.limits());
  } catch (const GuardError& e) {
    out.message = std::string(e.what()) + "; nothing was sent";
    return out;
  }
  if (!run_plan(cell, out, plan)) return out;
  phase_ = Phase::Bin;
  out.status = PickResult::Status::Running;
  out.message = "at the bin shot pose: waiting for a frame taken there";
  return out;
}

// [UR10e-binpick] §6: "after point 2 the robot will be moved in a second position along the y
// axis to grab another frame"; the part is picked from the target of both frames.
PickResult StationPick::move_to_second_shot(PickCell& cell) {
  PickResult out;
  const ArmBackend& arm = cell.arm;
  const Eigen::Isometry3d second = raised(arm.model().fk(bin_shot_q_), cfg_.two_shot_offset * Eigen::Vector3d::UnitY());
  const CartesianPath line = plan_cartesian(arm.ik(), cell.arm.joint_state().q, second, cfg_.path);
  StepPlanner plan(cell.arm, cell.arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
  try {
    if (!line.complete()) throw GuardError("the second shot pose is not reachable in a straight line: " + line.error);
    plan.move_along("second_shot", line.q);
  } catch (const GuardError& e) {
    out.message = std::string(e.what()) + "; nothing was sent";
    return out;
  }
  if (!run_plan(cell, out, plan)) return out;
  phase_ = Phase::SecondShot;
  out.status = PickResult::Status::Running;
  std::ostringstream s;
  s << "at the second shot pose (" << cfg_.two_shot_offset
    << " m along base y): waiting for the target from both shots";
  out.message = s.str();
  return out;
}

bool StationPick::back_off(PickCell& cell, StepRunner& run, PickResult& out, const Eigen::Isometry3d& over,
                           const JointVector& shot, const char* shot_name) {
  ArmBackend& arm = cell.arm;
  try {
    // Planned from where the arm stopped: the way it came down, then to the shot pose.
    StepPlanner up(arm, arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    const CartesianPath c = plan_cartesian(arm.ik(), up.state(), over, cfg_.path);
    if (!c.complete()) throw GuardError("the way back up to " + xyz(over.translation()) + " is not reachable: " + c.error);
    up.move_along("back_off", c.q);
    up.move_to(shot_name, shot);
    run.clear_blocked();
    return run_steps(cell, run, up.steps(), 0, up.steps().size());
  } catch (const GuardError& e) {
    // The arm stays where it stopped, against something: nothing more is sent.
    phase_ = Phase::Interrupted;
    out.status = PickResult::Status::Stopped;
    out.message = std::string("a descent stopped at contact and the back-off could not be planned (") + e.what() +
                  "): the arm stays where it stopped; nothing more was sent";
    return false;
  }
}

// One pick: from the bin or the station, to the station, the next slot or (a part of flat_labels)
// the next lane of the tray. Planned whole first.
PickResult StationPick::pick_and_carry(PickCell& cell, const PickTarget& target, Source from, Dest to) {
  const bool to_station = to == Dest::Station, to_lane = to == Dest::Lane;
  ArmBackend& arm = cell.arm;
  GripperBackend& hand = cell.gripper;
  const IkSolver& ik = arm.ik();
  const GripperLimits& gl = hand.limits();
  PickResult out;
  const JointVector& back_to_source = from == Source::Station ? station_shot_q_ : bin_shot_q_;
  const char* source_shot = from == Source::Station ? "to_station_shot" : "to_bin_shot";
  const int slot = slot_, lane = lane_;
  bool turn = false;
  StepPlanner grab(arm, arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
  std::optional<StepPlanner> carry, release, onward, lost, miss, put_back;
  Eigen::Isometry3d over_pose = Eigen::Isometry3d::Identity();  // where a blocked descent backs off to
  // Where the part is let go and the pose above it, for a lowering that stops at contact.
  Eigen::Isometry3d put_pose = Eigen::Isometry3d::Identity(), over_put_pose = Eigen::Isometry3d::Identity();
  GripperCommand release_cmd;
  try {
    // The grasp: the tool z along the approach, closing (tool y) across the part's axis (the
    // target's x), the x on the down_side() half: the placing tilt turns the tool's +x end down.
    const Eigen::Vector3d z = target.approach.normalized();
    Eigen::Vector3d axis = target.pose.linear().col(0);
    axis -= axis.dot(z) * z;
    if (axis.norm() < 1e-6) throw Unplannable("the target's x axis (the part's axis) lies along its approach");
    axis.normalize();
    Eigen::Vector3d down = down_side();
    down -= down.dot(z) * z;
    const double side = axis.dot(down);
    const Eigen::Vector3d nominal_x = side >= 0 ? axis : Eigen::Vector3d(-axis);
    // [UR10e-binpick] §6 step 6: "only if the head is below ... rotate of 180 degree": the head
    // (the target's +x) on the side the tilt turns up. Only where the part goes to the pattern:
    // from the bin to the station its head is not known yet.
    turn = to == Dest::Slot && side < 0;
    // For the pattern, held place_grasp_offset from the picking point towards the tail: the head
    // then hangs further below the tilted gripper, whose body would otherwise reach the pattern.
    const Eigen::Vector3d at = target.pose.translation() + cfg_.grasp_depth_offset * z -
                               (to == Dest::Slot ? cfg_.place_grasp_offset : 0.0) * axis;
    // For the tray, the tool x on the head: the lane's pose (tool x along tray_head_yaw) carries
    // the head there whichever way it pointed.
    const Eigen::Vector3d grasp_x = to_lane ? axis : turn ? Eigen::Vector3d(-nominal_x) : nominal_x;
    const Eigen::Isometry3d grasp = tool_pose(at, z, grasp_x);
    const Eigen::Isometry3d over = raised(tool_pose(at, z, to_lane ? axis : nominal_x), -cfg_.approach_height * z);
    arm.guard().check_pose(grasp, "grasp pose");
    arm.guard().check_pose(over, "pre-grasp pose");

    auto nearest = [&](const Eigen::Isometry3d& pose, const JointVector& from_q, const std::string& what) {
      const IkResult r = ik.nearest(pose, from_q);
      if (!r.ok) throw Unplannable(what + " at " + xyz(pose.translation()) + " not reachable: " + r.error);
      return r.q;
    };
    auto line = [&](StepPlanner& p, const std::string& name, const Eigen::Isometry3d& goal, const ContactStop& contact = {}) {
      const CartesianPath c = plan_cartesian(ik, p.state(), goal, cfg_.path);
      if (!c.complete())
        throw Unplannable("'" + name + "' to " + xyz(goal.translation()) +
                          " not reachable in a straight line: " + c.error);
      p.move_along(name, c.q, contact);
      return c.q;
    };
    over_pose = over;
    const double open = std::min(gl.max_width, std::max(cfg_.open_width, target.width + cfg_.open_margin));
    const GripperCommand open_cmd{open, cfg_.gripper_speed, cfg_.gripper_force};
    grab.move_to("to_pick", nearest(over, grab.state(), "pre-grasp pose"));
    if (turn) line(grab, "turn_180", raised(grasp, -cfg_.approach_height * z));
    grab.grip("open", open_cmd, gl);
    const std::vector<JointVector> descend = line(grab, "descend", grasp, ContactStop{cfg_.contact_force, cfg_.contact_time});
    grab.grip("close", {std::max(gl.min_width, cfg_.grasp_width), cfg_.gripper_speed, cfg_.gripper_force}, gl);
    grab.move_along("lift", reversed(descend));

    // Nothing in the fingers: back to the shot pose it was seen from.
    miss.emplace(arm, grab.state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    miss->move_to(source_shot, back_to_source);
    // Wider than the part: after the lift, dropped over the bin from bin_drop_height (put back
    // where they were, two parts side by side would be taken together again and again).
    put_back.emplace(arm, grab.state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    JointVector over_bin = drop_joints(arm);
    unwrap_near(arm.model(), put_back->state(), over_bin);
    put_back->move_to("to_bin", over_bin);
    put_back->grip("drop", open_cmd, gl);
    put_back->move_to("to_bin_shot", bin_shot_q_);

    // The tray: released at the height it was held at on the station (+ 1 mm).
    const Eigen::Isometry3d put =
        to_station ? station_release_pose()
        : to_lane  ? tool_pose(lane_position(lane) + (std::max(0.0, at.z() - cfg_.station_place.z()) + 0.001) *
                                                         Eigen::Vector3d::UnitZ(),
                               -Eigen::Vector3d::UnitZ(), {std::cos(cfg_.tray_head_yaw), std::sin(cfg_.tray_head_yaw), 0})
                   : place_pose(slot);
    carry.emplace(arm, grab.state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    JointVector over_put = to_station ? station_over_q_ : to_lane ? lane_over_q_.at(lane) : slot_over_q_.at(slot);
    unwrap_near(arm.model(), carry->state(), over_put);  // the same pose, the wrist turned the shorter way
    carry->move_to(to_station ? "to_station" : to_lane ? "to_tray" : "to_slot", over_put);
    // Guarded as the descents are: a part already there, or a station or pattern not where the
    // configuration puts it, stops the arm instead of pressing the part into it.
    const std::vector<JointVector> lower = line(*carry, "lower", put, ContactStop{cfg_.contact_force, cfg_.contact_time});
    put_pose = put;
    over_put_pose = arm.model().fk(over_put);
    release_cmd = open_cmd;
    release.emplace(arm, carry->state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    release->grip("release", open_cmd, gl);
    release->move_along("rise", reversed(lower));
    onward.emplace(arm, release->state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    onward->move_to(to_station ? "to_station_shot" : "to_bin_shot", to_station ? station_shot_q_ : bin_shot_q_);
    // Lost on the way to the station: nothing to re-detect there, back to the bin.
    lost.emplace(arm, release->state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
    lost->move_to("to_bin_shot", bin_shot_q_);
  } catch (const Unplannable& e) {
    out.message = std::string(e.what()) + "; nothing was sent";
    return out;
  } catch (const GuardError& e) {
    out.message = std::string("target rejected: ") + e.what() + "; nothing was sent";
    return out;
  }

  std::string lowered;  // how a lowering stopped at contact ended, for the message
  StepRunner run(cell, out, cfg_.motion_timeout, cfg_.gripper_timeout);
  phase_ = Phase::Interrupted;  // until the sequence ends where it was planned to (a stop or an exception leaves it so)
  auto sequence = [&](const StepPlanner& p, std::size_t first, std::size_t last) {
    return run_steps(cell, run, p.steps(), first, last);
  };
  auto all = [&](const StepPlanner& p) { return sequence(p, 0, p.steps().size()); };
  auto stopped = [&] {
    out.motion_time = run.executed_motion_time();
    return out;
  };
  auto finish = [&](PickResult::Status status, Phase phase, const std::string& message) {
    out.motion_time = run.executed_motion_time();
    if (status == PickResult::Status::Done) ++picks_;
    out.status = status;
    phase_ = phase;
    out.message = message + (turn ? " (turned 180 degrees: the head lay on the side the placing tilt turns up)" : "") + lowered;
    return out;
  };
  const std::size_t lift = grab.steps().size() - 1;
  if (!sequence(grab, 0, lift)) return stopped();  // up to the close
  if (!run.blocked().empty()) {
    // The fingers met something on the way down (the close did not run): back up.
    if (!back_off(cell, run, out, over_pose, back_to_source, source_shot)) return stopped();
    std::ostringstream s;
    s.precision(3);
    s << "not picked: the descent onto the target at " << xyz(target.pose.translation()) << " stopped at contact ("
      << cfg_.contact_force << " N for " << cfg_.contact_time << " s); backed off, back at the "
      << (from == Source::Station ? "station" : "bin") << " shot pose";
    out.holding = false;
    if (from == Source::Station) {
      out.motion_time = run.executed_motion_time();
      return station_blocked(out, s.str());
    }
    // In the bin the spot is refused for a while.
    const std::optional<std::int64_t> now = arm.now_ns();
    std::optional<std::int64_t> until_ns;
    if (now) until_ns = *now + static_cast<std::int64_t>(cfg_.blocked_time * 1e9);
    blocked_.push_back({target.pose.translation(), picks_ + 1 + cfg_.blocked_picks, until_ns});
    s << "; the spot is refused for " << cfg_.blocked_picks << " pick(s) or " << cfg_.blocked_time << " s";
    return finish(PickResult::Status::Done, Phase::Bin, s.str());
  }
  const GripperStatus closed = hand.status();
  const bool held = closed.holding();
  if (!sequence(grab, lift, lift + 1)) return stopped();
  if (held && cfg_.held_width_tolerance > 0 && closed.width > target.width + cfg_.held_width_tolerance) {
    if (!all(*put_back)) return stopped();
    std::ostringstream s;
    s.precision(3);
    s << "not picked: the gripper closed at " << closed.width * 1000 << " mm, the part is " << target.width * 1000
      << " mm wide (two parts, or held across): dropped back into the bin; back at the bin shot pose";
    out.holding = false;
    return finish(PickResult::Status::Done, Phase::Bin, s.str());
  }
  if (!held) {
    if (!all(*miss)) return stopped();
    if (from == Source::Station)
      return finish(PickResult::Status::Running, Phase::Station,
                    "missed the part on the station (the gripper closed on nothing): back at the station shot pose, "
                    "waiting for its re-detection");
    return finish(PickResult::Status::Done, Phase::Bin,
                  "missed: the gripper closed on nothing; back at the bin shot pose");
  }
  if (!all(*carry)) return stopped();
  if (!run.blocked().empty()) {
    // The part met something on the way down: let go there, and up from where the arm stopped
    // (the planned rise starts at the place), then on as planned.
    const double high = (arm.model().fk(arm.joint_state().q).translation() - put_pose.translation()).norm();
    try {
      release.emplace(arm, arm.joint_state().q, cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
      release->grip("release", release_cmd, gl);
      const CartesianPath up = plan_cartesian(ik, release->state(), over_put_pose, cfg_.path);
      if (!up.complete()) throw GuardError("the way back up to " + xyz(over_put_pose.translation()) + " is not reachable: " + up.error);
      release->move_along("rise", up.q);
      onward.emplace(arm, release->state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
      onward->move_to(to_station ? "to_station_shot" : "to_bin_shot", to_station ? station_shot_q_ : bin_shot_q_);
      lost.emplace(arm, release->state(), cfg_.speed_scale, cfg_.acceleration_scale, cfg_.period);
      lost->move_to("to_bin_shot", bin_shot_q_);
    } catch (const GuardError& e) {
      phase_ = Phase::Interrupted;
      out.status = PickResult::Status::Stopped;
      out.holding = hand.status().holding();
      out.message = std::string("the lowering stopped at contact and the way up could not be planned (") + e.what() +
                    "): the arm stays where it stopped" + (out.holding ? ", holding the part" : "") + "; nothing more was sent";
      return stopped();
    }
    run.clear_blocked();
    std::ostringstream m;
    m.precision(3);
    m << "; the lowering stopped at contact " << high * 1000 << " mm above the place (" << cfg_.contact_force << " N for "
      << cfg_.contact_time << " s): let go there";
    lowered = m.str();
  }
  out.holding = hand.status().holding();  // held until the release
  if (!all(*release)) return stopped();
  if (to_station && !out.holding) {
    if (!all(*lost)) return stopped();
    return finish(PickResult::Status::Done, Phase::Bin,
                  "lost the part on the way to the station; back at the bin shot pose");
  }
  if (!all(*onward)) return stopped();
  if (to_station) {
    station_blocks_ = 0;
    station_width_ = target.width;
    station_object_ = target.object_id;
    return finish(PickResult::Status::Running, Phase::Station, "on the station, waiting for its re-detection");
  }
  const std::string where = to_lane ? "lane " + std::to_string(lane) + " of the tray"
                                    : "slot " + std::to_string(slot) + " (row " + std::to_string(slot / cfg_.cols) +
                                          ", col " + std::to_string(slot % cfg_.cols) + ")";
  if (!out.holding)
    return finish(PickResult::Status::Done, Phase::Bin, "lost the part before " + where + ", which stays free");
  if (to_lane) {
    ++lane_;
    return finish(PickResult::Status::Done, Phase::Bin,
                  "laid down in " + where + ", head towards the tray's head side; back at the bin shot pose");
  }
  ++slot_;
  return finish(PickResult::Status::Done, Phase::Bin, "placed in " + where + ", head down; back at the bin shot pose");
}

}  // namespace graspflow::arms
