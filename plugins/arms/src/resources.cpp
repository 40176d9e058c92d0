// The arms plugin's resource types: arms (ideal_arm, ur_arm, rt100_arm), grippers (ideal_gripper,
// robotiq_2f85, onrobot_rg6, rt100_gripper) and pick strategies (top_pick, servo_pick, station_pick). The simulated arm and gripper (sim_arm,
// sim_gripper) live in the sim plugin, next to the world they move in.
//
//   resources:
//     ur5:     {type: ur_arm, params: {model: ur5, host: 192.168.1.10}}
//     gripper: {type: robotiq_2f85, params: {host: 192.168.1.10}}
//     pick:    {type: top_pick, params: {pregrasp_height: 0.27}}
//
//     rt100:   {type: rt100_arm, params: {model: rt100, device: /dev/ttyUSB0, tcp_offset: 0.09}}
//     fingers: {type: rt100_gripper, params: {arm: rt100}}
#include "resources.hpp"

#include <cmath>

#include "arm_params.hpp"
#include "onrobot_rg6.hpp"
#include "robotiq.hpp"
#include "rt100_backend.hpp"
#include "servo_pick.hpp"
#include "station_pick.hpp"
#include "top_pick.hpp"
#include "ur_backend.hpp"

namespace graspflow::arms {

namespace {
JointVector joints(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())); }
std::uint16_t port(const Params& p, const char* name) { return static_cast<std::uint16_t>(p.get<int>(name)); }
}  // namespace

Contract IdealArmResource::describe() {
  Contract c("Kinematic arm: every trajectory is reached at once, the state is what was commanded (tests, dry runs)");
  c.provides<ArmBackend>();
  declare_arm_params(c);
  c.param<std::vector<double>>("initial", std::vector<double>{},
                               "joints it starts at (rad or m); empty: the model's 'home' pose, else all zero");
  return c;
}

std::shared_ptr<ArmBackend> IdealArmResource::create(ResourceContext& ctx) {
  const ArmSetup s = arm_setup(ctx.params());
  JointVector q0 = joints(ctx.params().get<std::vector<double>>("initial"));
  if (q0.size() == 0) {
    auto home = s.model.poses.find("home");
    q0 = home != s.model.poses.end() ? home->second : JointVector::Zero(s.model.dof());
  }
  return std::make_shared<IdealArm>(s.guard(), s.ik, q0);
}

Contract UrArmResource::describe() {
  Contract c("Universal Robots arm on its controller: URScript (30002), state over RTDE (30004), messages (30001), dashboard (29999)");
  c.provides<ArmBackend>();
  declare_arm_params(c);
  c.required_param<std::string>("host", "controller address; connected when the graph starts");
  c.param<int>("script_port", 30002, "URScript (secondary interface)").range(1, 65535);
  c.param<int>("rtde_port", 30004, "RTDE state").range(1, 65535);
  c.param<int>("dashboard_port", 29999, "dashboard server").range(1, 65535);
  c.param<int>("primary_port", 30001, "primary interface: the controller's messages (runtime exceptions, errors) in "
               "the errors (0: not connected)").range(0, 65535);
  c.param<bool>("use_dashboard", true, "check the robot mode at connect and send 'stop' when stopping");
  c.param<double>("connect_timeout", 3.0, "s per connection attempt").range(0.1, 60);
  c.param<double>("io_timeout", 2.0, "s per request").range(0.1, 60);
  c.param<double>("rtde_frequency", 125, "Hz of the state stream (CB3: 125; e-Series up to 500)").range(1, 500);
  c.param<double>("state_max_age", 0.05, "s: no motion is planned from an RTDE state older than this").range(0.005, 5);
  c.param<bool>("take_over", false, "stop a program that is running on the controller at connect (else an error)");
  c.param<bool>("check_model", true, "the controller's robot model (and CB3 / e-Series) must be the configured model");
  c.param<int>("watchdog_register", 24,
               "RTDE input_int_register the PC's heartbeat is written to; every program stops the arm by itself "
               "when it stops changing (-1: no watchdog)")
      .range(-1, 47);
  c.param<double>("watchdog_timeout", 0.1, "s without a heartbeat before the program stops the arm").range(0.02, 2);
  return c;
}

