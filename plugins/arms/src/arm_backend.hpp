// ArmBackend and GripperBackend: the one interface behind which every arm and every gripper runs —
// the kinematic `ideal` ones, the MuJoCo simulation (plugins/sim) and the real controllers (UR,
// Robotiq, ...). Graphs get them as resources (ideal_arm, sim_arm, ur_arm; ideal_gripper,
// sim_gripper, robotiq_2f85) and one sink (arm_pick_sink) drives them through a pick strategy.
//
// Commands go through non-virtual entry points (execute, move) that run the guard first and hand
// the backend only what passed; a backend implements the protected send_* hooks and cannot be
// reached around the guard. After a communication failure a backend is faulted: it stops, reports
// the reason and refuses every further command (no retry, no resend of the rest of a motion) until
// it is rebuilt.
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ik.hpp"
#include "safety.hpp"
#include "trajectory.hpp"

namespace graspflow::arms {

// A failure of the robot or the link to it (connection lost, protective stop, timeout).
class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A wait for a motion ended early because the caller asked (the graph is stopping); the arm has
// been stopped. Not a fault: the backend takes commands again.
class MotionInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Asked between the steps of a wait: true means stop now.
using Interrupt = std::function<bool()>;

// A motion that stops where the arm meets something (a guarded move: the descent onto a part in a
// bin, where a finger may land on a neighbour): the backend watches the force at the tool while
// the motion runs and, once it has stayed above `force` for `duration`, stops the arm there and
// reports MotionEnd::Blocked. That is not a fault: the backend takes commands again and the caller
// backs off. force = 0: an ordinary motion (a stall is then a fault, as for every motion).
struct ContactStop {
  double force = 0;        // N at the tool (the fingers' contacts with the world in the simulation)
  double duration = 0.02;  // s above `force` (a finger brushing past a part is a spike, not a stop)
  bool enabled() const { return force > 0; }
};

// The ContactStop's rule, for the backends' waits: press(force, dt) with each new force reading
// (dt: s since the previous one) is true once the force has stayed above stop.force for
// stop.duration. It also keeps the peak force and the longest time above stop.force (for tests
// and the sim's report).
struct ContactWatch {
  ContactStop stop;
  double pressed = 0, longest = 0, peak = 0;
  bool press(double force, double dt) {
    peak = std::max(peak, force);
    pressed = force > stop.force ? pressed + dt : 0.0;
    longest = std::max(longest, pressed);
    return stop.enabled() && pressed >= stop.duration;
  }
};

// How a wait for a motion ended (an interrupt throws MotionInterrupted, a failure BackendError).
enum class MotionEnd { Reached, Blocked };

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
  bool holding() const { return object_detected() || !touching.empty(); }
};

// The first failure of a backend, kept until it is rebuilt. Thread-safe.
class FaultLatch {
 public:
  bool faulted() const;
  std::string fault() const;
  void set(const std::string& why);  // keeps the first reason

  // Runs a command of `who` ("ur arm"): refused once faulted; a BackendError faults, calls
  // stop() and propagates. GuardErrors (nothing was sent) pass through without a fault.
  template <class F, class Stop>
  void run(const std::string& who, F&& command, Stop&& stop) {
    if (faulted()) throw BackendError(who + " is faulted (" + fault() + "); no further commands are sent");
    try {
      command();
    } catch (const BackendError& e) {
      set(e.what());
      stop();
      throw;
    }
  }

 private:
  mutable std::mutex mutex_;
  std::string fault_;
};

class ArmBackend {
 public:
  ArmBackend(MotionGuard guard, std::shared_ptr<const IkSolver> ik);
  virtual ~ArmBackend() = default;
  ArmBackend(const ArmBackend&) = delete;
  ArmBackend& operator=(const ArmBackend&) = delete;

  virtual std::string name() const = 0;  // "ideal", "sim", "ur", ...
  // True for a real arm: it moves in wall-clock time, so targets are aged by the system clock
  // (arm_pick_sink's clock: auto).
  virtual bool real_time() const { return false; }
  // The arm's clock in the time base of the graph's stream, ns: the system clock for a real arm
  // (cameras stamp frames at acquisition by it), the simulation time for a simulated one;
  // nullopt for an arm without time (the ideal arm). A node that must see a picture taken after
  // a motion ended compares frame timestamps with it.
  virtual std::optional<std::int64_t> now_ns() { return real_time() ? std::optional<std::int64_t>(system_now_ns()) : std::nullopt; }
  static std::int64_t system_now_ns();
  const MotionGuard& guard() const { return guard_; }
  const RobotModel& model() const { return guard_.model(); }
  // Inverse kinematics of model() (closed form for the UR family, numeric otherwise).
  const IkSolver& ik() const { return *ik_; }

