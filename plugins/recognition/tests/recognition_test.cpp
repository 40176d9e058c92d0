#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "clustering.hpp"
#include "cube_scene.hpp"
#include "recognizer.hpp"
#include "textures.hpp"

namespace graspflow::recognition {
namespace {

using testdata::CubePose;
using testdata::TexturedCube;

// The model every test here uses: the cube turned 0..60 degrees in depth, 5 degree steps.
const ViewModel& cube_model() {
  static const ViewModel model = [] {
    const TexturedCube cube(1);
    ViewClusterer vc({}, {}, "cube", Eigen::Vector3d(0.1, 0.1, 0.1));
    for (int yaw = 0; yaw <= 60; yaw += 5) {
      TrainingImage t;
      cv::cvtColor(cube.render({static_cast<double>(yaw), 0, 1, {}}, {}, &t.mask), t.grey, cv::COLOR_BGR2GRAY);
      t.name = std::to_string(yaw);
      vc.add(t);
    }
    return vc.model();
  }();
  return model;
}

struct Frame {
  cv::Mat grey;
  bool visible = false;
  cv::Point2d centre;  // centroid of the object's silhouette (what the model's centre stands for)
  double size = 0;     // sqrt of the silhouette area, pixels
  CubePose pose;
};

// A new view of the cube: yaw anywhere in the trained range (not on the 5 degree grid), turned in
// the image plane, smaller than in training, anywhere in the frame, on clutter, with noise and,
// in a third of the frames, an occluder hiding up to ~40% of it.
Frame positive(int i) {
  static const TexturedCube cube(1);
  cv::RNG rng(static_cast<std::uint64_t>(i + 1) * 0x9E3779B97F4A7C15ULL);  // decorrelated per frame
  CubePose pose{rng.uniform(0.0, 60.0), rng.uniform(-30.0, 30.0), rng.uniform(0.55, 0.9), {}};
  pose.shift = {rng.uniform(-70.0, 70.0), rng.uniform(-40.0, 40.0)};
  cv::Mat mask;
  cv::Mat bgr = cube.render(pose, testdata::procedural_texture(320, 240, static_cast<std::uint64_t>(5000 + i)), &mask);
  Frame f;
  f.pose = pose;
  const cv::Moments m = cv::moments(mask, true);
  f.centre = {m.m10 / m.m00, m.m01 / m.m00};
  f.size = std::sqrt(m.m00);
  if (i % 3 == 0) {
    const cv::Rect box = cv::boundingRect(mask);
    const int w = box.width * 2 / 5, h = box.height;
    const cv::Rect occ(i % 2 ? box.x : box.x + box.width - w, box.y, w, h);
    testdata::procedural_texture(occ.width, occ.height, static_cast<std::uint64_t>(9000 + i)).copyTo(bgr(occ));
    mask(occ).setTo(0);
  }
  f.visible = cv::countNonZero(mask) >= 0.5 * m.m00;
  testdata::add_noise(bgr, 4.0, static_cast<std::uint64_t>(i));
  cv::cvtColor(bgr, f.grey, cv::COLOR_BGR2GRAY);
  return f;
}

// No trained object: clutter, and in every other frame a cube with other textures.
Frame negative(int i) {
  cv::Mat bgr = testdata::procedural_texture(320, 240, static_cast<std::uint64_t>(7000 + i));
  if (i % 2 == 0) {
    const TexturedCube other(static_cast<std::uint64_t>(100 + i));
    cv::RNG rng(static_cast<std::uint64_t>(i + 1) * 0xC2B2AE3D27D4EB4FULL);
    bgr = other.render({rng.uniform(0.0, 60.0), rng.uniform(-30.0, 30.0), rng.uniform(0.55, 0.9), {}}, bgr);
  }
  testdata::add_noise(bgr, 4.0, static_cast<std::uint64_t>(i));
  Frame f;
  cv::cvtColor(bgr, f.grey, cv::COLOR_BGR2GRAY);
  return f;
}

TEST(Recognition, FindsTheObjectInNewViewsAndNothingWhereItIsAbsent) {
  Recognizer rec(cube_model(), RecognizerParams{});
  features::SiftExtractor sift;
  int visible = 0, found = 0, wrong_place = 0, negatives = 0, false_detections = 0;
  double centre_error = 0;
  const int n = 110;
  for (int i = 0; i < n; ++i) {
    const Frame f = positive(i);
    if (!f.visible) continue;
    ++visible;
    const auto r = rec.recognize(sift.detect(f.grey));
    if (r.empty()) continue;
    const double err = cv::norm(r.front().centre - f.centre);
    if (err <= 0.15 * f.size) {
      ++found;
      centre_error += err;
    } else {
      ++wrong_place;
      std::printf("frame %d: centre error %.1f px (size %.0f), inliers %zu, view %d yaw %.0f roll %.0f s %.2f\n", i, err, f.size,
                  r.front().hypothesis.inliers.size(), r.front().hypothesis.view, f.pose.yaw_deg, f.pose.roll_deg, f.pose.scale);
    }
  }
  for (int i = 0; i < n; ++i) {
    ++negatives;
    const auto r = rec.recognize(sift.detect(negative(i).grey));
    if (r.empty()) continue;
    ++false_detections;
    std::printf("false detection in frame %d: %zu inliers, e %.2f, scale %.2f, score %.2f\n", i,
                r.front().hypothesis.inliers.size(), r.front().hypothesis.error, r.front().scale, r.front().score);
  }
  std::printf("model: %zu views, %zu features; found %d/%d visible (%d elsewhere), mean centre error %.2f px; "
              "false detections %d/%d\n",
              cube_model().views.size(), cube_model().feature_count(), found, visible, wrong_place,
              centre_error / std::max(1, found), false_detections, negatives);
  ASSERT_GE(visible, 100);
  EXPECT_GE(found, 0.95 * visible);
  EXPECT_LT(false_detections, 0.01 * negatives);
}

TEST(Recognition, ReportsScaleAngleAndBoxOfAKnownPlacement) {
  Recognizer rec(cube_model(), RecognizerParams{});
  features::SiftExtractor sift;
  const TexturedCube cube(1);
  // Exactly a training view, turned by 20 degrees in the image and shrunk to 0.7.
  const CubePose pose{0, 20, 0.7, {10, -5}};
  cv::Mat mask, grey;
  cv::cvtColor(cube.render(pose, testdata::procedural_texture(320, 240, 42), &mask), grey, cv::COLOR_BGR2GRAY);
  const auto r = rec.recognize(sift.detect(grey));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].hypothesis.view, 0);
  EXPECT_NEAR(r[0].scale, 0.7, 0.03);
  EXPECT_NEAR(r[0].angle_deg, 20, 2.0);
  const cv::Moments m = cv::moments(mask, true);
  EXPECT_LT(cv::norm(r[0].centre - cv::Point2d(m.m10 / m.m00, m.m01 / m.m00)), 2.0);
  const cv::Rect truth = cv::boundingRect(mask);
  const cv::Rect2f box = r[0].bounds;
  EXPECT_GT((cv::Rect2f(truth) & box).area() / (cv::Rect2f(truth) | box).area(), 0.8) << "box IoU";
  EXPECT_EQ(r[0].proposed_centres.size(), r[0].hypothesis.inliers.size());
  EXPECT_GT(r[0].score, 0.3);
  EXPECT_LE(r[0].score, 1.0);
}

