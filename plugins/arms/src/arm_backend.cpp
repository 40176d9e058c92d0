#include "arm_backend.hpp"

namespace graspflow::arms {

bool ArmBackend::faulted() const {
  std::lock_guard<std::mutex> lock(fault_mutex_);
  return !fault_.empty();
}
std::string ArmBackend::fault() const {
  std::lock_guard<std::mutex> lock(fault_mutex_);
  return fault_;
}
void ArmBackend::set_fault(const std::string& why) {
  std::lock_guard<std::mutex> lock(fault_mutex_);
  if (fault_.empty()) fault_ = why;
}

// Runs a command; a BackendError faults the backend and stops the arm before it propagates.
template <class F>
void ArmBackend::guarded(F&& fn) {
  if (faulted()) throw BackendError(name() + " backend is faulted (" + fault() + "); no further commands are sent");
  try {
    fn();
  } catch (const BackendError& e) {
    set_fault(e.what());
    stop();
    throw;
  }
}

void ArmBackend::execute(const JointTrajectory& traj) {
  guarded([&] {
    const JointState s = joint_state();
    guard_.check_trajectory(traj, s.q);  // GuardError: nothing sent, backend not faulted
    send_trajectory(traj);
  });
}

void ArmBackend::move_to(const JointVector& q, double speed_scale, double period) {
  if (!(speed_scale > 0 && speed_scale <= 1)) throw GuardError("speed scale must be in (0, 1]");
  JointTrajectory traj;
  guarded([&] {
    const JointState s = joint_state();
    if (s.q.size() != q.size()) throw GuardError("joint target has the wrong number of joints");
    const auto& l = guard_.limits();
    traj = guard_.fit({s.q, q}, s.q, l.max_velocity * speed_scale, l.max_acceleration * speed_scale, period);
  });
  execute(traj);
}

void ArmBackend::wait_motion(double timeout_s) {
  guarded([&] { do_wait_motion(timeout_s); });
}

void ArmBackend::gripper_move(const GripperCommand& cmd) {
  guarded([&] {
    guard_.check_gripper(cmd);
    send_gripper(cmd);
  });
}

void ArmBackend::wait_gripper(double timeout_s) {
  guarded([&] { do_wait_gripper(timeout_s); });
}

IdealBackend::IdealBackend(MotionGuard guard, JointVector initial) : ArmBackend(std::move(guard)), q_(std::move(initial)) {
  if (q_.size() != model().dof()) throw std::invalid_argument("ideal backend: initial state has the wrong size");
  width_ = this->guard().limits().gripper.max_width;
}

JointState IdealBackend::joint_state() {
  JointState s;
  s.q = q_;
  s.qd = JointVector::Zero(q_.size());
  return s;
}

GripperStatus IdealBackend::gripper_status() {
  GripperStatus g;
  g.active = true;
  g.width = width_;
  return g;
}

void IdealBackend::send_trajectory(const JointTrajectory& traj) {
  trajectories_.push_back(traj);
  q_ = traj.q.back();
}

void IdealBackend::send_gripper(const GripperCommand& cmd) {
  gripper_.push_back(cmd);
  width_ = cmd.width;
}

}  // namespace graspflow::arms
