#include "sim_cell.hpp"

#include "arm_params.hpp"


namespace graspflow::arms::test {

Cell::Cell(const std::string& scene, const std::string& robot, const std::string& attach_body)
    : world(std::make_shared<sim::World>(scene)), model(robot_by_name(robot)) {
  const sim::SimArmConfig cfg = sim::sim_arm_config(robot);
  const mjModel* m = world->model();
  // The TCP is the MJCF site in the flange body: the DH model's tool is the same offset.
  const int site = mj_name2id(m, mjOBJ_SITE, cfg.tcp_site.c_str());
  if (site < 0) throw std::runtime_error("no site " + cfg.tcp_site);
  model.tool = Eigen::Isometry3d::Identity();
  model.tool.translation() = Eigen::Vector3d(m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2]);
  auto d = world->make_data();
  world->state_at(0, d.get());
  world_T_base = world->body_pose(d.get(), world->body_id(attach_body));
  arm = std::make_unique<sim::SimArm>(MotionGuard(model, SafetyLimits::of(model)), make_ik_solver(model), world, cfg);
  hand = std::make_unique<sim::SimGripper>(gripper_limits(cfg.gripper), world, sim::sim_gripper_config(cfg.gripper));
}

Eigen::Isometry3d Cell::object_pose(const std::string& id) {
  auto d = world->make_data();
  world->state_at(std::llround(world->time() * 1e9), d.get());
  return world->body_pose(d.get(), world->body_id("obj_" + id));
}

void Cell::move(const JointVector& q, double speed) {
  arm->move_to(q, speed, 0.008);
  arm->wait_motion(10);
}

void Cell::grip(double width, double force) {
  const GripperLimits& g = hand->limits();
  hand->move({std::clamp(width, g.min_width, g.max_width), std::min(0.1, g.max_speed), force});
  hand->wait(5);
}

Eigen::Vector3d Cell::tcp_now() {
  auto d = world->make_data();
  world->state_at(std::llround(world->time() * 1e9), d.get());
  const int site = mj_name2id(world->model(), mjOBJ_SITE, arm->config().tcp_site.c_str());
  return {d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]};
}

double Cell::outcome(const std::string& object, const std::string& params) {
  testing::NodeRunner runner("grasp_outcome", {GRASPFLOW_PLUGIN_DIR});
  runner.params("{object: " + object + (params.empty() ? "" : ", " + params) + "}");
  auto d = world->make_data();
  const int body = world->body_id("obj_" + object);
  const auto end = std::int64_t(world->time() * 10);
  for (std::int64_t k = 0; k <= end; ++k) {
    world->state_at(k * 100'000'000, d.get());
    GroundTruth gt;
    GroundTruthObject o;
    o.id = object;
    o.pose_world = world->body_pose(d.get(), body);
    gt.objects.push_back(o);
    runner.push<GroundTruth>("ground_truth", gt, k * 100'000'000);
  }
  const RunResult r = runner.run();
  EXPECT_TRUE(r.ok) << r.error;
  return r.report.metrics.at("grasp_success").mean;
}

double scripted_pick(Cell& c, const Pick& p, const Solver& solve, double* height) {
  const double rest_z = c.object_pose(p.object).translation().z();
  Eigen::Isometry3d pre = p.grasp, lift = p.grasp;
  pre.translation().z() += 0.10;
  lift.translation().z() += 0.15;
  const JointVector q0 = c.arm->joint_state().q;
  const IkResult a = solve(c.model, c.in_base(pre), q0);
  EXPECT_TRUE(a.ok) << "pre-grasp: " << a.error;
  const IkResult b = solve(c.model, c.in_base(p.grasp), a.q);
  EXPECT_TRUE(b.ok) << "grasp: " << b.error;
  const IkResult l = solve(c.model, c.in_base(lift), b.q);
  EXPECT_TRUE(l.ok) << "lift: " << l.error;
  if (!a.ok || !b.ok || !l.ok) return -1;
  c.grip(p.open_width, p.force);
  c.move(a.q, p.speed);
  c.move(b.q, 0.2);
  // The TCP really is where the DH model says (position servo + gravity compensation).
  EXPECT_LT((c.tcp_now() - p.grasp.translation()).norm(), 0.003);
  c.grip(0, p.force);
  c.move(l.q, 0.2);
  c.world->advance(1.5);
  if (height) *height = c.object_pose(p.object).translation().z() - rest_z;
  return c.outcome(p.object, p.outcome_params);
}

}  // namespace graspflow::arms::test
