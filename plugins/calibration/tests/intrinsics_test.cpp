// Intrinsics against a known camera (rendered boards, exact distortion) and on real photographs
// (OpenCV's chessboard set from Debian's opencv-doc); the calibration files round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibration_file.hpp"
#include "intrinsics.hpp"
#include "synthetic_board.hpp"

namespace graspflow::calibration {
namespace {

const cv::Matx33d kK(410.0, 0, 163.4, 0, 412.5, 117.2, 0, 0, 1);
const cv::Size kSize(320, 240);
cv::Mat true_dist() { return (cv::Mat_<double>(1, 5) << -0.22, 0.09, 0.0012, -0.0008, 0.0); }

Board board_8x5() {
  Board b;
  b.grid = {8, 5};
  b.square = 0.02;
  return b;
}

// 18 poses: the board's centre on a 3x3 grid over the image (corners and edges too, so the
// distortion is seen where it is strong), each tilted two ways by ~30 degrees, 0.40-0.44 m away.
std::vector<std::pair<cv::Vec3d, cv::Vec3d>> poses() {
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> p;
  for (int gy = -1; gy <= 1; ++gy)
    for (int gx = -1; gx <= 1; ++gx)
      for (int tilt = 0; tilt < 2; ++tilt) {
        const double s = tilt ? 1 : -1;
        const cv::Vec3d r(s * 0.5 * (gy == 0 ? 1 : -gy), s * 0.5 * (gx == 0 ? -1 : gx), 0.1 * gx);
        const double z = 0.40 + 0.02 * tilt;
        p.emplace_back(r, cv::Vec3d(0.06 * gx - 0.07, 0.045 * gy - 0.04, z));
      }
  return p;
}

// Rendered once per process: running the binary by hand renders them once for all tests (ctest
// runs each test in a process of its own).
std::vector<View> render_views(const Board& b) {
  std::vector<View> views;
  int i = 0;
  for (const auto& [r, t] : poses()) {
    const cv::Mat img = testing::render_board(b, kK, true_dist(), kSize, r, t);
    if (auto c = find_board(img, b)) views.push_back({"view" + std::to_string(i), *c});
    ++i;
  }
  return views;
}

const std::vector<View>& rendered_views(const Board& b) {
  static const std::vector<View> views = render_views(b);
  return views;
}

TEST(Intrinsics, RecoversTheRenderedCamera) {
  const Board b = board_8x5();
  const std::vector<View> views = rendered_views(b);
  ASSERT_GE(views.size(), 12u) << "the board was not found in most rendered views";
  const Intrinsics r = calibrate_intrinsics(views, kSize, b);
  // The bar: fx, fy within 0.5 %, principal point within 2 px.
  EXPECT_NEAR(r.K.at<double>(0, 0), kK(0, 0), 0.005 * kK(0, 0));
  EXPECT_NEAR(r.K.at<double>(1, 1), kK(1, 1), 0.005 * kK(1, 1));
  EXPECT_NEAR(r.K.at<double>(0, 2), kK(0, 2), 2.0);
  EXPECT_NEAR(r.K.at<double>(1, 2), kK(1, 2), 2.0);
  EXPECT_NEAR(r.dist.at<double>(0), -0.22, 0.03);
  EXPECT_LT(r.rms, 0.2);
  EXPECT_EQ(r.views_used(), static_cast<int>(views.size()));
  std::printf("rendered: %d views, RMS %.3f px, fx %.2f (true %.1f) fy %.2f (%.1f) cx %.2f (%.1f) cy %.2f (%.1f) k1 %.4f\n",
              r.views_used(), r.rms, r.K.at<double>(0, 0), kK(0, 0), r.K.at<double>(1, 1), kK(1, 1), r.K.at<double>(0, 2), kK(0, 2),
              r.K.at<double>(1, 2), kK(1, 2), r.dist.at<double>(0));
}

TEST(Intrinsics, AViewWithBadCornersIsLeftOut) {
  const Board b = board_8x5();
  std::vector<View> views = rendered_views(b);  // a copy: this test spoils one view
  ASSERT_GE(views.size(), 8u);
  for (cv::Point2f& p : views[3].corners) p += cv::Point2f(static_cast<float>(std::sin(p.x) * 3), static_cast<float>(std::cos(p.y) * 3));
  const Intrinsics r = calibrate_intrinsics(views, kSize, b);
  EXPECT_TRUE(r.views[3].rejected);
  EXPECT_EQ(r.views_used(), static_cast<int>(views.size()) - 1);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find(views[3].name + ":"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.warnings.size(), 1u) << "a good view was left out with the bad one";
  EXPECT_NEAR(r.K.at<double>(0, 0), kK(0, 0), 0.005 * kK(0, 0));
}

TEST(Intrinsics, TooFewViewsAndPoorCoverageAreSaid) {
  const Board b = board_8x5();
  std::vector<View> views = rendered_views(b);
  views.resize(3);
  try {
    calibrate_intrinsics(views, kSize, b);
    FAIL() << "calibrated from 3 views";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3 views with the board found; at least 5"), std::string::npos) << e.what();
  }
  // One pose, six times (slightly moved): the board covers the middle only.
  std::vector<View> same;
  for (int i = 0; i < 6; ++i) {
    const cv::Mat img = testing::render_board(b, kK, true_dist(), kSize, {0.05 * i, 0.1, 0}, {-0.07, -0.04, 0.6 + 0.01 * i});
    auto c = find_board(img, b);
    ASSERT_TRUE(c) << i;
    same.push_back({"same" + std::to_string(i), *c});
  }
  const Intrinsics r = calibrate_intrinsics(same, kSize, b);
  EXPECT_LT(r.coverage, 0.75);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("% of the image"), std::string::npos) << r.warnings.back();
}

// A half turn of the board about its normal must not change which board point corners[0] is
// (stereo pairs and hand-eye poses are matched corner by corner). On the same picture OpenCV's
// two detectors start from opposite ends; find_board's corners, and the sector-based detector's
// after canonical_corner_order, start at object point 0 whatever the turn.
TEST(Board, CornerOrderIsCanonicalUnderAHalfTurn) {
  const Board b = board_8x5();
  ASSERT_TRUE(b.orientation_is_unique());
  const testing::RenderCamera camera(kK, true_dist(), kSize);
  const std::vector<cv::Point3f> object = b.object_points();
  const cv::Vec3d mid(3.5 * b.square, 2 * b.square, 0), r0(0.25, -0.3, 0.05), t0(-0.07, -0.04, 0.42);
  cv::Matx33d R0;
  cv::Rodrigues(r0, R0);
  int reversed_sb = 0, views = 0;
  for (const double deg : {0.0, 6.0, 90.0, 174.0, 180.0, 186.0}) {
    // The board turned by `deg` about its normal through its middle.
    const double a = deg * CV_PI / 180;
    const cv::Matx33d Rz(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
    cv::Vec3d r;
    cv::Rodrigues(R0 * Rz, r);
    const cv::Vec3d t = t0 + R0 * (mid - Rz * mid);
    const cv::Mat img = camera.render(b, r, t);
    std::vector<cv::Point2f> truth;
    cv::projectPoints(object, r, t, kK, true_dist(), truth);
    const auto c = find_board(img, b);
    ASSERT_TRUE(c) << deg << " deg";
    EXPECT_LT(cv::norm(c->front() - truth.front()), 1.0) << deg << " deg: corners[0] is not object point 0";
    EXPECT_LT(cv::norm(c->back() - truth.back()), 1.0) << deg << " deg";
    std::vector<cv::Point2f> sb;
    ASSERT_TRUE(cv::findChessboardCornersSB(img, b.grid, sb)) << deg << " deg";
    if (cv::norm(sb.front() - truth.back()) < 1.0) ++reversed_sb;
    canonical_corner_order(img, b, sb);
    EXPECT_LT(cv::norm(sb.front() - truth.front()), 1.0) << deg << " deg, sector-based detector";
    ++views;
  }
  std::printf("half turns: the sector-based detector began at the far end in %d of %d views; all canonical after it\n",
              reversed_sb, views);
  EXPECT_GT(reversed_sb, 0) << "no view exercised the reordering";
  Board square_even = b, both_odd = b;
  square_even.grid = {8, 6};
  both_odd.grid = {7, 5};
  EXPECT_FALSE(square_even.orientation_is_unique());
  EXPECT_FALSE(both_odd.orientation_is_unique());
}

// Real photographs: OpenCV's left01..left14 (a real camera, 9x6 inner corners; Debian package
// opencv-doc, installed by setup.sh). Lens distortion, uneven light, boards at steep angles.
TEST(Intrinsics, CalibratesOnRealChessboardPhotographs) {
  const std::filesystem::path dir(GRASPFLOW_OPENCV_SAMPLES);
  if (!std::filesystem::exists(dir / "left01.jpg")) GTEST_SKIP() << "no " << dir.string() << " (apt-get install opencv-doc)";
  Board b;
  b.grid = {9, 6};
  b.square = 0.025;
  std::vector<View> views;
  cv::Size size;
  int images = 0;
  for (int i = 1; i <= 14; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    const cv::Mat img = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    ++images;
    size = img.size();
    if (auto c = find_board(img, b)) views.push_back({name, *c});
  }
  ASSERT_GE(images, 12);
  EXPECT_GE(views.size(), 11u) << "the board was not found in most photographs";
  const Intrinsics r = calibrate_intrinsics(views, size, b);
  std::printf("real photographs: %d of %d used, RMS %.3f px, fx %.1f fy %.1f cx %.1f cy %.1f k1 %.3f k2 %.3f\n", r.views_used(),
              images, r.rms, r.K.at<double>(0, 0), r.K.at<double>(1, 1), r.K.at<double>(0, 2), r.K.at<double>(1, 2),
              r.dist.at<double>(0), r.dist.at<double>(1));
  EXPECT_LT(r.rms, 0.5);
  // A 640x480 camera: square pixels, principal point near the centre, barrel distortion.
  EXPECT_NEAR(r.K.at<double>(0, 0) / r.K.at<double>(1, 1), 1.0, 0.01);
  EXPECT_NEAR(r.K.at<double>(0, 2), size.width / 2.0, 40);
  EXPECT_NEAR(r.K.at<double>(1, 2), size.height / 2.0, 40);
  EXPECT_LT(r.dist.at<double>(0), 0);
  // Leave-one-out: the intrinsics do not hinge on any single photograph (fx within 1 %).
  for (std::size_t skip = 0; skip < views.size(); skip += 3) {
    std::vector<View> rest = views;
    rest.erase(rest.begin() + static_cast<long>(skip));
    const Intrinsics o = calibrate_intrinsics(rest, size, b);
    EXPECT_NEAR(o.K.at<double>(0, 0), r.K.at<double>(0, 0), 0.01 * r.K.at<double>(0, 0)) << "without " << views[skip].name;
  }
}

TEST(CalibrationFile, OpenCvAndRosFilesRoundTrip) {
  CameraCalibration c;
  c.camera_name = "lab_camera";
  c.image_size = {640, 480};
  c.K = (cv::Mat_<double>(3, 3) << 589.37, 0, 320.5, 0, 589.37, 240.5, 0, 0, 1);
  c.dist = (cv::Mat_<double>(1, 5) << -0.1, 0.02, 0.001, -0.002, 0.0);
  c.rms = 0.42;
  c.board = "chessboard 8x5, 0.01 m";
  c.views = 14;
  c.date = "2026-12-16T12:00:00Z";
  const auto dir = std::filesystem::temp_directory_path() / "graspflow_calibration_file_test";
  std::filesystem::create_directories(dir);
  for (const bool ros : {false, true}) {
    const std::string path = (dir / (ros ? "camera_info.yaml" : "camera.yaml")).string();
    ros ? write_ros_camera_info(c, path) : write_opencv_yaml(c, path);
    const CameraCalibration back = read_calibration(path);
    EXPECT_EQ(back.camera_name, "lab_camera");
    EXPECT_EQ(back.image_size, c.image_size);
    EXPECT_LT(cv::norm(back.K, c.K), 1e-9) << path;
    EXPECT_LT(cv::norm(back.dist, c.dist), 1e-9) << path;
    EXPECT_EQ(back.rms, ros ? -1.0 : 0.42);
    if (!ros) {
      EXPECT_EQ(back.board, c.board);
    }
  }
  // Malformed files name themselves and what is wrong; a failed write leaves nothing.
  const std::string bad = (dir / "bad.yaml").string();
  {
    std::ofstream f(bad);
    f << "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 2, 3]\n";
  }
  try {
    read_calibration(bad);
    FAIL() << "read a 3-value camera matrix";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:4: 'camera_matrix' has 3 values, expected 9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_calibration((dir / "missing.yaml").string()), std::runtime_error);
  EXPECT_THROW(write_opencv_yaml(c, (dir / "no_such_folder" / "x.yaml").string()), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "no_such_folder"));
}

}  // namespace
}  // namespace graspflow::calibration
