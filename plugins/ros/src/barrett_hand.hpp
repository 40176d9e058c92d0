// The BarrettHand BH8 on a WAM behind GripperBackend (resource `barrett_hand`), through wam_node's
// hand services (barrett-ros-pkg, wam_robot/wam_node/src/wam_node.cpp):
//
//   /bhand/joint_states  sensor_msgs/JointState, 5 Hz: positions of inner_f1, inner_f2, inner_f3,
//                        spread, outer_f1, outer_f2, outer_f3 (rad; no velocities)
//   /bhand/open_grasp, /bhand/close_grasp        std_srvs/Empty: all fingers fully open / closed
//   /bhand/finger_pos    wam_srvs/BHandFingerPos: inner link angle per finger (0 open .. 2.44 closed)
//   /bhand/spread_pos    wam_srvs/BHandSpreadPos: the spread of fingers 1 and 2 (rad)
//
// A width command becomes one inner link angle for all three fingers (width_to_angle below); the
// largest width is open_grasp, zero is close_grasp (close until each finger stalls). Before
// closing, the spread is set to the `spread` parameter (0: fingers 1 and 2 side by side opposite
// the thumb). The command's speed and force are checked against the limits but not sent:
// finger_pos has no such fields, the hand's own trapezoidal profile and TorqueSwitch apply.
//
// Contact: a closing motion whose fingers stopped (two joint_states in a row without change)
// more than position_tolerance short of the commanded angle stopped on an object.
#pragma once

#include <memory>
#include <string>

#include "arm_backend.hpp"
#include "wam_link.hpp"

namespace graspflow::rosnode::wam {

// The width model (uncalibrated; README.md): each finger a knuckle 25 mm off the palm axis, an
// inner link of 70 mm and an outer link of 56 mm turning with the inner one at the BH8's coupling
// 0.84 / 2.44 (outer 0..0.84 rad while inner 0..2.44 rad). Angle 0 is the flat, fully open hand.
// The opening between the thumb (F3) and fingers 1 and 2 at spread 0, m (negative: past each other).
double finger_reach(double inner_angle);  // fingertip distance from the palm axis, m
double width_of_angles(double thumb, double fingers);
// The inner angle at which all three fingers give `width` (m, clamped to what the model reaches).
double angle_for_width(double width);

struct BarrettHandConfig {
  std::string master_uri;            // empty: $ROS_MASTER_URI
  std::string ns = "/bhand";         // wam_node's NodeHandle("bhand")
  double master_timeout_s = 3.0;
  double connect_timeout_s = 5.0;    // s for the first /bhand/joint_states
  double service_timeout_s = 2.0;
  double watchdog_s = 1.5;           // s without /bhand/joint_states (5 Hz) before wam_node counts as gone
  double spread = 0.0;               // rad, set before every close
  double spread_tolerance = 0.02;    // rad: closer than this the spread is not commanded again
  double position_tolerance = 0.05;  // rad short of the target when stopped: an object
  double still_tolerance = 0.003;    // rad between two joint_states: not moving
  double spread_timeout_s = 5.0;     // s for the spread to settle before the fingers close
};

class BarrettHand : public arms::GripperBackend {
 public:
  // Connects and waits for the first /bhand/joint_states; BackendError naming it and the master.
  BarrettHand(arms::GripperLimits limits, BarrettHandConfig config);
  ~BarrettHand() override;
  std::string name() const override { return "barrett_hand"; }
  // From the newest /bhand/joint_states; BackendError when it is older than watchdog_s.
  arms::GripperStatus status() override;
  // finger_pos at the fingers' current angles. Never throws.
  void stop() noexcept override;

  const std::string& master_uri() const { return conn_->master_uri(); }

 protected:
  void send(const arms::GripperCommand& cmd) override;
  void do_wait(double timeout_s) override;

 private:
  struct Fingers {
    double inner[3] = {0, 0, 0};
    double spread = 0;
  };
  Fingers fingers_of(const JointStateWatch::Sample& s) const;
  JointStateWatch::Sample fresh_state() const;  // BackendError when stale
  // Waits until two consecutive joint_states after `since` show no change; the last one.
  JointStateWatch::Sample wait_still(Clock::time_point since, double timeout_s, const std::string& what);
  template <class Srv>
  void call(const std::string& service, Srv& srv);

  BarrettHandConfig cfg_;
  std::shared_ptr<RosConnection> conn_;
  std::unique_ptr<JointStateWatch> state_;
  std::vector<int> order_;  // inner_f1, inner_f2, inner_f3, spread in joint_states

  std::mutex mutex_;  // the command below
  bool commanded_ = false, closing_ = false;
  double target_ = 0;  // commanded inner angle
  Clock::time_point sent_at_{};
};

}  // namespace graspflow::rosnode::wam
