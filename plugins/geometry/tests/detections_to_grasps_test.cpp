// detections_to_grasps: the picking point's ray meets the surface (one shot) or stops at a measured
// depth (two shots), the part's image axis becomes the tool's x axis; bad input names the port.
#include <gtest/gtest.h>

#include <cstdio>
#include <mutex>
#include <opencv2/calib3d.hpp>

#include "graph_run.hpp"
#include "graspflow/runtime.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "pixel_to_world.hpp"

namespace gf = graspflow;
namespace geo = graspflow::geometry;

namespace {

// A wrist camera 0.6 m above the surface looking straight down, image x along base -y and image
// y along base -x (optical z = base -z), with a little barrel distortion.
gf::CameraModel wrist(bool distorted) {
  gf::CameraModel K{1280, 1024, 1360.0, 1360.0, 640.0, 512.0, {}};
  if (distorted) K.distortion = {-0.08, 0.02, 0.0005, -0.0003, 0.0};
  return K;
}
Eigen::Isometry3d base_T_optical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  T.translation() = Eigen::Vector3d(0.6, -0.25, 0.61);
  return T;
}
// Where a base-frame point shows in the (distorted) image.
cv::Point2d image_of(const gf::CameraModel& K, const Eigen::Vector3d& p_base) {
  const Eigen::Vector3d p = base_T_optical().inverse() * p_base;
  std::vector<cv::Point3d> obj{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> px;
  const cv::Matx33d M(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), M, K.distortion, px);
  return px.front();
}

TEST(PixelOnPlane, TheRayMeetsTheSurfaceWhereThePointWas) {
  for (bool distorted : {false, true}) {
    const auto K = wrist(distorted);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.6, -0.25, 0.015), Eigen::Vector3d(0.72, -0.13, 0.015),
                                    Eigen::Vector3d(0.45, -0.38, 0.015)}) {
      const auto hit = geo::pixel_on_plane(K, image_of(K, p), 0.015, base_T_optical());
      ASSERT_TRUE(hit);
      EXPECT_LT((*hit - p).norm(), 1e-5) << "distorted " << distorted << " at " << p.transpose();
    }
  }
  // A plane above the camera is behind it.
  EXPECT_FALSE(geo::pixel_on_plane(wrist(false), {640, 512}, 0.9, base_T_optical()));
}

// The node under test, fed by a source that emits one prepared frame.
struct Frame {
  gf::Detections detections;
  gf::Image image;
  std::vector<double> depth;
};
std::mutex g_mu;
Frame g_frame;
std::vector<gf::GraspTargets> g_out;

class FrameSource : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("one prepared frame");
    c.output<gf::Detections>("detections", "");
    c.output<gf::Image>("image", "");
    c.output<std::vector<double>>("depth", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::lock_guard<std::mutex> l(g_mu);
    ctx.set_timestamp(1000);
    ctx.emit("detections", g_frame.detections);
    ctx.emit("image", g_frame.image);
    ctx.emit("depth", g_frame.depth);
    ctx.close();
  }
};
class TargetProbe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("records the targets");
    c.input<gf::GraspTargets>("targets", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::lock_guard<std::mutex> l(g_mu);
    g_out.push_back(ctx.in<gf::GraspTargets>("targets"));
  }
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12f", v);
  return b;
}

using Run = graspflow::geometry::testing::GraphRun;
Run run(bool with_depth, const std::vector<std::string>& overrides = {}) {
  g_out.clear();
  const Eigen::Quaterniond q(base_T_optical().linear());
  std::string yaml = R"(
graph: to_grasps_test
nodes:
  src: {type: frame_source}
  grasps: {type: detections_to_grasps, params: {surface_z: 0.01, heights: [0.004, 0.0065], widths: [0.008, 0.025]}}
  probe: {type: target_probe}
edges:
  - src.detections -> grasps.detections
  - src.image -> grasps.image
  - grasps.targets -> probe.targets
)";
  if (with_depth) yaml += "  - src.depth -> grasps.depth\n";
  yaml += "frames:\n  - {parent: base_link, child: wrist_optical, translation: [0.6, -0.25, 0.61], quaternion: [" +
          fmt(q.x()) + ", " + fmt(q.y()) + ", " + fmt(q.z()) + ", " + fmt(q.w()) + "]}\n";  // x y z w
  return graspflow::geometry::testing::run_test_graph(
      yaml, "to_grasps_test.yaml",
      {{"frame_source", &FrameSource::describe, &gf::create_node<FrameSource>},
       {"target_probe", &TargetProbe::describe, &gf::create_node<TargetProbe>}},
      overrides);
}

