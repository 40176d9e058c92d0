#include "servo_pick.hpp"

#include <cmath>
#include <sstream>

namespace graspflow::arms {

namespace {

std::string mm(double m) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << m * 1000 << " mm";
  return s.str();
}

}  // namespace

void ServoPick::prepare(PickCell& cell) {
  const RobotModel& m = cell.arm.model();
  if (cfg_.start.size() != 0) {
    if (cfg_.start.size() != m.dof())
      throw std::invalid_argument("servo_pick: 'start' has " + std::to_string(cfg_.start.size()) + " joints, the " + m.name +
                                  " has " + std::to_string(m.dof()));
    if (!m.within_limits(cfg_.start))
      throw std::invalid_argument("servo_pick: 'start' is outside the " + m.name + "'s joint limits");
  }
  const GripperLimits& gl = cell.gripper.limits();
  if (cfg_.open_width > gl.max_width + 1e-12 || cfg_.grasp_width > gl.max_width + 1e-12)
    throw std::invalid_argument("servo_pick: open_width / grasp_width exceed the " + cell.gripper.name() +
                                " gripper's opening of " + std::to_string(gl.max_width) + " m");
  phase_ = Phase::Start;
  stable_ = 0;
  anchor_.reset();
  last_stamp_.reset();
  motion_end_.reset();
}

Eigen::Isometry3d ServoPick::hover_pose(const PickTarget& target, double above) const {
  const Eigen::Vector3d z = target.approach.normalized();
  Eigen::Vector3d d = cfg_.closing_yaw ? Eigen::Vector3d(std::cos(*cfg_.closing_yaw), std::sin(*cfg_.closing_yaw), 0)
                                       : Eigen::Vector3d(target.pose.linear().col(1));
  d = (d - d.dot(z) * z).normalized();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (cfg_.closing_axis == 'x') {
    t.linear().col(0) = d;
    t.linear().col(1) = z.cross(d);
  } else {
    t.linear().col(1) = d;
    t.linear().col(0) = d.cross(z);
  }
  t.linear().col(2) = z;
  t.translation() = target.pose.translation() - above * z;
  return t;
}

// One guarded joint motion from the current state; the result keeps `out` and adds the step.
PickResult ServoPick::move_to(PickCell& cell, const JointVector& goal, const std::string& step, PickResult out) {
  ArmBackend& arm = cell.arm;
  const JointVector now = arm.joint_state().q;
  const SafetyLimits& l = arm.guard().limits();
  JointTrajectory traj;
  try {
    traj = arm.guard().fit({now, goal}, now, l.max_velocity * cfg_.speed_scale, l.max_acceleration * cfg_.acceleration_scale,
                           cfg_.period);
    arm.execute(traj);  // the guard checks again against the state then (GuardError: nothing was sent)
  } catch (const GuardError& e) {
    out.status = PickResult::Status::Rejected;
    out.message = "motion '" + step + "' rejected by the guard: " + e.what() + "; nothing was sent";
    return out;
  }
  try {
    arm.wait_motion(cfg_.motion_timeout + traj.duration(), cell.should_stop);
  } catch (const MotionInterrupted& e) {
    cell.gripper.stop();
    out.status = PickResult::Status::Stopped;
    out.message = std::string(e.what()) + " (during '" + step + "')";
    return out;
  }
  out.motion_time += traj.duration();
  out.steps.push_back(step);
  motion_end_ = arm.now_ns();
  return out;
}

