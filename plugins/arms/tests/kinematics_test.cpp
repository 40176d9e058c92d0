// Kinematics of the arm library: DH forward kinematics, the UR closed-form IK against it, the
// nearest-solution choice, Cartesian paths, the time law and the motion guard.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "arm_backend.hpp"
#include "arm_params.hpp"
#include "ik.hpp"
#include "robot_model.hpp"
#include "safety.hpp"
#include "trajectory.hpp"
#include "graspflow/math.hpp"
#include "sanitized.hpp"

namespace graspflow::arms {
namespace {


JointVector vec(std::initializer_list<double> v) {
  JointVector q(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}
// The [UR5-Kinect] SRDF "ready" pose (Figure 46).
JointVector ready() { return vec({0, -1.571, 0.785, -0.785, -1.571, 0}); }

TEST(RobotModels, KnownModelsAndErrors) {
  for (const auto& n : robot_names()) {
    const RobotModel m = robot_by_name(n);
    EXPECT_EQ(m.name, n);
    EXPECT_GE(m.dof(), 6);
  }
  EXPECT_EQ(barrett_wam().dof(), 7);
  EXPECT_THROW(robot_by_name("ur3"), std::invalid_argument);
  EXPECT_THROW(ur5().flange(JointVector::Zero(5)), std::invalid_argument);
}

// UR5 at zero in the controller's frame: the arm stretched along -x at height d1, the flange
// offset by d4 + ... Values follow directly from the DH table: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
TEST(RobotModels, Ur5ZeroPoseMatchesTheDhTable) {
  RobotModel m = ur5();
  m.base = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d p = m.flange(JointVector::Zero(6)).translation();
  EXPECT_NEAR(p.x(), -0.425 - 0.39225, 1e-12);
  EXPECT_NEAR(p.y(), -(0.10915 + 0.0823), 1e-12);
  EXPECT_NEAR(p.z(), 0.089159 - 0.09465, 1e-12);
}

// In base_link the [UR5-Kinect] ready pose has the tool pointing straight down in front of the robot
// ([UR5-Kinect]: "in the states of ready, the end effect of manipulator is perpendicular to the desktop").
TEST(RobotModels, ReadyPoseLooksDownInFrontOfTheRobot) {
  const Eigen::Isometry3d f = ur5().flange(ready());
  EXPECT_GT(f.translation().x(), 0.3);
  EXPECT_GT(f.translation().z(), 0.6);
  EXPECT_LT(f.linear().col(2).z(), -0.999);
}

// 10,000 random configurations (2,000 in the sanitizer builds, where 10,000 took 72 s): every
// returned solution reproduces the pose to 1e-6, and the generating configuration is among them.
TEST(UrIk, AllSolutionsMatchForwardKinematics) {
#if defined(GRASPFLOW_SANITIZED)
  constexpr int kPoses = 2000;
#else
  constexpr int kPoses = 10000;
#endif
  for (const RobotModel& model : {ur5(), ur10e()}) {
    const UrIkSolver ik(model);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-kPi, kPi);
    int total = 0, poses_with_8 = 0;
    for (int n = 0; n < kPoses; ++n) {
      JointVector q(6);
      for (int j = 0; j < 6; ++j) q[j] = u(rng);
      const Eigen::Isometry3d T = model.fk(q);
      std::string why;
      const auto sols = ik.solve_all(T, q, &why);
      ASSERT_FALSE(sols.empty()) << model.name << " pose " << n << ": " << why;
      bool found_q = false;
      for (const auto& s : sols) {
        const Eigen::Isometry3d Ts = model.fk(s);
        ASSERT_LT(position_error(Ts, T), 1e-6) << model.name << " pose " << n;
        ASSERT_LT(rotation_error(Ts, T), 1e-6) << model.name << " pose " << n;
        JointVector d = s - q;
        for (int j = 0; j < 6; ++j) d[j] = std::remainder(d[j], 2 * kPi);
        found_q |= d.cwiseAbs().maxCoeff() < 1e-6;
      }
      EXPECT_TRUE(found_q) << model.name << " pose " << n << ": the generating configuration is not a solution";
      total += static_cast<int>(sols.size());
      poses_with_8 += sols.size() == 8;
    }
    // Most random poses have all 8 (both shoulders, both wrists, both elbows).
    EXPECT_GT(poses_with_8, kPoses / 2) << model.name;
    RecordProperty(model.name + "_solutions", total);
  }
}

TEST(UrIk, NearestSolutionIsTheOneNextToTheReference) {
  const UrIkSolver ik(ur5());
  const JointVector q = ready();
  // A reference a little away from the ready pose still picks the ready branch.
  const IkResult r = ik.nearest(ur5().fk(q), q + JointVector::Constant(6, 0.05));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-6);
  // Among all solutions it is the closest one.
  for (const auto& s : ik.solve_all(ur5().fk(q), q)) {
    JointVector su = s;
    ASSERT_TRUE(unwrap_near(ur5(), q, su));
    EXPECT_GE((su - q).squaredNorm() + 1e-12, (r.q - q).squaredNorm());
  }
}

// The solver returns angles in (-pi, pi]; near a reference at +3.5 rad the chosen joint is
// unwrapped by 2 pi instead of swinging the wrist all the way round.
TEST(UrIk, UnwrapsByTwoPiWithinLimits) {
  const UrIkSolver ik(ur5());
  JointVector q = ready();
  q[5] = 3.5;  // beyond pi: the solver reports 3.5 - 2 pi
  const IkResult r = ik.nearest(ur5().fk(q), q);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.q[5], 3.5, 1e-6);
  // With the limit at +-pi for wrist 3, 3.5 is not allowed: the solution is 3.5 - 2 pi.
  RobotModel tight = ur5();
  tight.joints[5].lower = -kPi;
  tight.joints[5].upper = kPi;
  const UrIkSolver ik2(tight);
  const IkResult r2 = ik2.nearest(tight.fk(q), q);
  ASSERT_TRUE(r2.ok) << r2.error;
  EXPECT_NEAR(r2.q[5], 3.5 - 2 * kPi, 1e-6);
}

