#include "top_pick.hpp"

#include <cmath>
#include <sstream>

namespace graspflow::arms {

JointVector TopPick::ready_pose(const RobotModel& m) const {
  JointVector ready = cfg_.ready;
  if (ready.size() == 0) {
    auto it = m.poses.find("ready");
    if (it == m.poses.end())
      throw std::invalid_argument("top_pick: the " + m.name + " model has no 'ready' pose; give the strategy's 'ready' joints");
    ready = it->second;
  }
  if (ready.size() != m.dof())
    throw std::invalid_argument("top_pick: 'ready' has " + std::to_string(ready.size()) + " joints, the " + m.name +
                                " has " + std::to_string(m.dof()));
  if (!m.within_limits(ready)) throw std::invalid_argument("top_pick: 'ready' is outside the " + m.name + "'s joint limits");
  return ready;
}

void TopPick::prepare(PickCell& cell) {
  ready_pose(cell.arm.model());
  const GripperLimits& gl = cell.gripper.limits();
  if (cfg_.open_width > gl.max_width + 1e-12 || cfg_.grasp_width > gl.max_width + 1e-12)
    throw std::invalid_argument("top_pick: open_width / grasp_width exceed the " + cell.gripper.name() +
                                " gripper's opening of " + std::to_string(gl.max_width) + " m");
}

PickResult TopPick::on_target(PickCell& cell, const PickTarget& target) {
  ArmBackend& arm = cell.arm;
  GripperBackend& hand = cell.gripper;
  const IkSolver& ik = arm.ik();
  const Eigen::Isometry3d& grasp_in = target.pose;
  const Eigen::Vector3d& approach_in = target.approach;
  const double width = target.width;
  const JointVector ready = ready_pose(arm.model());
  PickResult out;
  auto reject = [&](const std::string& why) {
    out.message = why + "; nothing was sent";
    return out;
  };
  if (!grasp_in.matrix().allFinite() || !approach_in.allFinite() || approach_in.norm() < 1e-9 || !std::isfinite(width))
    return reject("target pose, approach or width is not finite");
  const GripperLimits& gl = hand.limits();
  if (width > gl.max_width) {
    std::ostringstream s;
    s << "object width " << width << " m exceeds the gripper's opening " << gl.max_width << " m";
    return reject(s.str());
  }
  const RobotModel& m = arm.model();
  const Eigen::Vector3d approach = approach_in.normalized();
  Eigen::Isometry3d grasp = grasp_in;
  if (cfg_.keep_ready_orientation) grasp.linear() = m.fk(ready).linear();
  Eigen::Isometry3d pregrasp = grasp;
  pregrasp.translation() -= cfg_.pregrasp_height * approach;
  try {
    arm.guard().check_pose(grasp, "grasp pose");
    arm.guard().check_pose(pregrasp, "pre-grasp pose");
  } catch (const GuardError& e) {
    return reject(std::string("target rejected: ") + e.what());
  }

  // Plan all of it from the states the arm will be in.
  const JointVector current = arm.joint_state().q;
  std::vector<JointVector> to_pregrasp;
  if (cfg_.joint_to_pregrasp) {
    // One joint motion: no Cartesian corners, which slow the time law of a long line down.
    const IkResult q = ik.nearest(pregrasp, ready);
    if (!q.ok) return reject("pre-grasp pose not reachable: " + q.error);
    to_pregrasp = {ready, q.q};
  } else {
    const CartesianPath line = plan_cartesian(ik, ready, pregrasp, cfg_.path);
    if (!line.complete()) return reject("pre-grasp pose not reachable in a straight line from ready: " + line.error);
    to_pregrasp = line.q;
  }
  const CartesianPath descend = plan_cartesian(ik, to_pregrasp.back(), grasp, cfg_.path);
  if (!descend.complete()) return reject("grasp pose not reachable in a straight line: " + descend.error);
  std::vector<JointVector> retreat(descend.q.rbegin(), descend.q.rend());

  const SafetyLimits& l = arm.guard().limits();
  const JointVector vmax = l.max_velocity * cfg_.speed_scale, amax = l.max_acceleration * cfg_.acceleration_scale;
  struct Motion {
    std::string name;
    JointTrajectory traj;
  };
  const std::vector<std::pair<std::string, std::vector<JointVector>>> paths = {
      {"ready", {current, ready}},
      {"pregrasp", to_pregrasp},
      {"descend", descend.q},
      {"retreat", retreat},
      {"return", {retreat.back(), ready}},
  };
  // Every trajectory through the guard from the state the previous one leaves (a dry run).
  std::vector<Motion> motions;
  JointVector state = current;
  for (const auto& [name, path] : paths) {
    try {
      motions.push_back({name, arm.guard().fit(path, state, vmax, amax, cfg_.period)});
    } catch (const GuardError& e) {
      return reject("motion '" + name + "' rejected by the guard: " + e.what());
    }
    state = motions.back().traj.q.back();
    out.motion_time += motions.back().traj.duration();
  }

  // Between motions: a stop request (Ctrl-C, an error elsewhere) ends the pick with the arm held.
  auto stopped = [&] {
    if (!cell.should_stop()) return false;
    arm.stop();
    hand.stop();
    out.status = PickResult::Status::Stopped;
    out.message = "stopped after " + std::to_string(out.steps.size()) + " step(s): the graph is stopping";
    return true;
  };
  auto move = [&](const Motion& mo) {
    if (stopped()) return false;
    arm.execute(mo.traj);
    try {
      arm.wait_motion(cfg_.motion_timeout + mo.traj.duration(), cell.should_stop);
    } catch (const MotionInterrupted& e) {
      hand.stop();
      out.status = PickResult::Status::Stopped;
      out.message = std::string(e.what()) + " (during '" + mo.name + "')";
      return false;
    }
    out.steps.push_back(mo.name);
    return true;
  };
  auto gripper = [&](const char* name, double w) {
    if (stopped()) return false;
    hand.move({w, cfg_.gripper_speed, cfg_.gripper_force});
    hand.wait(cfg_.gripper_timeout);
    out.steps.push_back(name);
    return true;
  };
  const double open = std::min(gl.max_width, std::max(cfg_.open_width, width + cfg_.open_margin));
  if (!move(motions[0]) || !gripper("open", open) || !move(motions[1]) || !move(motions[2]) ||
      !gripper("close", std::max(gl.min_width, cfg_.grasp_width)))
    return out;
  out.holding = hand.status().holding();
  if (!move(motions[3]) || !move(motions[4])) return out;
  out.status = PickResult::Status::Done;
  out.message = out.holding ? "picked: the gripper holds an object" : "sequence done: the gripper reports no object";
  return out;
}

}  // namespace graspflow::arms
