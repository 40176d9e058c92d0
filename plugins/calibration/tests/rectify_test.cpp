// rectify through the real plugin (NodeRunner): a rendered pair of two known cameras, rectified
// with cv::stereoRectify of their true R and T, against the true rectified projections; OpenCV's
// real stereo photographs with a calibration computed here; bad files and images.
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "nodes_test_support.hpp"

namespace graspflow::calibration::nodes_test {
namespace {

// A stereo calibration file in the key layout of `graspflow calibrate stereo`; without the
// rectification when `rectify` is false.
struct Stereo {
  cv::Size left_size = kSize, right_size = kSize;
  cv::Mat K1, D1, K2, D2, R, T, R1, R2, P1, P2, Q;
};

// Squares of 18 px or more: on smaller ones the detector itself is off by over 0.1 px.
Board stereo_board() {
  Board b = board_9x6();
  b.square = 0.03;
  return b;
}

void compute_rectification(Stereo& s) {
  cv::stereoRectify(s.K1, s.D1, s.K2, s.D2, s.left_size, s.R, s.T, s.R1, s.R2, s.P1, s.P2, s.Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
}

std::string write_stereo_file(const std::string& name, const Stereo& s, bool rectify = true, bool with_R = true) {
  const std::string path = temp_dir() + "/" + name;
  cv::FileStorage f(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  f << "image_width_left" << s.left_size.width << "image_height_left" << s.left_size.height;
  f << "image_width_right" << s.right_size.width << "image_height_right" << s.right_size.height;
  f << "camera_matrix_left" << s.K1 << "distortion_left" << s.D1 << "camera_matrix_right" << s.K2 << "distortion_right"
    << s.D2;
  if (with_R) f << "R" << s.R;
  cv::Mat E, F, left_T_right = cv::Mat::eye(4, 4, CV_64F);
  const cv::Mat t = s.T;
  const cv::Mat tx = (cv::Mat_<double>(3, 3) << 0, -t.at<double>(2), t.at<double>(1), t.at<double>(2), 0,
                      -t.at<double>(0), -t.at<double>(1), t.at<double>(0), 0);
  E = tx * s.R;
  F = s.K2.inv().t() * E * s.K1.inv();
  // x_right = R x_left + T, so the right camera's pose in the left frame is the inverse.
  cv::Mat(s.R.t()).copyTo(left_T_right(cv::Rect(0, 0, 3, 3)));
  cv::Mat(-s.R.t() * s.T).copyTo(left_T_right(cv::Rect(3, 0, 1, 3)));
  f << "T" << s.T << "E" << E << "F" << F << "rms" << 0.0 << "epipolar_error_mean" << 0.0 << "epipolar_error_max"
    << 0.0;
  f << "baseline" << cv::norm(s.T) << "board" << stereo_board().describe() << "views" << 2 << "calibration_time"
    << utc_now_iso8601();
  f << "left_T_right" << left_T_right;
  if (rectify) f << "R1" << s.R1 << "R2" << s.R2 << "P1" << s.P1 << "P2" << s.P2 << "Q" << s.Q;
  return path;
}

// render_board at twice the size, area-averaged down: 6x6 samples per pixel, so that the corners
// the detector finds are the render's and not its sampling's.
cv::Mat render_fine(const Board& b, const cv::Mat& K, const cv::Mat& dist, const cv::Vec3d& r, const cv::Vec3d& t) {
  // Pixel u of the small image spans pixels 2u and 2u + 1 of the big one: centre 2u + 0.5.
  cv::Matx33d K2(K);
  K2(0, 0) *= 2, K2(1, 1) *= 2, K2(0, 2) = 2 * K2(0, 2) + 0.5, K2(1, 2) = 2 * K2(1, 2) + 0.5;
  cv::Mat small;
  cv::resize(testing::render_board(b, K2, dist, kSize * 2, r, t), small, kSize, 0, 0, cv::INTER_AREA);
  return small;
}

// Two slightly different cameras 8 cm apart, the right one turned a little.
Stereo rendered_rig() {
  Stereo s;
  s.K1 = (cv::Mat_<double>(3, 3) << 300, 0, 158.7, 0, 301, 121.2, 0, 0, 1);
  s.D1 = (cv::Mat_<double>(1, 5) << -0.12, 0.04, 0.0008, -0.0005, 0);
  s.K2 = (cv::Mat_<double>(3, 3) << 296, 0, 163.1, 0, 297.5, 117.9, 0, 0, 1);
  s.D2 = (cv::Mat_<double>(1, 5) << -0.10, 0.03, -0.0006, 0.0004, 0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.03, 0.015), s.R);
  s.T = (cv::Mat_<double>(3, 1) << -0.08, 0.002, 0.001);
  compute_rectification(s);
  return s;
}

std::vector<std::pair<cv::Vec3d, cv::Vec3d>> stereo_poses(const Board& b) {
  return {pose_at(b, {0.1, -0.15, 0.03}, {0.04, 0.0, 0.5}), pose_at(b, {-0.25, 0.3, 0.1}, {0.03, 0.02, 0.55})};
}

// The board in the right camera: x_right = R x_left + T.
std::pair<cv::Vec3d, cv::Vec3d> in_camera(const cv::Mat& R, const cv::Mat& T, const cv::Vec3d& r, const cv::Vec3d& t) {
  cv::Mat Rb;
  cv::Rodrigues(r, Rb);
  cv::Vec3d r2;
  cv::Rodrigues(cv::Mat(R * Rb), r2);
  const cv::Mat t2 = R * cv::Mat(t) + T;
  return {r2, cv::Vec3d(t2.at<double>(0), t2.at<double>(1), t2.at<double>(2))};
}

struct RowAgreement {
  double mean = 0, max = 0;
};

RowAgreement rows(const std::vector<cv::Point2f>& l, const std::vector<cv::Point2f>& r) {
  RowAgreement a;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const double d = std::abs(l[i].y - r[i].y);
    a.mean += d / static_cast<double>(l.size());
    a.max = std::max(a.max, d);
  }
  return a;
}

TEST(Rectify, RenderedPairLandsOnCommonRowsAtTheTrueProjection) {
  const Board b = stereo_board();
  const Stereo s = rendered_rig();
  NodeRunner runner("rectify", {GRASPFLOW_PLUGIN_DIR});
  runner.params("{stereo: '" + write_stereo_file("rig.yaml", s) + "'}");
  const auto poses = stereo_poses(b);
  std::vector<std::pair<cv::Mat, cv::Mat>> raw;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto [r, t] = poses[i];
    const auto [r2, t2] = in_camera(s.R, s.T, r, t);
    raw.emplace_back(render_fine(b, s.K1, s.D1, r, t), render_fine(b, s.K2, s.D2, r2, t2));
    const auto ts = static_cast<Timestamp>(i + 1);
    runner.push<Image>("left", image_of(raw.back().first, "mono8"), ts)
        .push<Image>("right", image_of(raw.back().second, "mono8"), ts);
  }
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(runner.outputs("left").size(), poses.size());
  std::printf(
      "| rectify (rendered) | pose | rows before (mean / max) | rows after (mean / max) | left / right vs truth rms |\n"
      "|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Image& l = runner.outputs("left")[i].get<Image>();
    const Image& r = runner.outputs("right")[i].get<Image>();
    ASSERT_TRUE(l.camera && r.camera);
    EXPECT_DOUBLE_EQ(l.camera->fx, s.P1.at<double>(0, 0));
    EXPECT_DOUBLE_EQ(r.camera->cx, s.P2.at<double>(0, 2));
    EXPECT_DOUBLE_EQ(l.camera->cy, r.camera->cy);
    EXPECT_TRUE(l.camera->distortion.empty() && r.camera->distortion.empty());
    const auto bl = find_board(raw[i].first, b), br = find_board(raw[i].second, b);
    const auto al = find_board(l.mat, b), ar = find_board(r.mat, b);
    ASSERT_TRUE(bl && br && al && ar) << "pose " << i << ": board not found";
    // Truth: the board in each rectified camera frame (R1, R2), projected with P1, P2.
    const auto [r0, t0] = poses[i];
    const auto [rl, tl] = in_camera(s.R1, cv::Mat::zeros(3, 1, CV_64F), r0, t0);
    const auto [rr0, tr0] = in_camera(s.R, s.T, r0, t0);
    const auto [rr, tr] = in_camera(s.R2, cv::Mat::zeros(3, 1, CV_64F), rr0, tr0);
    const Residual el = residual(*al, project(b, rl, tl, cv::Matx33d(s.P1(cv::Rect(0, 0, 3, 3)))));
    const Residual er = residual(*ar, project(b, rr, tr, cv::Matx33d(s.P2(cv::Rect(0, 0, 3, 3)))));
    const RowAgreement before = rows(*bl, *br), after = rows(*al, *ar);
    const Residual raw_l = residual(*bl, project(b, r0, t0, cv::Matx33d(s.K1), s.D1));
    const Residual raw_r = residual(*br, project(b, rr0, tr0, cv::Matx33d(s.K2), s.D2));
    std::printf("| | %zu | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f (raw %.3f / %.3f) |\n", i, before.mean, before.max,
                after.mean, after.max, el.rms, er.rms, raw_l.rms, raw_r.rms);
    EXPECT_GT(before.max, 2.0) << "the rig is nearly rectified already: it would not show a rectification";
    // Each corner is found to about 0.1 px (the raw column), so single rows differ by up to 3x
    // that; the mean is the rectification's.
    EXPECT_LT(after.mean, 0.2) << "pose " << i;
    EXPECT_LT(after.max, 0.4) << "pose " << i;
    EXPECT_LT(el.rms, 0.15);
    EXPECT_LT(er.rms, 0.15);
  }
}

TEST(Rectify, BadFilesAndImagesAreClearErrors) {
  Stereo s = rendered_rig();
  const Image grey = image_of(lens_views()[0], "mono8");
  auto node = [&](const std::string& file, const Image& left, const Image& right) {
    NodeRunner r("rectify", {GRASPFLOW_PLUGIN_DIR});
    r.params("{stereo: '" + file + "'}").push<Image>("left", left, 3).push<Image>("right", right, 3);
    return r;
  };
  Stereo wide = s;
  wide.right_size = {640, 480};
  auto a = node(write_stereo_file("sizes.yaml", wide, false), grey, grey);
  EXPECT_NE(error_of(a).find("failed to start: parameter 'stereo': " + temp_dir() +
                             "/sizes.yaml: no rectification (cameras of different sizes): left 320x240, right 640x480"),
            std::string::npos)
      << error_of(a);
  auto b = node(write_stereo_file("no_r.yaml", s, true, false), grey, grey);
  EXPECT_NE(error_of(b).find("no_r.yaml: 'R' (a 3x3 rotation) is missing"), std::string::npos) << error_of(b);
  auto c = node(write_text("not_stereo.yaml", "%YAML:1.0\n---\nimage_width: 320\n"), grey, grey);
  EXPECT_NE(error_of(c).find("not_stereo.yaml: 'image_width_left' / 'image_height_left' are missing"),
            std::string::npos)
      << error_of(c);
  const std::string good = write_stereo_file("rig.yaml", s);
  Image small = grey;
  cv::resize(grey.mat, small.mat, {160, 120});
  auto d = node(good, grey, small);
  EXPECT_NE(error_of(d).find("input 'right' is 160x120, the stereo calibration '" + good + "' is for 320x240 images"),
            std::string::npos)
      << error_of(d);
  auto e = node(good, Image{}, grey);
  EXPECT_NE(error_of(e).find("input 'left' is empty"), std::string::npos) << error_of(e);
  NodeRunner f("rectify", {GRASPFLOW_PLUGIN_DIR});
  f.push<Image>("left", grey, 1).push<Image>("right", grey, 1);
  EXPECT_NE(error_of(f).find("required parameter 'stereo' (string) is not set"), std::string::npos) << error_of(f);
}

// Real photographs: OpenCV's left01..14 / right01..14 (13 pairs; Debian's opencv-doc). The pair
// is calibrated here (intrinsics of each camera, then cv::stereoCalibrate), then rectified by the
// node; the board's corners must then share rows.
TEST(Rectify, RealStereoPhotographsShareRowsAfterwards) {
  const fs::path dir(GRASPFLOW_OPENCV_SAMPLES);
  if (!fs::exists(dir / "left01.jpg")) GTEST_SKIP() << "no " << dir.string() << " (apt-get install opencv-doc)";
  Board b;
  b.grid = {9, 6};
  b.square = 0.025;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  std::vector<cv::Mat> left_images, right_images;
  std::vector<std::string> names;
  for (int i = 1; i <= 14; ++i) {
    char l[16], r[16];
    std::snprintf(l, sizeof l, "left%02d.jpg", i);
    std::snprintf(r, sizeof r, "right%02d.jpg", i);
    if (!fs::exists(dir / l) || !fs::exists(dir / r)) continue;  // the set has no pair 10
    const cv::Mat li = cv::imread((dir / l).string(), cv::IMREAD_GRAYSCALE),
                  ri = cv::imread((dir / r).string(), cv::IMREAD_GRAYSCALE);
    if (li.empty() || ri.empty()) continue;
    const auto cl = find_board(li, b), cr = find_board(ri, b);
    if (!cl || !cr) continue;
    object.push_back(b.object_points());
    left.push_back(*cl);
    right.push_back(*cr);
    left_images.push_back(li);
    names.push_back(l);
    right_images.push_back(ri);
  }
  ASSERT_GE(left.size(), 12u) << "the board was not found in most pairs";
  ASSERT_EQ(names[0], "left01.jpg");
  Stereo s;
  s.left_size = s.right_size = left_images[0].size();
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(object, left, s.left_size, s.K1, s.D1, rv, tv);
  cv::calibrateCamera(object, right, s.right_size, s.K2, s.D2, rv, tv);
  cv::Mat E, F;
  const double rms = cv::stereoCalibrate(object, left, right, s.K1, s.D1, s.K2, s.D2, s.left_size, s.R, s.T, E, F,
                                         cv::CALIB_USE_INTRINSIC_GUESS);
  compute_rectification(s);

  NodeRunner runner("rectify", {GRASPFLOW_PLUGIN_DIR});
  runner.params("{stereo: '" + write_stereo_file("opencv_pair.yaml", s) + "'}");
  for (std::size_t i = 0; i < left_images.size(); ++i) {
    const auto ts = static_cast<Timestamp>(i + 1);
    runner.push<Image>("left", image_of(left_images[i], "mono8"), ts)
        .push<Image>("right", image_of(right_images[i], "mono8"), ts);
  }
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(runner.outputs("left").size(), left_images.size());
  RowAgreement before_all, after_all, first;
  int found = 0;
  for (std::size_t i = 0; i < left_images.size(); ++i) {
    const auto al = find_board(runner.outputs("left")[i].get<Image>().mat, b);
    const auto ar = find_board(runner.outputs("right")[i].get<Image>().mat, b);
    if (i == 0) {
      ASSERT_TRUE(al && ar) << names[0] << ": the board was not found after rectification";
    }
    if (!al || !ar) continue;
    const RowAgreement before = rows(left[i], right[i]), after = rows(*al, *ar);
    if (i == 0) first = after;
    before_all.mean += before.mean, after_all.mean += after.mean, ++found;
    before_all.max = std::max(before_all.max, before.max), after_all.max = std::max(after_all.max, after.max);
  }
  ASSERT_GE(found, 11) << "the board was not found in most rectified pairs";
  before_all.mean /= found, after_all.mean /= found;
  std::printf(
      "| rectify (OpenCV's photographs) | stereo rms | rows before (mean / max) | rows after (mean / max) | pair 01 "
      "after |\n"
      "|---|---|---|---|---|\n| %d of %zu pairs | %.3f px | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |\n",
      found, left_images.size(), rms, before_all.mean, before_all.max, after_all.mean, after_all.max, first.mean,
      first.max);
  EXPECT_LT(rms, 1.0);
  EXPECT_LT(first.mean, 0.5) << "left01.jpg / right01.jpg";
  EXPECT_LT(after_all.mean, 0.5);
}

}  // namespace
}  // namespace graspflow::calibration::nodes_test
