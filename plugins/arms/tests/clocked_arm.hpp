// The ideal arm with a clock, for the strategies that compare frame times with the end of their
// last motion (servo_pick, station_pick): each motion takes its planned duration.
#pragma once

#include <cstdint>
#include <optional>

#include "arm_backend.hpp"

namespace graspflow::arms {

class ClockedArm : public IdealArm {
 public:
  using IdealArm::IdealArm;
  std::optional<std::int64_t> now_ns() override { return now_; }
  std::int64_t now_ = 0;

 protected:
  void send_trajectory(const JointTrajectory& traj) override {
    IdealArm::send_trajectory(traj);
    now_ += static_cast<std::int64_t>(traj.duration() * 1e9);
  }
  void send_guarded_trajectory(const JointTrajectory& traj, const ContactStop& contact) override {
    IdealArm::send_guarded_trajectory(traj, contact);
    now_ += static_cast<std::int64_t>(traj.duration() * 1e9);
  }
};

}  // namespace graspflow::arms
