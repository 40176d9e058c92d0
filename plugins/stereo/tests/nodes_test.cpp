// The stereo plugin's nodes through the loader and the scheduler (the node test harness, or a
// small graph where a node needs the graph's frames): what each one emits for synthetic inputs
// with known answers, and how each one refuses bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <random>
#include <unistd.h>

#include "box_model.hpp"
#include "graspflow/runtime.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "segmentation.hpp"

namespace gf = graspflow;
namespace st = graspflow::stereo;
namespace fs = std::filesystem;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

gf::testing::NodeRunner runner(const std::string& type) { return gf::testing::NodeRunner(type, {GRASPFLOW_PLUGIN_DIR}); }

gf::CameraModel camera(double f = 300) {
  gf::CameraModel c;
  c.width = 320, c.height = 240, c.fx = c.fy = f, c.cx = 159.5, c.cy = 119.5;
  return c;
}

int valid_in(const cv::Mat& d, cv::Rect r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += st::valid_disparity(d.at<float>(y, x));
  return n;
}
int valid_count(const cv::Mat& d) { return valid_in(d, cv::Rect(0, 0, d.cols, d.rows)); }

gf::Disparity disparity_of(cv::Mat pixels, const std::string& frame = "cam") {
  gf::Disparity d;
  d.disparity = std::move(pixels);
  d.focal_px = 300;
  d.baseline_m = 0.1;
  d.frame_id = frame;
  d.camera = camera();
  return d;
}

// ------------------------------------------------------------------ stereo_disparity
// A rectified pair of a fronto-parallel textured plane d px away: x_r = x_l - d.
struct Pair {
  cv::Mat left, right;
};
Pair shifted_pair(int d, bool colour = false, int seed = 7) {
  cv::Mat wide(240, 320 + d, colour ? CV_8UC3 : CV_8U);
  cv::RNG rng(seed);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(wide, wide, cv::Size(3, 3), 0.8);
  Pair p;
  p.left = wide(cv::Rect(0, 0, 320, 240)).clone();
  p.right = cv::Mat(240, 320, wide.type(), cv::Scalar::all(0));
  wide(cv::Rect(d, 0, 320 - d, 240)).copyTo(p.right(cv::Rect(0, 0, 320 - d, 240)));
  return p;
}

gf::Image image(const cv::Mat& m, const std::string& encoding, bool with_camera = true) {
  gf::Image i;
  i.mat = m;
  i.encoding = encoding;
  i.frame_id = "triclops_optical";
  if (with_camera) i.camera = camera(290);
  return i;
}

float median_valid(const cv::Mat& d, cv::Rect r, std::size_t* count = nullptr) {
  std::vector<float> v;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x)
      if (st::valid_disparity(d.at<float>(y, x))) v.push_back(d.at<float>(y, x));
  if (count) *count = v.size();
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(StereoDisparityNode, AKnownShiftGivesThatDisparityWithTheCameraCarried) {
  const Pair p = shifted_pair(24);
  auto node = runner("stereo_disparity");
  node.params("{baseline: 0.12, num_disparities: 48}");
  node.push<gf::Image>("left", image(p.left, "mono8"), 1).push<gf::Image>("right", image(p.right, "mono8"), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("disparity").size(), 1u);
  const auto& d = node.outputs("disparity")[0].get<gf::Disparity>();
  ASSERT_EQ(d.disparity.type(), CV_32F);
  ASSERT_EQ(d.disparity.size(), p.left.size());
  std::size_t n = 0;
  EXPECT_NEAR(median_valid(d.disparity, cv::Rect(80, 20, 220, 200), &n), 24, 0.2);
  EXPECT_GT(n, 30000u);
  EXPECT_TRUE(std::isnan(d.disparity.at<float>(120, 2))) << "no match left of the shift: unknown, not 0";
  EXPECT_DOUBLE_EQ(d.focal_px, 290);  // the left camera's fx
  EXPECT_DOUBLE_EQ(d.baseline_m, 0.12);
  EXPECT_EQ(d.frame_id, "triclops_optical");
  ASSERT_TRUE(d.camera);
  EXPECT_DOUBLE_EQ(d.camera->fx, 290);
  EXPECT_EQ(d.camera->width, 320);
  EXPECT_EQ(node.outputs("disparity")[0].timestamp(), 1);
}

TEST(StereoDisparityNode, FocalLengthFromTheParameterWhenTheViewHasNoCamera) {
  const Pair p = shifted_pair(16);
  {
    auto node = runner("stereo_disparity");
    node.params("{baseline: 0.1, num_disparities: 32, focal_px: 410}");
    node.push<gf::Image>("left", image(p.left, "mono8", false), 1).push<gf::Image>("right", image(p.right, "mono8", false), 1);
    const auto r = node.run();
    ASSERT_TRUE(r.ok) << r.error;
    const auto& d = node.outputs("disparity")[0].get<gf::Disparity>();
    EXPECT_DOUBLE_EQ(d.focal_px, 410);
    EXPECT_FALSE(d.camera);
  }
  {
    auto node = runner("stereo_disparity");
    node.params("{baseline: 0.1, num_disparities: 32}");
    node.push<gf::Image>("left", image(p.left, "mono8", false), 1).push<gf::Image>("right", image(p.right, "mono8", false), 1);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "input 'left' has no camera model")) << r.error;
    EXPECT_TRUE(contains(r.error, "focal_px")) << r.error;
  }
}