TEST(UrIk, UnreachablePoseIsAClearError) {
  const UrIkSolver ik(ur5());
  Eigen::Isometry3d far = ur5().fk(ready());
  far.translation() = Eigen::Vector3d(1.5, 0, 0.3);  // UR5 reach is 0.85 m
  const IkResult r = ik.nearest(far, ready());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("unreachable"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("out of the arm's reach"), std::string::npos) << r.error;
  Eigen::Isometry3d nan = far;
  nan.translation().x() = std::nan("");
  EXPECT_FALSE(ik.nearest(nan, ready()).ok);
}

TEST(CartesianPath, StraightLineInOneCentimetreSteps) {
  const UrIkSolver ik(ur5());
  const JointVector q0 = ready();
  Eigen::Isometry3d goal = ur5().fk(q0);
  goal.translation() += Eigen::Vector3d(0.05, 0.12, -0.1);
  const CartesianPath path = plan_cartesian(ik, q0, goal);
  ASSERT_TRUE(path.complete()) << path.error;
  const double len = std::sqrt(0.05 * 0.05 + 0.12 * 0.12 + 0.1 * 0.1);
  EXPECT_EQ(path.q.size(), static_cast<std::size_t>(std::ceil(len / 0.01)) + 1);
  const Eigen::Vector3d a = ur5().fk(q0).translation(), b = goal.translation();
  for (std::size_t i = 1; i < path.q.size(); ++i) {
    const Eigen::Isometry3d T = ur5().fk(path.q[i]);
    // On the line, at most 1 cm from the previous waypoint, orientation unchanged.
    const Eigen::Vector3d p = T.translation();
    EXPECT_LT(((p - a).cross(b - a)).norm() / (b - a).norm(), 1e-6);
    EXPECT_LE((p - ur5().fk(path.q[i - 1]).translation()).norm(), 0.01 + 1e-9);
    EXPECT_LT(rotation_error(T, goal), 1e-6);
    // Continuity in joint space: no branch switch.
    EXPECT_LT((path.q[i] - path.q[i - 1]).cwiseAbs().maxCoeff(), 0.1);
  }
  EXPECT_LT(position_error(ur5().fk(path.q.back()), goal), 1e-6);
}