// A textured plane (12 cm, 0.5 m from a 640x480 camera, f = 500 px) turned `yaw_deg` in depth
// about its vertical axis through its centre, shifted in the image: the homography of that pose
// renders it, and the plane centre's projection is the truth.
struct TurnedPlane {
  cv::Mat grey, mask;
  cv::Point2d centre;
};
TurnedPlane turned_plane(double yaw_deg, cv::Point2d shift, std::uint64_t noise_seed) {
  static const cv::Mat tex = testdata::procedural_texture(256, 256, 77);
  const double f = 500, D = 0.5, side = 0.12, y = yaw_deg * CV_PI / 180;
  // Texture pixel (a, b) -> plane (X, Y) = ((a / 256 - 0.5) side, (b / 256 - 0.5) side) -> camera
  // R_y(yaw) (X, Y, 0) + (0, 0, D) -> pixel K p.
  const cv::Matx33d K(f, 0, 320 + shift.x, 0, f, 240 + shift.y, 0, 0, 1);
  const cv::Matx33d P(std::cos(y) * side / 256, 0, -0.5 * side * std::cos(y),  // columns: a, b, 1
                      0, side / 256, -0.5 * side,                               //
                      -std::sin(y) * side / 256, 0, D + 0.5 * side * std::sin(y));
  const cv::Matx33d H = K * P;
  TurnedPlane t;
  cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar::all(255));
  cv::warpPerspective(tex, bgr, cv::Mat(H), bgr.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::warpPerspective(cv::Mat(256, 256, CV_8U, cv::Scalar(255)), t.mask, cv::Mat(H), bgr.size(), cv::INTER_NEAREST);
  testdata::add_noise(bgr, 3.0, noise_seed);
  cv::cvtColor(bgr, t.grey, cv::COLOR_BGR2GRAY);
  const cv::Vec3d c = H * cv::Vec3d(128, 128, 1);
  t.centre = {c[0] / c[2], c[1] / c[2]};
  return t;
}

