// The real UR arm backend (resource `ur_arm`): URScript programs over the secondary interface
// (30002), the arm's state over RTDE (30004), the controller's messages (runtime exceptions,
// errors, textmsg) from the primary interface (30001, ur_primary.hpp), the dashboard server
// (29999) for the robot mode check at connect and "stop". The Robotiq 2F-85 on its wrist is a gripper of its own
// (robotiq.hpp, resource `robotiq_2f85`).
//
// Safety: every program is a complete `def ... end` built from one guard-checked trajectory and
// written in one piece. If the link fails while a program is sent or runs, the backend stops the
// arm (a stopj program on a fresh connection, then dashboard "stop"), reports it and is faulted:
// nothing is resent, the rest of the sequence is not attempted.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "arm_backend.hpp"
#include "rtde.hpp"
#include "ur_primary.hpp"
#include "ur_script.hpp"

namespace graspflow::arms {

class TcpConnection;

struct UrConfig {
  std::string host;  // the controller; required, nothing is contacted without it
  std::uint16_t script_port = 30002, rtde_port = 30004, dashboard_port = 29999;
  std::uint16_t primary_port = 30001;  // 0: no controller messages in the errors
  bool use_dashboard = true;
  double connect_timeout = 3.0;  // s
  double io_timeout = 2.0;       // s per request
  double start_timeout = 1.0;    // s for a sent program to show up as playing (plus 1 ms per line)
  double rtde_frequency = 125;   // Hz (CB3 maximum; e-Series up to 500)
  double goal_tolerance = 2e-3;  // rad: a finished motion must end this close to its last sample
  // Motions are planned from the newest RTDE state only when it is at most this old (s): an older
  // one means the stream stalled and the arm may be somewhere else.
  double state_max_age = 0.05;
  // A program already running on the controller is an error at connect, unless this is set: then
  // it is stopped (dashboard "stop") and the arm taken over.
  bool take_over = false;
  // The dashboard's "get robot model" (and CB3 / e-Series from the controller version) must
  // match the configured model ("ur5", "ur5e", "ur10", "ur10e").
  bool check_model = true;
  // The controller-side watchdog (ur_script.hpp): the RTDE input register of the heartbeat (-1:
  // none) and how long the program may miss it before it stops the arm by itself, s.
  int watchdog_register = 24;
  double watchdog_timeout = 0.1;
  ServoSettings servo;
};

class UrArm : public ArmBackend {
 public:
  // Connects RTDE and the dashboard and checks, each with its own error: the controller is in
  // remote control (e-Series), its robot mode is RUNNING, the safety mode allows motion, no
  // program is running (or take_over), and the robot model is the configured one.
  UrArm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, UrConfig config);
  ~UrArm() override;
  std::string name() const override { return "ur"; }
  bool real_time() const override { return true; }
  const rtde::Version& controller_version() const { return rtde_->version(); }
  // The servo and watchdog settings every program is written with.
  const ServoSettings& servo() const { return cfg_.servo; }
  JointState joint_state() override;
  void stop() noexcept override;
  int programs_sent() const { return programs_; }
  // Contact stops are watched here, on the PC: the TCP force the controller streams
  // (actual_TCP_force; the norm of Fx, Fy, Fz less its value when the motion was sent, so a
  // payload or sensor offset does not count) above the ContactStop's force for its duration
  // stops the arm as stop() does (a stopj program, then dashboard "stop"); the wait returns
  // Blocked, not a fault. A controller that does not stream the force cannot.
  bool can_stop_at_contact() const override;

 protected:
  void send_trajectory(const JointTrajectory& traj) override;
  void send_guarded_trajectory(const JointTrajectory& traj, const ContactStop& contact) override;
  bool stopped_at_contact() const override { return blocked_; }
  bool do_wait_motion(double timeout_s, const Interrupt& interrupt) override;

 private:
  std::string dashboard(const std::string& command);
  UrConfig cfg_;
  std::unique_ptr<rtde::Client> rtde_;
  std::unique_ptr<TcpConnection> dashboard_;
  std::unique_ptr<TcpConnection> script_;  // the connection the running program came over
  std::unique_ptr<primary::Monitor> primary_;
  primary::Clock::time_point sent_at_;  // when the running program was sent
  JointVector goal_;
  int programs_ = 0;
  int program_lines_ = 0;
  ContactStop contact_;               // the running program's (force 0: none)
  std::array<double, 3> force_zero_{};  // the TCP force when it was sent
  bool blocked_ = false;              // it was stopped at contact
};

}  // namespace graspflow::arms