TEST(CartesianPath, StopsAtTheEdgeOfTheReach) {
  const UrIkSolver ik(ur5());
  Eigen::Isometry3d goal = ur5().fk(ready());
  goal.translation() = Eigen::Vector3d(1.2, 0.1, 0.5);
  const CartesianPath path = plan_cartesian(ik, ready(), goal);
  EXPECT_FALSE(path.complete());
  EXPECT_GT(path.fraction, 0.0);
  EXPECT_NE(path.error.find("waypoint"), std::string::npos) << path.error;
}

TEST(CartesianPath, JumpThresholdStopsABranchSwitch) {
  const UrIkSolver ik(ur5());
  Eigen::Isometry3d goal = ur5().fk(ready());
  goal.translation() += Eigen::Vector3d(0, 0.05, 0);
  CartesianPathOptions o;
  o.jump_threshold = 1e-4;  // far below one 1 cm step's joint motion
  const CartesianPath path = plan_cartesian(ik, ready(), goal, o);
  EXPECT_FALSE(path.complete());
  EXPECT_NE(path.error.find("jump"), std::string::npos) << path.error;
}

TEST(TimeLaw, StaysWithinVelocityAndAccelerationLimits) {
  const RobotModel m = ur5();
  const JointVector vmax = m.max_velocity() * 0.3, amax = m.max_acceleration() * 0.3;
  const JointVector a = ready(), b = ready() + vec({0.8, -0.3, 0.2, 0.1, 0.5, -1.0});
  const JointTrajectory t = time_parameterize({a, b}, vmax, amax, 0.008);
  ASSERT_GT(t.q.size(), 10u);
  EXPECT_EQ(t.q.front(), a);
  EXPECT_EQ(t.q.back(), b);
  JointVector pv, pa;
  trajectory_peaks(t, pv, pa);
  EXPECT_TRUE((pv.array() <= vmax.array() * (1 + 1e-9)).all()) << pv.transpose();
  EXPECT_TRUE((pa.array() <= amax.array() * (1 + 1e-9)).all()) << pa.transpose();
  // The slowest joint (wrist 3, 1.0 rad) sets the pace: it reaches full speed.
  EXPECT_GT(pv[5], 0.95 * vmax[5]);
}

// The box holds the whole arm above the table (the elbow stands over the base at ready), not only
// the TCP: the guard checks the elbow and wrists too.
MotionGuard ur5_guard() {
  SafetyLimits l = SafetyLimits::of(ur5());
  l.workspace.min = Eigen::Vector3d(-0.1, -0.6, 0.2);
  l.workspace.max = Eigen::Vector3d(0.85, 0.6, 0.9);
  return MotionGuard(ur5(), l);
}

