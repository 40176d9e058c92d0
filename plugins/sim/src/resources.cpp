// The sim plugin's resource types: the simulated cell (sim_world) and the arm and gripper that
// move in it (sim_arm, sim_gripper). Every sim node and sim arm of a graph names the same world,
// so they share one physics and one clock.
//
//   resources:
//     world:   {type: sim_world, params: {scene: ../plugins/sim/scenes/ur5_kinect.xml}}
//     ur5:     {type: sim_arm, params: {world: world, model: ur5}}
//     gripper: {type: sim_gripper, params: {world: world, model: robotiq_2f85}}
#include "resources.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "arm_params.hpp"

namespace graspflow::sim {

Contract SimWorldResource::describe() {
  Contract c("A simulated cell: the MuJoCo scene with its physics, shared by the sim sensors and arms that name it");
  c.provides<World>();
  c.required_param<std::string>("scene", "MJCF scene file (relative to the graph file)").file();
  c.param<std::int64_t>("seed", 0, "seed of the randomisation below (same seed, same world)").at_least(0);
  c.param<double>("pose_jitter", 0.0, "randomisation: +- metres added to free objects' x and y").at_least(0);
  c.param<double>("yaw_jitter", 0.0, "randomisation: +- degrees of free objects' rotation about z").range(0, 180);
  c.param<bool>("keep_apart", false,
                "the pose jitter redraws an object that would go into one drawn before it or into the scenery (up to "
                "50 draws; changes the draws of the seeds that overlap)");
  c.param<double>("light_jitter", 0.0, "randomisation: lights' diffuse intensity scaled by 1 +- this").range(0, 1);
  c.param<double>("texture_jitter", 0.0, "randomisation: objects' material colours and texture scale multiplied by 1 +- this")
      .range(0, 1);
  c.param<double>("path_jitter", 0.0,
                  "randomisation: +- metres (per axis) by which each scripted mocap path (the handover's hand) and "
                  "the objects welded to it are moved")
      .range(0, 1);
  c.param<double>("path_start", 0.0, "s into the scripted mocap paths at which the world starts (the handover's hand "
                                      "holds the box still from 20 s)")
      .range(0, 1e6);
  c.param<std::vector<std::string>>("place", std::vector<std::string>{},
                                    "objects put at known places before the randomisation: 'ID X Y [YAW_DEG]' each, world "
                                    "metres (the height as in the scene)");
  c.param<std::vector<std::string>>("joints", std::vector<std::string>{},
                                    "initial joint positions that replace the scene's: 'JOINT VALUE' each (MJCF joint "
                                    "name, rad or m), where an arm stands when the world starts");
  return c;
}

std::shared_ptr<World> SimWorldResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  WorldOptions options;
  options.seed = std::uint64_t(p.get<std::int64_t>("seed"));
  options.pose_jitter_m = p.get<double>("pose_jitter");
  options.yaw_jitter_deg = p.get<double>("yaw_jitter");
  options.keep_apart = p.get<bool>("keep_apart");
  options.light_jitter = p.get<double>("light_jitter");
  options.texture_jitter = p.get<double>("texture_jitter");
  options.path_jitter_m = p.get<double>("path_jitter");
  options.path_start_s = p.get<double>("path_start");
  for (const std::string& entry : p.get<std::vector<std::string>>("place")) {
    std::istringstream in(entry);
    WorldOptions::Placement pl;
    pl.yaw_deg = std::numeric_limits<double>::quiet_NaN();
    bool ok = bool(in >> pl.id >> pl.x >> pl.y) && std::isfinite(pl.x) && std::isfinite(pl.y);
    double yaw = 0;
    std::string rest;
    if (ok && in >> yaw) pl.yaw_deg = yaw;
    else if (ok && !in.eof()) ok = false;  // a fourth word that is no number
    in.clear();
    if (!ok || (in >> rest) || !std::isfinite(pl.yaw_deg == pl.yaw_deg ? pl.yaw_deg : 0.0))
      throw std::invalid_argument("parameter 'place': '" + entry + "' is not 'ID X Y [YAW_DEG]'");
    options.place.push_back(pl);
  }
  for (const std::string& entry : p.get<std::vector<std::string>>("joints")) {
    std::istringstream in(entry);
    std::pair<std::string, double> joint;
    std::string rest;
    if (!(in >> joint.first >> joint.second) || !std::isfinite(joint.second) || (in >> rest))
      throw std::invalid_argument("parameter 'joints': '" + entry + "' is not 'JOINT VALUE'");
    options.joints.push_back(joint);
  }
  if (!options.randomised()) options.seed = 0;
  return std::make_shared<World>(p.get<std::string>("scene"), options);
}

Contract SimArmResource::describe() {
  Contract c("A simulated arm in a sim_world: position servos on the scene's arm joints, stepping the shared physics");
  c.provides<arms::ArmBackend>();
  c.resource<World>("world", "world", "the sim_world the arm is in");
  arms::declare_arm_params(c);
  return c;
}

