// The real Barrett WAM behind ArmBackend (resource `wam_arm`), through Barrett's ROS 1 driver
// wam_node (barrett-ros-pkg, wam_robot/wam_node/src/wam_node.cpp):
//
//   /wam/joint_states   sensor_msgs/JointState, 250 Hz: the state (names wam_j1..wam_j7)
//   /wam/jnt_pos_cmd    wam_msgs/RTJointPos: the real-time joint position reference, followed by
//                       libbarrett's RateLimiter at rate_limits (rad/s per joint)
//   /wam/hold_joint_pos wam_srvs/Hold: hold the current joint positions (stop())
//
// Motion: the guarded trajectory is streamed on /wam/jnt_pos_cmd at stream_rate, each message the
// linear interpolation of the trajectory's samples at that moment (so every position sent lies on
// the guarded joint path, at the guarded speed), with rate_limits = the guard's velocity limits:
// the controller itself never moves the reference faster than the guard allows, even if messages
// bunch up on the network. wam_node leaves real-time mode and holds where the arm is 0.3 s after
// the last message (its rt_msg_timeout), so a client that dies mid-motion stops the arm.
// /wam/joint_move is not used: libbarrett's moveTo plans its own profile to the end point, which
// is neither the guarded timing nor, for a Cartesian path, the guarded path.
//
// Faults: joint_states silent for watchdog_s (wam_node gone or stuck), the command topic without
// its subscriber, or a failed service call is a BackendError; the latch faults the arm, stop()
// asks wam_node to hold (if it still answers) and nothing is resent.
#pragma once

#include <ros/publisher.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "arm_backend.hpp"
#include "wam_link.hpp"

namespace graspflow::rosnode::wam {

struct WamArmConfig {
  std::string master_uri;          // empty: $ROS_MASTER_URI
  std::string ns = "/wam";         // wam_node's NodeHandle("wam")
  double master_timeout_s = 3.0;   // s to reach the master
  double connect_timeout_s = 5.0;  // s for the first joint_states and the command topic's subscriber
  double watchdog_s = 0.2;         // s: joint_states older than this mean wam_node is gone (50 periods at 250 Hz)
  double service_timeout_s = 2.0;  // s per service call
  double stream_rate = 125;        // Hz of /wam/jnt_pos_cmd during a motion (wam_node's loop runs at 250 Hz)
  double goal_tolerance = 0.01;    // rad: a motion is done this close to its last sample...
  double settle_velocity = 0.02;   // rad/s: ...with every joint slower than this
};

class WamArm : public arms::ArmBackend {
 public:
  // Connects, waits for the first /wam/joint_states and for wam_node's subscription of
  // /wam/jnt_pos_cmd, checks /wam/hold_joint_pos is there; BackendError naming what is missing,
  // the topic or service and the master.
  WamArm(arms::MotionGuard guard, std::shared_ptr<const arms::IkSolver> ik, WamArmConfig config);
  ~WamArm() override;

  std::string name() const override { return "wam"; }
  bool real_time() const override { return true; }
  // The newest /wam/joint_states; BackendError when it is older than watchdog_s.
  arms::JointState joint_state() override;
  // Ends the stream, then /wam/hold_joint_pos(true). Never throws.
  void stop() noexcept override;

  const std::string& master_uri() const { return conn_->master_uri(); }
  std::uint64_t commands_published() const { return published_; }

 protected:
  void send_trajectory(const arms::JointTrajectory& traj) override;
  bool do_wait_motion(double timeout_s, const arms::Interrupt& interrupt) override;

 private:
  void stream(arms::JointTrajectory traj);  // the stream thread
  void end_stream() noexcept;
  void join_streamer() noexcept;
  // BackendError text when joint_states are older than the watchdog, else empty.
  std::string stale_state() const;
  bool settled(const JointStateWatch::Sample& s) const;
  std::string where() const;  // "wam_node (ROS master http://...)"

  WamArmConfig cfg_;
  std::shared_ptr<RosConnection> conn_;  // first: outlives the subscriber and the publisher
  std::unique_ptr<JointStateWatch> state_;
  ros::Publisher command_;
  std::vector<int> order_;  // index in joint_states of each model joint (by name, else by position)
  arms::JointVector goal_;

  std::thread streamer_;
  std::mutex join_mutex_;  // streamer_ itself
  std::mutex stream_mutex_;
  std::condition_variable stream_cv_;
  bool cancel_ = false, stream_done_ = true;
  std::optional<std::string> stream_error_;
  std::atomic<bool> streaming_{false};
  std::atomic<std::uint64_t> published_{0};
  // When the last command went out, and whether wam_node was told to hold since (send_trajectory
  // waits out its real-time timeout then).
  std::atomic<Clock::time_point> last_command_{Clock::time_point{}};
  std::atomic<bool> hold_after_stream_{false};
};

}  // namespace graspflow::rosnode::wam