TEST(MotionGuard, RejectsLimitsWorkspaceSpeedAndJumps) {
  const MotionGuard g = ur5_guard();
  const JointVector a = ready();
  const auto& l = g.limits();
  JointTrajectory ok = time_parameterize({a, a + vec({0.1, 0, 0, 0, 0, 0})}, l.max_velocity * 0.5, l.max_acceleration * 0.5, 0.008);
  EXPECT_NO_THROW(g.check_trajectory(ok, a));
  // Too fast: the same samples in half the time.
  JointTrajectory fast = ok;
  for (double& t : fast.t) t *= 0.25;
  EXPECT_THROW(g.check_trajectory(fast, a), GuardError);
  // Does not start where the arm is.
  EXPECT_THROW(g.check_trajectory(ok, a + JointVector::Constant(6, 0.1)), GuardError);
  // Out of the workspace: shoulder pan turned by pi puts the tool behind the robot.
  JointVector behind = a;
  behind[0] = kPi;
  try {
    g.check_trajectory(time_parameterize({a, behind}, l.max_velocity * 0.5, l.max_acceleration * 0.5, 0.008), a);
    FAIL() << "accepted a trajectory leaving the workspace";
  } catch (const GuardError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the workspace"), std::string::npos) << e.what();
  }
  // Joint limit.
  JointVector over = a;
  over[5] = 7.0;
  EXPECT_THROW(g.check_trajectory(time_parameterize({a, over}, l.max_velocity, l.max_acceleration, 0.008), a), GuardError);
  // An elbow above the box (the upper arm upright, 0.514 m) while TCP, flange and wrists are in
  // it, under a 0.5 m ceiling: refused for the elbow.
  SafetyLimits low = g.limits();
  low.workspace.max.z() = 0.5;
  const MotionGuard gl_low(ur5(), low);
  JointVector bent;
  for (double e = 1.6; e < 2.9 && bent.size() == 0; e += 0.05)
    for (double w1 = -3.0; w1 < 0.5 && bent.size() == 0; w1 += 0.1) {
      const JointVector q = vec({0, -1.571, e, w1, -1.571, 0});
      const auto f = ur5().frames(q);
      bool rest_inside = true;
      for (std::size_t i = 3; i < f.size(); ++i) rest_inside = rest_inside && low.workspace.contains(f[i].translation());
      if (f[2].translation().z() > 0.5 && rest_inside && low.workspace.contains(ur5().fk(q).translation())) bent = q;
    }
  ASSERT_EQ(bent.size(), 6) << "no configuration with only the elbow above 0.5 m found";
  JointTrajectory still;
  still.t = {0};
  still.q = {bent};
  try {
    gl_low.check_trajectory(still, bent);
    FAIL() << "accepted an elbow above the workspace";
  } catch (const GuardError& e) {
    EXPECT_NE(std::string(e.what()).find("link frame 2 (after joint shoulder_lift_joint)"), std::string::npos) << e.what();
  }
  // The step from the measured joints to sample 0 counts: 9 mrad in the first 8 ms interval is
  // 1.1 rad/s, over a limit of a tenth of pi.
  SafetyLimits slow = g.limits();
  slow.max_velocity *= 0.1;
  slow.max_acceleration *= 0.1;
  const MotionGuard gs(ur5(), slow);
  const JointTrajectory calm = time_parameterize({a, a + vec({0.1, 0, 0, 0, 0, 0})}, slow.max_velocity, slow.max_acceleration, 0.008);
  EXPECT_NO_THROW(gs.check_trajectory(calm, a));
  EXPECT_THROW(gs.check_trajectory(calm, a + vec({0.009, 0, 0, 0, 0, 0})), GuardError);
  // Gripper ranges.
  const GripperLimits gl = gripper_limits("robotiq_2f85");
  EXPECT_NO_THROW(check_gripper_command(gl, {0.05, 0.1, 50}));
  EXPECT_THROW(check_gripper_command(gl, {0.2, 0.1, 50}), GuardError);
  EXPECT_THROW(check_gripper_command(gl, {0.05, 0.1, 500}), GuardError);
  EXPECT_THROW(check_gripper_command(gl, {std::nan(""), 0.1, 50}), GuardError);
}

TEST(IdealArm, SendsOnlyWhatTheGuardAccepts) {
  IdealArm arm(ur5_guard(), make_ik_solver(ur5()), ready());
  JointVector behind = ready();
  behind[0] = kPi;
  EXPECT_THROW(arm.move_to(behind, 0.5, 0.008), GuardError);
  EXPECT_TRUE(arm.trajectories().empty());
  EXPECT_FALSE(arm.faulted());  // a rejected command is not a fault of the robot
  const JointVector target = ready() + vec({0.1, 0, 0, 0, 0, 0.2});
  arm.move_to(target, 0.5, 0.008);
  ASSERT_EQ(arm.trajectories().size(), 1u);
  EXPECT_EQ(arm.joint_state().q, target);
  IdealGripper hand(gripper_limits("robotiq_2f85"));
  EXPECT_THROW(hand.move({0.3, 0.1, 50}), GuardError);
  EXPECT_TRUE(hand.commands().empty());
  hand.move({0.04, 0.1, 50});
  EXPECT_DOUBLE_EQ(hand.status().width, 0.04);
}