PickResult ServoPick::on_target(PickCell& cell, const PickTarget& target) {
  ArmBackend& arm = cell.arm;
  GripperBackend& hand = cell.gripper;
  PickResult out;
  auto reject = [&out](const std::string& why) {
    out.status = PickResult::Status::Rejected;
    out.message = why + "; nothing was sent";
    return out;
  };
  if (!target.pose.matrix().allFinite() || !target.approach.allFinite() || target.approach.norm() < 1e-9)
    return reject("target pose or approach is not finite");
  if (phase_ == Phase::Done) return reject("the pick is over");
  if (cell.should_stop()) {
    out.status = PickResult::Status::Stopped;
    out.message = "the graph is stopping";
    return out;
  }
  // A frame from before the last motion ended shows the object where it was (step 2 takes a new
  // image after each move).
  if (target.stamp_ns && motion_end_ && *target.stamp_ns < *motion_end_) {
    out.status = PickResult::Status::Running;
    out.message = "target from a frame before the last motion ended: waiting for a newer one";
    return out;
  }

  if (phase_ == Phase::Start) {
    // Step 1: the start pose, the hand open.
    out.status = PickResult::Status::Running;
    hand.move({cfg_.open_width, cfg_.gripper_speed, cfg_.gripper_force});
    hand.wait(cfg_.gripper_timeout);
    out.steps.push_back("open");
    if (cfg_.start.size() != 0) out = move_to(cell, cfg_.start, "start", out);
    else motion_end_ = arm.now_ns();
    if (out.status == PickResult::Status::Running) {
      phase_ = Phase::Approach;
      out.message = "at the start pose, hand open";
    }
    return out;
  }

  // Stability (step 6): the object stayed within stable_tolerance of where it was when the count
  // began (a slow, steady motion drifts out of it; measured loop to loop it would pass).
  const Eigen::Vector3d p = target.pose.translation();
  if (last_stamp_ && target.stamp_ns && double(*target.stamp_ns - *last_stamp_) * 1e-9 > cfg_.max_gap) anchor_.reset();
  if (anchor_ && (p - *anchor_).norm() < cfg_.stable_tolerance) {
    ++stable_;
  } else {
    stable_ = 0;
    anchor_ = p;
  }
  if (target.stamp_ns) last_stamp_ = target.stamp_ns;

  // Step 4: the hover pose palm down (first approach_height above it), the IK solution nearest
  // the current joints.
  const bool descending = phase_ == Phase::Descend || cfg_.approach_height <= 0;
  const Eigen::Isometry3d hover = hover_pose(target, cfg_.above + (descending ? 0.0 : cfg_.approach_height));
  try {
    arm.guard().check_pose(hover, "hover pose");
  } catch (const GuardError& e) {
    return reject(std::string("target rejected: ") + e.what());
  }
  const JointVector q_now = arm.joint_state().q;
  const IkResult ik = arm.ik().nearest(hover, q_now, 1e-4, 1e-3);
  if (!ik.ok) return reject("hover pose not reachable: " + ik.error);
  const double off = position_error(arm.model().fk(q_now), hover);

  if (!descending && off <= cfg_.arrive_tolerance) phase_ = Phase::Descend;  // above it: now down to the hover pose
  if (descending && off <= cfg_.arrive_tolerance && stable_ >= cfg_.stable_loops) {
    // Step 7: close, then lift straight up.
    hand.move({std::max(hand.limits().min_width, cfg_.grasp_width), cfg_.gripper_speed, cfg_.gripper_force});
    hand.wait(cfg_.gripper_timeout);
    out.steps.push_back("close");
    out.holding = hand.status().holding();
    const JointVector closed_at = arm.joint_state().q;
    Eigen::Isometry3d up = arm.model().fk(closed_at);
    up.translation().z() += cfg_.lift;
    const CartesianPath lift = plan_cartesian(arm.ik(), closed_at, up, cfg_.path);
    phase_ = Phase::Done;
    if (!lift.complete()) {
      out.status = PickResult::Status::Done;
      out.message = "closed" + std::string(out.holding ? " on the object" : " on nothing") +
                    ", but the lift is not reachable in a straight line: " + lift.error + "; the arm holds";
      return out;
    }
    const SafetyLimits& l = arm.guard().limits();
    JointTrajectory traj;
    try {
      traj = arm.guard().fit(lift.q, lift.q.front(), l.max_velocity * cfg_.speed_scale,
                             l.max_acceleration * cfg_.acceleration_scale, cfg_.period);
      arm.execute(traj);
    } catch (const GuardError& e) {
      out.status = PickResult::Status::Done;
      out.message = std::string("closed, the lift rejected by the guard: ") + e.what() + "; the arm holds";
      return out;
    }
    try {
      arm.wait_motion(cfg_.motion_timeout + traj.duration(), cell.should_stop);
    } catch (const MotionInterrupted& e) {
      out.status = PickResult::Status::Stopped;
      out.message = std::string(e.what()) + " (during 'lift')";
      return out;
    }
    out.motion_time += traj.duration();
    out.steps.push_back("lift");
    out.holding = hand.status().holding();
    out.status = PickResult::Status::Done;
    out.message = out.holding ? "taken: the hand holds an object" : "sequence done: the hand reports no object";
    return out;
  }

  // Step 5: a fixed fraction of the way.
  const JointVector goal = q_now + cfg_.fraction * (ik.q - q_now);
  out.status = PickResult::Status::Running;
  out = move_to(cell, goal, "approach", out);
  if (out.status == PickResult::Status::Running)
    out.message = std::string(descending ? "descent: " : "approach: ") + mm(off) + " from the " +
                  (descending ? "hover pose" : "pose above it") + ", object stable for " + std::to_string(stable_) + " loop(s)";
  return out;
}

}  // namespace graspflow::arms