// A screw lying at `p` (its axis height above the surface), its head towards base +x rotated by yaw.
gf::Detection screw(const gf::CameraModel& K, const Eigen::Vector3d& p, double yaw) {
  const Eigen::Vector3d head = p + 0.03 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  const cv::Point2d c = image_of(K, p), h = image_of(K, head);
  gf::Detection d;
  d.class_id = 0;
  d.label = "screw";
  d.score = 0.9;
  d.box = cv::Rect2d(c.x - 40, c.y - 40, 80, 80);
  d.rotated = cv::RotatedRect(cv::Point2f(float(c.x), float(c.y)), cv::Size2f(90, 12),
                              float(std::atan2(h.y - c.y, h.x - c.x) * 180 / M_PI));
  return d;
}

void prepare(const gf::CameraModel& K, std::vector<gf::Detection> items, std::vector<double> depth = {}) {
  g_frame.detections.items = std::move(items);
  g_frame.detections.image_size = {K.width, K.height};
  g_frame.detections.frame_id = "wrist_optical";
  g_frame.image = gf::Image{cv::Mat(K.height, K.width, CV_8UC3, cv::Scalar(40, 40, 40)), "bgr8", "wrist_optical", K};
  g_frame.depth = depth.empty() ? std::vector<double>(g_frame.detections.items.size(), NAN) : std::move(depth);
}

TEST(DetectionsToGrasps, OneShotPutsTheToolOnThePartsAxisPointingAtItsHead) {
  const auto K = wrist(true);
  const Eigen::Vector3d a(0.66, -0.20, 0.014), b(0.52, -0.31, 0.014);  // surface 0.01 + the screw's 4 mm
  prepare(K, {screw(K, a, 0.4), screw(K, b, -2.5)});
  const auto r = run(false);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  ASSERT_EQ(g_out[0].targets.size(), 2u);
  EXPECT_EQ(g_out[0].frame_id, "base_link");
  const Eigen::Vector3d truth[2] = {a, b};
  const double yaw[2] = {0.4, -2.5};
  for (int i = 0; i < 2; ++i) {
    const gf::GraspTarget& t = g_out[0].targets[static_cast<std::size_t>(i)];
    EXPECT_LT((t.pose.translation() - truth[i]).norm(), 2e-4) << t.object_id;
    // x along the axis towards the head, z down, the fingers across.
    const Eigen::Vector3d x = t.pose.linear().col(0), z = t.pose.linear().col(2);
    EXPECT_GT(x.dot(Eigen::Vector3d(std::cos(yaw[i]), std::sin(yaw[i]), 0)), std::cos(0.01)) << t.object_id;
    EXPECT_NEAR(z.z(), -1.0, 1e-9);
    EXPECT_NEAR(t.width, 0.008 + 0.01, 1e-12);
  }
}

