#include "pick_steps.hpp"

namespace graspflow::arms {

StepPlanner::StepPlanner(const ArmBackend& arm, JointVector start, double speed_scale, double acceleration_scale,
                         double period)
    : guard_(arm.guard()),
      vmax_(arm.guard().limits().max_velocity * speed_scale),
      amax_(arm.guard().limits().max_acceleration * acceleration_scale),
      period_(period),
      state_(std::move(start)) {}

void StepPlanner::move_along(const std::string& name, const std::vector<JointVector>& path, const ContactStop& contact) {
  PickStep s;
  s.name = name;
  s.contact = contact;
  try {
    s.traj = guard_.fit(path, state_, vmax_, amax_, period_);
  } catch (const GuardError& e) {
    throw GuardError("motion '" + name + "' rejected by the guard: " + e.what());
  }
  state_ = s.traj.q.back();
  motion_time_ += s.traj.duration();
  steps_.push_back(std::move(s));
}

void StepPlanner::grip(const std::string& name, const GripperCommand& cmd, const GripperLimits& limits) {
  try {
    check_gripper_command(limits, cmd);
  } catch (const GuardError& e) {
    throw GuardError("gripper step '" + name + "' rejected: " + e.what());
  }
  PickStep s;
  s.name = name;
  s.gripper = cmd;
  steps_.push_back(std::move(s));
}

bool StepRunner::stopped() {
  if (!cell_.should_stop()) return false;
  cell_.arm.stop();
  cell_.gripper.stop();
  out_.status = PickResult::Status::Stopped;
  out_.message = "stopped after " + std::to_string(out_.steps.size()) + " step(s): the graph is stopping";
  return true;
}

bool StepRunner::grip(const std::string& name, const GripperCommand& cmd) {
  if (stopped()) return false;
  cell_.gripper.move(cmd);
  cell_.gripper.wait(gripper_timeout_);
  out_.steps.push_back(name);
  return true;
}

bool StepRunner::run(const PickStep& step) {
  if (!step.is_motion()) return grip(step.name, step.gripper);
  if (stopped()) return false;
  ArmBackend& arm = cell_.arm;
  arm.execute(step.traj, step.contact);
  MotionEnd end = MotionEnd::Reached;
  try {
    end = arm.wait_motion(motion_timeout_ + step.traj.duration(), cell_.should_stop);
  } catch (const MotionInterrupted& e) {
    cell_.gripper.stop();
    out_.status = PickResult::Status::Stopped;
    out_.message = std::string(e.what()) + " (during '" + step.name + "')";
    return false;
  } catch (const BackendError& e) {
    throw BackendError(std::string(e.what()) + " (during '" + step.name + "')");  // the arm is faulted and stopped
  }
  executed_ += step.traj.duration();
  out_.steps.push_back(step.name);
  if (end == MotionEnd::Blocked) {
    blocked_ = step.name;
    out_.steps.back() += " (stopped at contact)";
  }
  return true;
}

bool StepRunner::run(const std::vector<PickStep>& steps, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to && i < steps.size() && blocked_.empty(); ++i)
    if (!run(steps[i])) return false;
  return true;
}

}  // namespace graspflow::arms
