// detections_to_grasps: the picking point's ray meets the surface (one shot) or stops at a measured
// depth (two shots), the part's image axis becomes the tool's x axis; bad input names the port.
#include <gtest/gtest.h>

#include <algorithm>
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
Run run(bool with_depth, const std::vector<std::string>& overrides = {}, const std::string& extra_edge = "") {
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
  if (!extra_edge.empty()) yaml += "  - " + extra_edge + "\n";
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
  // A depth 6 mm too deep (below the floor): the grasp stays at the height of a part lying on the
  // surface, on the picking point's ray, not in the floor.
  const Eigen::Vector3d on_floor(0.62, -0.22, 0.014);
  prepare(K, {screw(K, on_floor, 0.0)}, {0.61 - (0.014 + 0.004) + 0.006});
  ASSERT_TRUE(run(true).result.ok);
  ASSERT_EQ(g_out.at(0).targets.size(), 1u);
  EXPECT_LT((g_out[0].targets[0].pose.translation() - on_floor).norm(), 2e-4);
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

// The slide's candidates on a part lying along image x: its box 100 px long, the picking point 20 px
// from the tail end (a screw's thread centre): 0 first, then alternately head- and tailwards, the
// pads (24 px) kept inside the box and 10 px off the head end.
TEST(GripSlide, ShiftsKeepThePadsOnThePartAndOffItsHead) {
  gf::Detection d;
  d.box = cv::Rect2d(100, 200, 100, 12);
  d.rotated = cv::RotatedRect(cv::Point2f(120, 206), cv::Size2f(100, 12), 0.f);
  // from -20 + 12 = -8 to 80 - 12 - 10 = 58
  const std::vector<double> s = geo::grip_shifts_px(d, 60, 5, 24, 10);
  const std::vector<double> want{0, 5, -5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55};
  EXPECT_EQ(s, want);
  // The head the other way: the picking point 20 px from the box's right end.
  d.rotated.center = cv::Point2f(180, 206);
  const std::vector<double> mirrored = geo::grip_shifts_px(d, 60, 5, 24, 10);
  std::vector<double> neg;
  for (double v : want) neg.push_back(v == 0 ? 0 : -v);
  std::sort(neg.begin() + 1, neg.end(), [](double a, double b) { return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a > b; });
  EXPECT_EQ(mirrored, neg);
  // both_ends (a grasp at the middle, the head either way): 10 px off each end: from -68 + 10 to
  // 8 - 10, and with the point 20 px from the left end from -8 + 10 to 68 - 10.
  const std::vector<double> both = geo::grip_shifts_px(d, 60, 5, 24, 10, true);
  EXPECT_EQ(both, (std::vector<double>{0, -5, -10, -15, -20, -25, -30, -35, -40, -45, -50, -55}));
  d.rotated.center = cv::Point2f(120, 206);
  EXPECT_EQ(geo::grip_shifts_px(d, 60, 5, 24, 10, true),
            (std::vector<double>{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55}));
  // A diagonal part: the chord through the point, not the box's width.
  d.box = cv::Rect2d(0, 0, 100, 100);
  d.rotated = cv::RotatedRect(cv::Point2f(50, 50), cv::Size2f(141, 12), 45.f);
  const std::vector<double> diag = geo::grip_shifts_px(d, 100, 10, 20, 0);
  EXPECT_DOUBLE_EQ(*std::max_element(diag.begin(), diag.end()), 60);  // 70.7 - 10
  EXPECT_DOUBLE_EQ(*std::min_element(diag.begin(), diag.end()), -60);
  // No orientation, a point outside its box, or no slide: the picking point only.
  d.rotated.size = cv::Size2f(0, 0);
  EXPECT_EQ(geo::grip_shifts_px(d, 60, 5, 24, 10), std::vector<double>{0});
  d.rotated = cv::RotatedRect(cv::Point2f(150, 50), cv::Size2f(141, 12), 0.f);
  EXPECT_EQ(geo::grip_shifts_px(d, 60, 5, 24, 10), std::vector<double>{0});
  d.rotated.center = cv::Point2f(50, 50);
  EXPECT_EQ(geo::grip_shifts_px(d, 0, 5, 24, 10), std::vector<double>{0});
}

// Another part's extent is its box's chord along its axis, not a rect centred on its picking point:
// a screw lying in line ahead of this one (its tail end 30 mm from this one's picking point, 20 mm to
// the side, its picking point 15 mm in from that end) is clear of the jaws (12 mm along the axis),
// though a 68 mm rect on its picking point would reach back to 11 mm.
TEST(GripSlide, AnotherPartsExtentIsItsBoxChord) {
  const auto K = wrist(false);
  const Eigen::Vector3d p(0.60, -0.25, 0.014), x(1, 0, 0), y(0, 1, 0);
  gf::Detections dets;
  dets.items = {screw(K, p, 0.0), screw(K, p + 0.045 * x + 0.02 * y, 0.0)};
  gf::Detection& b = dets.items[1];
  const cv::Point2d tail = image_of(K, p + 0.030 * x + 0.02 * y), head = image_of(K, p + 0.098 * x + 0.02 * y);
  b.box = cv::Rect2d(std::min(tail.x, head.x) - 6, std::min(tail.y, head.y), 12, std::abs(head.y - tail.y));
  b.rotated.size = cv::Size2f(static_cast<float>(b.box.height), 12.f);
  gf::GraspTarget t;
  t.pose.translation() = p;
  t.width = 0.008;
  geo::JawParams jaws;
  jaws.opening = 0.018;
  EXPECT_FALSE(geo::jaws_blocked(dets, 0, t, K, base_T_optical(), jaws));
  // Pads reaching 35 mm along the axis come down on its tail end.
  jaws.length = 0.07;
  EXPECT_TRUE(geo::jaws_blocked(dets, 0, t, K, base_T_optical(), jaws));
}

// A screw with another lying across its picking point's jaws: without grip_slide_m it is skipped;
// with it the grasp moves along the screw's axis, away from the other, staying on the shank. The
// other's own jaws are clear at its picking point: it is a target either way.
TEST(DetectionsToGrasps, BlockedJawsSlideAlongThePartToWhereTheyAreClear) {
  const auto K = wrist(false);
  const Eigen::Vector3d p(0.60, -0.25, 0.014);
  gf::Detection s = screw(K, p, 0.0);  // its head towards base +x
  // The screw's extent: 68 mm along base x, its picking point 15 mm from the centre towards the tail.
  const Eigen::Vector3d tail_end = p - Eigen::Vector3d(0.019, 0, 0), head_end = p + Eigen::Vector3d(0.049, 0, 0);
  const cv::Point2d te = image_of(K, tail_end), he = image_of(K, head_end);
  s.box = cv::Rect2d(std::min(te.x, he.x) - 6, std::min(te.y, he.y), std::abs(he.x - te.x) + 12, std::abs(he.y - te.y));
  s.rotated.size = cv::Size2f(static_cast<float>(s.box.height), 14.f);
  // Another screw across the jaws at the picking point: 15 mm to the screw's side, lying along
  // base y, its near end 2 cm past the screw's tail along x, reaching 1 cm headwards.
  gf::Detection other = screw(K, p + Eigen::Vector3d(-0.005, 0.03, 0), M_PI / 2);
  const cv::Point2d oc = image_of(K, p + Eigen::Vector3d(-0.005, 0.03, 0));
  other.rotated = cv::RotatedRect(cv::Point2f(float(oc.x), float(oc.y)), cv::Size2f(110, 14), 0.f);
  other.box = cv::Rect2d(oc.x - 55, oc.y - 7, 110, 14);
  prepare(K, {s, other});
  auto r = run(false, {"grasps.jaw_opening_m=0.018", "grasps.blocked=skip"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  ASSERT_EQ(g_out[0].targets.size(), 1u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_1");
  r = run(false, {"grasps.jaw_opening_m=0.018", "grasps.blocked=skip", "grasps.grip_slide_m=0.03",
                  "grasps.head_clearance_m=[0.008]"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.size(), 1u);
  ASSERT_EQ(g_out[0].targets.size(), 2u);
  const gf::GraspTarget& t = g_out[0].targets[0];
  EXPECT_EQ(t.object_id, "screw_0");
  const Eigen::Vector3d at = t.pose.translation();
  // Headwards (+x) on the screw's axis, far enough for the 19 mm the jaw reaches from the axis to
  // pass the other's end, the pads off the head (at most 49 - 12 - 8 = 29 mm from the point).
  EXPECT_NEAR(at.y(), p.y(), 1e-3);
  EXPECT_GT(at.x() - p.x(), 0.0);
  EXPECT_LE(at.x() - p.x(), 0.029 + 1e-3);
  EXPECT_EQ(r.result.report.metrics.at("grasp_targets_slid").mean, 1.0);
  // Without room to slide (a head clearance that leaves none) it is skipped again.
  r = run(false, {"grasps.jaw_opening_m=0.018", "grasps.blocked=skip", "grasps.grip_slide_m=0.03",
                  "grasps.head_clearance_m=[0.04]"});
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_out.at(0).targets.size(), 1u);
  EXPECT_EQ(g_out[0].targets[0].object_id, "screw_1");
  // grip_slide_m needs the jaws' sweep.
  EXPECT_FALSE(run(false, {"grasps.grip_slide_m=0.03"}).result.ok);
}

// grip_from_head_m: the grasp a set distance back from the head end of the part's box, wherever the
// picking point fell (here 15 mm off the screw's centre towards its tail, its head 49 mm ahead of it),
// for a screw lying either way; a class without a value keeps its picking point; where the jaws
// are blocked there, the picking point is tried next.
TEST(DetectionsToGrasps, GripFromTheHeadEndOfThePartsBox) {
  const auto K = wrist(false);
  const Eigen::Vector3d p(0.60, -0.25, 0.014);
  for (const double yaw : {0.0, M_PI, 0.6}) {
    const Eigen::Vector3d ax(std::cos(yaw), std::sin(yaw), 0);
    gf::Detection s = screw(K, p, yaw);
    const cv::Point2d te = image_of(K, p - 0.019 * ax), he = image_of(K, p + 0.049 * ax);
    s.box = cv::Rect2d(std::min(te.x, he.x), std::min(te.y, he.y), std::max(1.0, std::abs(he.x - te.x)),
                       std::max(1.0, std::abs(he.y - te.y)));
    gf::Detection lighter = s;
    lighter.class_id = 1;
    lighter.label = "lighter";
    prepare(K, {s, lighter});
    const auto r = run(false, {"grasps.grip_from_head_m=[0.034]"});
    ASSERT_TRUE(r.result.ok) << r.result.error;
    ASSERT_EQ(g_out.at(0).targets.size(), 2u);
    EXPECT_LT((g_out[0].targets[0].pose.translation() - (p + 0.015 * ax)).norm(), 1e-3) << yaw;
    EXPECT_LT((g_out[0].targets[1].pose.translation() - Eigen::Vector3d(p.x(), p.y(), 0.0165)).norm(), 2e-4) << yaw;
    // A short part 18 mm beside the middle (13 mm long, centred 25 mm headwards of the picking
    // point) blocks the jaws there but not at the picking point: the screw is taken there.
    const Eigen::Vector3d perp(-ax.y(), ax.x(), 0), o = p + 0.025 * ax + 0.018 * perp;
    gf::Detection near = screw(K, o, yaw);
    near.rotated.size = cv::Size2f(30, 12);
    const cv::Point2d oc = image_of(K, o);
    near.box = cv::Rect2d(oc.x - 15, oc.y - 15, 30, 30);
    prepare(K, {s, near});
    const auto b = run(false, {"grasps.grip_from_head_m=[0.034]", "grasps.jaw_opening_m=0.018", "grasps.blocked=skip"});
    ASSERT_TRUE(b.result.ok) << b.result.error;
    ASSERT_GE(g_out.at(0).targets.size(), 1u);
    EXPECT_EQ(g_out[0].targets[0].object_id, "screw_0");
    EXPECT_LT((g_out[0].targets[0].pose.translation() - p).norm(), 1e-3) << yaw;
  }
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

// On the station (head_known_in) a part whose head head_tail did not tell gets no target: the
// strategy would turn it by a guess. Elsewhere it is picked as before. (The source's `depth`
// port carries the head confidences here.)
TEST(DetectionsToGrasps, AnUnknownHeadInHeadKnownInGetsNoTarget) {
  const auto K = wrist(false);
  const Eigen::Vector3d on_station(0.62, -0.22, 0.014), in_bin(0.55, -0.30, 0.014);
  const std::string edge = "src.depth -> grasps.head_confidence";
  const std::string area = "grasps.head_known_in=[0.60, -0.24, 0.64, -0.20]";
  for (const double confidence : {0.0, 0.4}) {
    prepare(K, {screw(K, on_station, 0.3), screw(K, in_bin, 1.0)}, {confidence, 0.0});
    const auto r = run(false, {area}, edge);
    ASSERT_TRUE(r.result.ok) << r.result.error;
    ASSERT_EQ(g_out.size(), 1u);
    bool station = false, bin = false;
    for (const auto& t : g_out[0].targets) {
      station |= (t.pose.translation() - on_station).norm() < 2e-3;
      bin |= (t.pose.translation() - in_bin).norm() < 2e-3;
    }
    EXPECT_EQ(station, confidence > 0) << confidence;
    EXPECT_TRUE(bin) << "outside head_known_in the head is not needed";
    bool said = false;
    for (const auto& l : r.logs) said |= l.find("whose head is not told") != std::string::npos;
    EXPECT_EQ(said, confidence == 0);
  }
  // The areas without the confidences, or malformed: clear errors.
  prepare(K, {screw(K, on_station, 0.3)});
  auto r = run(false, {area});
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("'head_known_in' needs input 'head_confidence'"), std::string::npos) << r.result.error;
  prepare(K, {screw(K, on_station, 0.3)}, {0.5, 0.5});
  r = run(false, {area}, edge);
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("'head_confidence' has 2 values for 1 detections"), std::string::npos) << r.result.error;
  r = run(false, {"grasps.head_known_in=[0.64, -0.24, 0.60, -0.20]"}, edge);
  EXPECT_FALSE(r.result.ok);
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
