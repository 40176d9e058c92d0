// SimArm and SimGripper: the arm and gripper backends of the simulator (resources `sim_arm`,
// `sim_gripper`), over the graph's MuJoCo World (resource `sim_world`).
//
// Joints are position servos (the MJCF <position> actuators of plugins/arms/models); the World
// compensates gravity on actuated joints, and the arm's controller adds velocity feed-forward:
// ctrl = q_des + (damping / kp) qd_des, so the servo tracks the trajectory instead of lagging it
// by damping * qd / kp. The joint state is read back from the physics.
//
// Simulation time: the arm steps the shared physics. execute() stamps the trajectory with the
// world's current time; wait_motion() steps the world until the arm has reached the last sample
// and settled, so a pick takes as much simulation time as the trajectories say. Sensors that
// render later see the new state; sensors that are behind render their own (older) timestamps from
// the world's history. Whoever steps the world runs every controller, so the motion is the same
// whether a sensor or the arm stepped it. Timeouts (wait_motion, wait) are in seconds of
// simulation time.
//
// The gripper closes its finger servos at the commanded speed with the commanded force as the
// actuators' force limit, until the fingers stall (on an object, or at the commanded width).
// Contacts between finger geoms and scene objects (bodies obj_<id>) are reported as `touching`.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_backend.hpp"
#include "world.hpp"

namespace graspflow::sim {

using arms::GripperCommand;
using arms::GripperStatus;
using arms::JointState;
using arms::JointTrajectory;
using arms::JointVector;

struct SimGripperConfig {
  std::string model;                       // gripper model (arms::gripper_limits)
  std::vector<std::string> actuators;      // finger servos, all driven to the same control
  std::vector<std::string> finger_bodies;  // their geoms (and descendants') count as touching
  std::function<double(double width)> width_to_ctrl;  // opening (m) -> finger servo control
  std::vector<std::string> width_joints;              // joints whose positions give the opening
  std::function<double(const std::vector<double>& q)> width_of;  // their positions -> opening (m)
  double force_scale = 1;  // actuator force limit = commanded force (N) * force_scale
  // A closing gripper that touches an object releases the weld constraints holding that object
  // to something else: the user's hand lets go once the robot holds the object (handover cell).
  bool release_welds = true;
};

struct SimArmConfig {
  std::string robot;                  // RobotModel name: ur5, ur10e, wam, rt100
  std::vector<std::string> joints;    // MJCF joint of each DH joint, in order
  std::string flange_body, tcp_site;  // for tests and pictures
  std::string gripper;                // the gripper model mounted on it in plugins/arms/models
  double position_tolerance = 0.002;  // rad or m from the goal: the motion is done
  double velocity_tolerance = 0.02;   // rad/s or m/s: ...and the arm is at rest
};

// The MJCF names of each arm model in plugins/arms/models ("ur5", "ur10e", "wam", "rt100") and of
// each gripper ("robotiq_2f85", "onrobot_rg6", "barrett_hand", "rt100_gripper"); throw
// std::invalid_argument for others.
SimArmConfig sim_arm_config(const std::string& robot);
SimGripperConfig sim_gripper_config(const std::string& gripper);

class SimArm : public arms::ArmBackend {
 public:
  // Throws std::invalid_argument when the world's model lacks a joint or actuator of the config,
  // or the joints do not match the guard's model.
  SimArm(arms::MotionGuard guard, std::shared_ptr<const arms::IkSolver> ik, std::shared_ptr<World> world,
         SimArmConfig config);
  ~SimArm() override;

  std::string name() const override { return "sim"; }
  std::optional<std::int64_t> now_ns() override { return static_cast<std::int64_t>(std::llround(world_->time() * 1e9)); }
  JointState joint_state() override;
  void stop() noexcept override;

  World& world() { return *world_; }
  const SimArmConfig& config() const { return cfg_; }

  // Contact stops: the net force of every contact between the arm's tree (links, gripper,
  // fingers) and anything else, as a wrist force sensor reads it (a held part's grip cancels
  // out), checked every physics step of the wait; above the ContactStop's force for its duration
  // the arm holds where it is (Blocked).
  bool can_stop_at_contact() const override { return true; }
  // That sum now, N.
  double contact_force();
  // The last guarded motion's watch: its peak force and longest time above the stop's force.
  const arms::ContactWatch& last_contact() const { return last_contact_; }

 protected:
  void send_trajectory(const JointTrajectory& traj) override;
  void send_guarded_trajectory(const JointTrajectory& traj, const arms::ContactStop& contact) override;
  bool stopped_at_contact() const override { return blocked_; }
  bool do_wait_motion(double timeout_s, const arms::Interrupt& interrupt) override;

 private:
  // The world controller (runs under the world lock before every physics step).
  void control(mjData* d, double t);
  bool motion_done(const mjData* d) const;
  double contact_force(const mjModel* m, const mjData* d) const;
  // Calls visit(contact, normal force N, force on the arm N in the world) for each contact between
  // the arm's tree and anything else.
  template <class F>
  void arm_contacts(const mjModel* m, const mjData* d, F&& visit) const;

  std::shared_ptr<World> world_;
  SimArmConfig cfg_;
  std::vector<int> qadr_, dadr_, act_;
  int arm_root_ = -1;  // the root body of the arm's kinematic tree (its contacts, when a motion fails)
  std::vector<double> feed_forward_;  // damping / kp per joint
  int controller_ = -1;

  // Guarded by the world lock (touched by the controller and by the commands through with_data).
  JointTrajectory traj_;
  double traj_t0_ = 0;
  bool have_traj_ = false;
  arms::ContactStop stop_;  // the running motion's (force 0: none)
  bool blocked_ = false;   // it stopped at contact
  arms::ContactWatch last_contact_;
};

class SimGripper : public arms::GripperBackend {
 public:
  // Throws std::invalid_argument when the world's model lacks an actuator, joint or body of the config.
  SimGripper(arms::GripperLimits limits, std::shared_ptr<World> world, SimGripperConfig config);
  ~SimGripper() override;

  std::string name() const override { return "sim " + cfg_.model; }
  GripperStatus status() override;
  void stop() noexcept override;

 protected:
  void send(const GripperCommand& cmd) override;
  void do_wait(double timeout_s) override;

 private:
  void control(mjData* d, double t);
  std::vector<std::string> touching(const mjData* d) const;
  double width(const mjData* d) const;
  double finger_speed(const mjData* d) const;
  bool ramping(const mjData* d) const;

  std::shared_ptr<World> world_;
  SimGripperConfig cfg_;
  std::vector<int> finger_act_, finger_qadr_, finger_dadr_, width_qadr_;
  std::vector<char> finger_geom_;  // per model geom: part of a finger
  int controller_ = -1;

  // Guarded by the world lock.
  double grip_from_ = 0, grip_to_ = 0, grip_t0_ = 0, grip_rate_ = 0;  // finger control ramp
  double grip_width_cmd_ = 0;
  bool grip_closing_ = false;
};

}  // namespace graspflow::sim
