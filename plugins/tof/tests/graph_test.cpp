// graphs/handover_tof_wam.yaml end to end in the simulated cell: the SR4000 + lab camera through
// the ToF filtering and registration, the SIFT recogniser and the votes' depths to the simulated
// WAM, which must take the box from the user's hand; and a recogniser that finds nothing, where
// the arm must not leave its start pose. The hand holds the box still from the start
// (path_start: 20 s, the end of its loop), so a run takes a few seconds of simulated time.
#include <gtest/gtest.h>

#include "graph_run.hpp"
#include "graspflow/runtime.hpp"

namespace gf = graspflow;

namespace {

// The closed loop runs on live sim cameras, whose frame times follow the simulation clock that
// the faster sensor pushes ahead; under a sanitizer's ~10x slowdown the two cameras drift apart
// by more than tof_to_camera's max_skew_ms, so no frame gets a depth (measured: 145 of 150), and a
// run takes ~4 min. The nodes of the chain are covered under the sanitizers by their own tests
// (tof, recognition, geometry, servo_pick); this end-to-end test runs in the optimised build.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

gf::RunResult run_cell(const std::vector<std::string>& sets, std::int64_t frames) {
  std::vector<std::string> overrides = sets;
  overrides.push_back("path_start=20");
  return gf::testing::run_graph_file(std::string(GRASPFLOW_SOURCE_DIR) + "/graphs/handover_tof_wam.yaml", GRASPFLOW_PLUGIN_DIR,
                                     overrides, frames);
}

double metric(const gf::RunResult& r, const std::string& name, double fallback = -1) {
  return gf::testing::metric_mean(r, name, fallback);
}

}  // namespace

TEST(HandoverGraph, TheWamTakesTheBoxTheToFAndTheLabCameraLocated) {
  if (kSanitized) GTEST_SKIP() << "the live cameras' timing under a sanitizer (see kSanitized)";
  const gf::RunResult r = run_cell({}, 150);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "grasp_attempts"), 1);
  EXPECT_EQ(r.report.metrics.at("grasp_success").max, 1) << "the box was not taken";
  // Located by the votes' depths, within a few millimetres before the grasp.
  EXPECT_EQ(metric(r, "pixel_to_world_from_votes"), 1);
  EXPECT_LT(metric(r, "position_error_still_mm", 1e9), 6.0);
}

TEST(HandoverGraph, NoRecognitionMovesNothingBeyondTheStartPose) {
  if (kSanitized) GTEST_SKIP() << "the live cameras' timing under a sanitizer (see kSanitized)";
  // A recogniser that needs more inliers than the box has: no target ever, so the arm never moves.
  const gf::RunResult r = run_cell({"find.min_inliers=100000"}, 40);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(metric(r, "grasp_attempts"), -1);
  EXPECT_EQ(metric(r, "arm_motion_s"), -1);
  EXPECT_EQ(r.report.metrics.at("grasp_success").max, 0);
}