std::shared_ptr<ArmBackend> UrArmResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  const ArmSetup s = arm_setup(p);
  UrConfig u;
  u.host = p.get<std::string>("host");
  if (u.host.empty()) throw std::invalid_argument("parameter 'host' is empty: give the controller's address");
  u.script_port = port(p, "script_port");
  u.rtde_port = port(p, "rtde_port");
  u.dashboard_port = port(p, "dashboard_port");
  u.primary_port = port(p, "primary_port");
  u.use_dashboard = p.get<bool>("use_dashboard");
  u.connect_timeout = p.get<double>("connect_timeout");
  u.io_timeout = p.get<double>("io_timeout");
  u.rtde_frequency = p.get<double>("rtde_frequency");
  u.state_max_age = p.get<double>("state_max_age");
  u.take_over = p.get<bool>("take_over");
  u.check_model = p.get<bool>("check_model");
  u.watchdog_register = p.get<int>("watchdog_register");
  u.watchdog_timeout = p.get<double>("watchdog_timeout");
  auto arm = std::make_shared<UrArm>(s.guard(), s.ik, u);
  ctx.log(LogLevel::Info, "connected to the " + s.model.name + " controller at " + u.host);
  return arm;
}

// The gripper is a motor of the arm's controller, on the same serial line: the arm resource opens
// the line (one process, one owner), the gripper resource names the arm and shares its link, so
// a graph cannot open the port twice or give the two different devices.
Contract Rt100ArmResource::describe() {
  Contract c("UMI RT100 on its controller's RS-232 line (the intelligent-peripheral byte protocol); the "
             "rt100_gripper shares the line");
  c.provides<ArmBackend>();
  declare_arm_params(c);
  c.required_param<std::string>("device", "serial device of the controller (/dev/ttyUSB0); opened when the graph starts");
  c.param<int>("baud", 9600, "line speed; the controller's documents give 9600 (8N1)")
      .check<int>([](int b) { return b == 1200 || b == 2400 || b == 4800 || b == 9600 || b == 19200 || b == 38400; },
                  "one of 1200, 2400, 4800, 9600, 19200, 38400");
  c.param<double>("io_timeout", 0.2, "s for an answer to each command (the documents: within 100 ms)").range(0.02, 5);
  c.param<double>("command_gap", 0.008, "s from one command to the next (the documents: 8 ms)").range(0, 0.1);
  c.param<double>("stream_period", 0.25, "s between the setpoints a trajectory is streamed as (six targets take "
                  "about 0.2 s of line time at 9600 baud)").range(0.05, 2);
  c.param<std::vector<double>>("counts_per_unit", std::vector<double>{},
                               "encoder counts per m (zed) or rad (shoulder, elbow, yaw, pitch, roll); empty: the "
                               "documented 3749.5, 1674.3, 837.2, 558.1, 772.7, 772.7")
      .check<std::vector<double>>([](const std::vector<double>& v) { return v.empty() || v.size() == 6; }, "needs 6 values or none");
  c.param<std::vector<double>>("zero_counts", std::vector<double>{},
                               "counts at joint 0 of the motors zed, shoulder, elbow, yaw, wrist1, wrist2; empty: "
                               "[-3374.6, 0, 0, 0, 0, 0] (zed 0 at the top of the column)")
      .check<std::vector<double>>([](const std::vector<double>& v) { return v.empty() || v.size() == 6; }, "needs 6 values or none");
  c.param<int>("motor_speed", 0, "SPEED parameter written to the arm's motors at start (0: the controller's; units "
               "not documented)").range(0, 1000);
  c.param<double>("goal_tolerance", 0.01, "rad / m: a finished motion must end this close to its goal").range(0.0005, 0.2);
  c.param<bool>("power_on", true, "power the motors at start ('free off', 0x27)");
  return c;
}