// The arms without the UR closed form (the WAM's KDL solver, wam_ik_test.cpp; the RT100's own
// closed form, rt100_test.cpp), and DlsIkSolver, which the WAM used before and other chains
// keep, on the WAM: every solution returned reproduces the pose; the UR family gets the UR one.
TEST(DlsIk, SolvesTheWamAndTheRt100ToTheirPoses) {
  std::mt19937 rng(7);
  const std::pair<RobotModel, std::shared_ptr<const IkSolver>> solvers[] = {
      {barrett_wam(), make_ik_solver(barrett_wam())},
      {umi_rt100(), make_ik_solver(umi_rt100())},
      {barrett_wam(), std::make_shared<DlsIkSolver>(barrett_wam())}};
  for (const auto& [m, ik] : solvers) {
    EXPECT_EQ(dynamic_cast<const UrIkSolver*>(ik.get()), nullptr);
    int solved = 0;
    for (int k = 0; k < 20; ++k) {
      JointVector q(m.dof());
      for (int j = 0; j < m.dof(); ++j) {
        std::uniform_real_distribution<double> u(m.joints[j].lower * 0.8, m.joints[j].upper * 0.8);
        q[j] = u(rng);
      }
      // A seed near the answer, as the Cartesian paths give it (the previous waypoint).
      JointVector seed = q;
      seed.array() += 0.05;
      const IkResult r = ik->nearest(m.fk(q), seed.cwiseMax(m.lower()).cwiseMin(m.upper()));
      if (!r.ok) continue;
      ++solved;
      EXPECT_LT(position_error(m.fk(r.q), m.fk(q)), 1e-6) << m.name;
      EXPECT_LT(rotation_error(m.fk(r.q), m.fk(q)), 1e-6) << m.name;
    }
    EXPECT_GE(solved, 18) << m.name;
  }
  EXPECT_NE(dynamic_cast<const UrIkSolver*>(make_ik_solver(ur10e()).get()), nullptr);
}

// A TCP speed limit: the guard refuses a faster trajectory, fit() slows one down to it.
TEST(MotionGuard, KeepsTheTcpUnderItsSpeedLimit) {
  SafetyLimits l = SafetyLimits::of(ur5());
  l.max_tcp_speed = 0.1;
  const MotionGuard g(ur5(), l);
  const JointVector a = ready(), b = ready() + vec({0.6, 0, 0, 0, 0, 0});  // the pan swings the TCP ~0.3 m
  const JointTrajectory fast = time_parameterize({a, b}, l.max_velocity, l.max_acceleration, 0.008);
  ASSERT_GT(g.peak_tcp_speed(fast), 0.2);
  EXPECT_THROW(g.check_trajectory(fast, a), RateLimitError);
  const JointTrajectory fitted = g.fit({a, b}, a, l.max_velocity, l.max_acceleration, 0.008);
  EXPECT_LE(g.peak_tcp_speed(fitted), 0.1);
  EXPECT_GT(g.peak_tcp_speed(fitted), 0.08) << "slowed by what the limit needs, not halved again and again";
}

TEST(StaleTargets, OlderThanMaxAge) {
  EXPECT_FALSE(is_stale(1'000'000'000, 1'400'000'000, 0.5));
  EXPECT_TRUE(is_stale(1'000'000'000, 1'600'000'000, 0.5));
  EXPECT_FALSE(is_stale(0, 100'000'000'000, 0.0));  // 0 disables
}

}  // namespace
}  // namespace graspflow::arms
