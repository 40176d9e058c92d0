// The plan-then-run pattern the pick strategies share (top_pick, station_pick): every arm motion
// of a sequence is fitted by the guard from the state the motion before it leaves, before the
// first one moves (a dry run: a sequence the guard refuses anywhere moves nothing); then the steps
// run in order, and a stop request between two of them (Ctrl-C, an error elsewhere in the graph)
// ends the sequence with the arm and the gripper stopped.
#pragma once

#include <string>
#include <vector>

#include "pick_strategy.hpp"

namespace graspflow::arms {

// One step of a planned sequence: an arm motion (a guarded trajectory), or, when `traj` is empty,
// a gripper command.
struct PickStep {
  std::string name;
  JointTrajectory traj;
  ContactStop contact;  // a motion that stops where it meets something (a guarded descent)
  GripperCommand gripper;
  bool is_motion() const { return !traj.empty(); }
};

// Fits the motions of a sequence one after the other under the guard's limits scaled by
// speed_scale / acceleration_scale, sampled every `period` s.
class StepPlanner {
 public:
  StepPlanner(const ArmBackend& arm, JointVector start, double speed_scale, double acceleration_scale, double period);
  // The guard's time law of `path` (whose first point should be state()) from state(); throws
  // GuardError "motion 'NAME' rejected by the guard: WHY".
  // With `contact` enabled the motion stops at contact when it runs (StepRunner::blocked()).
  void move_along(const std::string& name, const std::vector<JointVector>& path, const ContactStop& contact = {});
  // One joint motion from state() to `goal`.
  void move_to(const std::string& name, const JointVector& goal) { move_along(name, {state_, goal}); }
  // A gripper command, checked against `limits` now; throws GuardError "gripper step 'NAME' rejected: WHY".
  void grip(const std::string& name, const GripperCommand& cmd, const GripperLimits& limits);

  const JointVector& state() const { return state_; }  // where the last motion ends
  double motion_time() const { return motion_time_; }  // s of the motions planned so far
  const std::vector<PickStep>& steps() const { return steps_; }

 private:
  const MotionGuard& guard_;
  JointVector vmax_, amax_;
  double period_;
  JointVector state_;
  double motion_time_ = 0;
  std::vector<PickStep> steps_;
};

// Runs planned steps on a cell, recording each in out.steps.
class StepRunner {
 public:
  StepRunner(PickCell& cell, PickResult& out, double motion_timeout, double gripper_timeout)
      : cell_(cell), out_(out), motion_timeout_(motion_timeout), gripper_timeout_(gripper_timeout) {}
  // False when the graph asked to stop before the step (arm and gripper stopped) or during the
  // motion (the backend stopped the arm; the gripper is stopped): out.status is then Stopped and
  // out.message says where. A GuardError at execution (the arm is not where the plan began) or a
  // BackendError propagates.
  bool run(const PickStep& step);
  bool operator()(const PickStep& step) { return run(step); }
  // Steps [from, to) of `steps`; a guarded motion that stopped at contact ends them there (true,
  // with blocked() set).
  bool run(const std::vector<PickStep>& steps, std::size_t from, std::size_t to);
  // The guarded motion that stopped at contact (its name), if one did; the arm stands there.
  const std::string& blocked() const { return blocked_; }
  // Runs again after a block (the caller has planned the way back from where the arm stopped).
  void clear_blocked() { blocked_.clear(); }
  bool grip(const std::string& name, const GripperCommand& cmd);
  double executed_motion_time() const { return executed_; }  // s of the motions that ran

 private:
  bool stopped();
  PickCell& cell_;
  PickResult& out_;
  double motion_timeout_, gripper_timeout_;
  double executed_ = 0;
  std::string blocked_;
};

}  // namespace graspflow::arms
