// ur5_robotiq_sink: the arm of the ur5_kinect setup (seed 001). Takes grasp targets, runs the
// thesis' pick sequence (PickSequence) on the chosen backend and reports the arm's state.
//
//   arm: {type: ur5_robotiq_sink, params: {backend: sim, scene: ../plugins/sim/scenes/ur5_kinect.xml}}
//   edges: [{from: locate.targets, to: arm.target, queue: 1, policy: latest}]
//
// Real robot: --set arm.backend=ur --set arm.host=192.168.1.10
#include <chrono>
#include <memory>
#include <sstream>

#include "graspflow/plugin.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "pick_sequence.hpp"
#include "sim_backend.hpp"
#include "ur_backend.hpp"

namespace gf = graspflow;
namespace arms = graspflow::arms;
namespace sim = graspflow::sim;

namespace {

// Thesis SRDF (seed 001, Figure 46): joint order shoulder_pan, shoulder_lift, elbow, wrist_1..3.
const std::vector<double> kHome = {0, -1.588, -0.0345, 0, 0, 0};
const std::vector<double> kReady = {0, -1.571, 0.785, -0.785, -1.571, 0};
// SRDF gripper states are robotiq_85_left_knuckle_joint angles: "open" 0.1 rad, "grasp" 0.4 rad,
// of the joint's 0 (85 mm open) .. 0.8 rad (closed) range; linear in between is close enough.
constexpr double kStroke = 0.085;
const double kOpenWidth = kStroke * (1 - 0.1 / 0.8);   // 0.0744 m
const double kGraspWidth = kStroke * (1 - 0.4 / 0.8);  // 0.0425 m

arms::JointVector joints(const std::vector<double>& v, const char* what) {
  if (v.size() != 6) throw std::runtime_error(std::string("parameter '") + what + "' needs 6 joint values");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), 6);
}
Eigen::Vector3d vec3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw std::runtime_error(std::string("parameter '") + what + "' needs 3 values (x, y, z)");
  return {v[0], v[1], v[2]};
}
std::uint16_t port(const gf::Params& p, const char* name) { return static_cast<std::uint16_t>(p.get<int>(name)); }