TEST(StereoDisparityNode, AColourPairWorks) {
  const Pair p = shifted_pair(20, true);
  auto node = runner("stereo_disparity");
  node.params("{baseline: 0.1, num_disparities: 48}");
  node.push<gf::Image>("left", image(p.left, "bgr8"), 1).push<gf::Image>("right", image(p.right, "bgr8"), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& d = node.outputs("disparity")[0].get<gf::Disparity>();
  std::size_t n = 0;
  EXPECT_NEAR(median_valid(d.disparity, cv::Rect(80, 20, 220, 200), &n), 20, 0.2);
  EXPECT_GT(n, 30000u);
}

TEST(StereoDisparityNode, BadViewsAreClearErrorsNamingThePorts) {
  const Pair p = shifted_pair(16);
  {
    auto node = runner("stereo_disparity");
    node.params("{baseline: 0.1, num_disparities: 32}");
    node.push<gf::Image>("left", image(p.left, "mono8"), 5)
        .push<gf::Image>("right", image(p.right(cv::Rect(0, 0, 300, 240)).clone(), "mono8"), 5);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "inputs 'left' and 'right'")) << r.error;
    EXPECT_TRUE(contains(r.error, "differ in size")) << r.error;
    EXPECT_TRUE(contains(r.error, "320x240 and 300x240")) << r.error;
  }
  {
    auto node = runner("stereo_disparity");
    node.params("{baseline: 0.1, num_disparities: 32}");
    node.push<gf::Image>("left", image(cv::Mat(), "mono8"), 5).push<gf::Image>("right", image(p.right, "mono8"), 5);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "input 'left' is empty")) << r.error;
  }
  {
    // A colour matrix labelled mono8: the encoding and the matrix disagree.
    auto node = runner("stereo_disparity");
    node.params("{baseline: 0.1, num_disparities: 32}");
    cv::Mat bgr;
    cv::cvtColor(p.right, bgr, cv::COLOR_GRAY2BGR);
    node.push<gf::Image>("left", image(p.left, "mono8"), 5).push<gf::Image>("right", image(bgr, "mono8"), 5);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "input 'right'")) << r.error;
  }
}

TEST(StereoDisparityNode, BadParametersAreClearErrorsNamingTheParameter) {
  const Pair p = shifted_pair(16);
  auto attempt = [&](const std::string& params) {
    auto node = runner("stereo_disparity");
    node.params(params);
    node.push<gf::Image>("left", image(p.left, "mono8"), 1).push<gf::Image>("right", image(p.right, "mono8"), 1);
    return node.run();
  };
  {
    const auto r = attempt("{num_disparities: 32}");  // baseline left at 0
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "parameter 'baseline'")) << r.error;
  }
  {
    const auto r = attempt("{baseline: 0.1, num_disparities: 50}");
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "parameter 'num_disparities'")) << r.error;
    EXPECT_TRUE(contains(r.error, "multiple of 16")) << r.error;
  }
  {
    const auto r = attempt("{baseline: 0.1, num_disparities: 32, block_size: 4}");
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "parameter 'block_size'")) << r.error;
  }
  // A value outside the contract's range is refused by the loader, before anything runs.
  EXPECT_THROW(attempt("{baseline: -1}"), std::runtime_error);
  EXPECT_THROW(attempt("{baseline: 0.1, algorithm: census}"), std::runtime_error);
}

// ------------------------------------------------------------------ disparity_average
TEST(DisparityAverageNode, MeanOfTheLastMFramesWithUnknownPixelsLeftOut) {
  auto node = runner("disparity_average");
  node.params("{frames: 3}");
  const float values[4][2] = {{10, 10}, {20, kNaN}, {30, 40}, {50, kNaN}};
  for (int k = 0; k < 4; ++k) {
    cv::Mat m(2, 2, CV_32F, cv::Scalar(kNaN));
    m.at<float>(0, 0) = values[k][0];
    m.at<float>(0, 1) = values[k][1];
    node.push<gf::Disparity>("disparity", disparity_of(m), 10 * (k + 1));
  }
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& out = node.outputs("disparity");
  ASSERT_EQ(out.size(), 4u);
  auto px = [&](std::size_t k, int x) { return out[k].get<gf::Disparity>().disparity.at<float>(0, x); };
  EXPECT_FLOAT_EQ(px(0, 0), 10);
  EXPECT_FLOAT_EQ(px(1, 0), 15);
  EXPECT_FLOAT_EQ(px(2, 0), 20);
  EXPECT_FLOAT_EQ(px(3, 0), 100.0f / 3);  // 10 left the window of 3
  EXPECT_FLOAT_EQ(px(1, 1), 10);          // the NaN left out, not averaged as 0
  EXPECT_FLOAT_EQ(px(2, 1), 25);
  EXPECT_FLOAT_EQ(px(3, 1), 40);
  EXPECT_TRUE(std::isnan(out[3].get<gf::Disparity>().disparity.at<float>(1, 1))) << "never known: unknown";
  const auto& last = out[3].get<gf::Disparity>();
  EXPECT_EQ(last.frame_id, "cam");
  EXPECT_DOUBLE_EQ(last.baseline_m, 0.1);
  EXPECT_DOUBLE_EQ(last.focal_px, 300);
  EXPECT_EQ(out[3].timestamp(), 40);
}