std::shared_ptr<ArmBackend> Rt100ArmResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  const ArmSetup s = arm_setup(p);
  if (s.model.name != "rt100")
    throw std::invalid_argument("parameter 'model' is '" + s.model.name + "': rt100_arm drives only the rt100");
  Rt100LinkConfig lc;
  lc.device = p.get<std::string>("device");
  if (lc.device.empty()) throw std::invalid_argument("parameter 'device' is empty: give the controller's serial device");
  lc.baud = p.get<int>("baud");
  lc.io_timeout = p.get<double>("io_timeout");
  lc.command_gap = p.get<double>("command_gap");
  Rt100ArmConfig ac;
  const auto k = p.get<std::vector<double>>("counts_per_unit"), z = p.get<std::vector<double>>("zero_counts");
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!(std::abs(k[i]) > 0)) throw std::invalid_argument("parameter 'counts_per_unit': value " + std::to_string(i) + " is 0");
    ac.scale.counts_per_unit[i] = k[i];
  }
  for (std::size_t i = 0; i < z.size(); ++i) ac.scale.zero_counts[i] = z[i];
  ac.stream_period = p.get<double>("stream_period");
  ac.motor_speed = p.get<int>("motor_speed");
  ac.goal_tolerance = p.get<double>("goal_tolerance");
  ac.power_on = p.get<bool>("power_on");
  auto arm = std::make_shared<Rt100Arm>(s.guard(), s.ik, std::make_shared<Rt100Link>(lc), ac);
  ctx.log(LogLevel::Info, "connected to the RT100 controller on " + lc.device);
  return arm;
}

Contract Rt100GripperResource::describe() {
  Contract c("UMI RT100 gripper: motor 4 of the controller's IP1, on the line of the rt100_arm it names");
  c.provides<GripperBackend>();
  c.required_resource<ArmBackend>("arm", "the rt100_arm whose controller drives the gripper");
  c.param<int>("open_counts", 1200, "gripper motor counts at the widest opening (100 mm)").range(-32768, 32767);
  c.param<int>("closed_counts", 0, "counts at the closed fingers").range(-32768, 32767);
  c.param<double>("stall_time", 0.3, "s without motion short of the target while closing: an object is held").range(0.05, 5);
  return c;
}

std::shared_ptr<GripperBackend> Rt100GripperResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  auto arm = std::dynamic_pointer_cast<Rt100Arm>(ctx.shared_resource<ArmBackend>("arm"));
  if (!arm) throw std::invalid_argument("parameter 'arm' must name an rt100_arm resource (the gripper is on its line)");
  Rt100GripperConfig gc;
  gc.open_counts = p.get<int>("open_counts");
  gc.closed_counts = p.get<int>("closed_counts");
  if (gc.open_counts == gc.closed_counts) throw std::invalid_argument("open_counts must differ from closed_counts");
  gc.stall_time = p.get<double>("stall_time");
  return std::make_shared<Rt100Gripper>(gripper_limits("rt100_gripper"), arm->link(), gc);
}

Contract IdealGripperResource::describe() {
  Contract c("Kinematic gripper: reaches every commanded width; closing stops on an object of object_width");
  c.provides<GripperBackend>();
  c.param<std::string>("model", "robotiq_2f85", "gripper model whose limits it has").one_of(gripper_models());
  c.param<double>("object_width", 0.0, "m: closing stops here with an object held (0: nothing to grasp)").at_least(0);
  return c;
}

std::shared_ptr<GripperBackend> IdealGripperResource::create(ResourceContext& ctx) {
  auto g = std::make_shared<IdealGripper>(gripper_limits(ctx.params().get<std::string>("model")));
  g->close_on(ctx.params().get<double>("object_width"));
  return g;
}

Contract Robotiq2f85Resource::describe() {
  Contract c("Robotiq 2F-85 through the Robotiq URCap's socket on the UR controller (63352); activated at start");
  c.provides<GripperBackend>();
  c.required_param<std::string>("host", "UR controller address (the URCap's socket server)");
  c.param<int>("port", 63352, "URCap socket").range(1, 65535);
  c.param<double>("io_timeout", 2.0, "s per request").range(0.1, 60);
  c.param<double>("activation_timeout", 5.0, "s for the activation to finish").range(0.5, 60);
  c.param<int>("open_pos", 0, "POS at the fully open fingers (the reference drivers calibrate 3-5)").range(0, 254);
  c.param<int>("closed_pos", 230, "POS at the fully closed fingers (the reference drivers calibrate 227-230)")
      .range(1, 255);
  c.param<bool>("activate", true, "activate the gripper when it is not active; activation opens and closes the fingers");
  c.param<bool>("auto_calibrate", false, "measure open_pos and closed_pos at start by opening and closing fully");
  return c;
}