class Ur5RobotiqSink : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("UR5 + Robotiq 2F-85: ready, open, straight line to z + pregrasp_height, descend, close, "
                   "retreat, back to ready (seed 001)");
    c.input<gf::GraspTargets>("target", "grasp targets in the robot base frame, best first");
    c.output<gf::ArmState>("state", "the arm after each target (joints, TCP, gripper, holding)");
    c.param<std::string>("backend", "sim", "sim (MuJoCo world of `scene`), ideal (kinematic) or ur (real controller)")
        .one_of({"ideal", "sim", "ur"});
    c.param<std::string>("scene", "",
                         "backend sim: the cell's MJCF (relative to the graph file), the same file as the cell's sim "
                         "sensors, whose world the arm joins");
    c.param<std::string>("host", "", "UR controller address (backend ur); nothing is contacted without it");
    c.param<int>("script_port", 30002, "URScript (secondary interface)").range(1, 65535);
    c.param<int>("rtde_port", 30004, "RTDE state").range(1, 65535);
    c.param<int>("dashboard_port", 29999, "dashboard server").range(1, 65535);
    c.param<int>("gripper_port", 63352, "Robotiq URCap socket").range(1, 65535);
    c.param<bool>("use_dashboard", true, "check the robot mode at connect and send 'stop' when stopping");
    c.param<std::string>("base_frame", "base_link", "frame the targets must be in (empty frame_id: assumed)");
    c.param<std::vector<double>>("home", kHome, "named pose 'home' (rad), the ideal arm's start");
    c.param<std::vector<double>>("ready", kReady, "named pose 'ready' (rad), start and end of every pick");
    c.param<std::vector<double>>("initial", kHome, "joints the ideal backend starts at (rad); the sim arm starts where the scene puts it");
    c.param<double>("pregrasp_height", 0.27, "m above the target for the pre-grasp pose (thesis: z + 0.27)").range(0, 1);
    c.param<double>("tcp_offset", 0.15, "m from the flange to the grasp point between the fingertips").range(0, 0.5);
    c.param<double>("open_width", kOpenWidth, "m, SRDF 'open' (knuckle 0.1 rad)").range(0, kStroke);
    c.param<double>("grasp_width", kGraspWidth, "m commanded to close, SRDF 'grasp' (knuckle 0.4 rad)").range(0, kStroke);
    c.param<double>("gripper_speed", 0.1, "m/s").range(0.02, 0.15);
    c.param<double>("gripper_force", 50.0, "N").range(20, 235);
    c.param<double>("step", 0.01, "m between Cartesian waypoints (thesis: 1 cm)").range(0.001, 0.1);
    c.param<double>("jump_threshold", 0.2, "rad: largest joint change between waypoints (0: off)").at_least(0);
    c.param<double>("speed", 0.25, "fraction of the joint velocity limits").range(0.01, 1);
    c.param<double>("acceleration", 0.25, "fraction of the joint acceleration limits").range(0.01, 1);
    c.param<double>("max_age", 2.0, "s: targets older than this are ignored (0: never)").at_least(0);
    c.param<std::string>("clock", "stream", "age against the stream (timestamps + motion time) or the system clock")
        .one_of({"stream", "system"});
    c.param<std::vector<double>>("workspace_min", std::vector<double>{-0.3, -0.7, 0.2}, "m, TCP and flange box, base frame");
    c.param<std::vector<double>>("workspace_max", std::vector<double>{0.9, 0.7, 1.2}, "m");
    c.param<std::string>("orientation", "ready", "tool orientation at the grasp: ready (thesis) or target")
        .one_of({"ready", "target"});
    c.param<int>("max_grasps", 1, "picks per run (0: no limit); later targets are ignored").at_least(0);
    c.param<double>("motion_timeout", 60.0, "s per motion beyond its planned duration").range(1, 600);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const gf::Params& p = ctx.params();
    arms::RobotModel model = arms::ur5();
    model.tool = Eigen::Isometry3d::Identity();
    model.tool.translation().z() = p.get<double>("tcp_offset");
    arms::SafetyLimits limits = arms::SafetyLimits::of(model);
    limits.workspace.min = vec3(p.get<std::vector<double>>("workspace_min"), "workspace_min");
    limits.workspace.max = vec3(p.get<std::vector<double>>("workspace_max"), "workspace_max");
    if ((limits.workspace.min.array() >= limits.workspace.max.array()).any())
      throw std::runtime_error("workspace_min must be below workspace_max on every axis");
    arms::MotionGuard guard(model, limits);
    ik_ = std::make_unique<arms::UrIkSolver>(model);

    const std::string backend = p.get<std::string>("backend");
    if (backend == "ideal") {
      backend_ = std::make_unique<arms::IdealBackend>(guard, joints(p.get<std::vector<double>>("initial"), "initial"));
    } else if (backend == "sim") {
      const std::string scene = p.get<std::string>("scene");
      if (scene.empty())
        throw std::runtime_error("backend 'sim' needs the cell's scene: give parameter 'scene' (the MJCF file of the "
                                 "cell's sim sensors, e.g. ../plugins/sim/scenes/ur5_kinect.xml), or use backend: ideal");
      // Sources start first (topological order), so the world the sensors made already exists.
      auto world = sim::World::join(sim::World::scope_of(ctx.graph_name(), ctx.run_id()), ctx.resolve_path(scene));
      backend_ = std::make_unique<arms::SimArmBackend>(guard, std::move(world), arms::sim_arm_config("ur5"));
    } else {
      arms::UrConfig u;
      u.host = p.get<std::string>("host");
      if (u.host.empty())
        throw std::runtime_error("backend 'ur' needs the controller's address: --set " + ctx.node_name() + ".host=ADDRESS");
      u.script_port = port(p, "script_port");
      u.rtde_port = port(p, "rtde_port");
      u.dashboard_port = port(p, "dashboard_port");
      u.gripper_port = port(p, "gripper_port");
      u.use_dashboard = p.get<bool>("use_dashboard");
      backend_ = std::make_unique<arms::UrRobotiqBackend>(guard, u);
    }

    arms::PickConfig pc;
    pc.ready = joints(p.get<std::vector<double>>("ready"), "ready");
    joints(p.get<std::vector<double>>("home"), "home");
    pc.pregrasp_height = p.get<double>("pregrasp_height");
    pc.open_width = p.get<double>("open_width");
    pc.grasp_width = p.get<double>("grasp_width");
    pc.gripper_speed = p.get<double>("gripper_speed");
    pc.gripper_force = p.get<double>("gripper_force");
    pc.speed_scale = p.get<double>("speed");
    pc.acceleration_scale = p.get<double>("acceleration");
    pc.motion_timeout = p.get<double>("motion_timeout");
    pc.keep_ready_orientation = p.get<std::string>("orientation") == "ready";
    pc.path.step = p.get<double>("step");
    pc.path.jump_threshold = p.get<double>("jump_threshold");
    sequence_ = std::make_unique<arms::PickSequence>(*backend_, *ik_, pc);
    ctx.log(gf::LogLevel::Info, "arm backend '" + backend_->name() + "' ready");
  }

  void process(gf::NodeContext& ctx) override {
    const gf::Params& p = ctx.params();
    const gf::Timestamp ts = ctx.timestamp();
    const bool system_clock = p.get<std::string>("clock") == "system";
    const gf::Timestamp now = system_clock ? system_now() : std::max(stream_now_, ts);
    stream_now_ = std::max(stream_now_, ts);
    const auto& targets = ctx.in<gf::GraspTargets>("target");
    const std::string base = p.get<std::string>("base_frame");
    const int max_grasps = p.get<int>("max_grasps");

    if (arms::is_stale(ts, now, p.get<double>("max_age"))) {
      ctx.record("arm_stale", 1);
      ctx.log(gf::LogLevel::Warn, "target at t=" + std::to_string(ts) + " ns is " +
                                      std::to_string((now - ts) / 1e9) + " s old (max_age " +
                                      std::to_string(p.get<double>("max_age")) + " s): ignored");
    } else if (max_grasps > 0 && grasps_ >= max_grasps) {
      // Once at Info: a source keeps sending targets after the pick, one line per frame is noise.
      ctx.log(said_done_ ? gf::LogLevel::Debug : gf::LogLevel::Info,
              "already picked " + std::to_string(grasps_) + " time(s): targets ignored");
      said_done_ = true;
    } else if (targets.targets.empty()) {
      ctx.log(gf::LogLevel::Debug, "no targets");
    } else if (!targets.frame_id.empty() && !base.empty() && targets.frame_id != base) {
      reject(ctx, "targets are in frame '" + targets.frame_id + "', this arm takes '" + base + "'; nothing was sent");
    } else {
      const gf::GraspTarget& t = targets.targets.front();
      const arms::PickOutcome o = sequence_->run(t.pose, t.approach, t.width);
      if (!o.done) {
        reject(ctx, "target '" + t.object_id + "': " + o.message);
      } else {
        ++grasps_;
        stream_now_ += static_cast<gf::Timestamp>(o.motion_time * 1e9);
        ctx.record("grasp_attempts", 1);
        ctx.record("grasp_holding", o.holding ? 1 : 0);
        ctx.record("arm_motion_s", o.motion_time);
        ctx.log(gf::LogLevel::Info, "target '" + t.object_id + "': " + o.message);
      }
    }
    emit_state(ctx);
  }

  void stop(gf::NodeContext& ctx) override {
    if (backend_) backend_->stop();
  }

 private:
  static gf::Timestamp system_now() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  void reject(gf::NodeContext& ctx, const std::string& why) {
    ctx.record("arm_rejected", 1);
    ctx.log(gf::LogLevel::Warn, why);
  }
  void emit_state(gf::NodeContext& ctx) {
    const arms::JointState js = backend_->joint_state();
    const arms::GripperStatus g = backend_->gripper_status();
    gf::ArmState s;
    s.q.assign(js.q.data(), js.q.data() + js.q.size());
    s.qd.assign(js.qd.data(), js.qd.data() + js.qd.size());
    s.tcp = backend_->model().fk(js.q);
    s.gripper_width = g.width;
    s.moving = js.moving;
    s.holding = g.object_detected() || !g.touching.empty();
    s.frame_id = ctx.params().get<std::string>("base_frame");
    ctx.emit("state", s);
  }

  std::unique_ptr<arms::UrIkSolver> ik_;
  std::unique_ptr<arms::ArmBackend> backend_;
  std::unique_ptr<arms::PickSequence> sequence_;
  gf::Timestamp stream_now_ = 0;
  int grasps_ = 0;
  bool said_done_ = false;
};

}  // namespace

GRASPFLOW_PLUGIN("arms", "0.1.0", GRASPFLOW_NODE(Ur5RobotiqSink, "ur5_robotiq_sink"))