TEST(DisparityAverageNode, MinValidAndBadInput) {
  {
    auto node = runner("disparity_average");
    node.params("{frames: 2, min_valid: 2}");
    cv::Mat a(1, 1, CV_32F, cv::Scalar(8)), b(1, 1, CV_32F, cv::Scalar(kNaN));
    node.push<gf::Disparity>("disparity", disparity_of(a), 1).push<gf::Disparity>("disparity", disparity_of(b), 2);
    const auto r = node.run();
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(node.outputs("disparity").size(), 2u);
    EXPECT_FLOAT_EQ(node.outputs("disparity")[0].get<gf::Disparity>().disparity.at<float>(0), 8) << "one frame so far";
    EXPECT_TRUE(std::isnan(node.outputs("disparity")[1].get<gf::Disparity>().disparity.at<float>(0)));
  }
  {
    auto node = runner("disparity_average");
    node.params("{frames: 2, min_valid: 3}");
    node.push<gf::Disparity>("disparity", disparity_of(cv::Mat(1, 1, CV_32F, cv::Scalar(1))), 1);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "parameter 'min_valid'")) << r.error;
  }
  {
    auto node = runner("disparity_average");
    node.push<gf::Disparity>("disparity", disparity_of(cv::Mat()), 3);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "input 'disparity' is an empty disparity map")) << r.error;
  }
  {
    auto node = runner("disparity_average");
    node.push<gf::Disparity>("disparity", disparity_of(cv::Mat(4, 4, CV_16S, cv::Scalar(1))), 3);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "CV_32F")) << r.error;
  }
}

// ------------------------------------------------------------------ ground_removal
// A table seen by a tilted camera: d = p1 y + p2 (a plane in 3D), with a box of constant
// disparity standing on it.
constexpr double kP1 = 0.15, kP2 = 12.0;
const cv::Rect kBox(140, 100, 40, 50);
cv::Mat table_with_box(double noise, int seed = 3) {
  cv::Mat d(240, 320, CV_32F);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, float(noise));
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) d.at<float>(y, x) = float(kP1 * y + kP2) + n(rng);
  d(kBox).setTo(60);
  return d;
}

const gf::MetricStats* metric(const gf::RunResult& r, const std::string& name) {
  for (const auto& [k, m] : r.report.metrics)
    if (k == name || (k.size() > name.size() && k.compare(k.size() - name.size() - 1, std::string::npos, "." + name) == 0))
      return &m;
  return nullptr;
}

TEST(GroundRemovalNode, VDisparityKeepsTheBoxRemovesTheTableAndRecordsTheLine) {
  auto node = runner("ground_removal");
  node.params("{method: v_disparity, threshold: 1.5}");
  node.push<gf::Disparity>("disparity", disparity_of(table_with_box(0.3)), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("disparity").size(), 1u);
  const auto& out = node.outputs("disparity")[0].get<gf::Disparity>();
  EXPECT_EQ(valid_in(out.disparity, kBox), kBox.area());
  EXPECT_LT(valid_count(out.disparity) - kBox.area(), 20) << "table left over";
  EXPECT_FLOAT_EQ(out.disparity.at<float>(120, 160), 60);
  EXPECT_EQ(out.frame_id, "cam");
  EXPECT_DOUBLE_EQ(out.baseline_m, 0.1);
  const auto* p1 = metric(r, "ground_p1");
  const auto* p2 = metric(r, "ground_p2");
  ASSERT_TRUE(p1 && p2) << "metrics ground_p1 / ground_p2 recorded";
  EXPECT_NEAR(p1->mean, kP1, 0.002);
  EXPECT_NEAR(p2->mean, kP2, 0.2);
  const auto* support = metric(r, "ground_support");
  ASSERT_TRUE(support);
  EXPECT_GT(support->mean, 0.9);
  // The mask: 255 on the table, 0 on the box.
  ASSERT_EQ(node.outputs("mask").size(), 1u);
  const auto& mask = node.outputs("mask")[0].get<gf::Image>();
  EXPECT_EQ(mask.encoding, "mono8");
  EXPECT_EQ(mask.mat.at<std::uint8_t>(120, 160), 0);
  EXPECT_EQ(mask.mat.at<std::uint8_t>(200, 40), 255);
  EXPECT_GT(cv::countNonZero(mask.mat), 320 * 240 - kBox.area() - 20);
  for (const auto& l : node.logs()) EXPECT_NE(l.level, gf::LogLevel::Warn) << l.message;
}

