// The UR arm and Robotiq gripper clients against the loopback fakes, which were written from
// Universal Robots' and Robotiq's documents (tests/fakes), not from these clients: the RTDE
// handshake and the background reader (a client that stops reading is dropped by the
// controller), the connect-time checks, the programs sent and the faults (connection drop
// mid-program, state stream lost, protective stop, a stop request mid-motion), the Robotiq
// framing (a bare "ack"), reset-then-activate, faults and calibration.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "fakes/fake_controller.hpp"
#include "fakes/fake_robotiq.hpp"
#include "robotiq.hpp"
#include "rtde.hpp"
#include "tcp.hpp"
#include "ur_backend.hpp"
#include "ur_script.hpp"
#include "ur_test_setup.hpp"
#include "graspflow/math.hpp"

namespace graspflow::arms {
namespace {

using fakes::FakeRobotiq;
using fakes::FakeRobotiqOptions;
using fakes::FakeUrController;
using fakes::FakeUrOptions;

using ur_test::guard;
using ur_test::kReady;
using ur_test::ready;

UrConfig config(const FakeUrController& ur) {
  return ur_test::loopback_config(ur.rtde_port(), ur.script_port(), ur.dashboard_port(), ur.primary_port());
}

// The fakes record on their own threads: wait (bounded) until `done` holds.
template <class F>
bool eventually(F done) {
  for (int i = 0; i < 300; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

FakeUrOptions at_ready(fakes::Series series = fakes::Series::ESeries) {
  FakeUrOptions o;
  o.initial_q = kReady;
  o.series = series;
  return o;
}

std::unique_ptr<UrArm> connect(const FakeUrController& ur, const RobotModel& m = ur5e(), UrConfig c = {}) {
  UrConfig base = config(ur);
  base.take_over = c.take_over;
  base.check_model = c.check_model;
  return std::make_unique<UrArm>(guard(m), make_ik_solver(m), base);
}

std::string connect_error(const FakeUrController& ur, const RobotModel& m = ur5e(), UrConfig c = {}) {
  try {
    connect(ur, m, c);
  } catch (const BackendError& e) {
    return e.what();
  }
  return "connected";
}

TEST(RtdeWire, PackagesAreBigEndianWithTheSizeIncludingTheHeader) {
  std::string v;
  rtde::put_u16(v, 2);
  EXPECT_EQ(rtde::encode(rtde::kRequestProtocolVersion, v), std::string("\x00\x05V\x00\x02", 5));
  std::string d;
  rtde::put_double(d, 125.0);  // 0x405F400000000000
  EXPECT_EQ(d, std::string("\x40\x5f\x40\x00\x00\x00\x00\x00", 8));
  EXPECT_EQ(rtde::encode(rtde::kStart, ""), std::string("\x00\x03S", 3));
  // A data package by its recipe's types: recipe 7, DOUBLE 1.5, INT32 -2, UINT32 2.
  std::string u;
  rtde::put_u8(u, 7);
  rtde::put_double(u, 1.5);
  rtde::put_i32(u, -2);
  rtde::put_u32(u, 2);
  const auto values = rtde::decode_values(u, 7, {"timestamp", "safety_mode", "runtime_state"}, {"DOUBLE", "INT32", "UINT32"});
  EXPECT_EQ(values.at("timestamp")[0], 1.5);
  EXPECT_EQ(values.at("safety_mode")[0], -2);
  EXPECT_EQ(values.at("runtime_state")[0], 2);
  EXPECT_THROW(rtde::decode_values(u.substr(0, 6), 7, {"timestamp"}, {"DOUBLE"}), BackendError);
}

TEST(RtdeClient, NegotiatesReadsTheVersionAndKeepsReadingInTheBackground) {
  FakeUrController ur(at_ready());
  rtde::Client c("127.0.0.1", ur.rtde_port(), 125, 2);
  EXPECT_TRUE(c.version().e_series());
  const rtde::State s = c.latest(0.05, 2);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(s.q[j], kReady[j], 1e-12);
  EXPECT_EQ(s.runtime_state, rtde::kStopped);
  EXPECT_EQ(s.robot_mode, rtde::kRobotModeRunning);
  const auto req = ur.rtde_requests();
  ASSERT_GE(req.size(), 4u);
  EXPECT_EQ(std::vector<std::uint8_t>(req.begin(), req.begin() + 4), (std::vector<std::uint8_t>{'V', 'v', 'O', 'S'}));
  // Nobody asks for a second: the controller would drop a client that stopped reading; the
  // background reader keeps it alive and the state fresh.
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_EQ(ur.rtde_drops(), 0);
  EXPECT_NO_THROW(c.latest(0.05, 2));
}

TEST(RtdeClient, PausesBeforeItDisconnects) {
  FakeUrController ur(at_ready());
  { rtde::Client c("127.0.0.1", ur.rtde_port(), 125, 2); }
  // The last bytes of the connection: the guide's 'P' package, 00 03 50.
  ASSERT_TRUE(eventually([&] {
    const auto conns = ur.rtde_connections();
    return conns.size() == 1 && conns[0].size() >= 3 && conns[0].substr(conns[0].size() - 3) == std::string("\x00\x03P", 3);
  }));
}

TEST(UrScript, ServojPerSampleHoldThenStopj) {
  JointTrajectory t;
  t.t = {0, 0.008, 0.016};
  t.q = {JointVector::Zero(6), JointVector::Constant(6, 0.001), JointVector::Constant(6, 0.0025)};
  ServoSettings servo;
  servo.hold_time = 0.016;  // two more servoj at the goal
  const std::string goal = "  servoj([0.002500, 0.002500, 0.002500, 0.002500, 0.002500, 0.002500], 0, 0, 0.008000, 0.100000, 300.000000)\n";
  EXPECT_EQ(motion_program(t, "m", servo),
            "def m():\n"
            "  servoj([0.000000, 0.000000, 0.000000, 0.000000, 0.000000, 0.000000], 0, 0, 0.008000, 0.100000, 300.000000)\n"
            "  servoj([0.001000, 0.001000, 0.001000, 0.001000, 0.001000, 0.001000], 0, 0, 0.008000, 0.100000, 300.000000)\n" +
                goal + goal + goal +
                "  stopj(2.000000)\n"
                "end\n");
  EXPECT_EQ(stop_program(4), "def graspflow_stop():\n  stopj(4.000000)\nend\n");
  // With the watchdog: its thread runs first and is killed after the stopj.
  servo.watchdog_register = 24;
  servo.watchdog_cycles = 12;
  const std::string armed = motion_program(t, "m", servo);
  EXPECT_EQ(armed.rfind("def m():\n  thread graspflow_watchdog():\n    last = read_input_integer_register(24)\n", 0), 0u) << armed;
  EXPECT_NE(armed.find("      if stale > 12:\n        textmsg(\"graspflow: no heartbeat from the PC, stopping\")\n        halt\n"),
            std::string::npos);
  EXPECT_NE(armed.find("  stopj(2.000000)\n  kill graspflow_watchdog_thread\nend\n"), std::string::npos);
}

TEST(UrBackend, SendsTheCheckedProgramAndWaitsForIt) {
  FakeUrController ur(at_ready());
  auto arm = connect(ur);
  JointVector target = ready();
  target[0] += 0.2;
  const auto& l = arm->guard().limits();
  const JointTrajectory traj = time_parameterize({ready(), target}, l.max_velocity * 0.5, l.max_acceleration * 0.5, 0.008);
  arm->execute(traj);
  arm->wait_motion(10);
  const auto scripts = ur.script_connections();
  ASSERT_EQ(scripts.size(), 1u);
  EXPECT_EQ(scripts[0], motion_program(traj, "graspflow_motion_1", arm->servo()));
  // The program carries the watchdog: heartbeat in register 24, 0.1 s = 50 e-Series cycles.
  EXPECT_EQ(arm->servo().watchdog_register, 24);
  EXPECT_EQ(arm->servo().watchdog_cycles, 50);
  EXPECT_NE(scripts[0].find("read_input_integer_register(24)"), std::string::npos);
  const auto programs = ur.programs();
  ASSERT_EQ(programs.size(), 1u);
  EXPECT_EQ(programs[0].outcome, fakes::ProgramRecord::Outcome::Completed);
  EXPECT_TRUE(programs[0].unsupported.empty()) << programs[0].unsupported.front();
  EXPECT_NEAR(ur.q()[0], target[0], 1e-6);
  EXPECT_NEAR(arm->joint_state().q[0], target[0], 1e-3);
  // The connect-time checks, in the dashboard's order.
  EXPECT_EQ(ur.dashboard_commands(), (std::vector<std::string>{"is in remote control", "robotmode", "programState",
                                                                "get robot model"}));
}

TEST(UrBackend, ConnectRefusesAControllerThatIsNotReady) {
  {
    FakeUrOptions o = at_ready();
    o.remote_control = false;
    FakeUrController ur(o);
    EXPECT_NE(connect_error(ur).find("is in local control"), std::string::npos) << connect_error(ur);
  }
  {
    FakeUrOptions o = at_ready();
    o.robot_mode = fakes::RobotMode::PowerOff;
    FakeUrController ur(o);
    EXPECT_NE(connect_error(ur).find("robot mode POWER_OFF"), std::string::npos) << connect_error(ur);
  }
  {
    FakeUrOptions o = at_ready();
    o.safety_mode = fakes::SafetyMode::ProtectiveStop;
    FakeUrController ur(o);
    EXPECT_NE(connect_error(ur).find("safety mode PROTECTIVE_STOP"), std::string::npos) << connect_error(ur);
  }
  {
    FakeUrOptions o = at_ready();
    o.model = "UR10";
    FakeUrController ur(o);
    EXPECT_NE(connect_error(ur).find("is a UR10, but the arm is configured as 'ur5e'"), std::string::npos)
        << connect_error(ur);
  }
  {
    FakeUrController ur(at_ready(fakes::Series::CB3));
    EXPECT_NE(connect_error(ur).find("is a CB3 controller, but the arm is configured as 'ur5e'"), std::string::npos)
        << connect_error(ur);
    EXPECT_EQ(connect_error(ur, ur5()), "connected");  // a CB3 UR5 is what it is
  }
  {
    FakeUrOptions o = at_ready();
    o.robot_mode = fakes::RobotMode::PowerOff;
    FakeUrController ur(o);
    EXPECT_EQ(ur.script_connection_count(), 0) << "nothing was sent to a controller that was refused";
  }
}

// A program already playing at connect: an error, unless take_over (then it is stopped).
TEST(UrBackend, ARunningProgramIsAnErrorUnlessTakenOver) {
  FakeUrController ur(at_ready());
  auto send_long_program = [&] {
    TcpConnection c("127.0.0.1", ur.script_port(), 2);
    c.write_all("def other():\n  sleep(30)\nend\n", 2);
    ASSERT_TRUE(eventually([&] { return ur.runtime_state() == fakes::RuntimeState::Playing; }));
  };
  send_long_program();
  EXPECT_NE(connect_error(ur).find("is running a program"), std::string::npos) << connect_error(ur);
  UrConfig take;
  take.take_over = true;
  EXPECT_EQ(connect_error(ur, ur5e(), take), "connected");
  EXPECT_TRUE(eventually([&] { return ur.runtime_state() == fakes::RuntimeState::Stopped; }));
  const auto cmds = ur.dashboard_commands();
  EXPECT_NE(std::find(cmds.begin(), cmds.end(), "stop"), cmds.end());
}

TEST(UrBackend, OutOfWorkspaceTargetSendsNothing) {
  FakeUrController ur(at_ready());
  auto arm = connect(ur);
  JointVector behind = ready();
  behind[0] = kPi;  // the tool would swing behind the robot and below the workspace floor
  try {
    arm->move_to(behind, 0.5, 0.008);
    FAIL() << "accepted";
  } catch (const GuardError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the workspace"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ur.script_connection_count(), 0);
  EXPECT_FALSE(arm->faulted());
}

TEST(UrBackend, ConnectionDropMidProgramStopsReportsAndNeverResends) {
  FakeUrOptions o = at_ready();
  o.drop_script_after_bytes = 100;
  FakeUrController ur(o);
  auto arm = connect(ur);
  JointVector target = ready();
  target[1] += 0.3;
  const auto& l = arm->guard().limits();
  const JointTrajectory traj = time_parameterize({ready(), target}, l.max_velocity * 0.5, l.max_acceleration * 0.5, 0.008);
  const std::string program = motion_program(traj, "graspflow_motion_1", arm->servo());
  std::string error;
  try {
    arm->execute(traj);
    arm->wait_motion(10);
  } catch (const BackendError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("graspflow_motion_1"), std::string::npos) << error;
  EXPECT_NE(error.find("nothing is resent"), std::string::npos) << error;
  EXPECT_TRUE(arm->faulted());
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(ur.q()[j], kReady[j], 1e-9);  // the half program never ran
  // Further commands are refused, not retried.
  EXPECT_THROW(arm->execute(traj), BackendError);
  ASSERT_TRUE(eventually([&] {
    const auto s = ur.script_connections();
    return s.size() >= 2 && s.back() == stop_program(2.0);
  }));
  const auto scripts = ur.script_connections();
  EXPECT_EQ(scripts[0], program.substr(0, 100));  // the first 100 bytes arrived, then the reset
  for (std::size_t i = 1; i < scripts.size(); ++i) EXPECT_EQ(scripts[i], stop_program(2.0)) << i;
  const auto dash = ur.dashboard_commands();
  ASSERT_FALSE(dash.empty());
  EXPECT_EQ(dash.back(), "stop");
}

TEST(UrBackend, StateStreamLostDuringTheProgramStopsTheArm) {
  FakeUrOptions o = at_ready();
  o.drop_rtde_while_playing = true;
  FakeUrController ur(o);
  auto arm = connect(ur);
  JointVector target = ready();
  target[0] += 0.3;
  arm->move_to(target, 0.5, 0.008);
  try {
    arm->wait_motion(10);
    FAIL() << "no error";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("state stream"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(eventually([&] {
    const auto s = ur.script_connections();
    return s.size() == 2 && s[1] == stop_program(2.0);
  }));
  EXPECT_EQ(ur.dashboard_commands().back(), "stop");
}

TEST(UrBackend, ProtectiveStopIsAFault) {
  FakeUrOptions o = at_ready();
  o.safety_mode_while_playing = fakes::SafetyMode::ProtectiveStop;
  o.safety_event_after_s = 0.05;
  FakeUrController ur(o);
  auto arm = connect(ur);
  JointVector target = ready();
  target[0] += 0.3;
  arm->move_to(target, 0.5, 0.008);
  try {
    arm->wait_motion(10);
    FAIL() << "no error";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("PROTECTIVE_STOP"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(arm->faulted());
}

// The graph stopping mid-motion: the wait ends, the arm is stopped, the backend is not faulted.
TEST(UrBackend, AStopRequestDuringAMotionStopsTheArm) {
  FakeUrController ur(at_ready());
  auto arm = connect(ur);
  JointVector target = ready();
  target[0] += 0.6;
  arm->move_to(target, 0.2, 0.008);
  const auto t0 = std::chrono::steady_clock::now();
  auto after_100ms = [&] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(100); };
  EXPECT_THROW(arm->wait_motion(10, after_100ms), MotionInterrupted);
  EXPECT_FALSE(arm->faulted());
  ASSERT_TRUE(eventually([&] {
    const auto s = ur.script_connections();
    return s.size() == 2 && s[1] == stop_program(2.0);
  }));
  EXPECT_TRUE(eventually([&] { return ur.runtime_state() == fakes::RuntimeState::Stopped; }));
  EXPECT_LT(std::abs(ur.q()[0] - kReady[0]), 0.55) << "stopped well before the goal";
}

// A guarded motion (ContactStop) 10 cm straight down, a surface 5 cm under the TCP: the backend
// watches the streamed TCP force, zeroed when the motion was sent (the fake's sensor reads 40 N
// before any contact: a payload not configured), stops the arm once the push stays above 30 N for
// 20 ms (a stopj program) and reports Blocked, not a fault; the arm then takes the next motion. A
// surface the motion does not reach: Reached.
TEST(UrBackend, AGuardedMotionStopsAtContactFromTheStreamedForce) {
  const RobotModel m = ur5e();
  const Eigen::Isometry3d start = m.fk(ready());
  for (const double depth : {0.05, 0.2}) {
    FakeUrOptions o = at_ready();
    o.tcp_force_offset = {0, 0, -40, 0, 0, 0};
    o.contact_surface_z = start.translation().z() - depth;
    FakeUrController ur(o);
    auto arm = connect(ur);
    ASSERT_TRUE(arm->can_stop_at_contact());
    Eigen::Isometry3d goal = start;
    goal.translation().z() -= 0.10;
    const CartesianPath down = plan_cartesian(arm->ik(), arm->joint_state().q, goal, {});
    ASSERT_TRUE(down.complete()) << down.error;
    const auto& l = arm->guard().limits();
    arm->execute(arm->guard().fit(down.q, arm->joint_state().q, l.max_velocity * 0.2, l.max_acceleration * 0.2, 0.008),
                 ContactStop{30, 0.02});
    const MotionEnd end = arm->wait_motion(10);
    EXPECT_FALSE(arm->faulted()) << arm->fault();
    const double z = ur.tcp_pose()[2];
    if (depth > 0.1) {
      EXPECT_EQ(end, MotionEnd::Reached);
      EXPECT_NEAR(z, goal.translation().z(), 1e-3);
      EXPECT_EQ(ur.script_connections().size(), 1u);
      continue;
    }
    ASSERT_EQ(end, MotionEnd::Blocked);
    ASSERT_TRUE(eventually([&] {
      const auto sc = ur.script_connections();
      return sc.size() == 2 && sc[1] == stop_program(2.0);
    }));
    EXPECT_LT(z, o.contact_surface_z - 0.0015) << "pressed at least 30 N into the surface";
    EXPECT_GT(z, goal.translation().z() + 0.02) << "stopped well short of the goal";
    EXPECT_FALSE(arm->joint_state().moving);
    // Back up: an ordinary motion from where it stopped.
    const CartesianPath up = plan_cartesian(arm->ik(), arm->joint_state().q, start, {});
    ASSERT_TRUE(up.complete()) << up.error;
    arm->execute(arm->guard().fit(up.q, arm->joint_state().q, l.max_velocity * 0.2, l.max_acceleration * 0.2, 0.008));
    EXPECT_EQ(arm->wait_motion(10), MotionEnd::Reached);
    EXPECT_NEAR(ur.tcp_pose()[2], start.translation().z(), 1e-3);
  }
}

TEST(UrBackend, NoControllerIsAClearError) {
  UrConfig c;
  c.host = "127.0.0.1";
  c.rtde_port = 1;  // nothing listens there
  c.connect_timeout = 1;
  try {
    UrArm arm(guard(), make_ik_solver(ur5e()), c);
    FAIL() << "connected";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:1"), std::string::npos) << e.what();
  }
  c.host = "";
  EXPECT_THROW(UrArm(guard(), make_ik_solver(ur5e()), c), BackendError);
  // A watchdog that would trip between two heartbeats is refused before anything connects.
  c.host = "127.0.0.1";
  c.rtde_frequency = 10;
  try {
    UrArm arm(guard(), make_ik_solver(ur5e()), c);
    FAIL() << "accepted";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("watchdog_timeout"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- Robotiq
FakeRobotiqOptions quick_gripper() {
  FakeRobotiqOptions o;
  o.activation_s = 0.1;
  o.speed_scale = 5;  // the simulated fingers hurry; the protocol is the same
  return o;
}

TEST(Robotiq, ResetsActivatesAndMovesOverTheBareAckFraming) {
  FakeRobotiq fake(quick_gripper());
  RobotiqGripper g(gripper_limits("robotiq_2f85"), "127.0.0.1", fake.port(), 2, 5);
  const auto lines = fake.lines();
  // Reset, activate, fault check, go: the manual's activation sequence.
  auto index = [&](const std::string& line) {
    return std::find(lines.begin(), lines.end(), line) - lines.begin();
  };
  ASSERT_LT(index("SET ACT 0"), static_cast<long>(lines.size()));
  EXPECT_LT(index("SET ACT 0"), index("SET ACT 1"));
  EXPECT_LT(index("SET ACT 1"), index("GET FLT"));
  EXPECT_EQ(lines.back(), "SET GTO 1");
  EXPECT_EQ(fake.sta(), 3);
  // 0.04 m at 0.1 m/s and 50 N: POS = (1 - 0.04/0.085) * 230 = 122, SPE 157, FOR 36.
  g.move({0.04, 0.1, 50});
  g.wait(5);
  EXPECT_EQ(fake.pos(), 122);
  EXPECT_NEAR(g.status().width, 0.085 * (1 - 122.0 / 230), 1e-9);
  const auto after = fake.lines();
  EXPECT_NE(std::find(after.begin(), after.end(), "SET SPE 157"), after.end());
  EXPECT_NE(std::find(after.begin(), after.end(), "SET FOR 36"), after.end());
  EXPECT_THROW(g.move({0.3, 0.1, 50}), GuardError);  // wider than the 2F-85: nothing sent
  EXPECT_EQ(fake.lines().size(), after.size());
}

TEST(Robotiq, AnActiveGripperIsNotActivatedAgainAndActivationCanBeRefused) {
  FakeRobotiqOptions o = quick_gripper();
  o.initially_active = true;
  FakeRobotiq active(o);
  RobotiqGripper g(gripper_limits("robotiq_2f85"), "127.0.0.1", active.port(), 2, 5);
  for (const auto& l : active.lines()) EXPECT_EQ(l.rfind("SET ACT", 0), std::string::npos) << l;
  FakeRobotiq inactive(quick_gripper());
  RobotiqStartup no;
  no.activate = false;
  try {
    RobotiqGripper bare(gripper_limits("robotiq_2f85"), "127.0.0.1", inactive.port(), 2, 5, {}, no);
    FAIL() << "an inactive gripper was accepted without activation";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("not active and activation is off"), std::string::npos) << e.what();
  }
  EXPECT_EQ(inactive.act(), 0) << "nothing moved";
}

TEST(Robotiq, AFaultIsAnErrorNamingIt) {
  FakeRobotiqOptions o = quick_gripper();
  o.fault_during_motion = 0x0E;  // overcurrent
  FakeRobotiq fake(o);
  RobotiqGripper g(gripper_limits("robotiq_2f85"), "127.0.0.1", fake.port(), 2, 5);
  try {
    g.move({0.0, 0.1, 50});
    g.wait(3);
    FAIL() << "no error";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("overcurrent"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(g.faulted());
}

TEST(Robotiq, CalibrationMeasuresTheRealOpenAndClosedPositions) {
  FakeRobotiqOptions o = quick_gripper();
  o.open_pos = 3;
  o.closed_pos = 227;
  FakeRobotiq fake(o);
  RobotiqConfig rc;
  RobotiqStartup calibrate;
  calibrate.auto_calibrate = true;
  RobotiqGripper g(gripper_limits("robotiq_2f85"), "127.0.0.1", fake.port(), 2, 5, rc, calibrate);
  EXPECT_NEAR(g.status().width, 0.085, 1e-9);  // back open after calibrating: full stroke
  g.move({0.0425, 0.1, 50});
  g.wait(5);
  EXPECT_EQ(fake.pos(), 115);  // half-way between 3 and 227
  EXPECT_NEAR(g.status().width, 0.0425, 0.085 / 224);
}

TEST(Robotiq, ReportsAnObjectBetweenTheFingers) {
  FakeRobotiqOptions o = quick_gripper();
  o.object_pos = 100;
  FakeRobotiq fake(o);
  RobotiqGripper g(gripper_limits("robotiq_2f85"), "127.0.0.1", fake.port(), 2, 5);
  g.move({0.0, 0.1, 50});
  g.wait(3);
  const GripperStatus s = g.status();
  EXPECT_TRUE(s.active);
  EXPECT_EQ(s.contact, GripperContact::Inner);
  EXPECT_TRUE(s.holding());
}

TEST(Robotiq, ActivationTimeoutIsAnError) {
  FakeRobotiqOptions o = quick_gripper();
  o.activation_completes = false;
  FakeRobotiq fake(o);
  EXPECT_THROW(RobotiqGripper(gripper_limits("robotiq_2f85"), "127.0.0.1", fake.port(), 2, 0.3), BackendError);
}

}  // namespace
}  // namespace graspflow::arms
