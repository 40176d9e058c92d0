#include "ur_script.hpp"

#include <cstdio>
#include <stdexcept>

namespace graspflow::arms {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}
}  // namespace

std::string motion_program(const JointTrajectory& traj, const std::string& name, const ServoSettings& servo) {
  if (traj.q.size() < 2) throw std::invalid_argument("a motion program needs at least two samples");
  std::string p = "def " + name + "():\n";
  for (std::size_t k = 1; k < traj.q.size(); ++k) {
    p += "  servoj([";
    for (Eigen::Index j = 0; j < traj.q[k].size(); ++j) p += (j ? ", " : "") + num(traj.q[k][j]);
    p += "], 0, 0, " + num(traj.t[k] - traj.t[k - 1]) + ", " + num(servo.lookahead_time) + ", " + num(servo.gain) + ")\n";
  }
  p += "  stopj(" + num(servo.stop_deceleration) + ")\n";
  p += "end\n";
  return p;
}

std::string stop_program(double deceleration) {
  return "def graspflow_stop():\n  stopj(" + num(deceleration) + ")\nend\n";
}

}  // namespace graspflow::arms