TEST(GroundRemovalNode, ThePlaneMethodKeepsTheBoxAndRemovesTheTable) {
  auto node = runner("ground_removal");
  node.params("{method: plane, distance: 0.008}");
  node.push<gf::Disparity>("disparity", disparity_of(table_with_box(0.05)), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& out = node.outputs("disparity")[0].get<gf::Disparity>();
  EXPECT_EQ(valid_in(out.disparity, kBox), kBox.area());
  EXPECT_LT(valid_count(out.disparity) - kBox.area(), 200) << "table left over";
  const auto* support = metric(r, "ground_support");
  ASSERT_TRUE(support);
  EXPECT_GT(support->mean, 0.9);
  for (const auto& l : node.logs()) EXPECT_NE(l.level, gf::LogLevel::Warn) << l.message;
}

TEST(GroundRemovalNode, NoGroundGivesAnAllUnknownMapAndAWarning) {
  cv::Mat noise(240, 320, CV_32F);
  cv::RNG rng(11);
  rng.fill(noise, cv::RNG::UNIFORM, 1, 80);
  const cv::Mat none(240, 320, CV_32F, cv::Scalar(kNaN));
  for (const std::string method : {"v_disparity", "plane"})
    for (const cv::Mat* in : {static_cast<const cv::Mat*>(&none), static_cast<const cv::Mat*>(&noise)}) {
      SCOPED_TRACE(method + (in == &none ? ", all unknown" : ", noise"));
      auto node = runner("ground_removal");
      node.params("{method: " + method + "}");
      node.push<gf::Disparity>("disparity", disparity_of(in->clone()), 1).push<gf::Disparity>("disparity", disparity_of(in->clone()), 2);
      const auto r = node.run();
      ASSERT_TRUE(r.ok) << r.error;
      ASSERT_EQ(node.outputs("disparity").size(), 2u) << "a frame without ground is still a frame";
      for (const auto& p : node.outputs("disparity")) {
        EXPECT_EQ(p.get<gf::Disparity>().disparity.size(), cv::Size(320, 240));
        EXPECT_EQ(valid_count(p.get<gf::Disparity>().disparity), 0);
      }
      int warnings = 0;
      for (const auto& l : node.logs())
        if (l.level == gf::LogLevel::Warn && contains(l.message, "no ground found")) ++warnings;
      EXPECT_EQ(warnings, 2);
      EXPECT_FALSE(metric(r, "ground_p1")) << "no line: no line recorded";
      const auto* nf = metric(r, "ground_not_found");
      ASSERT_TRUE(nf);
      EXPECT_EQ(nf->count, 2);
    }
}

TEST(GroundRemovalNode, AnEmptyMapIsAClearError) {
  for (const std::string method : {"v_disparity", "plane"}) {
    auto node = runner("ground_removal");
    node.params("{method: " + method + "}");
    node.push<gf::Disparity>("disparity", disparity_of(cv::Mat()), 4);
    const auto r = node.run();
    EXPECT_FALSE(r.ok) << method;
    EXPECT_TRUE(contains(r.error, "input 'disparity' is an empty disparity map")) << r.error;
  }
}

TEST(GroundRemovalNode, ThePlaneMethodWithoutABaselineIsAClearError) {
  // No metric points without a baseline: an error, not a plane fitted to points at the origin.
  auto node = runner("ground_removal");
  node.params("{method: plane}");
  gf::Disparity d = disparity_of(table_with_box(0.05));
  d.baseline_m = 0;
  node.push<gf::Disparity>("disparity", d, 1);
  const auto r = node.run();
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.error, "input 'disparity' has no baseline")) << r.error;
}

// ------------------------------------------------------------------ morph_open
TEST(MorphOpenNode, RemovesThinLeftoversAndKeepsTheObject) {
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
  d(cv::Rect(100, 100, 30, 30)).setTo(40);
  d(cv::Rect(10, 50, 60, 2)).setTo(20);  // a strip 2 px high, as the ground leaves
  d(cv::Rect(200, 200, 2, 2)).setTo(25);
  auto node = runner("morph_open");
  node.params("{width: 5, height: 3}");
  node.push<gf::Disparity>("disparity", disparity_of(d), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& out = node.outputs("disparity")[0].get<gf::Disparity>();
  const int kept = valid_in(out.disparity, cv::Rect(100, 100, 30, 30));
  EXPECT_GE(kept, 880);
  EXPECT_EQ(valid_count(out.disparity), kept) << "the strip and the speck are gone";
  EXPECT_FLOAT_EQ(out.disparity.at<float>(115, 115), 40);
  EXPECT_EQ(out.frame_id, "cam");
  EXPECT_DOUBLE_EQ(out.focal_px, 300);
  // An element wider than the 30 px square removes it too.
  auto wide = runner("morph_open");
  wide.params("{width: 41, height: 3, shape: rect}");
  wide.push<gf::Disparity>("disparity", disparity_of(d), 1);
  ASSERT_TRUE(wide.run().ok);
  EXPECT_EQ(valid_count(wide.outputs("disparity")[0].get<gf::Disparity>().disparity), 0);
}

TEST(MorphOpenNode, AnEmptyMapIsAClearError) {
  auto node = runner("morph_open");
  node.push<gf::Disparity>("disparity", disparity_of(cv::Mat()), 2);
  const auto r = node.run();
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.error, "input 'disparity' is an empty disparity map")) << r.error;
}

// ------------------------------------------------------------------ region_growing
cv::Mat two_touching_boxes_and_a_border_one() {
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
  for (int y = 80; y < 160; ++y)
    for (int x = 60; x < 120; ++x) d.at<float>(y, x) = 40 + 0.05f * float(x - 60);  // a gentle ramp
  d(cv::Rect(120, 90, 50, 60)).setTo(50);  // touches the first, 7 px nearer
  d(cv::Rect(250, 20, 5, 5)).setTo(30);    // too small
  d(cv::Rect(0, 200, 20, 20)).setTo(35);   // on the border
  return d;
}

TEST(RegionGrowingNode, TouchingRegionsAtTwoDepthsSeparateAndTheBorderOneIsDropped) {
  auto node = runner("region_growing");
  node.params("{threshold: 2, min_area: 100}");
  node.push<gf::Disparity>("disparity", disparity_of(two_touching_boxes_and_a_border_one()), 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("regions").size(), 1u);
  const auto& dets = node.outputs("regions")[0].get<gf::Detections>();
  EXPECT_EQ(dets.frame_id, "cam");
  EXPECT_EQ(dets.image_size, cv::Size(320, 240));
  ASSERT_EQ(dets.items.size(), 2u);
  EXPECT_EQ(dets.items[0].box, cv::Rect2d(60, 80, 60, 80));
  EXPECT_EQ(dets.items[1].box, cv::Rect2d(120, 90, 50, 60));
  EXPECT_EQ(dets.items[0].label, "region");
  EXPECT_NEAR(dets.items[0].score, 40 + 0.05 * 29.5, 1e-3);  // score = mean disparity
  EXPECT_NEAR(dets.items[1].score, 50, 1e-6);
  ASSERT_EQ(dets.items[0].mask.size(), cv::Size(320, 240));
  EXPECT_EQ(cv::countNonZero(dets.items[0].mask), 80 * 60);
  EXPECT_EQ(cv::countNonZero(dets.items[1].mask), 50 * 60);
  EXPECT_EQ(cv::countNonZero(dets.items[0].mask & dets.items[1].mask), 0);
  EXPECT_NEAR(dets.items[1].rotated.size.area(), 50 * 60, 120);
  const auto* n = metric(r, "regions");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->mean, 2);
}

