#include "arm_backend.hpp"

#include <chrono>
#include <cmath>

namespace graspflow::arms {

bool FaultLatch::faulted() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !fault_.empty();
}
std::string FaultLatch::fault() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fault_;
}
void FaultLatch::set(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fault_.empty()) fault_ = why.empty() ? std::string("unknown failure") : why;
}

ArmBackend::ArmBackend(MotionGuard guard, std::shared_ptr<const IkSolver> ik) : guard_(std::move(guard)), ik_(std::move(ik)) {
  if (!ik_) throw std::invalid_argument("arm backend: no IK solver");
  if (ik_->model().dof() != guard_.model().dof())
    throw std::invalid_argument("arm backend: the IK solver's model does not match the guard's");
}

void ArmBackend::execute(const JointTrajectory& traj, const ContactStop& contact) {
  guarded([&] {
    if (contact.enabled() && !can_stop_at_contact())
      throw GuardError("the " + name() + " arm cannot stop a motion at contact (a contact force was asked for)");
    if (contact.force < 0 || !std::isfinite(contact.force)) throw GuardError("contact force must be finite and >= 0");
    if (!(contact.duration >= 0 && contact.duration < 10)) throw GuardError("contact duration must be in [0, 10) s");
    const JointState s = joint_state();
    guard_.check_trajectory(traj, s.q);  // GuardError: nothing sent, backend not faulted
    if (traj.q.size() < 2) return;       // already there: nothing to send
    if (contact.enabled())
      send_guarded_trajectory(traj, contact);
    else
      send_trajectory(traj);
  });
}

void ArmBackend::send_guarded_trajectory(const JointTrajectory&, const ContactStop&) {
  throw GuardError("the " + name() + " arm cannot stop a motion at contact");
}

std::int64_t ArmBackend::system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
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

MotionEnd ArmBackend::wait_motion(double timeout_s, const Interrupt& interrupt) {
  bool done = true;
  guarded([&] { done = do_wait_motion(timeout_s, interrupt); });
  if (!done) {
    stop();
    throw MotionInterrupted(name() + " arm stopped mid-motion: the graph is stopping");
  }
  return stopped_at_contact() ? MotionEnd::Blocked : MotionEnd::Reached;
}

void GripperBackend::move(const GripperCommand& cmd) {
  guarded([&] {
    check_gripper_command(limits_, cmd);  // GuardError: nothing sent
    send(cmd);
  });
}

void GripperBackend::wait(double timeout_s) {
  guarded([&] { do_wait(timeout_s); });
}

IdealArm::IdealArm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, JointVector initial)
    : ArmBackend(std::move(guard), std::move(ik)), q_(std::move(initial)) {
  if (q_.size() != model().dof())
    throw std::invalid_argument("ideal arm: the initial pose has " + std::to_string(q_.size()) + " joints, the " +
                                model().name + " has " + std::to_string(model().dof()));
  if (!model().within_limits(q_)) throw std::invalid_argument("ideal arm: the initial pose is outside the joint limits");
}

JointState IdealArm::joint_state() {
  JointState s;
  s.q = q_;
  s.qd = JointVector::Zero(q_.size());
  return s;
}

void IdealArm::send_trajectory(const JointTrajectory& traj) {
  blocked_ = false;
  trajectories_.push_back(traj);
  q_ = traj.q.back();
}

void IdealArm::send_guarded_trajectory(const JointTrajectory& traj, const ContactStop&) {
  ++guarded_;
  trajectories_.push_back(traj);
  blocked_ = blocks_left_ > 0 && skip_ == 0;
  if (skip_ > 0 && blocks_left_ > 0) --skip_;
  if (!blocked_) {
    q_ = traj.q.back();
    return;
  }
  --blocks_left_;
  const auto k = static_cast<std::size_t>(block_fraction_ * double(traj.q.size() - 1));
  q_ = traj.q[std::min(k, traj.q.size() - 1)];
}

IdealGripper::IdealGripper(GripperLimits limits) : GripperBackend(limits), width_(limits.max_width) {}

GripperStatus IdealGripper::status() {
  GripperStatus g;
  g.active = true;
  g.width = width_;
  if (holding_) g.contact = GripperContact::Inner;
  return g;
}

void IdealGripper::send(const GripperCommand& cmd) {
  commands_.push_back(cmd);
  const bool closing = cmd.width < width_;
  holding_ = closing && object_width_ > 0 && cmd.width < object_width_ && width_ >= object_width_;
  width_ = holding_ ? object_width_ : cmd.width;
}

}  // namespace graspflow::arms