std::shared_ptr<GripperBackend> Robotiq2f85Resource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  const std::string host = p.get<std::string>("host");
  if (host.empty()) throw std::invalid_argument("parameter 'host' is empty: give the UR controller's address");
  RobotiqConfig rc;
  rc.open_pos = p.get<int>("open_pos");
  rc.closed_pos = p.get<int>("closed_pos");
  if (rc.closed_pos <= rc.open_pos) throw std::invalid_argument("closed_pos must be above open_pos");
  RobotiqStartup startup;
  startup.activate = p.get<bool>("activate");
  startup.auto_calibrate = p.get<bool>("auto_calibrate");
  return std::make_shared<RobotiqGripper>(gripper_limits("robotiq_2f85"), host, port(p, "port"), p.get<double>("io_timeout"),
                                          p.get<double>("activation_timeout"), rc, startup);
}

// The RG6 behind the OnRobot Compute Box ([RG6-Modbus]); the class is declared in onrobot_rg6.hpp.
Contract OnRobotRg6Resource::describe() {
  Contract c("OnRobot RG6 through the OnRobot Compute Box's Modbus TCP server (502, unit 65; [RG6-Modbus])");
  c.provides<GripperBackend>();
  c.required_param<std::string>("host", "Compute Box address (its Modbus TCP server)");
  c.param<int>("port", 502, "Modbus TCP port").range(1, 65535);
  c.param<int>("unit", 65, "Modbus unit id (device address): 65 for the RG on the Quick Changer ([RG6-Modbus]; the "
               "addresses on a Dual Quick Changer are not in its sources)").range(1, 247);
  c.param<double>("io_timeout", 1.0, "s per Modbus request and for the connect").range(0.05, 60);
  c.param<double>("start_timeout", 0.5, "s after a grip command for the gripper to report busy (else it ignored the "
                  "command)").range(0.05, 10);
  c.param<double>("width_tolerance", 0.002, "m: a finger width this close to the target counts as reached").range(0.0001, 0.02);
  c.param<bool>("fingertip_offset", false, "command and report the width with the gripper's fingertip offset (control 16, "
                "register 275) instead of between the aluminium fingers (control 1, register 267)");
  return c;
}

std::shared_ptr<GripperBackend> OnRobotRg6Resource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  OnRobotRg6Config cfg;
  cfg.host = p.get<std::string>("host");
  if (cfg.host.empty()) throw std::invalid_argument("parameter 'host' is empty: give the Compute Box's address");
  cfg.port = port(p, "port");
  cfg.unit = p.get<int>("unit");
  cfg.io_timeout = p.get<double>("io_timeout");
  cfg.start_timeout = p.get<double>("start_timeout");
  cfg.width_tolerance = p.get<double>("width_tolerance");
  cfg.fingertip_offset = p.get<bool>("fingertip_offset");
  auto g = std::make_shared<OnRobotRg6>(gripper_limits("onrobot_rg6"), cfg);
  ctx.log(LogLevel::Info, "connected to the OnRobot RG6 at " + cfg.host);
  return g;
}

Contract TopPickResource::describe() {
  Contract c("Top grasp ([UR5-Kinect] §3.5): ready, open, straight line to pregrasp_height above the target, "
             "descend, close, retreat, back to ready; planned completely before the first motion");
  c.provides<PickStrategy>();
  c.param<std::vector<double>>("ready", std::vector<double>{},
                               "named pose 'ready' (rad), start and end of every pick; empty: the arm model's");
  c.param<double>("pregrasp_height", 0.27, "m above the target for the pre-grasp pose ([UR5-Kinect]: z + 0.27)").range(0, 1);
  c.param<double>("open_width", 0.0744, "m opened before the approach ([UR5-Kinect] SRDF 'open': knuckle 0.1 of 0.8 rad)")
      .range(0, 1);
  c.param<double>("grasp_width", 0.0425, "m commanded to close ([UR5-Kinect] SRDF 'grasp': knuckle 0.4 rad)").range(0, 1);
  c.param<double>("gripper_speed", 0.1, "m/s").range(0.001, 1);
  c.param<double>("gripper_force", 50.0, "N").range(1, 500);
  c.param<double>("step", 0.01, "m between Cartesian waypoints ([UR5-Kinect]: 1 cm)").range(0.001, 0.1);
  c.param<double>("jump_threshold", 0.2, "rad: largest joint change between waypoints (0: off)").at_least(0);
  c.param<double>("speed", 0.25, "fraction of the arm's joint velocity limits").range(0.01, 1);
  c.param<double>("acceleration", 0.25, "fraction of the arm's joint acceleration limits").range(0.01, 1);
  c.param<std::string>("orientation", "ready", "tool orientation at the grasp: ready ([UR5-Kinect]) or target")
      .one_of({"ready", "target"});
  c.param<std::string>("approach_path", "line",
                       "ready -> pre-grasp: a straight line ([UR5-Kinect]) or one joint motion (no Cartesian corners: "
                       "faster on arms with low acceleration limits); the descent and the retreat are always straight")
      .one_of({"line", "joint"});
  c.param<double>("motion_timeout", 60.0, "s per motion beyond its planned duration").range(1, 600);
  return c;
}

