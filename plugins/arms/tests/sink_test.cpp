// The pick sequence on the ideal arm, and the ur5_robotiq_sink node through the real plugin
// loader and scheduler (NodeRunner): ideal backend, the UR fakes, and rejected targets.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "fakes/fake_ur.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "pick_sequence.hpp"
#include "ur_script.hpp"

namespace graspflow::arms {
namespace {

const std::vector<double> kHome = {0, -1.588, -0.0345, 0, 0, 0};
const std::vector<double> kReady = {0, -1.571, 0.785, -0.785, -1.571, 0};
JointVector jv(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), 6); }

// The wood cube of the ur5_kinect cell: (0.4, 0.2), centre 0.22 m up in base_link.
GraspTargets cube_at(double x, double y, double z, const std::string& frame = "base_link") {
  GraspTarget t;
  t.object_id = "wood_cube";
  t.pose.translation() = Eigen::Vector3d(x, y, z);
  t.width = 0.05;
  GraspTargets ts;
  ts.targets.push_back(t);
  ts.frame_id = frame;
  return ts;
}

RobotModel ur5_with_tcp() {
  RobotModel m = ur5();
  m.tool.translation().z() = 0.15;
  return m;
}

MotionGuard cell_guard(const RobotModel& m) {
  SafetyLimits l = SafetyLimits::of(m);
  l.workspace.min = Eigen::Vector3d(-0.3, -0.7, 0.2);
  l.workspace.max = Eigen::Vector3d(0.9, 0.7, 1.2);
  return MotionGuard(m, l);
}

PickConfig thesis_config() {
  PickConfig c;
  c.ready = jv(kReady);
  c.open_width = 0.085 * (1 - 0.1 / 0.8);
  c.grasp_width = 0.085 * (1 - 0.4 / 0.8);
  return c;
}

void expect_straight(const RobotModel& m, const JointTrajectory& t, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (const auto& q : t.q) {
    const Eigen::Vector3d p = m.fk(q).translation();
    EXPECT_LT(((p - a).cross(b - a)).norm() / (b - a).norm(), 1e-4) << p.transpose();  // 0.1 mm
  }
}

TEST(PickSequence, RunsTheThesisSequenceOnTheIdealArm) {
  const RobotModel m = ur5_with_tcp();
  IdealBackend arm(cell_guard(m), jv(kHome));
  const UrIkSolver ik(m);
  PickSequence seq(arm, ik, thesis_config());
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.translation() = Eigen::Vector3d(0.4, 0.2, 0.22);
  const PickOutcome o = seq.run(grasp, -Eigen::Vector3d::UnitZ(), 0.05);
  ASSERT_TRUE(o.done) << o.message;
  EXPECT_EQ(o.steps, (std::vector<std::string>{"ready", "open", "pregrasp", "descend", "close", "retreat", "return"}));
  const auto& tr = arm.trajectories();
  ASSERT_EQ(tr.size(), 5u);
  EXPECT_LT((tr[0].q.back() - jv(kReady)).norm(), 1e-12);
  const Eigen::Vector3d ready_tcp = m.fk(jv(kReady)).translation();
  const Eigen::Vector3d pre(0.4, 0.2, 0.22 + 0.27), at(0.4, 0.2, 0.22);
  EXPECT_LT((m.fk(tr[1].q.back()).translation() - pre).norm(), 1e-6);
  EXPECT_LT((m.fk(tr[2].q.back()).translation() - at).norm(), 1e-6);
  expect_straight(m, tr[1], ready_tcp, pre);
  expect_straight(m, tr[2], pre, at);
  expect_straight(m, tr[3], at, pre);
  // The tool keeps the ready pose's orientation (pointing down) all the way.
  EXPECT_LT(rotation_error(m.fk(tr[2].q.back()), m.fk(jv(kReady))), 1e-6);
  EXPECT_LT((arm.joint_state().q - jv(kReady)).norm(), 1e-12);
  ASSERT_EQ(arm.gripper_commands().size(), 2u);
  EXPECT_NEAR(arm.gripper_commands()[0].width, 0.074375, 1e-9);
  EXPECT_NEAR(arm.gripper_commands()[1].width, 0.0425, 1e-9);
}

