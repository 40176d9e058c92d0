// ArmBackend: the one interface behind which every arm runs — the kinematic `ideal` arm, the
// MuJoCo simulation and the real controllers (UR + Robotiq, ...).
//
// Commands go through non-virtual entry points (execute, gripper_move) that run the MotionGuard
// first and hand the backend only what passed; a backend implements the protected send_* hooks
// and cannot be reached around the guard. After a communication failure the backend is faulted:
// it stops the arm, reports the reason and refuses every further command (no retry, no resend of
// the rest of a motion) until it is rebuilt.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "safety.hpp"
#include "trajectory.hpp"

namespace graspflow::arms {

// A failure of the robot or the link to it (connection lost, protective stop, timeout).
class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointState {
  JointVector q, qd;
  bool moving = false;
};

enum class GripperContact { None, Inner, Outer };  // Robotiq OBJ: 2 = inner, 1 = outer

struct GripperStatus {
  bool active = false;
  bool moving = false;
  double width = 0;  // m
  GripperContact contact = GripperContact::None;  // stopped on an object while closing/opening
  std::vector<std::string> touching;  // object ids in contact with the fingers (simulation only)
  std::string fault;                  // empty when fine
  bool object_detected() const { return contact != GripperContact::None; }
};

class ArmBackend {
 public:
  explicit ArmBackend(MotionGuard guard) : guard_(std::move(guard)) {}
  virtual ~ArmBackend() = default;
  ArmBackend(const ArmBackend&) = delete;
  ArmBackend& operator=(const ArmBackend&) = delete;

  virtual std::string name() const = 0;
  const MotionGuard& guard() const { return guard_; }
  const RobotModel& model() const { return guard_.model(); }

  // Checks the trajectory against the guard (GuardError: nothing was sent), then sends it.
  // Returns once the backend accepted it; wait_motion() blocks until it is done.
  void execute(const JointTrajectory& traj);
  // A joint target: a trajectory from the current state under the guard's limits scaled by
  // speed_scale (0, 1], sampled every `period` s, through execute().
  void move_to(const JointVector& q, double speed_scale, double period);
  // Blocks until the motion ends; BackendError on a fault or after timeout_s.
  void wait_motion(double timeout_s);

  void gripper_move(const GripperCommand& cmd);  // guard, then send
  void wait_gripper(double timeout_s);

  virtual JointState joint_state() = 0;
  virtual GripperStatus gripper_status() = 0;
  // Stops arm and gripper motion as fast as is safe. Never throws; callable in any state.
  virtual void stop() noexcept = 0;

  bool faulted() const;
  std::string fault() const;

 protected:
  virtual void send_trajectory(const JointTrajectory& traj) = 0;
  virtual void do_wait_motion(double timeout_s) = 0;
  virtual void send_gripper(const GripperCommand& cmd) = 0;
  virtual void do_wait_gripper(double timeout_s) = 0;

 private:
  template <class F>
  void guarded(F&& fn);
  void set_fault(const std::string& why);
  MotionGuard guard_;
  mutable std::mutex fault_mutex_;
  std::string fault_;
};

// The kinematic arm: a trajectory is reached instantly and the state is what was commanded.
// Everything sent is kept, so tests can inspect it.
class IdealBackend : public ArmBackend {
 public:
  IdealBackend(MotionGuard guard, JointVector initial);
  std::string name() const override { return "ideal"; }
  JointState joint_state() override;
  GripperStatus gripper_status() override;
  void stop() noexcept override { ++stops_; }

  const std::vector<JointTrajectory>& trajectories() const { return trajectories_; }
  const std::vector<GripperCommand>& gripper_commands() const { return gripper_; }
  int stops() const { return stops_; }

 protected:
  void send_trajectory(const JointTrajectory& traj) override;
  void do_wait_motion(double) override {}
  void send_gripper(const GripperCommand& cmd) override;
  void do_wait_gripper(double) override {}

 private:
  JointVector q_;
  double width_ = 0;
  std::vector<JointTrajectory> trajectories_;
  std::vector<GripperCommand> gripper_;
  int stops_ = 0;
};

}  // namespace graspflow::arms