std::shared_ptr<PickStrategy> TopPickResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  TopPickConfig cfg;
  cfg.ready = joints(p.get<std::vector<double>>("ready"));
  cfg.pregrasp_height = p.get<double>("pregrasp_height");
  cfg.open_width = p.get<double>("open_width");
  cfg.grasp_width = p.get<double>("grasp_width");
  cfg.gripper_speed = p.get<double>("gripper_speed");
  cfg.gripper_force = p.get<double>("gripper_force");
  cfg.path.step = p.get<double>("step");
  cfg.path.jump_threshold = p.get<double>("jump_threshold");
  cfg.speed_scale = p.get<double>("speed");
  cfg.acceleration_scale = p.get<double>("acceleration");
  cfg.keep_ready_orientation = p.get<std::string>("orientation") == "ready";
  cfg.joint_to_pregrasp = p.get<std::string>("approach_path") == "joint";
  cfg.motion_timeout = p.get<double>("motion_timeout");
  return std::make_shared<TopPick>(cfg);
}

Contract ServoPickResource::describe() {
  Contract c("Closed-loop approach ([ToF-handover] §II.D): from a start pose, each loop moves a fixed fraction of the "
             "joint-space way to the IK solution nearest the current joints for the pose `above` the newest target, "
             "palm down; when the hand is there and the object stayed put for stable_loops loops, closes and lifts");
  c.provides<PickStrategy>();
  c.param<std::vector<double>>("start", std::vector<double>{},
                               "joints (rad) of the start pose ([ToF-handover]: pointing up); empty: where the arm is");
  c.param<double>("above", 0.05, "m: the hover (and grasp) pose above the target along -approach ([ToF-handover]: 5 cm)")
      .range(0, 0.5);
  c.param<double>("approach_height", 0.1,
                  "m: first steer to this height over the hover pose, then down to it (the fingers come from above); 0: "
                  "straight to the hover pose")
      .range(0, 1);
  c.param<double>("fraction", 0.3, "of the joint-space way moved per loop").range(0.01, 1);
  c.param<std::int64_t>("stable_loops", 5, "T: loops the object must stay within stable_tolerance before the grasp")
      .range(0, 1000);
  c.param<double>("stable_tolerance", 0.01, "m: the object stays within this of where the stability count began")
      .range(1e-4, 1);
  c.param<double>("arrive_tolerance", 0.015, "m: the TCP this close to the hover pose is above the object").range(1e-4, 1);
  c.param<double>("max_gap", 0.5, "s between loops after which the stability count restarts (object lost)").range(0.001, 60);
  c.param<double>("lift", 0.15, "m lifted straight up after closing").range(0, 1);
  c.param<std::string>("closing_axis", "y", "tool axis the fingers close along: y (parallel grippers), x (BarrettHand)")
      .one_of({"x", "y"});
  c.param<std::string>("closing", "target",
                       "closing direction: target (the target pose's y axis) or fixed (closing_yaw_deg about base z)")
      .one_of({"target", "fixed"});
  c.param<double>("closing_yaw_deg", 0.0, "with closing: fixed, the direction the fingers close along").range(-180, 180);
  c.param<double>("open_width", 0.17, "m opened at the start").range(0, 1);
  c.param<double>("grasp_width", 0.0, "m commanded to close (the fingers stop on the object)").range(0, 1);
  c.param<double>("gripper_speed", 0.3, "m/s").range(0.001, 1);
  c.param<double>("gripper_force", 40.0, "N").range(1, 500);
  c.param<double>("speed", 0.5, "fraction of the arm's joint velocity limits").range(0.01, 1);
  c.param<double>("acceleration", 0.5, "fraction of the arm's joint acceleration limits").range(0.01, 1);
  c.param<double>("period", 0.008, "s between trajectory samples (wam_arm streams at 125 Hz)").range(0.001, 0.1);
  c.param<double>("motion_timeout", 30.0, "s per motion beyond its planned duration").range(1, 600);
  return c;
}