// Lowe 2004 §7.4's affine refinement: a plane seen 40-60 degrees turned in depth is foreshortened
// by cos(yaw) across, which a similarity averages over; the affine fit follows it, so the reported
// centre stays within 2% of the image diagonal (16 px) of the truth. Trained face-on, SIFT still
// matches up to 55 degrees (Lowe 2004 §4: repeatability falls off past 50 degrees); 60 degrees
// needs a second training view, at 30 degrees, as the view clustering of [ToF-handover] §II.B
// would make from an object spun in front of the camera (it starts a new view every ~20 degrees).
TEST(Recognition, AffineRefinementKeepsTheCentreOfAPlaneTurnedInDepth) {
  auto model_of = [](const std::vector<double>& yaws) {
    ViewClusterer vc({}, {}, "plane", Eigen::Vector3d(0.12, 0.12, 0.005));
    for (double yaw : yaws) {
      const TurnedPlane v = turned_plane(yaw, {0, 0}, 1);
      TrainingImage t;
      t.grey = v.grey;
      t.mask = v.mask;
      t.name = std::to_string(int(yaw));
      vc.add(t);
    }
    return vc.model();
  };
  const double limit = 0.02 * std::hypot(640.0, 480.0);
  features::SiftExtractor sift;
  double sum_affine = 0, sum_similarity = 0;
  for (const auto& [views, yaws] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{0}, {40, 45, 50, 55, -40, -50}}, {{0, 30}, {40, 50, 60, -60}}}) {
    const ViewModel model = model_of(views);
    RecognizerParams similarity;
    similarity.refine_affine = false;
    Recognizer with_affine(model, {}), with_similarity(model, similarity);
    std::printf("\nmodel trained at %s deg (%zu view(s))\n| yaw deg | shift px | affine: error px | inliers | similarity: error px | inliers |\n|---|---|---|---|---|---|\n",
                views.size() == 1 ? "0" : "0 and 30", model.views.size());
    int n = 0;
    for (double yaw : yaws) {
      const cv::Point2d shift(yaw > 0 ? 60 : -50, yaw > 50 ? -30 : 20);
      const TurnedPlane view = turned_plane(yaw, shift, static_cast<std::uint64_t>(100 + n++));
      const Features feats = sift.detect(view.grey);
      const auto a = with_affine.recognize(feats);
      const auto s = with_similarity.recognize(feats);
      ASSERT_EQ(a.size(), 1u) << "not found at yaw " << yaw;
      const double ea = cv::norm(a[0].centre - view.centre);
      const double es = s.empty() ? NAN : cv::norm(s[0].centre - view.centre);
      std::printf("| %.0f | (%.0f, %.0f) | %.1f | %zu | %.1f | %zu |\n", yaw, shift.x, shift.y, ea, a[0].hypothesis.inliers.size(),
                  es, s.empty() ? 0 : s[0].hypothesis.inliers.size());
      EXPECT_LT(ea, limit) << "yaw " << yaw;
      EXPECT_TRUE(a[0].hypothesis.affine.has_value());
      sum_affine += ea;
      sum_similarity += s.empty() ? 2 * limit : es;
    }
  }
  // And it is the refinement that does it: the similarity alone is worse over the set.
  EXPECT_LT(sum_affine, sum_similarity);
}

}  // namespace
}  // namespace graspflow::recognition