TEST(PickSequence, OutOfWorkspaceTargetIsRejectedAndNothingMoves) {
  const RobotModel m = ur5_with_tcp();
  IdealBackend arm(cell_guard(m), jv(kHome));
  const UrIkSolver ik(m);
  PickSequence seq(arm, ik, thesis_config());
  Eigen::Isometry3d below = Eigen::Isometry3d::Identity();
  below.translation() = Eigen::Vector3d(0.4, 0.2, 0.05);  // under the table top
  const PickOutcome o = seq.run(below, -Eigen::Vector3d::UnitZ(), 0.05);
  EXPECT_FALSE(o.done);
  EXPECT_NE(o.message.find("outside the workspace"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("nothing was sent"), std::string::npos) << o.message;
  EXPECT_TRUE(arm.trajectories().empty());
  EXPECT_TRUE(arm.gripper_commands().empty());
}

TEST(PickSequence, UnreachableTargetIsAClearErrorWithoutMotion) {
  const RobotModel m = ur5_with_tcp();
  SafetyLimits l = SafetyLimits::of(m);  // no workspace box: only the kinematics can refuse
  IdealBackend arm(MotionGuard(m, l), jv(kHome));
  const UrIkSolver ik(m);
  PickSequence seq(arm, ik, thesis_config());
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1.3, 0.0, 0.3);  // beyond the UR5's 0.85 m reach
  const PickOutcome o = seq.run(far, -Eigen::Vector3d::UnitZ(), 0.05);
  EXPECT_FALSE(o.done);
  EXPECT_NE(o.message.find("not reachable"), std::string::npos) << o.message;
  EXPECT_TRUE(arm.trajectories().empty());
  // Too wide for the gripper, and garbage, are refused the same way.
  Eigen::Isometry3d ok = Eigen::Isometry3d::Identity();
  ok.translation() = Eigen::Vector3d(0.4, 0.2, 0.22);
  EXPECT_FALSE(seq.run(ok, -Eigen::Vector3d::UnitZ(), 0.2).done);
  EXPECT_FALSE(seq.run(ok, Eigen::Vector3d::Zero(), 0.05).done);
  ok.translation().x() = std::nan("");
  EXPECT_FALSE(seq.run(ok, -Eigen::Vector3d::UnitZ(), 0.05).done);
  EXPECT_TRUE(arm.trajectories().empty());
}

testing::NodeRunner sink() { return testing::NodeRunner("ur5_robotiq_sink", {GRASPFLOW_PLUGIN_DIR}); }

std::int64_t metric_count(const RunResult& r, const std::string& name) {
  const auto it = r.report.metrics.find(name);
  return it == r.report.metrics.end() ? 0 : it->second.count;
}

TEST(Ur5RobotiqSink, PicksOnTheIdealArmAndReportsItsState) {
  auto runner = sink();
  runner.params("{backend: ideal}");
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric_count(r, "grasp_attempts"), 1);
  EXPECT_EQ(metric_count(r, "arm_rejected"), 0);
  EXPECT_GT(r.report.metrics.at("arm_motion_s").mean, 1.0);
  ASSERT_EQ(runner.outputs("state").size(), 1u);
  const ArmState& s = runner.outputs("state")[0].get<ArmState>();
  ASSERT_EQ(s.q.size(), 6u);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(s.q[j], kReady[j], 1e-9);
  EXPECT_NEAR(s.gripper_width, 0.0425, 1e-9);
  EXPECT_EQ(s.frame_id, "base_link");
}

TEST(Ur5RobotiqSink, RejectsOutOfWorkspaceAndForeignFrameTargetsWithoutMoving) {
  auto runner = sink();
  runner.params("{backend: ideal, max_grasps: 0}");
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.05), 1'000'000'000);
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22, "kinect_rgb_optical_frame"), 1'100'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric_count(r, "arm_rejected"), 2);
  EXPECT_EQ(metric_count(r, "grasp_attempts"), 0);
  ASSERT_EQ(runner.outputs("state").size(), 2u);
  const ArmState& s = runner.outputs("state")[1].get<ArmState>();
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(s.q[j], kHome[j], 1e-12);  // never left home
}