std::shared_ptr<PickStrategy> ServoPickResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  ServoPickConfig cfg;
  cfg.start = joints(p.get<std::vector<double>>("start"));
  cfg.above = p.get<double>("above");
  cfg.approach_height = p.get<double>("approach_height");
  cfg.fraction = p.get<double>("fraction");
  cfg.stable_loops = p.get<int>("stable_loops");
  cfg.stable_tolerance = p.get<double>("stable_tolerance");
  cfg.arrive_tolerance = p.get<double>("arrive_tolerance");
  cfg.max_gap = p.get<double>("max_gap");
  cfg.lift = p.get<double>("lift");
  cfg.closing_axis = p.get<std::string>("closing_axis")[0];
  if (p.get<std::string>("closing") == "fixed") cfg.closing_yaw = p.get<double>("closing_yaw_deg") * M_PI / 180;
  cfg.open_width = p.get<double>("open_width");
  cfg.grasp_width = p.get<double>("grasp_width");
  cfg.gripper_speed = p.get<double>("gripper_speed");
  cfg.gripper_force = p.get<double>("gripper_force");
  cfg.speed_scale = p.get<double>("speed");
  cfg.acceleration_scale = p.get<double>("acceleration");
  cfg.period = p.get<double>("period");
  cfg.motion_timeout = p.get<double>("motion_timeout");
  return std::make_shared<ServoPick>(cfg);
}

