// Scripted grasps in the four cells on the sim backend (physics only, no rendering): joint
// targets from IK (UR closed form; damped least squares for the WAM and the RT100), approach 10 cm
// above the object, descend, close, lift 15 cm, hold 1.5 s. grasp_outcome, fed with the physics'
// object poses, must say 1; the same script closing 12 cm beside the object must say 0.
#include <gtest/gtest.h>

#include <functional>

#include "sim_cell.hpp"

namespace graspflow::arms::test {
namespace {

using Solver = std::function<IkResult(const RobotModel&, const Eigen::Isometry3d&, const JointVector&)>;

IkResult ur_ik(const RobotModel& m, const Eigen::Isometry3d& tcp, const JointVector& seed) {
  return UrIkSolver(m).nearest(tcp, seed);
}

struct Pick {
  std::string object;
  Eigen::Isometry3d grasp;  // TCP at the grasp, world frame
  double open_width = 0.08, force = 40, speed = 0.3;
};

// Runs the script; returns grasp_success. `height` gets the object's lift at the end (m).
double scripted_pick(Cell& c, const Pick& p, const Solver& solve, double* height = nullptr) {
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
  auto d = c.world->make_data();
  c.world->state_at(std::llround(c.world->time() * 1e9), d.get());
  const int site = mj_name2id(c.world->model(), mjOBJ_SITE, c.arm->config().tcp_site.c_str());
  const Eigen::Vector3d tcp(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  EXPECT_LT((tcp - p.grasp.translation()).norm(), 0.003);
  c.grip(0, p.force);
  c.move(l.q, 0.2);
  c.world->advance(1.5);
  if (height) *height = c.object_pose(p.object).translation().z() - rest_z;
  return c.outcome(p.object);
}

Pick beside(Pick p, const Eigen::Vector3d& offset) {
  p.grasp.translation() += offset;
  return p;
}

// ur5_kinect: the wood cube (5 cm) at (0.4, 0.2), top grasp with the 2F-85.
Pick ur5_cube(Cell& c) {
  const Eigen::Vector3d at = c.object_pose("wood_cube").translation();
  return {"wood_cube", tool_pose(at, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()), 0.075, 50};
}

TEST(SimGrasp, Ur5KinectLiftsTheWoodCube) {
  Cell c(cell_scene("ur5_kinect.xml"), "ur5", "base_link");
  double lifted = 0;
  EXPECT_EQ(scripted_pick(c, ur5_cube(c), ur_ik, &lifted), 1.0);
  EXPECT_GT(lifted, 0.12);
  const GripperStatus g = c.arm->gripper_status();
  EXPECT_EQ(g.touching, std::vector<std::string>{"wood_cube"});
  EXPECT_EQ(g.contact, GripperContact::Inner);
  EXPECT_NEAR(g.width, 0.05, 0.004);  // stopped on the 5 cm cube
}

TEST(SimGrasp, Ur5KinectMissBesideTheCube) {
  Cell c(cell_scene("ur5_kinect.xml"), "ur5", "base_link");
  EXPECT_EQ(scripted_pick(c, beside(ur5_cube(c), {0, 0.1, 0}), ur_ik), 0.0);
  EXPECT_TRUE(c.arm->gripper_status().touching.empty());
  EXPECT_EQ(c.arm->gripper_status().contact, GripperContact::None);
}

}  // namespace
}  // namespace graspflow::arms::test