std::shared_ptr<arms::ArmBackend> SimArmResource::create(ResourceContext& ctx) {
  const arms::ArmSetup s = arms::arm_setup(ctx.params());
  auto world = ctx.shared_resource<World>("world");
  SimArmConfig cfg = sim_arm_config(s.model.name);
  // The TCP the guard and the IK use should be the scene's: a mismatch makes every grasp miss.
  const int site = mj_name2id(world->model(), mjOBJ_SITE, cfg.tcp_site.c_str());
  if (site >= 0) {
    const double mjcf = world->model()->site_pos[3 * site + 2];
    if (std::abs(mjcf - s.model.tool.translation().z()) > 1e-3)
      ctx.log(LogLevel::Warn, "tcp_offset " + std::to_string(s.model.tool.translation().z()) + " m differs from the scene's '" +
                                  cfg.tcp_site + "' site at " + std::to_string(mjcf) + " m from the flange");
  }
  return std::make_shared<SimArm>(s.guard(), s.ik, std::move(world), cfg);
}

Contract SimFramesResource::describe() {
  Contract c("The simulated robot's changing frames: named scene bodies (a flange) in the world frame at each packet's "
             "timestamp, for a graph's frames ('- {tf: NAME}'), as ros_tf is for a real robot");
  c.provides<TransformSource>();
  c.resource<World>("world", "world", "the sim_world the bodies are in");
  c.param<std::vector<std::string>>("bodies", std::vector<std::string>{"tool0"}, "MJCF bodies given as frames (their names)");
  c.param<std::string>("world_frame", "world", "name of the scene's world frame, the parent of every body given");
  return c;
}

std::shared_ptr<TransformSource> SimFramesResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  return std::make_shared<SimFrames>(ctx.shared_resource<World>("world"), p.get<std::vector<std::string>>("bodies"),
                                     p.get<std::string>("world_frame"));
}

Contract SimGripperResource::describe() {
  Contract c("A simulated gripper in a sim_world: finger servos closing at the commanded speed and force");
  c.provides<arms::GripperBackend>();
  c.resource<World>("world", "world", "the sim_world the gripper is in");
  c.required_param<std::string>("model", "gripper model of the scene's arm").one_of(arms::gripper_models());
  c.param<bool>("release_welds", true,
                "a closing gripper that touches an object frees it from what holds it (the hand of the handover cell)");
  return c;
}

std::shared_ptr<arms::GripperBackend> SimGripperResource::create(ResourceContext& ctx) {
  const std::string model = ctx.params().get<std::string>("model");
  SimGripperConfig cfg = sim_gripper_config(model);
  cfg.release_welds = ctx.params().get<bool>("release_welds");
  return std::make_shared<SimGripper>(arms::gripper_limits(model), ctx.shared_resource<World>("world"), cfg);
}

Contract SimBoardMotionResource::describe() {
  Contract c("Moves a calibration board (a mocap body of the scene) through seeded random poses in front of the cameras, "
             "holding each for `hold` s of simulation time");
  c.provides<BoardMotion>();
  c.resource<World>("world", "world", "the sim_world the board is in");
  c.param<std::string>("body", "calibration_board", "the scene's mocap body that carries the board");
  c.required_param<std::vector<double>>("center", "world point (x y z, m) the board's centre hovers around").size(3);
  c.required_param<std::vector<double>>("facing", "world point (x y z, m) the board faces: the cameras").size(3);
  c.param<double>("spread", 0.1, "m: uniform +- offset of the centre per axis").range(0, 2);
  c.param<double>("max_tilt", 30, "deg: largest turn away from facing the cameras").range(0, 80);
  c.param<double>("hold", 1.0, "s of simulation time per pose").range(0.01, 100);
  c.param<std::int64_t>("count", 40, "poses, repeated after the last").range(1, 10000);
  c.param<std::int64_t>("seed", 1, "seed of the poses").at_least(0);
  return c;
}

std::shared_ptr<BoardMotion> SimBoardMotionResource::create(ResourceContext& ctx) {
  const Params& p = ctx.params();
  BoardMotionOptions o;
  o.body = p.get<std::string>("body");
  const auto c = p.get<std::vector<double>>("center"), f = p.get<std::vector<double>>("facing");
  o.center = Eigen::Vector3d(c[0], c[1], c[2]);
  o.facing = Eigen::Vector3d(f[0], f[1], f[2]);
  o.spread = p.get<double>("spread");
  o.max_tilt = p.get<double>("max_tilt");
  o.hold = p.get<double>("hold");
  o.count = static_cast<int>(p.get<std::int64_t>("count"));
  o.seed = static_cast<unsigned>(p.get<std::int64_t>("seed"));
  return std::make_shared<BoardMotion>(ctx.shared_resource<World>("world"), o);
}

}  // namespace graspflow::sim