// A target that waited in the queue while the arm was busy is older than max_age by the time
// the arm is free: ignored. A fresh one afterwards is picked.
TEST(Ur5RobotiqSink, IgnoresTargetsOlderThanMaxAge) {
  auto runner = sink();
  runner.params("{backend: ideal, max_grasps: 0, max_age: 2.0}");
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
  runner.push<GraspTargets>("target", cube_at(0.4, -0.2, 0.22), 1'500'000'000);
  runner.push<GraspTargets>("target", cube_at(0.4, -0.2, 0.22), 100'000'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric_count(r, "arm_stale"), 1);
  EXPECT_EQ(metric_count(r, "grasp_attempts"), 2);
}

TEST(Ur5RobotiqSink, BackendChoicesFailClearly) {
  {
    auto runner = sink();
    runner.params("{backend: sim}").push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("backend 'sim' needs the cell's scene"), std::string::npos) << r.error;
  }
  {
    auto runner = sink();  // the default backend is sim
    runner.params("{scene: no/such/cell.xml}").push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("does not exist"), std::string::npos) << r.error;
  }
  {
    auto runner = sink();
    runner.params("{backend: ur}").push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("needs the controller's address"), std::string::npos) << r.error;
  }
  auto runner = sink();
  EXPECT_THROW(runner.params("{backend: kuka}").run(), std::runtime_error);  // not one of the choices
}

std::string ur_params(const fakes::FakeUrController& ur, const fakes::FakeRobotiq& g) {
  return "{backend: ur, host: 127.0.0.1, script_port: " + std::to_string(ur.script_port()) +
         ", rtde_port: " + std::to_string(ur.rtde_port()) + ", dashboard_port: " + std::to_string(ur.dashboard_port()) +
         ", gripper_port: " + std::to_string(g.port()) + ", speed: 1.0, acceleration: 1.0}";
}

TEST(Ur5RobotiqSink, RunsTheSequenceAgainstTheFakeController) {
  fakes::FakeUrOptions o;
  std::copy(kHome.begin(), kHome.end(), o.initial_q.begin());
  o.play_time = 0.01;
  fakes::FakeUrController ur(o);
  fakes::FakeRobotiqOptions go;
  go.object_pos = 110;  // the 5 cm cube stops the fingers
  fakes::FakeRobotiq gripper(go);
  {
    auto runner = sink();
    runner.params(ur_params(ur, gripper)).push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
    const RunResult r = runner.run();
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.report.metrics.at("grasp_holding").mean, 1.0);
    EXPECT_TRUE(runner.outputs("state").at(0).get<ArmState>().holding);
  }
  const auto scripts = ur.script_connections();
  ASSERT_EQ(scripts.size(), 6u);  // ready, pregrasp, descend, retreat, return, and stop() at the end
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(scripts[i].rfind("def graspflow_motion_" + std::to_string(i + 1) + "():\n", 0), 0u) << i;
  EXPECT_EQ(scripts[5], stop_program(2.0));
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(ur.q()[j], kReady[j], 1e-6);
  // Open to SRDF "open" (74.4 mm -> POS 29), close to SRDF "grasp" (42.5 mm -> POS 115).
  std::vector<std::string> pos;
  for (const auto& l : gripper.lines())
    if (l.rfind("SET POS", 0) == 0) pos.push_back(l);
  EXPECT_EQ(pos, (std::vector<std::string>{"SET POS 29", "SET POS 115"}));
  EXPECT_EQ(ur.dashboard_commands(), (std::vector<std::string>{"robotmode", "stop"}));
}

TEST(Ur5RobotiqSink, ConnectionDropMidProgramFailsTheRunAndSendsNoMoreMotion) {
  fakes::FakeUrOptions o;
  std::copy(kHome.begin(), kHome.end(), o.initial_q.begin());
  o.drop_after_bytes = 100;
  fakes::FakeUrController ur(o);
  fakes::FakeRobotiq gripper;
  {
    auto runner = sink();
    runner.params(ur_params(ur, gripper)).push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
    runner.push<GraspTargets>("target", cube_at(0.4, -0.2, 0.22), 1'100'000'000);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("nothing is resent"), std::string::npos) << r.error;
  }
  for (int i = 0; i < 200 && ur.script_connections().size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto scripts = ur.script_connections();
  ASSERT_GE(scripts.size(), 2u);
  EXPECT_EQ(scripts[0].size(), 100u);
  for (std::size_t i = 1; i < scripts.size(); ++i) EXPECT_EQ(scripts[i].rfind("def graspflow_stop():", 0), 0u) << scripts[i];
  for (int j = 0; j < 6; ++j) EXPECT_EQ(ur.q()[j], kHome[j]);
}

}  // namespace
}  // namespace graspflow::arms