Contract StationPickResource::describe() {
  Contract c("The bin-picking cycle ([UR10e-binpick] §2.4, §6): bin shot -> pick -> release on an intermediate station -> "
             "station shot -> pick again, turned 180 deg when the head lies on the wrong side -> place in the next slot of a "
             "pattern, vertical, head down -> bin shot. Or one_shot (bin -> pattern); two_shot adds a second bin shot");
  c.provides<PickStrategy>();
  auto none_or_4 = [](const std::vector<double>& v) { return v.empty() || v.size() == 4; };
  c.param<std::string>("mode", "station",
                       "station: bin -> station -> pattern ([UR10e-binpick] §6); one_shot: bin -> pattern (§2.4's first "
                       "approach: fastest, the head judged from the bin shot)")
      .one_of({"station", "one_shot"});
  c.param<bool>("two_shot", false, "before the bin pick, a second shot two_shot_offset_m along base y (a depth estimate "
                "needs two images, [UR10e-binpick] §6); the pick then takes the target of both shots");
  c.param<double>("two_shot_offset_m", 0.06, "m along the base y axis to the second shot ([UR10e-binpick]: 6 cm)")
      .range(-0.5, 0.5)
      .check<double>([](double v) { return std::abs(v) >= 0.001; }, "must be at least 1 mm");
  c.param<std::vector<double>>("bin_shot", std::vector<double>{},
                               "joints (rad) of the shot pose over the bin; empty: bin_shot_tcp, else the arm model's 'shot' "
                               "pose (UR10e: the flange 0.85 m above the bin floor of the binpick_ur10e cell)");
  c.param<std::vector<double>>("bin_shot_tcp", std::vector<double>{},
                               "[x, y, z, yaw_deg]: the bin shot as a TCP pose (base frame, tool z down, tool x at yaw about "
                               "base z), used when bin_shot is empty")
      .check<std::vector<double>>(none_or_4, "needs 4 values [x, y, z, yaw_deg] or none");
  c.param<std::vector<double>>("station_shot", std::vector<double>{},
                               "joints (rad) of the shot pose over the station; empty: station_shot_tcp");
  c.param<std::vector<double>>("station_shot_tcp", std::vector<double>{0.6, 0.12, 0.635, 0},
                               "[x, y, z, yaw_deg]: the station shot as a TCP pose, used when station_shot is empty "
                               "(default: over the station at the bin shot's height and yaw)")
      .check<std::vector<double>>(none_or_4, "needs 4 values [x, y, z, yaw_deg] or none");
  c.param<std::vector<double>>("station_place", std::vector<double>{0.6, 0.12, 0.01},
                               "m, base frame: the point on the station's surface where a part is released")
      .size(3);
  c.param<double>("station_release_height", 0.015, "m of the TCP above station_place at the release").range(0, 0.5);
  c.param<std::vector<double>>("pattern_origin", std::vector<double>{0.305, 0.37, 0.02},
                               "m, base frame: slot 0 on the pattern's surface; slot k is row k / cols (along base y), "
                               "column k % cols (along base x)")
      .size(3);
  c.param<double>("pitch_x", 0.03, "m between the pattern's columns, along base x").range(0.001, 1);
  c.param<double>("pitch_y", 0.03, "m between the pattern's rows, along base y").range(0.001, 1);
  c.param<int>("rows", 3, "rows of the pattern").range(1, 100);
  c.param<int>("cols", 4, "columns of the pattern").range(1, 100);
  c.param<int>("first_slot", 0, "slots before this one are taken (a pattern filled in part)").at_least(0);
  c.param<double>("place_height", 0.036,
                  "m of the TCP above the slot at the release: the part hangs below the fingers, so about the distance "
                  "from the picking point to the head's end (a 68 mm screw held at its middle: 34 mm, + 2 mm)")
      .range(0, 0.5);
  c.param<double>("place_approach_height", 0.15,
                  "m above the release pose; lowered onto the slot vertically (the held part's lower end must pass "
                  "over the parts standing in the pattern: with 0.08 a held screw knocked one over)")
      .range(0.005, 0.5);
  c.param<double>("place_yaw_deg", 180.0,
                  "direction (deg about base z) the tool z points at the slots, tilted 90 deg about its closing axis so the "
                  "part hangs vertical; the part's end on the opposite side (-(cos, sin)) goes down")
      .range(-360, 360);
  c.param<double>("approach_height", 0.12, "m above the picks (along -approach) and above the station's release pose")
      .range(0.005, 0.5);
  c.param<double>("grasp_depth_offset", 0.0, "m the grasp lies beyond the target point along the approach (deeper: positive)")
      .range(-0.1, 0.1);
  c.param<double>("place_grasp_offset", 0.0,
                  "m from the picking point towards the part's tail where a part going to the pattern is held: the "
                  "head then hangs below the tilted gripper's body (raise place_height by as much)")
      .range(-0.2, 0.2);
  c.param<double>("open_width", 0.04, "m opened before each pick and at each release (wider for a wider target)").range(0, 1);
  c.param<double>("grasp_width", 0.0, "m commanded to close (the fingers stop on the part)").range(0, 1);
  c.param<double>("held_width_tolerance", 0.0,
                  "m: closed wider than the target's width by more than this, the gripper holds something else (two "
                  "parts side by side): they are dropped back into the bin from bin_drop_height; 0: not checked")
      .range(0, 0.2);
  c.param<std::vector<std::string>>("flat_labels", std::vector<std::string>{},
                                    "labels laid down flat in a tray lane from the station instead of stood in the "
                                    "pattern (the target's object_id without its _N)");
  c.param<std::vector<double>>("tray_origin", std::vector<double>{0.55, 0.35, 0.02},
                               "lane 0's centre on the tray's surface, m in the arm's base frame")
      .size(3);
  c.param<double>("tray_pitch", 0.05, "m between the tray's lanes, along base y").range(0.001, 1);
  c.param<int>("tray_lanes", 3, "lanes of the tray").range(1, 100);
  c.param<double>("tray_head_yaw_deg", 0.0, "direction (deg about base z) a part's head points in its lane").range(-360, 360);
  c.param<double>("station_timeout", 0.0,
                  "s at the station shot pose without a target before the part there is given up: taken where it was "
                  "released and dropped back into the bin; 0: wait for ever")
      .range(0, 3600);
  c.param<double>("bin_drop_height", 0.15, "m (base z) under the bin shot's TCP where a given-up part (or two taken together) is dropped")
      .range(-2, 2);
  c.param<double>("gripper_speed", 0.1, "m/s (the RG6 has no speed register: checked, not sent)").range(0.001, 1);
  c.param<double>("gripper_force", 40.0, "N").range(1, 500);
  c.param<double>("contact_force", 0.0,
                  "N at the fingers that stops a descent onto a part (a guarded move: the arm backs off and the "
                  "spot is refused for blocked_picks picks); 0: ordinary descents, a stall faults the arm")
      .range(0, 500);
  c.param<double>("contact_time", 0.02, "s the contact force stays above contact_force before the descent stops (a finger "
                  "brushing past a part is a spike)")
      .range(0, 5);
  c.param<double>("blocked_radius", 0.02, "m (base x-y) around a stopped descent's target within which targets are refused")
      .range(0, 1);
  c.param<int>("blocked_picks", 3, "picks for which the spot of a stopped descent is refused").range(0, 1000);
  c.param<double>("blocked_time", 30.0,
                  "s (the arm's clock) after which the spot of a stopped descent is tried again even without picks "
                  "(when every part left is refused, no pick comes)")
      .range(0, 3600);
  c.param<double>("step", 0.01, "m between Cartesian waypoints").range(0.001, 0.1);
  c.param<double>("jump_threshold", 0.2, "rad: largest joint change between waypoints (0: off)").at_least(0);
  c.param<double>("speed", 0.25, "fraction of the arm's joint velocity limits").range(0.01, 1);
  c.param<double>("acceleration", 0.25, "fraction of the arm's joint acceleration limits").range(0.01, 1);
  c.param<double>("period", 0.008, "s between trajectory samples (UR servo rate, 125 Hz)").range(0.001, 0.1);
  c.param<double>("motion_timeout", 60.0, "s per motion beyond its planned duration").range(1, 600);
  return c;
}