TEST(RegionGrowingNode, TheBorderRegionIsKeptWhenAskedAndAThresholdAboveTheStepMerges) {
  {
    auto node = runner("region_growing");
    node.params("{threshold: 2, min_area: 100, drop_border: false}");
    node.push<gf::Disparity>("disparity", disparity_of(two_touching_boxes_and_a_border_one()), 1);
    ASSERT_TRUE(node.run().ok);
    const auto& dets = node.outputs("regions")[0].get<gf::Detections>();
    ASSERT_EQ(dets.items.size(), 3u);
    EXPECT_EQ(dets.items[2].box, cv::Rect2d(0, 200, 20, 20));
  }
  {
    auto node = runner("region_growing");
    node.params("{threshold: 12, min_area: 100}");
    node.push<gf::Disparity>("disparity", disparity_of(two_touching_boxes_and_a_border_one()), 1);
    ASSERT_TRUE(node.run().ok);
    const auto& dets = node.outputs("regions")[0].get<gf::Detections>();
    ASSERT_EQ(dets.items.size(), 1u);
    EXPECT_EQ(cv::countNonZero(dets.items[0].mask), 80 * 60 + 50 * 60);
  }
  {
    // 4-connected: two squares meeting at one corner stay apart.
    cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
    d(cv::Rect(50, 50, 20, 20)).setTo(30);
    d(cv::Rect(70, 70, 20, 20)).setTo(30);
    for (const auto& [conn, expected] : {std::pair{4, 2u}, std::pair{8, 1u}}) {
      auto node = runner("region_growing");
      node.params("{min_area: 50, connectivity: " + std::to_string(conn) + "}");
      node.push<gf::Disparity>("disparity", disparity_of(d), 1);
      ASSERT_TRUE(node.run().ok);
      EXPECT_EQ(node.outputs("regions")[0].get<gf::Detections>().items.size(), expected) << conn;
    }
  }
  {
    auto node = runner("region_growing");
    node.params("{connectivity: 6}");
    node.push<gf::Disparity>("disparity", disparity_of(two_touching_boxes_and_a_border_one()), 1);
    EXPECT_THROW(node.run(), std::runtime_error) << "connectivity is 4 or 8";
  }
}

TEST(RegionGrowingNode, NoRegionGivesEmptyDetections) {
  auto node = runner("region_growing");
  node.params("{min_area: 100}");
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
  d(cv::Rect(10, 10, 5, 5)).setTo(20);  // smaller than min_area
  node.push<gf::Disparity>("disparity", disparity_of(d), 1)
      .push<gf::Disparity>("disparity", disparity_of(cv::Mat(240, 320, CV_32F, cv::Scalar(kNaN))), 2);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("regions").size(), 2u) << "an empty list, not a missing packet";
  for (const auto& p : node.outputs("regions")) {
    EXPECT_TRUE(p.get<gf::Detections>().items.empty());
    EXPECT_EQ(p.get<gf::Detections>().image_size, cv::Size(320, 240));
  }
  auto bad = runner("region_growing");
  bad.push<gf::Disparity>("disparity", disparity_of(cv::Mat()), 1);
  const auto e = bad.run();
  EXPECT_FALSE(e.ok);
  EXPECT_TRUE(contains(e.error, "input 'disparity' is an empty disparity map")) << e.error;
}

// ------------------------------------------------------------------ sift_database_match
const std::string kModels = std::string("[") + GRASPFLOW_SOURCE_DIR + "/graphs/models/rt100_cube.yml.gz, " +
                            GRASPFLOW_SOURCE_DIR + "/graphs/models/rt100_cylinder.yml.gz]";

TEST(SiftDatabaseMatchNode, AMissingModelFileIsALoadTimeError) {
  auto node = runner("sift_database_match");
  node.params("{models: [/nonexistent/rt100_cube.yml.gz]}");
  node.push<gf::Image>("image", image(cv::Mat(240, 320, CV_8U, cv::Scalar(128)), "mono8"), 1)
      .push<gf::Detections>("regions", gf::Detections{}, 1);
  try {
    node.run();
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "parameter 'models'")) << e.what();
    EXPECT_TRUE(contains(e.what(), "/nonexistent/rt100_cube.yml.gz")) << e.what();
  }
  auto none = runner("sift_database_match");
  none.push<gf::Image>("image", image(cv::Mat(240, 320, CV_8U, cv::Scalar(128)), "mono8"), 1)
      .push<gf::Detections>("regions", gf::Detections{}, 1);
  EXPECT_THROW(none.run(), std::runtime_error) << "models is required";
}

TEST(SiftDatabaseMatchNode, AFileThatIsNoModelIsAStartError) {
  const fs::path f = fs::temp_directory_path() / ("stereo_nodes_not_a_model_" + std::to_string(::getpid()) + ".yml");
  std::ofstream(f) << "%YAML:1.0\n---\nsomething: else\n";
  auto node = runner("sift_database_match");
  node.params("{models: ['" + f.string() + "']}");
  node.push<gf::Image>("image", image(cv::Mat(240, 320, CV_8U, cv::Scalar(128)), "mono8"), 1)
      .push<gf::Detections>("regions", gf::Detections{}, 1);
  const auto r = node.run();
  fs::remove(f);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.error, "parameter 'models'")) << r.error;
}

