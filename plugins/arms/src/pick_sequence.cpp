#include "pick_sequence.hpp"

#include <cmath>
#include <sstream>

namespace graspflow::arms {

PickSequence::PickSequence(ArmBackend& arm, const IkSolver& ik, PickConfig config)
    : arm_(arm), ik_(ik), cfg_(std::move(config)) {
  if (cfg_.ready.size() != arm_.model().dof()) throw std::invalid_argument("ready pose has the wrong number of joints");
}

PickOutcome PickSequence::run(const Eigen::Isometry3d& grasp_in, const Eigen::Vector3d& approach_in, double width) {
  PickOutcome out;
  auto reject = [&](const std::string& why) {
    out.message = why + "; nothing was sent";
    return out;
  };
  if (!grasp_in.matrix().allFinite() || !approach_in.allFinite() || approach_in.norm() < 1e-9 || !std::isfinite(width))
    return reject("target pose, approach or width is not finite");
  const GripperLimits& gl = arm_.guard().limits().gripper;
  if (width > gl.max_width) {
    std::ostringstream s;
    s << "object width " << width << " m exceeds the gripper's opening " << gl.max_width << " m";
    return reject(s.str());
  }
  const RobotModel& m = arm_.model();
  const Eigen::Vector3d approach = approach_in.normalized();
  Eigen::Isometry3d grasp = grasp_in;
  if (cfg_.keep_ready_orientation) grasp.linear() = m.fk(cfg_.ready).linear();
  Eigen::Isometry3d pregrasp = grasp;
  pregrasp.translation() -= cfg_.pregrasp_height * approach;
  try {
    arm_.guard().check_pose(grasp, "grasp pose");
    arm_.guard().check_pose(pregrasp, "pre-grasp pose");
  } catch (const GuardError& e) {
    return reject(std::string("target rejected: ") + e.what());
  }

  // Plan all of it from the states the arm will be in.
  const JointVector current = arm_.joint_state().q;
  const CartesianPath to_pregrasp = plan_cartesian(ik_, cfg_.ready, pregrasp, cfg_.path);
  if (!to_pregrasp.complete()) return reject("pre-grasp pose not reachable in a straight line from ready: " + to_pregrasp.error);
  const CartesianPath descend = plan_cartesian(ik_, to_pregrasp.q.back(), grasp, cfg_.path);
  if (!descend.complete()) return reject("grasp pose not reachable in a straight line: " + descend.error);
  std::vector<JointVector> retreat(descend.q.rbegin(), descend.q.rend());

  const SafetyLimits& l = arm_.guard().limits();
  const JointVector vmax = l.max_velocity * cfg_.speed_scale, amax = l.max_acceleration * cfg_.acceleration_scale;
  struct Motion {
    std::string name;
    JointTrajectory traj;
  };
  const std::vector<std::pair<std::string, std::vector<JointVector>>> paths = {
      {"ready", {current, cfg_.ready}},
      {"pregrasp", to_pregrasp.q},
      {"descend", descend.q},
      {"retreat", retreat},
      {"return", {retreat.back(), cfg_.ready}},
  };
  // Every trajectory through the guard from the state the previous one leaves (a dry run).
  std::vector<Motion> motions;
  JointVector state = current;
  for (const auto& [name, path] : paths) {
    try {
      motions.push_back({name, arm_.guard().fit(path, state, vmax, amax, cfg_.period)});
    } catch (const GuardError& e) {
      return reject("motion '" + name + "' rejected by the guard: " + e.what());
    }
    state = motions.back().traj.q.back();
    out.motion_time += motions.back().traj.duration();
  }

  auto move = [&](const Motion& mo) {
    arm_.execute(mo.traj);
    arm_.wait_motion(cfg_.motion_timeout + mo.traj.duration());
    out.steps.push_back(mo.name);
  };
  auto gripper = [&](const char* name, double w) {
    arm_.gripper_move({w, cfg_.gripper_speed, cfg_.gripper_force});
    arm_.wait_gripper(cfg_.gripper_timeout);
    out.steps.push_back(name);
  };
  const double open = std::min(gl.max_width, std::max(cfg_.open_width, width + cfg_.open_margin));
  move(motions[0]);
  gripper("open", open);
  move(motions[1]);
  move(motions[2]);
  gripper("close", std::max(gl.min_width, cfg_.grasp_width));
  const GripperStatus g = arm_.gripper_status();
  out.holding = g.object_detected() || !g.touching.empty();
  move(motions[3]);
  move(motions[4]);
  out.done = true;
  out.message = out.holding ? "picked: the gripper holds an object" : "sequence done: the gripper reports no object";
  return out;
}

}  // namespace graspflow::arms
