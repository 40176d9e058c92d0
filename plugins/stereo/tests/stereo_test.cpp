// The stereo chain's functions on synthetic data with known answers: a textured pair shifted by a
// known disparity, a ground line with boxes on it, touching regions at two depths, point sets of
// known boxes, a known bias.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "box_model.hpp"
#include "plane_removal.hpp"
#include "segmentation.hpp"

namespace st = graspflow::stereo;
namespace fs = std::filesystem;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Mat texture(cv::Size s, int seed) {
  cv::Mat t(s, CV_8U);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0.8);
  return t;
}

// A table seen by a tilted camera: d = p1 y + p2, with a box region of constant disparity.
cv::Mat ground_scene(double p1, double p2, cv::Rect box, float box_d, double noise, int seed = 3) {
  cv::Mat d(240, 320, CV_32F);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, float(noise));
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) d.at<float>(y, x) = float(p1 * y + p2) + n(rng);
  d(box).setTo(box_d);
  return d;
}

int valid_in(const cv::Mat& d, cv::Rect r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += st::valid_disparity(d.at<float>(y, x));
  return n;
}
}  // namespace

TEST(StereoMatcher, SgbmAndBmFindAKnownShift) {
  // x_r = x_l - d: the right view is the left one moved d px to the left.
  const cv::Mat wide = texture({400, 240}, 7);
  const int d = 24;
  cv::Mat r(240, 320, CV_8U, cv::Scalar(0));
  for (int y = 0; y < 240; ++y)
    for (int x = d; x < 320; ++x) r.at<std::uint8_t>(y, x - d) = wide.at<std::uint8_t>(y, x);
  const cv::Mat l = wide(cv::Rect(0, 0, 320, 240)).clone();
  for (const std::string algo : {"sgbm", "bm"}) {
    st::MatcherParams p;
    p.algorithm = algo;
    p.num_disparities = 48;
    p.block_size = algo == "bm" ? 9 : 5;
    st::DisparityMatcher m(p);
    const cv::Mat out = m.compute(l, r);
    ASSERT_EQ(out.type(), CV_32F);
    std::vector<float> v;
    for (int y = 20; y < 220; ++y)
      for (int x = 80; x < 300; ++x)
        if (st::valid_disparity(out.at<float>(y, x))) v.push_back(out.at<float>(y, x));
    ASSERT_GT(v.size(), 30000u) << algo;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    EXPECT_NEAR(v[v.size() / 2], d, 0.2) << algo;
    // The left border, where the right view has no match, is unknown (NaN), not 0.
    EXPECT_TRUE(std::isnan(out.at<float>(120, 2))) << algo;
  }
}

TEST(StereoMatcher, BadParametersAndViewsAreClearErrors) {
  st::MatcherParams p;
  p.num_disparities = 50;
  EXPECT_THROW(st::DisparityMatcher{p}, std::invalid_argument);
  p.num_disparities = 64;
  p.block_size = 4;
  EXPECT_THROW(st::DisparityMatcher{p}, std::invalid_argument);
  p.block_size = 5;
  st::DisparityMatcher m(p);
  EXPECT_THROW(m.compute(cv::Mat(), cv::Mat()), std::invalid_argument);
  EXPECT_THROW(m.compute(cv::Mat(240, 320, CV_8U), cv::Mat(240, 300, CV_8U)), std::invalid_argument);
  EXPECT_THROW(m.compute(cv::Mat(240, 320, CV_8UC3), cv::Mat(240, 320, CV_8UC3)), std::invalid_argument);
}