std::shared_ptr<PickStrategy> StationPickResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  auto vec3 = [&p](const char* name) {
    const auto v = p.get<std::vector<double>>(name);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  StationPickConfig cfg;
  cfg.mode = p.get<std::string>("mode") == "one_shot" ? StationPickConfig::Mode::OneShot : StationPickConfig::Mode::Station;
  cfg.two_shot = p.get<bool>("two_shot");
  cfg.two_shot_offset = p.get<double>("two_shot_offset_m");
  cfg.bin_shot = joints(p.get<std::vector<double>>("bin_shot"));
  cfg.bin_shot_tcp = p.get<std::vector<double>>("bin_shot_tcp");
  cfg.station_shot = joints(p.get<std::vector<double>>("station_shot"));
  cfg.station_shot_tcp = p.get<std::vector<double>>("station_shot_tcp");
  cfg.station_place = vec3("station_place");
  cfg.station_release_height = p.get<double>("station_release_height");
  cfg.pattern_origin = vec3("pattern_origin");
  cfg.pitch_x = p.get<double>("pitch_x");
  cfg.pitch_y = p.get<double>("pitch_y");
  cfg.rows = p.get<int>("rows");
  cfg.cols = p.get<int>("cols");
  cfg.first_slot = p.get<int>("first_slot");
  cfg.place_height = p.get<double>("place_height");
  cfg.place_approach_height = p.get<double>("place_approach_height");
  cfg.place_yaw = p.get<double>("place_yaw_deg") * M_PI / 180;
  cfg.approach_height = p.get<double>("approach_height");
  cfg.grasp_depth_offset = p.get<double>("grasp_depth_offset");
  cfg.place_grasp_offset = p.get<double>("place_grasp_offset");
  cfg.open_width = p.get<double>("open_width");
  cfg.grasp_width = p.get<double>("grasp_width");
  cfg.held_width_tolerance = p.get<double>("held_width_tolerance");
  cfg.station_timeout = p.get<double>("station_timeout");
  cfg.flat_labels = p.get<std::vector<std::string>>("flat_labels");
  cfg.tray_origin = vec3("tray_origin");
  cfg.tray_pitch = p.get<double>("tray_pitch");
  cfg.tray_lanes = p.get<int>("tray_lanes");
  cfg.tray_head_yaw = p.get<double>("tray_head_yaw_deg") * M_PI / 180;
  cfg.bin_drop_height = p.get<double>("bin_drop_height");
  cfg.gripper_speed = p.get<double>("gripper_speed");
  cfg.gripper_force = p.get<double>("gripper_force");
  cfg.contact_force = p.get<double>("contact_force");
  cfg.contact_time = p.get<double>("contact_time");
  cfg.blocked_radius = p.get<double>("blocked_radius");
  cfg.blocked_picks = p.get<int>("blocked_picks");
  cfg.blocked_time = p.get<double>("blocked_time");
  cfg.path.step = p.get<double>("step");
  cfg.path.jump_threshold = p.get<double>("jump_threshold");
  cfg.speed_scale = p.get<double>("speed");
  cfg.acceleration_scale = p.get<double>("acceleration");
  cfg.period = p.get<double>("period");
  cfg.motion_timeout = p.get<double>("motion_timeout");
  return std::make_shared<StationPick>(cfg);
}

}  // namespace graspflow::arms
