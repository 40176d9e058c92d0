// Stereo calibration against known rigs (rendered pairs from two distorted cameras; a 176x144
// mono16 "ToF" view with a 640x480 one) and on OpenCV's real stereo photographs, where the
// rectified images themselves are checked: the board's corners must lie on the same rows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include "stereo.hpp"
#include "synthetic_board.hpp"

namespace graspflow::calibration {
namespace {

namespace fs = std::filesystem;

// A rig: the right camera at `centre` (left camera's frame), turned by `rvec`; x_right = R x_left + T.
struct Rig {
  cv::Matx33d R;
  cv::Vec3d T;
  Rig(const cv::Vec3d& rvec, const cv::Vec3d& centre) {
    cv::Rodrigues(rvec, R);
    T = -(R * centre);
  }
};

double rotation_error_deg(const cv::Mat& R, const cv::Matx33d& truth) {
  return rotation_angle_deg(R * cv::Mat(truth).t());
}

struct Pairs {
  std::vector<BoardImage> left, right;
};

// Both cameras render every pose (given in the left camera's frame); `store` may turn an image
// into what a file would give back (the ToF's mono16).
template <class Store>
Pairs render_pairs(const Board& b, const testing::RenderCamera& left, const testing::RenderCamera& right,
                   const Rig& rig, const std::vector<std::pair<cv::Vec3d, cv::Vec3d>>& poses, Store store) {
  Pairs p;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto [rr, tr] = testing::pose_in(rig.R, rig.T, poses[i].first, poses[i].second);
    const std::string n = std::to_string(i);
    p.left.push_back({"left" + n, detect_board(store("left" + n, left.render(b, poses[i].first, poses[i].second)), b)});
    p.right.push_back({"right" + n, detect_board(store("right" + n, right.render(b, rr, tr)), b)});
  }
  return p;
}

Board board_8x5(double square) {
  Board b;
  b.grid = {8, 5};
  b.square = square;
  return b;
}

// (a) Two 640x480 cameras with different lenses, 0.06 m apart, about 2 degrees between them.
// At 320x240 each camera's principal point came out up to 1 px off, which alone turns the
// rig by ~0.15 deg; twice the pixels halve that.
const Rig kRigA({0.012, -0.034, 0.008},
                cv::Vec3d(0.0598, 0.003, -0.004) * (0.06 / cv::norm(cv::Vec3d(0.0598, 0.003, -0.004))));
const cv::Matx33d kKLeft(820.0, 0, 326.8, 0, 825.0, 234.4, 0, 0, 1), kKRight(804.0, 0, 316.4, 0, 806.2, 243.0, 0, 0, 1);
const cv::Size kSizeA(640, 480);

const Pairs& rendered_a() {
  static const Pairs pairs = [] {
    const testing::RenderCamera left(kKLeft, (cv::Mat_<double>(1, 5) << -0.22, 0.09, 0.0012, -0.0008, 0.0), kSizeA);
    const testing::RenderCamera right(kKRight, (cv::Mat_<double>(1, 5) << -0.18, 0.05, -0.0006, 0.0011, 0.0), kSizeA);
    const Board b = board_8x5(0.02);
    return render_pairs(b, left, right, kRigA, testing::board_poses(b, {0.03, 0.0, 0.5}, {0.06, 0.05}, 0.45),
                        [](const std::string&, const cv::Mat& m) { return m; });
  }();
  return pairs;
}

TEST(Stereo, RenderedPairRecoversBaselineAndRotation) {
  const Pairs& p = rendered_a();
  for (const bool refine : {false, true}) {
    StereoOptions o;
    o.refine_intrinsics = refine;
    const StereoResult r = calibrate_stereo(p.left, p.right, kSizeA, kSizeA, board_8x5(0.02), o);
    const StereoCalibration& c = r.calibration;
    const double dT = cv::norm(c.T - cv::Mat(kRigA.T)), dR = rotation_error_deg(c.R, kRigA.R);
    std::printf(
        "rendered pair, intrinsics %s: %d of %zu pairs, RMS %.3f px, baseline %.5f m (true 0.06), |T - truth| %.2f mm, "
        "rotation %.3f deg (true %.3f, error %.3f deg), epipolar error mean %.3f max %.3f px\n",
        refine ? "refined" : "fixed  ", c.views, p.left.size(), c.rms, c.baseline, dT * 1000, r.rotation_deg,
        rotation_angle_deg(cv::Mat(kRigA.R)), dR, c.epipolar_error_mean, c.epipolar_error_max);
    EXPECT_EQ(r.refined, refine);
    EXPECT_GE(c.views, 16) << "the board was not found in both images of most pairs";
    EXPECT_NEAR(c.baseline, 0.06, 0.001);
    EXPECT_LT(dT, 0.001);
    ASSERT_TRUE(c.rectified());
    EXPECT_LT(c.epipolar_error_mean, 0.2);
    if (!refine) continue;
    // The default (refined) meets the bar; the fixed one is printed for comparison.
    EXPECT_LT(dR, 0.1);
    EXPECT_NEAR(c.K_left.at<double>(0, 0), kKLeft(0, 0), 0.005 * kKLeft(0, 0));
    EXPECT_NEAR(c.K_right.at<double>(0, 0), kKRight(0, 0), 0.005 * kKRight(0, 0));
    // left_T_right takes the right camera's origin to its place in the left frame.
    const cv::Mat origin = c.left_T_right * (cv::Mat_<double>(4, 1) << 0, 0, 0, 1);
    EXPECT_LT(cv::norm(origin.rowRange(0, 3) - cv::Mat(-(kRigA.R.t() * kRigA.T))), 0.001);
    // The file round trips through the rectify node's reader; a failed write leaves nothing.
    const fs::path dir = fs::temp_directory_path() / ("graspflow_stereo_test_" + std::to_string(getpid()));
    fs::create_directories(dir);
    write_stereo_calibration(c, (dir / "rig.yaml").string());
    const StereoCalibration back = read_stereo_calibration((dir / "rig.yaml").string());
    ASSERT_TRUE(back.rectified());
    EXPECT_LT(cv::norm(back.P2, c.P2), 1e-9);
    EXPECT_LT(cv::norm(back.left_T_right, c.left_T_right), 1e-12);
    EXPECT_EQ(back.views, c.views);
    EXPECT_THROW(write_stereo_calibration(c, (dir / "no_such_folder" / "rig.yaml").string()), std::runtime_error);
    EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
    fs::remove_all(dir);
  }
}

// (a) with a ChArUco board, one pose half outside the right camera's view: pairs are matched by
// corner id, so a pair seen in part by one camera still counts with the corners both see.
TEST(Stereo, ChArUcoPairsMatchedByIdIncludingAPartialView) {
  Board b;
  b.pattern = Board::Pattern::Charuco;
  b.grid = {6, 4};
  b.square = 0.03;
  b.marker = 0.022;
  const testing::RenderCamera left(kKLeft, (cv::Mat_<double>(1, 5) << -0.22, 0.09, 0.0012, -0.0008, 0.0), kSizeA);
  const testing::RenderCamera right(kKRight, (cv::Mat_<double>(1, 5) << -0.18, 0.05, -0.0006, 0.0011, 0.0), kSizeA);
  auto poses = testing::board_poses(b, {0.03, 0.0, 0.5}, {0.06, 0.05}, 0.4);
  // The board near the left edge of both views: the right camera, 0.06 m further right, has
  // its left edge at x = -0.137 m at 0.5 m, and sees only part of a board spanning -0.21..-0.03 m.
  poses.emplace_back(cv::Vec3d(0.1, 0.2, 0.0), cv::Vec3d(-0.21, -0.06, 0.5));
  const Pairs p = render_pairs(b, left, right, kRigA, poses, [](const std::string&, const cv::Mat& m) { return m; });
  const StereoResult r = calibrate_stereo(p.left, p.right, kSizeA, kSizeA, b);
  const StereoCalibration& c = r.calibration;
  std::size_t fewest = 1000;
  for (const StereoPair& pair : r.pairs) fewest = std::min(fewest, pair.object.size());
  const double dT = cv::norm(c.T - cv::Mat(kRigA.T)), dR = rotation_error_deg(c.R, kRigA.R);
  std::printf(
      "rendered ChArUco pair: %d of %zu pairs (fewest corners in a pair %zu of 15), RMS %.3f px, |T - truth| "
      "%.2f mm, rotation error %.3f deg, epipolar error mean %.3f px\n",
      c.views, p.left.size(), fewest, c.rms, dT * 1000, dR, c.epipolar_error_mean);
  EXPECT_GE(c.views, 16);
  EXPECT_LT(fewest, 12u) << "the partial view was not used";
  // Corners matched to the wrong ids would put the rig degrees and centimetres off; the accuracy
  // bar itself is (a)'s.
  EXPECT_LT(dT, 0.001);
  EXPECT_LT(dR, 0.15);
  EXPECT_LT(c.epipolar_error_mean, 0.2);
}

// (b) OpenCV's real stereo photographs (left01..14, right01..14; no 10 in the set).
struct RealPairs {
  Pairs pairs;
  std::vector<cv::Mat> left, right;
};

const RealPairs& real_pairs(const Board& b) {
  static const RealPairs real = [&] {
    RealPairs r;
    const fs::path dir(GRASPFLOW_OPENCV_SAMPLES);
    for (int i = 1; i <= 14; ++i) {
      char l[16], rn[16];
      std::snprintf(l, sizeof l, "left%02d.jpg", i);
      std::snprintf(rn, sizeof rn, "right%02d.jpg", i);
      if (!fs::exists(dir / l) || !fs::exists(dir / rn)) continue;
      r.left.push_back(read_grey8((dir / l).string()));
      r.right.push_back(read_grey8((dir / rn).string()));
      r.pairs.left.push_back({l, detect_board(r.left.back(), b)});
      r.pairs.right.push_back({rn, detect_board(r.right.back(), b)});
    }
    return r;
  }();
  return real;
}

TEST(Stereo, CalibratesOnRealStereoPhotographs) {
  const fs::path dir(GRASPFLOW_OPENCV_SAMPLES);
  if (!fs::exists(dir / "left01.jpg") || !fs::exists(dir / "right01.jpg"))
    GTEST_SKIP() << "no " << dir.string() << " (apt-get install opencv-doc)";
  Board b96 = board_8x5(0.025);
  b96.grid = {9, 6};
  const RealPairs& real = real_pairs(b96);
  ASSERT_GE(real.left.size(), 12u);
  const cv::Size size = real.left.front().size();
  const StereoResult r = calibrate_stereo(real.pairs.left, real.pairs.right, size, size, b96);
  const StereoCalibration& c = r.calibration;
  std::printf(
      "real stereo photographs: %d of %zu pairs, RMS %.3f px, baseline %.4f m, rotation %.3f deg, epipolar error mean "
      "%.3f "
      "max %.3f px\n",
      c.views, real.left.size(), c.rms, c.baseline, r.rotation_deg, c.epipolar_error_mean, c.epipolar_error_max);
  EXPECT_GE(c.views, 12);
  ASSERT_TRUE(c.rectified());
  EXPECT_LT(c.epipolar_error_mean, 0.5);
  EXPECT_LT(c.rms, 0.5);
  // A horizontal rig: the baseline is almost all x.
  EXPECT_GT(std::abs(c.T.at<double>(0)), 0.99 * c.baseline);

  // The rectified images themselves: rectify each pair with the maps, find the board again, and
  // compare the rows of matching corners.
  cv::Mat lx, ly, rx, ry;
  cv::initUndistortRectifyMap(c.K_left, c.dist_left, c.R1, c.P1, size, CV_32FC1, lx, ly);
  cv::initUndistortRectifyMap(c.K_right, c.dist_right, c.R2, c.P2, size, CV_32FC1, rx, ry);
  double sum = 0, worst = 0;
  int n = 0;
  for (std::size_t i = 0; i < real.left.size(); ++i) {
    cv::Mat rl, rr;
    cv::remap(real.left[i], rl, lx, ly, cv::INTER_LINEAR);
    cv::remap(real.right[i], rr, rx, ry, cv::INTER_LINEAR);
    const auto cl = find_board(rl, b96), cr = find_board(rr, b96);
    if (!cl || !cr) continue;  // alpha 0 crops: a board near the edge may be cut
    for (std::size_t k = 0; k < cl->size(); ++k) {
      const double dy = std::abs((*cl)[k].y - (*cr)[k].y);
      sum += dy, worst = std::max(worst, dy), ++n;
    }
  }
  ASSERT_GT(n, 0);
  std::printf("  rectified images: %d corners found again, row difference mean %.3f px, max %.3f px\n", n, sum / n,
              worst);
  EXPECT_LT(sum / n, 0.5);
  EXPECT_LT(worst, 2.0);
}

// Intrinsics fixed, or refined in a second stereoCalibrate (the default): each pair left out in
// turn, its epipolar error under the calibration from the others.
TEST(Stereo, HeldOutRealPairsWithIntrinsicsFixedOrRefined) {
  const fs::path dir(GRASPFLOW_OPENCV_SAMPLES);
  if (!fs::exists(dir / "left01.jpg") || !fs::exists(dir / "right01.jpg"))
    GTEST_SKIP() << "no " << dir.string() << " (apt-get install opencv-doc)";
  Board b96 = board_8x5(0.025);
  b96.grid = {9, 6};
  const RealPairs& real = real_pairs(b96);
  ASSERT_GE(real.left.size(), 12u);
  const cv::Size size = real.left.front().size();
  double error[2] = {0, 0};
  for (const bool refine : {false, true}) {
    StereoOptions o;
    o.refine_intrinsics = refine;
    double held_out = 0, rms = 0;
    int folds = 0;
    for (std::size_t skip = 0; skip < real.left.size(); ++skip) {
      Pairs train = real.pairs;
      train.left.erase(train.left.begin() + static_cast<long>(skip));
      train.right.erase(train.right.begin() + static_cast<long>(skip));
      const auto test = match_pair(real.pairs.left[skip], real.pairs.right[skip]);
      if (!test) continue;
      const StereoResult f = calibrate_stereo(train.left, train.right, size, size, b96, o);
      held_out += epipolar_error(f.calibration, {*test}).mean;
      rms += f.calibration.rms;
      ++folds;
    }
    std::printf(
        "real photographs, leave one pair out, intrinsics %s: stereo RMS %.3f px, held-out epipolar error mean %.3f px "
        "(%d folds)\n",
        refine ? "refined" : "fixed  ", rms / folds, held_out / folds, folds);
    error[refine] = held_out / folds;
    EXPECT_LT(error[refine], 0.5);
  }
  // Why refining is the default; a margin for other OpenCV builds' rounding.
  EXPECT_LT(error[1], error[0] * 1.02);
}

// (c) [ToF-handover]'s pair: the ToF camera's 176x144 amplitude image (mono16, its values in a
// small part of the 16-bit range) and the 640x480 lab camera. Through the files and back, as the
// verb reads them; no rectification for images of different sizes.
TEST(Stereo, TofAndLabCameraOfDifferentSizes) {
  const cv::Size tof_size(176, 144), lab_size(640, 480);
  const cv::Matx33d K_tof(218.0, 0, 89.1, 0, 218.5, 71.6, 0, 0, 1), K_lab(600.0, 0, 318.3, 0, 601.0, 243.7, 0, 0, 1);
  const testing::RenderCamera tof(K_tof, (cv::Mat_<double>(1, 5) << -0.17, 0.08, 0.0005, -0.0004, 0.0), tof_size);
  const testing::RenderCamera lab(K_lab, (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.0008, -0.0005, 0.0), lab_size);
  const Rig rig({0.02, -0.05, 0.01}, {0.07, -0.01, 0.005});
  const Board b = board_8x5(0.035);
  const fs::path dir = fs::temp_directory_path() / ("graspflow_stereo_tof_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  int mono16 = 0;
  const Pairs p = render_pairs(b, tof, lab, rig, testing::board_poses(b, {0.0, 0.0, 0.7}, {0.06, 0.04}, 0.45),
                               [&](const std::string& name, const cv::Mat& img) {
                                 cv::Mat out = img;
                                 if (img.size() == tof_size)
                                   img.convertTo(out, CV_16U, 9.0, 500.0);  // amplitude 500..2800
                                 const std::string path = (dir / (name + ".png")).string();
                                 cv::imwrite(path, out);
                                 const cv::Mat back = read_grey8(path);
                                 mono16 += cv::imread(path, cv::IMREAD_ANYDEPTH).depth() == CV_16U;
                                 return back;
                               });
  EXPECT_EQ(mono16, static_cast<int>(p.left.size())) << "the ToF views were not stored as mono16";
  const StereoResult r = calibrate_stereo(p.left, p.right, tof_size, lab_size, b);
  const std::string out = (dir / "stereo.yaml").string();
  write_stereo_calibration(r.calibration, out);
  const StereoCalibration c = read_stereo_calibration(out);
  const double dT = cv::norm(c.T - cv::Mat(rig.T)), dR = rotation_error_deg(c.R, rig.R);
  std::printf(
      "ToF 176x144 mono16 + lab 640x480: %d of %zu pairs, RMS %.3f px, baseline %.4f m (true %.4f), |T - truth| %.2f "
      "mm, "
      "rotation error %.3f deg, epipolar line distance mean %.3f max %.3f px\n",
      c.views, p.left.size(), c.rms, c.baseline, cv::norm(rig.T), dT * 1000, dR, c.epipolar_error_mean,
      c.epipolar_error_max);
  EXPECT_GE(c.views, 14);
  EXPECT_LT(dT, 0.002);
  EXPECT_LT(dR, 0.2);
  EXPECT_LT(c.epipolar_error_mean, 0.2);
  EXPECT_EQ(c.left_size, tof_size);
  EXPECT_EQ(c.right_size, lab_size);
  EXPECT_FALSE(c.rectified());
  cv::FileStorage f(out, cv::FileStorage::READ);
  EXPECT_TRUE(f["R1"].empty() && f["P1"].empty() && f["Q"].empty()) << "a rectification for cameras of different sizes";
  EXPECT_FALSE(f["left_T_right"].empty());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("no rectification"), std::string::npos) << r.notes.back();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspflow::calibration