TEST(StereoAverage, UnknownPixelsAreLeftOutAndOldFramesLeave) {
  st::DisparityAverager a(3, 2);
  cv::Mat f(1, 1, CV_32F);
  f.at<float>(0) = 10;
  a.add(f.clone());
  f.at<float>(0) = kNaN;
  cv::Mat out = a.add(f.clone());
  EXPECT_TRUE(std::isnan(out.at<float>(0))) << "one valid of two frames, min_valid 2";
  f.at<float>(0) = 30;
  out = a.add(f.clone());
  EXPECT_FLOAT_EQ(out.at<float>(0), 20);  // (10 + 30) / 2, the NaN left out
  f.at<float>(0) = 50;
  out = a.add(f.clone());  // the 10 left the window of 3
  EXPECT_FLOAT_EQ(out.at<float>(0), 40);
  EXPECT_EQ(a.size(), 3);
  EXPECT_THROW(st::DisparityAverager(0, 1), std::invalid_argument);
  EXPECT_THROW(st::DisparityAverager(3, 4), std::invalid_argument);
}

TEST(StereoGround, TheVDisparityLineIsFoundAndOnlyTheObjectsRemain) {
  const cv::Rect box(140, 100, 40, 50);
  const cv::Mat d = ground_scene(0.15, 12.0, box, 60, 0.3);
  st::GroundLineParams gp;
  gp.max_disparity = 80;
  const st::GroundLine line = st::fit_ground_line(d, gp);
  ASSERT_TRUE(line.found) << line.why;
  EXPECT_NEAR(line.p1, 0.15, 0.002);
  EXPECT_NEAR(line.p2, 12.0, 0.2);
  EXPECT_GT(line.support, 0.9);
  const cv::Mat objects = st::remove_ground(d, line, 1.5);
  EXPECT_EQ(valid_in(objects, box), box.area());
  EXPECT_LT(valid_in(objects, cv::Rect(0, 0, 320, 240)) - box.area(), 20) << "ground left over";
}

TEST(StereoGround, NoGroundIsSaidNotGuessed) {
  const cv::Mat none(240, 320, CV_32F, cv::Scalar(kNaN));
  st::GroundLineParams gp;
  st::GroundLine line = st::fit_ground_line(none, gp);
  EXPECT_FALSE(line.found);
  EXPECT_NE(line.why.find("no valid pixel"), std::string::npos) << line.why;
  // Uniform noise: no line holds a fifth of the pixels.
  cv::Mat noise(240, 320, CV_32F);
  cv::randu(noise, 1, 80);
  gp.max_disparity = 80;
  line = st::fit_ground_line(noise, gp);
  EXPECT_FALSE(line.found);
  EXPECT_NE(line.why.find("min_support"), std::string::npos) << line.why;
}

TEST(StereoGround, ThePclPlaneRemovesTheSameTable) {
  const cv::Rect box(140, 100, 40, 50);
  const cv::Mat d = ground_scene(0.15, 12.0, box, 60, 0.05);
  graspflow::CameraModel cam;
  cam.width = 320, cam.height = 240, cam.fx = cam.fy = 290, cam.cx = 159.5, cam.cy = 119.5;
  st::PlaneParams pp;
  const st::GroundPlane plane = st::fit_ground_plane(d, cam, 0.1, pp);
  ASSERT_TRUE(plane.found) << plane.why;
  EXPECT_GT(plane.support, 0.9);
  const cv::Mat objects = st::remove_plane(d, cam, 0.1, plane, 0.008);
  EXPECT_EQ(valid_in(objects, box), box.area());
  EXPECT_LT(valid_in(objects, cv::Rect(0, 0, 320, 240)) - box.area(), 200);
}

TEST(StereoOpen, TheEllipseRemovesThinLeftoversAndKeepsObjects) {
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
  d(cv::Rect(100, 100, 30, 30)).setTo(40);
  d(cv::Rect(10, 50, 60, 2)).setTo(20);  // a 2 px high strip, as ground noise leaves (wide along rows)
  d(cv::Rect(200, 200, 2, 2)).setTo(25);
  const cv::Mat out = st::open_disparity(d, 5, 3);
  // The ellipse rounds the square's corners (8 px) and removes all the rest.
  const int kept = valid_in(out, cv::Rect(100, 100, 30, 30));
  EXPECT_GE(kept, 880);
  EXPECT_EQ(valid_in(out, cv::Rect(0, 0, 320, 240)), kept);
  EXPECT_FLOAT_EQ(out.at<float>(110, 110), 40);
}