TEST(DetectionsToGrasps, MeasuredDepthsPlaceThePartAndTheNearestComesFirst) {
  const auto K = wrist(false);
  // Two screws on a pile: 3 and 1 cm above the surface; their tops are what the depth measured.
  const Eigen::Vector3d low(0.62, -0.22, 0.024), high(0.55, -0.28, 0.044);
  const double top_low = 0.61 - (0.024 + 0.004), top_high = 0.61 - (0.044 + 0.004);
  prepare(K, {screw(K, low, 0.0), screw(K, high, 1.0)}, {top_low, top_high});
  const auto r = run(true);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  ASSERT_EQ(g_out[0].targets.size(), 2u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_1");  // the higher one is nearer the camera
  EXPECT_LT((g_out[0].targets[0].pose.translation() - high).norm(), 2e-4);
  EXPECT_LT((g_out[0].targets[1].pose.translation() - low).norm(), 2e-4);
  // A NaN depth falls back to the surface: the point then lies on the surface's axis height.
  prepare(K, {screw(K, low, 0.0)}, {NAN});
  ASSERT_TRUE(run(true).result.ok);
  ASSERT_EQ(g_out.at(0).targets.size(), 1u);
  EXPECT_NEAR(g_out[0].targets[0].pose.translation().z(), 0.014, 1e-9);
}

// Two screws side by side 12 mm apart (a 40 mm opening closes on both) and one alone: with jaw_opening_m the one alone comes first, the pair after it; without, the order
// is the detector's (all at the surface's distance, the same score).
TEST(DetectionsToGrasps, PartsWithAnotherWhereAJawGoesComeLast) {
  const auto K = wrist(false);
  const Eigen::Vector3d a(0.60, -0.25, 0.014), b(0.60, -0.238, 0.014), alone(0.52, -0.18, 0.014);
  prepare(K, {screw(K, a, 0.0), screw(K, b, 0.0), screw(K, alone, 0.0)});
  auto r = run(false, {"grasps.jaw_opening_m=0.04"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  ASSERT_EQ(g_out[0].targets.size(), 3u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_2");
  EXPECT_EQ(g_out[0].targets[1].object_id, "screw_0");
  EXPECT_EQ(g_out[0].targets[2].object_id, "screw_1");
  EXPECT_EQ(r.result.report.metrics.at("grasp_targets_blocked").mean, 2.0);
  // 60 mm apart the jaws (reaching 30 mm from the axis) are clear: the detector's order.
  prepare(K, {screw(K, a, 0.0), screw(K, {0.60, -0.19, 0.014}, 0.0), screw(K, alone, 0.0)});
  r = run(false, {"grasps.jaw_opening_m=0.04"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.at(0).targets.size(), 3u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_0");
  EXPECT_EQ(r.result.report.metrics.at("grasp_targets_blocked").mean, 0.0);
  prepare(K, {screw(K, a, 0.0), screw(K, b, 0.0), screw(K, alone, 0.0)});
  ASSERT_TRUE(run(false).result.ok);
  EXPECT_EQ(g_out.at(0).targets.at(0).object_id, "screw_0");
  // keep_in: the bin's inner floor x 0.42-0.78, y -0.38 to -0.12 (the jaws reach 30 mm across the
  // part, 12 mm along it): a screw 20 mm from the -x wall lying along it (the jaws towards the
  // wall) and one 20 mm from the +y wall lying along that one get no target; one in the middle
  // does; an area without x_min < x_max is an error, and so is keep_in without jaw_opening_m.
  prepare(K, {screw(K, {0.44, -0.25, 0.014}, M_PI / 2), screw(K, {0.52, -0.25, 0.014}, 0.0),
              screw(K, {0.60, -0.14, 0.014}, 0.0)});
  r = run(false, {"grasps.jaw_opening_m=0.04", "grasps.keep_in=[0.42, -0.38, 0.78, -0.12]"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.at(0).targets.size(), 1u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_1");
  EXPECT_EQ(r.result.report.metrics.at("grasp_targets_outside").mean, 2.0);
  EXPECT_FALSE(run(false, {"grasps.jaw_opening_m=0.04", "grasps.keep_in=[0.78, -0.38, 0.42, -0.12]"}).result.ok);
  EXPECT_FALSE(run(false, {"grasps.keep_in=[0.42, -0.38, 0.78, -0.12]"}).result.ok);  // needs jaw_opening_m
  prepare(K, {screw(K, a, 0.0), screw(K, b, 0.0), screw(K, alone, 0.0)});
  // blocked: skip leaves only the part alone.
  ASSERT_TRUE(run(false, {"grasps.jaw_opening_m=0.04", "grasps.blocked=skip"}).result.ok);
  ASSERT_EQ(g_out.at(0).targets.size(), 1u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_2");
}

TEST(DetectionsToGrasps, PartsWithoutOrientationOrTooWideGetNoTarget) {
  const auto K = wrist(false);
  gf::Detection none = screw(K, {0.6, -0.25, 0.014}, 0.0);
  none.rotated.size = cv::Size2f(0, 0);
  gf::Detection wide = screw(K, {0.65, -0.2, 0.014}, 0.0);
  wide.class_id = 1;
  wide.label = "lighter";
  prepare(K, {none, wide});
  auto r = run(false, {"grasps.max_width=0.03"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  EXPECT_TRUE(g_out[0].targets.empty());
  bool said = false;
  for (const auto& l : r.logs) said |= l.find("without an orientation") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(DetectionsToGrasps, BadInputNamesThePort) {
  const auto K = wrist(false);
  prepare(K, {screw(K, {0.6, -0.25, 0.014}, 0.0)});
  g_frame.image.camera.reset();
  auto r = run(false);
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("'image' has no CameraModel"), std::string::npos) << r.result.error;
  prepare(K, {screw(K, {0.6, -0.25, 0.014}, 0.0)}, {0.5, 0.6});
  r = run(true);
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("input 'depth' has 2 values for 1 detections"), std::string::npos) << r.result.error;
  // A camera frame the graph does not know: no targets and a warning, not a failure.
  prepare(K, {screw(K, {0.6, -0.25, 0.014}, 0.0)});
  g_frame.image.frame_id = "elsewhere";
  r = run(false);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  EXPECT_TRUE(g_out[0].targets.empty());
}

}  // namespace