  // Checks the trajectory against the guard (GuardError: nothing was sent), then sends it.
  // Returns once the backend accepted it; wait_motion() blocks until it is done. With `contact`
  // enabled the motion stops at contact (see ContactStop); GuardError, nothing sent, on an arm
  // that cannot (can_stop_at_contact()).
  void execute(const JointTrajectory& traj, const ContactStop& contact = {});
  // A joint target: a trajectory from the current state under the guard's limits scaled by
  // speed_scale (0, 1], sampled every `period` s, through execute().
  void move_to(const JointVector& q, double speed_scale, double period);
  // Blocks until the motion ends; BackendError on a fault or after timeout_s; when `interrupt`
  // turns true meanwhile, stops the arm and throws MotionInterrupted. Blocked: a motion sent with
  // a ContactStop met something and the arm was stopped there (it stands still, not faulted).
  MotionEnd wait_motion(double timeout_s, const Interrupt& interrupt = {});
  // Whether this backend can run a motion with a ContactStop (it senses contact while moving).
  virtual bool can_stop_at_contact() const { return false; }

  virtual JointState joint_state() = 0;
  // Stops the arm as fast as is safe. Never throws; callable in any state.
  virtual void stop() noexcept = 0;

  bool faulted() const { return fault_.faulted(); }
  std::string fault() const { return fault_.fault(); }

 protected:
  virtual void send_trajectory(const JointTrajectory& traj) = 0;
  // The same with a contact stop; only called where can_stop_at_contact(). The backend stops the
  // arm itself at contact; stopped_at_contact() then says so until the next motion is sent.
  virtual void send_guarded_trajectory(const JointTrajectory& traj, const ContactStop& contact);
  virtual bool stopped_at_contact() const { return false; }
  // Waits; returns false when `interrupt` (may be empty) turned true before the motion ended.
  virtual bool do_wait_motion(double timeout_s, const Interrupt& interrupt) = 0;

 private:
  template <class F>
  void guarded(F&& fn) {
    fault_.run(name() + " arm", fn, [this] { stop(); });
  }
  MotionGuard guard_;
  std::shared_ptr<const IkSolver> ik_;
  FaultLatch fault_;
};

class GripperBackend {
 public:
  explicit GripperBackend(GripperLimits limits) : limits_(limits) {}
  virtual ~GripperBackend() = default;
  GripperBackend(const GripperBackend&) = delete;
  GripperBackend& operator=(const GripperBackend&) = delete;

  virtual std::string name() const = 0;
  // What the gripper can do; every command is checked against it before it is sent.
  const GripperLimits& limits() const { return limits_; }

  // GuardError (nothing sent) for a command outside the limits; BackendError on a link failure.
  void move(const GripperCommand& cmd);
  // Blocks until the fingers stopped (at the width, or on an object).
  void wait(double timeout_s);
  virtual GripperStatus status() = 0;
  // Stops the fingers where they are. Never throws.
  virtual void stop() noexcept = 0;

  bool faulted() const { return fault_.faulted(); }
  std::string fault() const { return fault_.fault(); }

 protected:
  virtual void send(const GripperCommand& cmd) = 0;
  virtual void do_wait(double timeout_s) = 0;

 private:
  template <class F>
  void guarded(F&& fn) {
    fault_.run(name() + " gripper", fn, [this] { stop(); });
  }
  GripperLimits limits_;
  FaultLatch fault_;
};

// The kinematic arm: a trajectory is reached instantly and the state is what was commanded.
// Everything sent is kept, so tests can inspect it.
class IdealArm : public ArmBackend {
 public:
  IdealArm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, JointVector initial);
  std::string name() const override { return "ideal"; }
  JointState joint_state() override;
  void stop() noexcept override { ++stops_; }

  const std::vector<JointTrajectory>& trajectories() const { return trajectories_; }
  int stops() const { return stops_; }

  // Contact for tests: the next `count` motions sent with a ContactStop, after `skip` that run
  // through, stop after this fraction of their samples (0 < fraction < 1), as if they met
  // something there.
  bool can_stop_at_contact() const override { return true; }
  void block_guarded_motions(double fraction, int count = 1, int skip = 0) {
    block_fraction_ = fraction;
    blocks_left_ = count;
    skip_ = skip;
  }
  int guarded_motions() const { return guarded_; }

 protected:
  void send_trajectory(const JointTrajectory& traj) override;
  void send_guarded_trajectory(const JointTrajectory& traj, const ContactStop& contact) override;
  bool stopped_at_contact() const override { return blocked_; }
  bool do_wait_motion(double, const Interrupt&) override { return true; }

 private:
  JointVector q_;
  double block_fraction_ = 0.5;
  int blocks_left_ = 0, guarded_ = 0, skip_ = 0;
  bool blocked_ = false;
  std::vector<JointTrajectory> trajectories_;
  int stops_ = 0;
};

// The kinematic gripper: reaches every commanded width; it holds an object only when a test says
// so (close_on).
class IdealGripper : public GripperBackend {
 public:
  explicit IdealGripper(GripperLimits limits);
  std::string name() const override { return "ideal"; }
  GripperStatus status() override;
  void stop() noexcept override { ++stops_; }

  // Closing stops at this width with an object between the fingers (0: nothing to grasp).
  void close_on(double object_width) { object_width_ = object_width; }
  const std::vector<GripperCommand>& commands() const { return commands_; }
  int stops() const { return stops_; }

 protected:
  void send(const GripperCommand& cmd) override;
  void do_wait(double) override {}

 private:
  double width_ = 0, object_width_ = 0;
  bool holding_ = false;
  std::vector<GripperCommand> commands_;
  int stops_ = 0;
};

}  // namespace graspflow::arms