TEST(StereoRegions, TouchingObjectsAtDifferentDepthsSeparate) {
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN));
  // Two boxes that touch in the image, 6 px of disparity apart; a ramp inside the first.
  for (int y = 80; y < 160; ++y)
    for (int x = 60; x < 120; ++x) d.at<float>(y, x) = 40 + 0.05f * float(x - 60);
  d(cv::Rect(120, 90, 50, 60)).setTo(50);
  d(cv::Rect(250, 20, 5, 5)).setTo(30);    // too small
  d(cv::Rect(0, 200, 20, 20)).setTo(35);   // on the border
  st::RegionParams p;
  p.min_area = 100;
  const auto regions = st::grow_regions(d, p);
  ASSERT_EQ(regions.size(), 3u);
  EXPECT_EQ(regions[0].area, 80 * 60);
  EXPECT_EQ(regions[0].box, cv::Rect(60, 80, 60, 80));
  EXPECT_NEAR(regions[0].mean_disparity, 40 + 0.05 * 29.5, 1e-3);
  EXPECT_EQ(regions[1].area, 50 * 60);
  EXPECT_FALSE(regions[0].touches_border);
  EXPECT_TRUE(regions[2].touches_border);
  EXPECT_EQ(cv::countNonZero(regions[1].mask), 3000);
  // With a threshold above the step they merge.
  p.threshold = 12;
  EXPECT_EQ(st::grow_regions(d, p).size(), 2u);
}

namespace {
// Points on the visible faces of a box (top and the side facing -y), yaw about z.
std::vector<Eigen::Vector3d> box_points(Eigen::Vector3d centre, double yaw, double l, double w, double h, double step = 0.002) {
  std::vector<Eigen::Vector3d> pts;
  const Eigen::AngleAxisd R(yaw, Eigen::Vector3d::UnitZ());
  for (double a = -l / 2; a <= l / 2; a += step)
    for (double b = -w / 2; b <= w / 2; b += step) pts.push_back(centre + R * Eigen::Vector3d(a, b, h / 2));
  for (double a = -l / 2; a <= l / 2; a += step)
    for (double c = -h / 2; c <= h / 2; c += step) pts.push_back(centre + R * Eigen::Vector3d(a, -w / 2, c));
  return pts;
}
}  // namespace

TEST(StereoBox, MomentsGiveTheAxesAndTheTopGivesTheCentre) {
  const Eigen::Vector3d c(0.3, -0.1, 0.025);  // on a table at z = 0
  const auto pts = box_points(c, 30 * M_PI / 180, 0.12, 0.04, 0.05);
  st::BoxParams p;
  p.trim = 0.0;
  const auto b = st::fit_box(pts, p);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->yaw, 30 * M_PI / 180, 1.5 * M_PI / 180);
  EXPECT_NEAR(b->length, 0.12, 0.003);
  EXPECT_NEAR(b->width, 0.04, 0.003);
  EXPECT_NEAR(b->height, 0.05, 1e-9);
  EXPECT_NEAR((b->centroid - c).norm(), 0, 0.002);  // the points lie on a 2 mm grid
  // The top face's mean: the band's share of the side face pulls it a little.
  p.centroid = st::BoxParams::CentroidFrom::Top;
  const auto top = st::fit_box(pts, p);
  EXPECT_NEAR((top->centroid - c).norm(), 0, 0.003);
  // The mean of all points ([Stereo-RT100] eqs. 9–10): the side face pulls the centre towards it.
  p.centroid = st::BoxParams::CentroidFrom::All;
  const auto all = st::fit_box(pts, p);
  EXPECT_GT((all->centroid.head<2>() - c.head<2>()).norm(), 0.008);
}

TEST(StereoBox, ASquareFootprintOpensAcrossTheSideNotTheDiagonal) {
  const auto pts = box_points({0, 0, 0.0315}, 20 * M_PI / 180, 0.063, 0.063, 0.063);
  st::BoxParams p;
  p.trim = 0.0;
  const auto b = st::fit_box(pts, p);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->width, 0.063, 0.003);
  const double yaw_mod = std::fmod(b->yaw - 20 * M_PI / 180 + 2 * M_PI, M_PI / 2);
  EXPECT_LT(std::min(yaw_mod, M_PI / 2 - yaw_mod), 2.5 * M_PI / 180) << b->yaw * 180 / M_PI;
}