TEST(SiftDatabaseMatchNode, NoRegionsGiveEmptyOutputsWithTheShippedModels) {
  cv::Mat img(240, 320, CV_8U);
  cv::RNG(3).fill(img, cv::RNG::UNIFORM, 0, 255);
  auto node = runner("sift_database_match");
  node.params("{models: " + kModels + "}");
  gf::Detections none;
  none.image_size = img.size();
  none.frame_id = "triclops_optical";
  node.push<gf::Image>("image", image(img, "mono8"), 1).push<gf::Detections>("regions", none, 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("regions").size(), 1u);
  ASSERT_EQ(node.outputs("objects").size(), 1u);
  const auto& out = node.outputs("regions")[0].get<gf::Detections>();
  EXPECT_TRUE(out.items.empty());
  EXPECT_EQ(out.frame_id, "triclops_optical");
  EXPECT_EQ(out.image_size, img.size());
  EXPECT_TRUE(node.outputs("objects")[0].get<gf::ObjectPoses>().objects.empty());
}

TEST(SiftDatabaseMatchNode, AnUntexturedRegionIsNotNamedUnlessUnknownsAreKept) {
  const cv::Mat img(240, 320, CV_8U, cv::Scalar(90));
  gf::Detections regions;
  regions.image_size = img.size();
  gf::Detection d;
  d.label = "region";
  d.box = cv::Rect2d(100, 80, 60, 50);
  d.mask = cv::Mat::zeros(img.size(), CV_8U);
  d.mask(cv::Rect(100, 80, 60, 50)).setTo(255);
  regions.items.push_back(d);
  for (const bool keep : {false, true}) {
    auto node = runner("sift_database_match");
    node.params("{models: " + kModels + ", keep_unknown: " + (keep ? "true" : "false") + "}");
    node.push<gf::Image>("image", image(img, "mono8"), 1).push<gf::Detections>("regions", regions, 1);
    const auto r = node.run();
    ASSERT_TRUE(r.ok) << r.error;
    const auto& out = node.outputs("regions")[0].get<gf::Detections>();
    ASSERT_EQ(out.items.size(), keep ? 1u : 0u);
    if (keep) {
      EXPECT_EQ(out.items[0].label, "unknown");
      EXPECT_EQ(cv::countNonZero(out.items[0].mask), 60 * 50) << "the region's mask is passed on";
    }
    EXPECT_TRUE(node.outputs("objects")[0].get<gf::ObjectPoses>().objects.empty());
  }
}

// ------------------------------------------------------------------ box_model (in a graph: it needs frames)
// The camera 0.6 m above the table looking straight down (optical z = -z of base_link, optical
// x = base x, optical y = -base y), a box 0.06 x 0.04 x 0.10 m with its long side along x,
// footprint centred at (0.05, 0.02). From above only the top face is seen, at depth 0.5 m.
constexpr double kCamHeight = 0.6, kBoxH = 0.10, kBoxL = 0.06, kBoxW = 0.04, kBoxX = 0.05, kBoxY = 0.02;
constexpr double kF = 300, kB = 0.1;

struct BoxScene {
  gf::Disparity disparity;
  gf::Detections regions;
};
BoxScene g_box_scene;
std::mutex g_box_mu;
std::vector<gf::ObjectPoses> g_objects;
std::vector<gf::GraspTargets> g_targets;

BoxScene box_scene(const std::string& label = "cube", bool with_mask = true) {
  BoxScene s;
  cv::Mat d(240, 320, CV_32F, cv::Scalar(float(kF * kB / kCamHeight)));  // the table: 50 px
  cv::Mat mask(240, 320, CV_8U, cv::Scalar(0));
  const double z_top = kCamHeight - kBoxH;
  const gf::CameraModel cam = camera(kF);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      const Eigen::Vector3d q = cam.unproject(u, v, z_top);  // optical frame
      const double x = q.x(), y = -q.y();                      // base_link
      if (std::abs(x - kBoxX) <= kBoxL / 2 && std::abs(y - kBoxY) <= kBoxW / 2) {
        d.at<float>(v, u) = float(kF * kB / z_top);
        mask.at<std::uint8_t>(v, u) = 255;
      }
    }
  s.disparity = disparity_of(d, "cam");
  s.disparity.focal_px = kF;
  s.disparity.baseline_m = kB;
  gf::Detection det;
  det.label = label;
  det.score = 17;
  cv::Rect box = cv::boundingRect(mask);
  det.box = cv::Rect2d(box);
  if (with_mask) det.mask = mask;
  s.regions.items.push_back(det);
  s.regions.image_size = d.size();
  s.regions.frame_id = "cam";
  return s;
}

class BoxSceneSource : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("emits g_box_scene once");
    c.output<gf::Disparity>("disparity", "");
    c.output<gf::Detections>("regions", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    if (ctx.invocation() > 0) return ctx.close();
    ctx.emit("disparity", g_box_scene.disparity);
    ctx.emit("regions", g_box_scene.regions);
  }
};

class BoxProbe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("keeps the box model's outputs");
    c.input<gf::ObjectPoses>("objects", "");
    c.input<gf::GraspTargets>("targets", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::lock_guard<std::mutex> l(g_box_mu);
    g_objects.push_back(ctx.in<gf::ObjectPoses>("objects"));
    g_targets.push_back(ctx.in<gf::GraspTargets>("targets"));
  }
};

