// Property test of the path to the wire: random targets (reachable, unreachable, out of the
// workspace, garbage) from random arm states through top_pick on the ideal arm and gripper, whose
// recorded trajectories and gripper commands are what a real backend would send. Every one is
// checked here, independently of the guard's own code, against the joint limits, the joint
// speed and acceleration limits, the TCP speed limit and the workspace box.
//
// GRASPFLOW_PROPERTY_TARGETS sets the count (default 400 in the test suite, 100 in the sanitizer builds; the issue's
// 10,000: GRASPFLOW_PROPERTY_TARGETS=10000 build/bin/arms_property_test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "arm_params.hpp"
#include "top_pick.hpp"
#include "sanitized.hpp"

namespace graspflow::arms {
namespace {

int target_count() {
  if (const char* env = std::getenv("GRASPFLOW_PROPERTY_TARGETS")) return std::max(1, std::atoi(env));
#if defined(GRASPFLOW_SANITIZED)
  return 100;  // at -O0 under ASan 400 took 250 s, the longest test of the sanitizer stage
#else
  return 400;
#endif
}

struct Violations {
  int joint = 0, velocity = 0, acceleration = 0, tcp_speed = 0, workspace = 0, gripper = 0;
  int total() const { return joint + velocity + acceleration + tcp_speed + workspace + gripper; }
};

void check_trajectory(const RobotModel& m, const SafetyLimits& l, const JointTrajectory& t, Violations& v) {
  const double tol = 1e-6;
  std::vector<Eigen::Vector3d> tcp;
  for (const auto& q : t.q) {
    for (int j = 0; j < m.dof(); ++j)
      if (!(q[j] >= m.joints[j].lower - 1e-9 && q[j] <= m.joints[j].upper + 1e-9)) ++v.joint;
    const Eigen::Vector3d p = m.fk(q).translation(), f = m.flange(q).translation();
    if (!l.workspace.contains(p) || !l.workspace.contains(f)) ++v.workspace;
    tcp.push_back(p);
  }
  // Velocities per interval; accelerations between interval mid-points (samples need not be
  // evenly spaced: the last interval is shorter), from rest and back to rest.
  JointVector prev_v = JointVector::Zero(m.dof());
  double prev_dt = 0;
  for (std::size_t k = 1; k <= t.q.size(); ++k) {
    const bool end = k == t.q.size();
    const double dt = end ? prev_dt : t.t[k] - t.t[k - 1];
    const JointVector vel = end ? JointVector::Zero(m.dof()) : JointVector((t.q[k] - t.q[k - 1]) / dt);
    const double h = k == 1 || end ? dt : 0.5 * (dt + prev_dt);
    for (int j = 0; j < m.dof(); ++j) {
      if (std::abs(vel[j]) > l.max_velocity[j] * (1 + tol)) ++v.velocity;
      if (h > 0 && std::abs(vel[j] - prev_v[j]) / h > l.max_acceleration[j] * (1 + tol)) ++v.acceleration;
    }
    if (!end && (tcp[k] - tcp[k - 1]).norm() / dt > l.max_tcp_speed * (1 + tol)) ++v.tcp_speed;
    prev_v = vel;
    prev_dt = dt;
  }
}

TEST(PathToTheWire, NothingOutsideTheLimitsIsEverSent) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  RobotModel m = ur5();
  m.tool.translation().z() = 0.15;
  m.joints[2].lower = -M_PI, m.joints[2].upper = M_PI;
  SafetyLimits l = SafetyLimits::of(m);
  l.workspace.min = Eigen::Vector3d(-0.3, -0.7, 0.2);
  l.workspace.max = Eigen::Vector3d(0.9, 0.7, 1.2);
  l.max_tcp_speed = 0.25;
  const GripperLimits gl = gripper_limits("robotiq_2f85");
  const int n = target_count();
  Violations v;
  int sent = 0, picked = 0, rejected = 0;
  for (int i = 0; i < n; ++i) {
    // A random state the arm may be in: anywhere within its limits (one in five; mostly refused,
    // the arm being outside the box), else up to 0.4 rad per joint away from the ready pose.
    JointVector q0(6);
    const JointVector ready = m.poses.at("ready");
    for (int j = 0; j < 6; ++j)
      q0[j] = i % 5 == 0 ? m.joints[j].lower + unit(rng) * (m.joints[j].upper - m.joints[j].lower) : ready[j] + 0.4 * u(rng);
    IdealArm arm(MotionGuard(m, l), make_ik_solver(m), q0);
    IdealGripper hand(gl);
    PickCell cell{arm, hand};
    TopPickConfig cfg;
    cfg.speed_scale = 0.1 + 0.9 * unit(rng);
    cfg.acceleration_scale = 0.1 + 0.9 * unit(rng);
    TopPick pick(cfg);
    PickTarget t;
    switch (i % 4) {
      case 0:  // on the table in front of the robot
        t.pose.translation() = Eigen::Vector3d(0.25 + 0.4 * unit(rng), 0.5 * u(rng), 0.2 + 0.2 * unit(rng));
        break;
      case 1:  // anywhere within 1.5 m, much of it unreachable or outside the box
        t.pose.translation() = Eigen::Vector3d(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
        break;
      case 2:  // a random orientation too
        t.pose.translation() = Eigen::Vector3d(0.3 + 0.3 * unit(rng), 0.4 * u(rng), 0.25 + 0.3 * unit(rng));
        t.pose.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
        break;
      default:  // garbage: NaN, infinite, zero approach, huge widths
        t.pose.translation() = Eigen::Vector3d(i % 8 == 3 ? NAN : 0.4, i % 8 == 7 ? INFINITY : 0.1, 0.3);
        t.approach = i % 16 == 3 ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
        t.width = i % 16 == 7 ? 1e9 : 0.05;
    }
    t.width = i % 4 == 3 ? t.width : 0.02 + 0.06 * unit(rng);
    const PickResult r = pick.on_target(cell, t);
    (r.status == PickResult::Status::Done ? picked : rejected) += 1;
    for (const auto& traj : arm.trajectories()) {
      ++sent;
      check_trajectory(m, l, traj, v);
    }
    for (const auto& c : hand.commands())
      if (!(c.width >= gl.min_width && c.width <= gl.max_width && c.speed >= gl.min_speed && c.speed <= gl.max_speed &&
            c.force >= gl.min_force && c.force <= gl.max_force))
        ++v.gripper;
  }
  std::printf("%d targets: %d picked, %d rejected; %d trajectories sent\n", n, picked, rejected, sent);
  // The check itself sees violations: a 0.1 rad jump in 8 ms, an elbow past its limit.
  Violations control;
  JointTrajectory bad;
  bad.t = {0, 0.008};
  bad.q = {m.poses.at("ready"), m.poses.at("ready") + (JointVector(6) << 0.1, 0, 0, 0, 0, 0).finished()};
  check_trajectory(m, l, bad, control);
  bad.q[1] = m.poses.at("ready");
  bad.q[1][2] = 3.3;
  check_trajectory(m, l, bad, control);
  EXPECT_GT(control.velocity, 0);
  EXPECT_GT(control.joint, 0);
  EXPECT_GT(picked, n / 20) << "the test must also exercise motions that are sent";
  EXPECT_EQ(v.total(), 0) << "joint " << v.joint << ", velocity " << v.velocity << ", acceleration " << v.acceleration
                          << ", TCP speed " << v.tcp_speed << ", workspace " << v.workspace << ", gripper " << v.gripper;
}

}  // namespace
}  // namespace graspflow::arms