TEST(StereoBox, TooFewPointsOrNothingAboveTheTableIsNoBox) {
  std::string why;
  EXPECT_FALSE(st::fit_box({}, {}, &why));
  EXPECT_NE(why.find("min_points"), std::string::npos);
  std::vector<Eigen::Vector3d> flat(100, Eigen::Vector3d(0, 0, -0.01));
  EXPECT_FALSE(st::fit_box(flat, {}, &why));
  EXPECT_NE(why.find("surface"), std::string::npos) << why;
}

TEST(StereoBox, GraspHeightFollowsTheZPrimeRule) {
  // [Stereo-RT100] eq. 12 with 6 cm fingers: the 63 mm cube at its centroid, the 120 mm cylinder
  // 6 cm below its top.
  EXPECT_DOUBLE_EQ(st::grasp_height(0.063, 0.0315, 0.06), 0.0315);
  EXPECT_DOUBLE_EQ(st::grasp_height(0.12, 0.06, 0.06), 0.06);
  EXPECT_NEAR(st::grasp_height(0.20, 0.10, 0.06), 0.14, 1e-12);
}

TEST(StereoBox, PointsFromDisparityAreMetric) {
  graspflow::CameraModel cam;
  cam.width = 320, cam.height = 240, cam.fx = cam.fy = 300, cam.cx = 160, cam.cy = 120;
  cv::Mat d(240, 320, CV_32F, cv::Scalar(kNaN)), mask(240, 320, CV_8U, cv::Scalar(0));
  d.at<float>(120, 190) = 50;  // Z = 300 * 0.1 / 50 = 0.6, X = 30 / 300 * 0.6 = 0.06
  mask.at<std::uint8_t>(120, 190) = 255;
  mask.at<std::uint8_t>(10, 10) = 255;  // masked but unknown: skipped
  const auto pts = st::region_points(d, mask, cam, 0.1, Eigen::Isometry3d::Identity());
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_NEAR(pts[0].z(), 0.6, 1e-9);
  EXPECT_NEAR(pts[0].x(), 0.06, 1e-9);
}

TEST(StereoBias, AKnownLinearBiasIsFittedAndRemoved) {
  std::vector<Eigen::Vector3d> est, truth;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 7; ++j) {
      const Eigen::Vector3d t(0.25 + 0.04 * i, -0.16 + 0.04 * j, 0.03);
      // like [Stereo-RT100] eqs. 13–15: y + 5 mm, x + a share of the distance
      truth.push_back(t);
      est.push_back(t + Eigen::Vector3d(0.002 + 0.05 * t.x() + 0.02 * t.y(), 0.005, -0.001));
    }
  const st::BiasModel m = st::fit_bias(est, truth, "rt100_base");
  for (std::size_t k = 0; k < est.size(); ++k) EXPECT_LT((m.correct(est[k]) - truth[k]).norm(), 2e-4);
  const fs::path f = fs::temp_directory_path() / ("stereo_bias_" + std::to_string(::getpid()) + ".yml");
  st::save_bias(m, f.string());
  const st::BiasModel back = st::load_bias(f.string());
  EXPECT_EQ(back.frame, "rt100_base");
  EXPECT_EQ(back.samples, 21);
  EXPECT_LT((back.coefficients - m.coefficients).norm(), 1e-12);
  std::ofstream(f) << "%YAML:1.0\n---\nformat: something-else\n";
  EXPECT_THROW(st::load_bias(f.string()), std::runtime_error);
  fs::remove(f);
  EXPECT_THROW(st::load_bias(f.string()), std::runtime_error);
  EXPECT_THROW(st::fit_bias({est[0]}, {truth[0]}, "x"), std::invalid_argument);
}