std::string box_graph(const std::string& box_params) {
  return R"(
graph: box_model_test
nodes:
  src: {type: box_scene_source}
  box: {type: box_model, params: )" +
         box_params + R"(}
  probe: {type: box_probe}
edges:
  - src.disparity -> box.disparity
  - src.regions -> box.regions
  - box.objects -> probe.objects
  - box.targets -> probe.targets
frames:
  - {parent: base_link, child: cam, translation: [0, 0, 0.6], quaternion: [1, 0, 0, 0]}
)";
}

struct BoxRun {
  bool loaded = false;
  std::string load_errors;
  gf::RunResult result;
};

BoxRun run_box(const std::string& box_params) {
  static gf::PluginRegistry reg;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<std::string> errors;
    reg.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
    reg.add_builtin({"box_scene_source", &BoxSceneSource::describe, &gf::create_node<BoxSceneSource>});
    reg.add_builtin({"box_probe", &BoxProbe::describe, &gf::create_node<BoxProbe>});
  });
  g_objects.clear();
  g_targets.clear();
  BoxRun r;
  const auto g = gf::load_graph_text(box_graph(box_params), "box_model_test.yaml", reg);
  for (const auto& d : g.diagnostics)
    if (d.severity == gf::Diagnostic::Severity::Error) r.load_errors += d.str() + "\n";
  if (!g.ok()) return r;
  r.loaded = true;
  gf::RunOptions opt;
  opt.threads = 1;
  opt.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
  r.result = gf::run_graph(*g.model, opt);
  return r;
}

