// grasp_outcome: lifted for more than hold_time above lift_height -> grasp_success 1, else 0;
// and in the physics: an object lifted by a welded gripper counts, the one left behind does not;
// placement_outcome: parts standing in the pattern's slots, head down or up.
#include <gtest/gtest.h>

#include <algorithm>

#include "graspflow/runtime.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "world.hpp"
#include "sim_test_util.hpp"

namespace gf = graspflow;

namespace {

gf::GroundTruth at_height(double z) {
  gf::GroundTruth gt;
  gf::GroundTruthObject o;
  o.id = "cube";
  o.pose_world.translation() = Eigen::Vector3d(0.4, 0, z);
  gt.objects.push_back(o);
  return gt;
}

// Runs grasp_outcome over heights sampled every 100 ms; returns the grasp_success metric, which
// must be recorded exactly once (a missing lift at stop).
double outcome(const std::vector<double>& heights, const std::string& params = "") {
  auto runner = sim_test::plugin_node("grasp_outcome");
  runner.params("{" + params + "}");
  for (std::size_t i = 0; i < heights.size(); ++i)
    runner.push<gf::GroundTruth>("ground_truth", at_height(heights[i]), gf::Timestamp(i) * 100000000);
  const auto r = runner.run();
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report.metrics.at("grasp_success").count, 1);
  return r.report.metrics.at("grasp_success").mean;
}

}  // namespace

TEST(GraspOutcome, LiftedLongEnoughIsASuccess) {
  std::vector<double> lifted{0.22, 0.22};
  for (int i = 0; i < 13; ++i) lifted.push_back(0.30);  // 1.2 s above the table
  EXPECT_EQ(outcome(lifted), 1.0);
}

TEST(GraspOutcome, TooShortTooLowOrDroppedIsAFailure) {
  std::vector<double> brief{0.22, 0.30, 0.30, 0.30, 0.30, 0.30, 0.22, 0.22};  // 0.4 s up
  EXPECT_EQ(outcome(brief), 0.0);
  std::vector<double> low(15, 0.24);  // 2 cm up only
  low[0] = 0.22;
  EXPECT_EQ(outcome(low), 0.0);
  EXPECT_EQ(outcome({0.22, 0.22, 0.22}), 0.0);
  // ...unless the thresholds say so.
  EXPECT_EQ(outcome(low, "lift_height: 0.01, hold_time: 0.5"), 1.0);
}

TEST(GraspOutcome, DecideAtRecordsTheMissBeforeTheRunEnds) {
  std::vector<double> late(30, 0.22);  // lifted from 2.0 s on: after decide_at, so still a miss
  for (std::size_t i = 20; i < late.size(); ++i) late[i] = 0.30;
  EXPECT_EQ(outcome(late, "decide_at: 1.5"), 0.0);
  EXPECT_EQ(outcome(late, ""), 0.0);  // only 0.9 s up: a miss at stop
  late.resize(40, 0.30);
  EXPECT_EQ(outcome(late, ""), 1.0);
}

TEST(GraspOutcome, PhysicsLiftOfAWeldedObjectCountsAndTheObjectLeftBehindDoesNot) {
  gf::PluginRegistry registry;
  std::vector<std::string> errors;
  registry.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
  ASSERT_TRUE(errors.empty()) << errors.front();
  // No decide_at: the miss is recorded when the run stops.
  auto run = [&](const std::string& object) {
    const std::string yaml = "graph: lift\nresources:\n"
                             "  world: {type: sim_world, params: {scene: '" + sim_test::test_scene("lift.xml") + "'}}\n"
                             "nodes:\n"
                             "  cam: {type: sim_mono_camera, params: {camera: top, width: 64, height: 48, fps: 10, count: 20, visibility: false}}\n"
                             "  outcome: {type: grasp_outcome, params: {object: " + object + "}}\n"
                             "edges:\n  - cam.ground_truth -> outcome.ground_truth\n";
    const auto loaded = gf::load_graph_text(yaml, "lift.yaml", registry);
    EXPECT_TRUE(loaded.ok()) << (loaded.diagnostics.empty() ? "" : loaded.diagnostics.front().str());
    const auto result = gf::run_graph(*loaded.model);
    EXPECT_TRUE(result.ok) << result.error;
    EXPECT_EQ(result.report.metrics.at("grasp_success").count, 1);
    return result.report.metrics.at("grasp_success");
  };
  const auto held = run("held");
  EXPECT_EQ(held.mean, 1.0);
  EXPECT_EQ(run("left").mean, 0.0);
}

