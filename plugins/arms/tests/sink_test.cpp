// arm_pick_sink through the real plugin loader and scheduler (NodeRunner), with its arm, gripper
// and strategy as graph resources: the ideal arm (declared, and given by the test as an object it
// inspects), the UR + Robotiq backends against the loopback fakes, rejected and stale targets,
// and resources that are missing, of the wrong kind or fail to create.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "arm_backend.hpp"
#include "arm_params.hpp"
#include "fakes/fake_controller.hpp"
#include "fakes/fake_robotiq.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "ur_script.hpp"

#include "ur5_poses.hpp"
namespace graspflow::arms {
namespace {

using namespace ur5_poses;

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

const std::string kWorkspace = "workspace_min: [-0.3, -0.7, 0.2], workspace_max: [0.9, 0.7, 1.2]";
const std::string kIdealCell = "{ur5: {type: ideal_arm, params: {model: ur5, " + kWorkspace +
                               "}}, gripper: {type: ideal_gripper, params: {object_width: 0.05}}, pick: {type: top_pick}}";
const std::string kSinkParams = "{arm: ur5, gripper: gripper, strategy: pick";

testing::NodeRunner sink() { return testing::NodeRunner("arm_pick_sink", {GRASPFLOW_PLUGIN_DIR}); }

std::int64_t metric_count(const RunResult& r, const std::string& name) {
  const auto it = r.report.metrics.find(name);
  return it == r.report.metrics.end() ? 0 : it->second.count;
}

TEST(ArmPickSink, PicksOnTheIdealArmAndReportsItsState) {
  auto runner = sink();
  runner.resources(kIdealCell).params(kSinkParams + "}");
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
  EXPECT_NEAR(s.gripper_width, 0.05, 1e-9);  // closed on the 5 cm object
  EXPECT_TRUE(s.holding);
  EXPECT_EQ(r.report.metrics.at("grasp_holding").mean, 1.0);
  EXPECT_EQ(s.frame_id, "base_link");
}

// The program running the graph can hand it its own arm: here the test's ideal arm, whose
// trajectories it then inspects.
TEST(ArmPickSink, DrivesAnArmTheProgramGives) {
  RobotModel m = ur5();
  m.tool.translation().z() = 0.15;
  auto arm = std::make_shared<IdealArm>(MotionGuard(m, SafetyLimits::of(m)), make_ik_solver(m), jv(kHome));
  auto runner = sink();
  runner.resource<ArmBackend>("ur5", arm)
      .resources("{gripper: {type: ideal_gripper}, pick: {type: top_pick, params: {pregrasp_height: 0.2}}}")
      .params(kSinkParams + "}");
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(arm->trajectories().size(), 5u);
  EXPECT_NEAR(m.fk(arm->trajectories()[1].q.back()).translation().z(), 0.22 + 0.2, 1e-6);
  EXPECT_EQ(arm->stops(), 1);  // the sink leaves the arm stopped at the end of the run
}

TEST(ArmPickSink, RejectsOutOfWorkspaceAndForeignFrameTargetsWithoutMoving) {
  auto runner = sink();
  runner.resources(kIdealCell).params(kSinkParams + ", max_grasps: 0}");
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

// Two targets in one frame, the first out of the workspace: with candidates 1 (the default) the
// frame is rejected and nothing moves; with candidates 2 the second is picked, the first is
// counted as a rejected candidate.
TEST(ArmPickSink, CandidatesAreTriedInOrderUntilOneIsNotRejected) {
  GraspTargets two = cube_at(0.4, 0.2, 0.05);
  two.targets.push_back(cube_at(0.4, -0.2, 0.22).targets.front());
  for (int candidates : {1, 2}) {
    auto runner = sink();
    runner.resources(kIdealCell).params(kSinkParams + ", candidates: " + std::to_string(candidates) + "}");
    runner.push<GraspTargets>("target", two, 1'000'000'000);
    const RunResult r = runner.run();
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(metric_count(r, "grasp_attempts"), candidates == 1 ? 0 : 1) << candidates;
    EXPECT_EQ(metric_count(r, "arm_rejected"), candidates == 1 ? 1 : 0) << candidates;
    EXPECT_EQ(metric_count(r, "arm_rejected_candidate"), candidates == 1 ? 0 : 1) << candidates;
  }
}

// A target that waited in the queue while the arm was busy is older than max_age by the time
// the arm is free: ignored. A fresh one afterwards is picked.
TEST(ArmPickSink, IgnoresTargetsOlderThanMaxAge) {
  auto runner = sink();
  runner.resources(kIdealCell).params(kSinkParams + ", max_grasps: 0, max_age: 2.0}");
  runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
  runner.push<GraspTargets>("target", cube_at(0.4, -0.2, 0.22), 1'500'000'000);
  runner.push<GraspTargets>("target", cube_at(0.4, -0.2, 0.22), 100'000'000'000);
  const RunResult r = runner.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric_count(r, "arm_stale"), 1);
  EXPECT_EQ(metric_count(r, "grasp_attempts"), 2);
}

// Bad resources: every one a load-time error naming the parameter, or a creation error naming
// the resource; nothing runs.
TEST(ArmPickSink, MissingWrongOrFailingResourcesAreClearErrors) {
  auto expect_invalid = [](const std::string& resources, const std::string& params, const std::string& what) {
    auto runner = sink();
    runner.resources(resources).params(params);
    try {
      runner.run();
      ADD_FAILURE() << "graph accepted: " << params;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_invalid(kIdealCell, "{arm: ur6, gripper: gripper, strategy: pick}",
                 "parameter 'arm' names resource 'ur6', which the graph does not declare (did you mean 'ur5'?)");
  expect_invalid(kIdealCell, "{arm: gripper, gripper: gripper, strategy: pick}",
                 "parameter 'arm' needs a resource that provides graspflow::arms::ArmBackend, but resource 'gripper' (type "
                 "'ideal_gripper'");
  expect_invalid(kIdealCell, "{gripper: gripper, strategy: pick}", "required parameter 'arm'");
  expect_invalid("{ur5: {type: ideal_arm, params: {model: ur7}}, gripper: {type: ideal_gripper}, pick: {type: top_pick}}",
                 kSinkParams + "}", "resource 'ur5': parameter 'model' = 'ur7' is not one of");
  expect_invalid("{ur5: {type: ideal_arn, params: {model: ur5}}, gripper: {type: ideal_gripper}, pick: {type: top_pick}}",
                 kSinkParams + "}", "unknown resource type 'ideal_arn' (did you mean 'ideal_arm'?)");
  expect_invalid("{ur5: {type: arm_pick_sink}, gripper: {type: ideal_gripper}, pick: {type: top_pick}}", kSinkParams + "}",
                 "'arm_pick_sink' is a node type: declare it under 'nodes:'");
  {
    // Creation fails (nobody listens on this port): the run fails naming the resource, before the
    // sink starts.
    auto runner = sink();
    runner.resources("{ur5: {type: ur_arm, params: {model: ur5, host: 127.0.0.1, rtde_port: 1, connect_timeout: 0.5}}, "
                     "gripper: {type: ideal_gripper}, pick: {type: top_pick}}")
        .params(kSinkParams + "}");
    runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error.rfind("<node_runner>:2:", 0), 0u) << r.error;
    EXPECT_NE(r.error.find("resource 'ur5' (type 'ur_arm') cannot be created"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("cannot be created"), std::string::npos) << r.error;
    EXPECT_TRUE(runner.outputs("state").empty());
  }
  {
    // A strategy that does not fit the arm: the sink refuses to start.
    auto runner = sink();
    runner.resources("{ur5: {type: ideal_arm, params: {model: ur10e}}, gripper: {type: ideal_gripper}, pick: {type: top_pick}}")
        .params(kSinkParams + "}");
    runner.push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1);
    const RunResult r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("failed to start: top_pick: the ur10e model has no 'ready' pose"), std::string::npos) << r.error;
  }
}

// The real-controller resources pointed at the fakes (a CB3 UR5; the fakes move in real time,
// so the pick runs at full speed without the TCP limit).
std::string ur_resources(const fakes::FakeUrController& ur, const fakes::FakeRobotiq& g) {
  return "{ur5: {type: ur_arm, params: {model: ur5, host: 127.0.0.1, script_port: " + std::to_string(ur.script_port()) +
         ", rtde_port: " + std::to_string(ur.rtde_port()) + ", dashboard_port: " + std::to_string(ur.dashboard_port()) +
         ", primary_port: " + std::to_string(ur.primary_port()) + ", " +
         kWorkspace + ", max_tcp_speed: 0}}, gripper: {type: robotiq_2f85, params: {host: 127.0.0.1, port: " +
         std::to_string(g.port()) + "}}, pick: {type: top_pick, params: {speed: 1.0, acceleration: 1.0}}}";
}

fakes::FakeUrOptions cb3_at_home() {
  fakes::FakeUrOptions o;
  o.series = fakes::Series::CB3;
  std::copy(kHome.begin(), kHome.end(), o.initial_q.begin());
  return o;
}

fakes::FakeRobotiqOptions quick_gripper() {
  fakes::FakeRobotiqOptions o;
  o.activation_s = 0.1;
  o.speed_scale = 5;
  return o;
}

// The targets are stamped in stream time (1 s, 1.1 s): the sink ages them by the stream.
const std::string kStreamClock = ", clock: stream}";

TEST(ArmPickSink, RunsTheSequenceAgainstTheFakeController) {
  fakes::FakeUrController ur(cb3_at_home());
  fakes::FakeRobotiqOptions go = quick_gripper();
  go.object_pos = 110;  // the 5 cm cube stops the fingers
  fakes::FakeRobotiq gripper(go);
  {
    auto runner = sink();
    runner.resources(ur_resources(ur, gripper)).params(kSinkParams + kStreamClock).push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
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
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(ur.q()[j], kReady[j], 2e-3);
  for (const auto& p : ur.programs()) EXPECT_TRUE(p.unsupported.empty()) << p.name << ": " << p.unsupported.front();
  // Open to SRDF "open" (74.4 mm -> POS 29), close to SRDF "grasp" (42.5 mm -> POS 115).
  std::vector<std::string> pos;
  for (const auto& l : gripper.lines())
    if (l.rfind("SET POS", 0) == 0) pos.push_back(l);
  EXPECT_EQ(pos, (std::vector<std::string>{"SET POS 29", "SET POS 115"}));
  EXPECT_EQ(ur.dashboard_commands(), (std::vector<std::string>{"robotmode", "programState", "get robot model", "stop"}));
}

TEST(ArmPickSink, ConnectionDropMidProgramFailsTheRunAndSendsNoMoreMotion) {
  fakes::FakeUrOptions o = cb3_at_home();
  o.drop_script_after_bytes = 100;
  fakes::FakeUrController ur(o);
  fakes::FakeRobotiq gripper(quick_gripper());
  {
    auto runner = sink();
    runner.resources(ur_resources(ur, gripper)).params(kSinkParams + kStreamClock).push<GraspTargets>("target", cube_at(0.4, 0.2, 0.22), 1'000'000'000);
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
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(ur.q()[j], kHome[j], 1e-9);
}

}  // namespace
}  // namespace graspflow::arms
