// Pick strategies: what an arm + gripper do with the grasp targets that reach the one arm sink
// (arm_pick_sink). A strategy is a graph resource of its own type (top_pick, ...), with its own
// parameters, so adding a way to pick adds a resource type, never another sink.
//
// The sink hands a strategy every fresh target; the strategy plans before it moves (a target it
// cannot plan is rejected with nothing sent), runs its motions through the arm's and gripper's
// guards, and checks `should_stop` between motions so that Ctrl-C or an error elsewhere in the
// graph ends the pick with the arm stopped.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "arm_backend.hpp"

namespace graspflow::arms {

// Orientation convention for elongated parts (screws, pens; station_pick relies on it): the pose's
// x axis lies along the part's axis and, when the head is known, points from the tail to the head;
// the fingers close across the part (along the pose's y, as for every two-finger top grasp); z is
// the approach. Where the head is not known the sign of x is free.
struct PickTarget {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // tool pose at the grasp, arm base frame
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();    // direction of the final approach
  double width = 0;                                        // object width across the fingers, m
  std::string object_id;
  // Acquisition time of the frame the target came from, in the arm's clock (ArmBackend::now_ns);
  // nullopt when unknown. Closed-loop strategies compare it with the end of their last motion.
  std::optional<std::int64_t> stamp_ns;
};

struct PickResult {
  enum class Status {
    Rejected,  // not planned: nothing moved
    Ignored,   // not for now (a frame from before the last motion ended): nothing moved, no error
    Running,   // moved and wants the next target (closed-loop strategies)
    Done,      // the pick ended; `holding` says whether the gripper has the object
    Stopped,   // interrupted between motions; the arm was stopped
  };
  Status status = Status::Rejected;
  std::string message;     // why (rejected), or a summary
  bool holding = false;    // the gripper reports an object after closing
  double motion_time = 0;  // s of arm and gripper motion planned
  std::vector<std::string> steps;  // what ran, in order
};

// Everything a strategy drives.
struct PickCell {
  ArmBackend& arm;
  GripperBackend& gripper;
  std::function<bool()> should_stop = [] { return false; };
};

class PickStrategy {
 public:
  virtual ~PickStrategy() = default;
  virtual std::string name() const = 0;
  // Checks the strategy against the arm and gripper it will drive (joint counts of named poses,
  // reachability of fixed stations) before the graph runs; throws std::invalid_argument.
  virtual void prepare(PickCell& cell) = 0;
  // One target. Throws BackendError on a robot or link failure (the backend has stopped).
  virtual PickResult on_target(PickCell& cell, const PickTarget& target) = 0;
  // A frame without a target (stamp_ns: its acquisition time in the arm's clock, nullopt when
  // unknown): a strategy that waits for something to be seen may give up here. The default does
  // nothing (Ignored).
  virtual PickResult on_idle(PickCell& cell, std::optional<std::int64_t> stamp_ns) {
    (void)cell;
    (void)stamp_ns;
    PickResult r;
    r.status = PickResult::Status::Ignored;
    return r;
  }
};

}  // namespace graspflow::arms