namespace {

// Puts a free part at `pos` (world), its body x axis (towards its head) along `head`.
void pose_part(graspflow::sim::World& world, const std::string& body, const Eigen::Vector3d& pos,
               const Eigen::Vector3d& head) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), head.normalized());
  world.with_data([&](const mjModel* m, mjData* d) {
    const int b = mj_name2id(m, mjOBJ_BODY, body.c_str());
    const int adr = m->jnt_qposadr[m->body_jntadr[b]];
    const double v[7] = {pos.x(), pos.y(), pos.z(), q.w(), q.x(), q.y(), q.z()};
    std::copy(v, v + 7, d->qpos + adr);
    for (int i = 0; i < 6; ++i) d->qvel[m->jnt_dofadr[m->body_jntadr[b]] + i] = 0;
  });
}

double metric(const gf::RunResult& r, const std::string& name) { return r.report.metrics.at(name).mean; }

// placement_outcome over `world` at its end; `said` gets whether a log line holds each of `lines`.
gf::RunResult outcome(const std::shared_ptr<graspflow::sim::World>& world, const std::vector<std::string>& lines = {},
                      std::vector<bool>* said = nullptr) {
  auto runner = sim_test::plugin_node("placement_outcome");
  runner.resource("world", world);
  runner.push<gf::ArmState>("state", gf::ArmState{}, 0);
  const auto r = runner.run();
  if (said) {
    said->assign(lines.size(), false);
    for (const auto& l : runner.logs())
      for (std::size_t i = 0; i < lines.size(); ++i) (*said)[i] = (*said)[i] || l.message.find(lines[i]) != std::string::npos;
  }
  return r;
}

}  // namespace

// A screw standing head down in slot hole_00 is placed; one standing head up in hole_01 is placed
// head up; the parts left in the bin are not placed.
TEST(PlacementOutcome, CountsPartsStandingInTheSlotsAndWhichWayUp) {
  auto world = std::make_shared<graspflow::sim::World>(sim_test::scene("binpick_ur10e.xml"));
  // hole_00 and hole_01 at (0.305, 0.37) and (0.335, 0.37), the block's top at z = 0.82; the
  // screw's centre 35 mm above its head's end.
  pose_part(*world, "obj_screw_0", {0.305, 0.37, 0.82 + 0.0345}, -Eigen::Vector3d::UnitZ());
  pose_part(*world, "obj_screw_1", {0.335, 0.37, 0.82 + 0.0345}, Eigen::Vector3d::UnitZ());
  world->advance(0.05);
  std::vector<bool> said;
  const auto r = outcome(world, {"screw_1: placed, head UP"}, &said);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "parts"), 8);
  EXPECT_EQ(metric(r, "parts_placed"), 2);
  EXPECT_EQ(metric(r, "parts_placed_head_down"), 1);
  EXPECT_DOUBLE_EQ(metric(r, "placement_success"), 1.0 / 8);
  EXPECT_TRUE(said.at(0));
  // A scene without slots is a clear error.
  const auto e = outcome(std::make_shared<graspflow::sim::World>(sim_test::scene("ur5_kinect.xml")));
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("parameter 'slot_prefix'"), std::string::npos) << e.error;
}

// The tray's lanes (lane_0 at (0.55, 0.35), lane_1 at (0.55, 0.40), top at z = 0.81): the lighter
// lying flat in lane 0 with its head towards +x is placed right, the pen in lane 1 with its head
// towards -x is placed the wrong way, and the pen standing on end in lane 1 is not placed at all.
TEST(PlacementOutcome, CountsPartsLyingInTheTraysLanesAndWhichWayTheirHeadPoints) {
  auto world = std::make_shared<graspflow::sim::World>(sim_test::scene("binpick_ur10e.xml"));
  pose_part(*world, "obj_lighter", {0.55, 0.35, 0.81 + 0.0066}, Eigen::Vector3d::UnitX());
  pose_part(*world, "obj_marker", {0.555, 0.40, 0.81 + 0.0096}, -Eigen::Vector3d::UnitX());
  world->advance(0.05);
  std::vector<bool> said;
  const auto r = outcome(world, {"lighter: laid in the tray, head right", "marker: laid in the tray, head WRONG"}, &said);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "parts_placed"), 2);
  EXPECT_EQ(metric(r, "parts_placed_head_down"), 1);
  EXPECT_TRUE(said.at(0));
  EXPECT_TRUE(said.at(1));

  auto standing = std::make_shared<graspflow::sim::World>(sim_test::scene("binpick_ur10e.xml"));
  pose_part(*standing, "obj_marker", {0.55, 0.40, 0.81 + 0.066}, Eigen::Vector3d::UnitZ());
  standing->advance(0.002);
  const auto u = outcome(standing);
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_EQ(metric(u, "parts_placed"), 0);
}