TEST(BoxModelNode, AMetricBoxAndATopGraspInTheTargetFrame) {
  g_box_scene = box_scene();
  const auto r = run_box("{target_frame: base_link, surface_z: 0.0, gripper_length: 0.06, trim: 0.0}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_objects.size(), 1u);
  ASSERT_EQ(g_objects[0].objects.size(), 1u);
  EXPECT_EQ(g_objects[0].frame_id, "base_link");
  const auto& o = g_objects[0].objects[0];
  EXPECT_TRUE(o.metric);
  EXPECT_EQ(o.id, "cube");
  EXPECT_DOUBLE_EQ(o.confidence, 17);
  // The footprint to a pixel at 0.5 m (1.7 mm), the height exactly (one depth).
  EXPECT_NEAR(o.pose.translation().x(), kBoxX, 0.002);
  EXPECT_NEAR(o.pose.translation().y(), kBoxY, 0.002);
  EXPECT_NEAR(o.pose.translation().z(), kBoxH / 2, 1e-4);
  EXPECT_NEAR(o.size.x(), kBoxL, 0.004);
  EXPECT_NEAR(o.size.y(), kBoxW, 0.004);
  EXPECT_NEAR(o.size.z(), kBoxH, 1e-4);
  const double yaw = std::atan2(o.pose.linear()(1, 0), o.pose.linear()(0, 0));
  EXPECT_LT(std::abs(std::remainder(yaw, M_PI)), 2 * M_PI / 180) << "the long side is along x";
  // The grasp: h - z = 0.05 < 0.06 m fingers, so at the centroid ([Stereo-RT100] eq. 12); the
  // fingers close across the 4 cm side (along y), opened to the width and the margin.
  ASSERT_EQ(g_targets.size(), 1u);
  EXPECT_EQ(g_targets[0].frame_id, "base_link");
  ASSERT_EQ(g_targets[0].targets.size(), 1u);
  const auto& t = g_targets[0].targets[0];
  EXPECT_EQ(t.object_id, "cube");
  EXPECT_NEAR(t.pose.translation().z(), kBoxH / 2, 1e-4);
  EXPECT_NEAR(t.pose.translation().x(), kBoxX, 0.002);
  EXPECT_NEAR(t.pose.translation().y(), kBoxY, 0.002);
  EXPECT_NEAR(t.width, kBoxW + 0.01, 0.004);
  EXPECT_NEAR(std::abs(t.pose.linear().col(1).y()), 1, 1e-3) << "closing along y";
  EXPECT_NEAR(t.approach.z(), -1, 1e-12);
}

TEST(BoxModelNode, TheGraspHeightFollowsTheZPrimeRule) {
  g_box_scene = box_scene();
  // 4 cm fingers: h - z = 0.05 >= 0.04, so z' = h - gripper_length = 0.06 above the table.
  auto r = run_box("{target_frame: base_link, gripper_length: 0.04}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_targets.at(0).targets.size(), 1u);
  EXPECT_NEAR(g_targets[0].targets[0].pose.translation().z(), kBoxH - 0.04, 1e-4);
  EXPECT_NEAR(g_targets[0].targets[0].pose.translation().z(),
              st::grasp_height(g_objects[0].objects[0].size.z(), g_objects[0].objects[0].pose.translation().z(), 0.04), 1e-12);
  // The table 2 cm higher in base_link: the box is 8 cm tall above it, its centroid 4 cm; with
  // 6 cm fingers h - z = 0.04 < 0.06, the grasp at the centroid, 0.02 + 0.04 m.
  r = run_box("{target_frame: base_link, surface_z: 0.02, gripper_length: 0.06}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_NEAR(g_objects.at(0).objects.at(0).size.z(), kBoxH - 0.02, 1e-4);
  EXPECT_NEAR(g_targets.at(0).targets.at(0).pose.translation().z(), 0.02 + (kBoxH - 0.02) / 2, 1e-4);
}

TEST(BoxModelNode, LabelsAndWidthDecideWhichBoxesGetGrasps) {
  // A plain region (not named by the database) gets a box but no grasp.
  g_box_scene = box_scene("region");
  auto r = run_box("{target_frame: base_link}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_EQ(g_objects.at(0).objects.size(), 1u);
  EXPECT_TRUE(g_targets.at(0).targets.empty());
  // Only the labels asked for.
  g_box_scene = box_scene("cube");
  r = run_box("{target_frame: base_link, labels: [cylinder]}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_EQ(g_objects.at(0).objects.size(), 1u);
  EXPECT_TRUE(g_targets.at(0).targets.empty());
  // Wider than the stroke: no grasp.
  r = run_box("{target_frame: base_link, max_width: 0.03}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_TRUE(g_targets.at(0).targets.empty());
}

TEST(BoxModelNode, TheBiasModelIsAppliedAndABadOneIsAnErrorNamingBias) {
  const fs::path dir = fs::temp_directory_path() / ("stereo_nodes_bias_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  st::BiasModel m;
  m.coefficients(0, 0) = 0.003;   // x estimated 3 mm too far
  m.coefficients(1, 0) = -0.002;  // y 2 mm too near
  m.frame = "base_link";
  m.samples = 21;
  st::save_bias(m, (dir / "base.yml").string());
  m.frame = "world";
  st::save_bias(m, (dir / "world.yml").string());
  std::ofstream(dir / "bad.yml") << "%YAML:1.0\n---\nformat: something-else\n";
  g_box_scene = box_scene();
  {
    const auto r = run_box("{target_frame: base_link, trim: 0.0, bias: '" + (dir / "base.yml").string() + "'}");
    ASSERT_TRUE(r.loaded) << r.load_errors;
    ASSERT_TRUE(r.result.ok) << r.result.error;
    EXPECT_NEAR(g_objects.at(0).objects.at(0).pose.translation().x(), kBoxX - 0.003, 0.002);
    EXPECT_NEAR(g_objects.at(0).objects.at(0).pose.translation().y(), kBoxY + 0.002, 0.002);
  }
  {
    // Exactly the model's error taken off, whatever the box fit's own error.
    ASSERT_TRUE(run_box("{target_frame: base_link}").result.ok);
    const Eigen::Vector3d plain = g_objects.at(0).objects.at(0).pose.translation();
    ASSERT_TRUE(run_box("{target_frame: base_link, bias: '" + (dir / "base.yml").string() + "'}").result.ok);
    const Eigen::Vector3d biased = g_objects.at(0).objects.at(0).pose.translation();
    EXPECT_NEAR(plain.x() - biased.x(), 0.003, 1e-9);
    EXPECT_NEAR(plain.y() - biased.y(), -0.002, 1e-9);
    EXPECT_NEAR(plain.z() - biased.z(), 0, 1e-9);
  }
  {
    const auto r = run_box("{target_frame: base_link, bias: '" + (dir / "world.yml").string() + "'}");
    ASSERT_TRUE(r.loaded) << r.load_errors;
    EXPECT_FALSE(r.result.ok);
    EXPECT_TRUE(contains(r.result.error, "parameter 'bias'")) << r.result.error;
    EXPECT_TRUE(contains(r.result.error, "'world'")) << r.result.error;
    EXPECT_TRUE(contains(r.result.error, "'base_link'")) << r.result.error;
    EXPECT_TRUE(g_objects.empty()) << "nothing ran";
  }
  {
    const auto r = run_box("{target_frame: base_link, bias: '" + (dir / "bad.yml").string() + "'}");
    ASSERT_TRUE(r.loaded) << r.load_errors;
    EXPECT_FALSE(r.result.ok);
    EXPECT_TRUE(contains(r.result.error, "parameter 'bias'")) << r.result.error;
    EXPECT_TRUE(contains(r.result.error, "bad.yml")) << r.result.error;
  }
  {
    // A file that is not there: the loader's check of file parameters, before anything starts.
    const auto r = run_box("{target_frame: base_link, bias: '" + (dir / "missing.yml").string() + "'}");
    EXPECT_FALSE(r.loaded);
    EXPECT_TRUE(contains(r.load_errors, "parameter 'bias'")) << r.load_errors;
    EXPECT_TRUE(contains(r.load_errors, "missing.yml")) << r.load_errors;
  }
  fs::remove_all(dir);
}

TEST(BoxModelNode, ARegionWithoutAMaskIsAClearError) {
  g_box_scene = box_scene("cube", false);
  const auto r = run_box("{target_frame: base_link}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  EXPECT_FALSE(r.result.ok);
  EXPECT_TRUE(contains(r.result.error, "input 'regions'")) << r.result.error;
  EXPECT_TRUE(contains(r.result.error, "without a mask")) << r.result.error;
}

TEST(BoxModelNode, NoTransformToTheTargetFrameIsAClearErrorNamingBothFrames) {
  g_box_scene = box_scene();
  const auto r = run_box("{target_frame: rt100_base}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  EXPECT_FALSE(r.result.ok);
  EXPECT_TRUE(contains(r.result.error, "'cam'")) << r.result.error;
  EXPECT_TRUE(contains(r.result.error, "'rt100_base'")) << r.result.error;
}

TEST(BoxModelNode, NoRegionsAndTooSmallRegionsGiveEmptyOutputs) {
  g_box_scene = box_scene();
  g_box_scene.regions.items.clear();
  auto r = run_box("{target_frame: base_link}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_objects.size(), 1u) << "an empty list, not a missing packet";
  EXPECT_TRUE(g_objects[0].objects.empty());
  EXPECT_TRUE(g_targets.at(0).targets.empty());
  g_box_scene = box_scene();
  r = run_box("{target_frame: base_link, min_points: 100000}");
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_TRUE(g_objects.at(0).objects.empty());
}

}  // namespace
