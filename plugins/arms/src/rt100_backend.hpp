// The UMI RT100 on its controller's serial line (resources `rt100_arm`, `rt100_gripper`); the
// protocol is in rt100_protocol.hpp, its sources in docs/references.md ([RT100-IP]).
//
// One Rt100Link owns the serial port and knows which IP the line talks to; the arm and the
// gripper (a motor of IP1) share it through a shared_ptr, each command frame under its lock. A
// link that lost a byte, timed out or got an unexpected answer is broken: it refuses every later
// frame (nothing more is sent) except stop_all(), which only stops.
//
// Motion: the RT100's IPs drive each motor to a NEW_POSITION at the motor's SPEED; nothing in
// the documents synchronises the motors along a path, and at 9600 baud a set of six targets takes
// about 0.2 s of line time (12 frames of 4 bytes plus 8 ms between commands). So a trajectory is
// streamed as setpoints `stream_period` apart (every sample would need 50 updates a second; only
// its end points would let the controller take a path of its own between them, unchecked):
// before anything is written the setpoints are checked by the guard again as the trajectory that
// is really sent, so the straight joint line between two of them is what the guard checked.
// Each setpoint is sent when the trajectory reaches the previous one; the last is then waited
// for (general status "task in progress" clear on both IPs) and the arm must end within
// goal_tolerance of it.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "arm_backend.hpp"
#include "rt100_protocol.hpp"
#include "serial.hpp"

namespace graspflow::arms {

struct Rt100LinkConfig {
  std::string device;     // required: "/dev/ttyUSB0"
  int baud = 9600;        // [UvA], [Shearer], [iLab]: 9600 8N1
  double io_timeout = 0.2;   // s for an answer to start and finish ([UvA]: within 100 ms)
  double command_gap = 0.008;  // s from one command to the next ([UvA] sleepltp8: 8 ms)
};

class Rt100Link {
 public:
  // Opens the port and runs the start-up of [UvA] ttyio.c: toggle off, identify (a restarted IP
  // is sent GO first), toggle once, toggle off, identify the other IP. BackendError naming the
  // device on any failure.
  explicit Rt100Link(Rt100LinkConfig config);
  const std::string& device() const { return cfg_.device; }
  const std::string& who() const { return who_; }  // "RT100 controller on /dev/ttyUSB0"

  // One command frame to `ip` (switching the line to it first) and its answer. Throws
  // BackendError and breaks the link on a timeout, a short or unknown answer.
  rt100::Answer transact(rt100::Ip ip, const rt100::Frame& f);
  void ack(rt100::Ip ip, const rt100::Frame& f);
  std::int16_t read_value(rt100::Ip ip, const rt100::Frame& f);
  std::uint8_t status(rt100::Ip ip, const rt100::Frame& f);
  // A deferred write of a controller parameter (two frames).
  void write_param(const rt100::Motor& m, rt100::Param p, std::int16_t value);
  // Actual position of a motor: current position - servo error ([UvA] rtx_read ACTUAL_POSITION).
  std::int32_t actual_position(const rt100::Motor& m);
  bool busy(rt100::Ip ip);  // general status: a task in progress

  // Dead stop on both IPs, whatever the line's state: waits out a partial frame, flushes, sends
  // 0x24, toggles, sends 0x24 again. Never throws; works on a broken link too.
  void stop_all() noexcept;
  bool broken() const;
  std::string broken_reason() const;
  // Every frame written, in order (tests and diagnostics): "IP1 0x7a 0x70 0xfe".
  std::size_t frames_sent() const;

 private:
  rt100::Answer raw(const rt100::Frame& f, bool allow_broken);
  void select(rt100::Ip ip);
  [[noreturn]] void fail(const std::string& why);
  Rt100LinkConfig cfg_;
  std::string who_;
  SerialPort port_;
  mutable std::recursive_mutex mutex_;
  rt100::Ip current_ = rt100::Ip::Ip0;
  std::string broken_;
  std::chrono::steady_clock::time_point last_write_{};
  std::size_t frames_ = 0;
};

struct Rt100ArmConfig {
  rt100::Scale scale = rt100::Scale::documented();
  double stream_period = 0.25;  // s between setpoints (the line's budget for six targets)
  double goal_tolerance = 0.01; // rad / m: a finished motion must end this close to its goal
  int motor_speed = 0;          // SPEED written to the arm's motors at connect (0: the controller's)
  bool power_on = true;         // send "free off" (motors powered) at connect ([Shearer], [iLab])
  double poll_interval = 0.02;  // s between status polls
};

class Rt100Arm : public ArmBackend {
 public:
  // Checks the motors' modes (absolute position mode, set when not), powers the motors and
  // reads the joints. BackendError naming the device on a failure.
  Rt100Arm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, std::shared_ptr<Rt100Link> link, Rt100ArmConfig config);
  std::string name() const override { return "rt100"; }
  bool real_time() const override { return true; }
  const std::shared_ptr<Rt100Link>& link() const { return link_; }
  JointState joint_state() override;
  void stop() noexcept override;
  int setpoints_sent() const { return setpoints_; }

 protected:
  void send_trajectory(const JointTrajectory& traj) override;
  bool do_wait_motion(double timeout_s, const Interrupt& interrupt) override;

 private:
  void send_setpoint(const rt100::ArmCounts& c);
  std::shared_ptr<Rt100Link> link_;
  Rt100ArmConfig cfg_;
  std::vector<double> plan_t_;
  std::vector<rt100::ArmCounts> plan_;
  std::size_t next_ = 0;  // the next setpoint of plan_ to send
  rt100::ArmCounts last_sent_{};
  bool have_last_ = false;
  JointVector goal_;
  std::chrono::steady_clock::time_point started_;
  int setpoints_ = 0;
};

struct Rt100GripperConfig {
  int open_counts = 1200;  // gripper motor counts at the widest opening ([Shearer]: range -30 .. 1200)
  int closed_counts = 0;   // at the closed fingers ([iLab] homes it closed and calls that 0)
  double stall_time = 0.3; // s without motion while closing short of the target: an object is held
  int stall_counts = 3;    // counts of motion that still count as "no motion"
  double poll_interval = 0.02;
};

// The RT100's gripper: motor 4 of IP1, on the arm's link.
class Rt100Gripper : public GripperBackend {
 public:
  Rt100Gripper(GripperLimits limits, std::shared_ptr<Rt100Link> link, Rt100GripperConfig config);
  std::string name() const override { return "rt100_gripper"; }
  GripperStatus status() override;
  // Holds the fingers where they are (their position as the new target); if the line does not
  // take that, a dead stop of both IPs. Never throws.
  void stop() noexcept override;
  int width_to_counts(double width) const;
  double counts_to_width(int counts) const;

 protected:
  void send(const GripperCommand& cmd) override;
  void do_wait(double timeout_s) override;

 private:
  std::shared_ptr<Rt100Link> link_;
  Rt100GripperConfig cfg_;
  int target_ = 0;
  bool closing_ = false;
  GripperContact contact_ = GripperContact::None;
};

}  // namespace graspflow::arms
