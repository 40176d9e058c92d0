// graphs/stereo_rt100.yaml end to end in the simulated cell: the Triclops pair through the whole
// chain to the simulated RT100, which must lift the cube; and a table with nothing on it, where
// the arm must not move. One frame a second (triclops.fps = 1): the scene is still until the arm
// moves, and the pick takes about a minute of simulated time.
#include <gtest/gtest.h>

#include <functional>
#include <map>

#include "graph_run.hpp"
#include "graspflow/runtime.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/object_poses.hpp"

namespace gf = graspflow;

namespace {

gf::RunResult run_cell(const std::vector<std::string>& sets, std::int64_t frames,
                       std::map<std::string, std::function<void(const gf::Packet&)>> observe = {}) {
  std::vector<std::string> overrides = sets;
  overrides.push_back("triclops.fps=1");
  return gf::testing::run_graph_file(std::string(GRASPFLOW_SOURCE_DIR) + "/graphs/stereo_rt100.yaml", GRASPFLOW_PLUGIN_DIR,
                                     overrides, frames, std::move(observe));
}

double metric(const gf::RunResult& r, const std::string& name, double fallback = -1) {
  return gf::testing::metric_mean(r, name, fallback);
}

}  // namespace

TEST(StereoRt100Graph, TheRt100LiftsTheCubeTheStereoChainFound) {
  const gf::RunResult r = run_cell({}, 70);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "grasp_attempts"), 1);
  EXPECT_EQ(r.report.metrics.at("grasp_success").max, 1) << "the cube was not lifted";
  // Before the arm moved: the cube located within a few millimetres (bias model applied).
  EXPECT_LT(r.report.metrics.at("position_error_mm").min, 6.0);
  EXPECT_NEAR(metric(r, "ground_p1"), 0.187, 0.01) << "the ground line of the cell's tilted camera";
}

TEST(StereoRt100Graph, NothingOnTheTableMovesNothing) {
  // Both objects off the table (on the floor out of view): no region, no target, no motion.
  const gf::RunResult r = run_cell({"world.place=[cube 2 2, cylinder 2 2.3]"}, 6);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "grasp_attempts"), -1);
  EXPECT_EQ(metric(r, "arm_motion_s"), -1);
  EXPECT_EQ(metric(r, "recognised", -1), 0);
}

TEST(StereoRt100Graph, TouchingObjectsAtOneDepthAreSplitByTheirFeatures) {
  // The cylinder beside the cube, touching it, at the same distance from the camera: region
  // growing gives one region; the SIFT features of each object split it.
  gf::ObjectPoses last;
  gf::GroundTruth truth;
  const gf::RunResult r = run_cell({"world.place=[cube 0.36 0.0 10, cylinder 0.2865 0.0]", "box.labels=[no_grasp]"}, 4,
                                   {{"box.objects", [&](const gf::Packet& p) { last = p.get<gf::ObjectPoses>(); }},
                                    {"triclops.ground_truth", [&](const gf::Packet& p) { truth = p.get<gf::GroundTruth>(); }}});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report.metrics.at("regions").min, 1) << "the two objects touch: one region";
  const Eigen::Vector3d base(0, 0, 0.75);  // rt100_base in the world (graphs/stereo_rt100/cell.yaml)
  for (const std::string id : {"cube", "cylinder"}) {
    SCOPED_TRACE(id);
    const gf::ObjectPose* found = nullptr;
    for (const auto& o : last.objects)
      if (o.id == id) found = &o;
    ASSERT_TRUE(found) << "not located";
    for (const auto& g : truth.objects)
      if (g.id == id) {
        EXPECT_LT((found->pose.translation() - (g.pose_world.translation() - base)).norm(), 0.012);
      }
  }
}
