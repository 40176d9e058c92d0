// Hand-eye calibration on synthetic chains with a known answer: robot poses that keep an 8x5 board
// in a 640x480 camera's view, the board's corners projected through the true transforms (exact,
// then with 0.15 px of corner noise), for both setups. Every method is checked against the truth,
// and the scoring picks a solution that is as good as the best.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "hand_eye.hpp"  // Eigen before OpenCV's Eigen header
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace graspflow::calibration {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double rx, double ry, double rz) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

struct Chain {
  Eigen::Isometry3d X, Z;
  std::vector<HandEyeView> views;
};

const cv::Mat K = (cv::Mat_<double>(3, 3) << 1364, 0, 319.5, 0, 1364, 239.5, 0, 0, 1);
const cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);

std::vector<cv::Point3f> board_points() {
  std::vector<cv::Point3f> p;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 8; ++c) p.emplace_back(0.01f * c, 0.01f * r, 0.f);
  return p;
}

// Camera poses orbiting the board centre (tilt up to ~25 deg, turned about the optical axis),
// 0.4-0.6 m away; the robot pose follows from the true X (and Z) of the setup.
Chain make_chain(HandEyeSetup setup, int n, double noise_px, unsigned seed) {
  Chain c;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, noise_px);
  // eye-in-hand: X = tool_T_cam (75 mm beside the flange axis, looking along it), Z = base_T_board.
  // eye-to-hand: X = base_T_cam (a camera 1 m up looking down), Z = tool_T_board.
  if (setup == HandEyeSetup::EyeInHand) {
    c.X = pose(0.075, 0.01, 0.03, 0.02, -0.03, 1.6);
    c.Z = pose(0.315, -0.53, 0.80, M_PI, 0.0, 0.1);
  } else {
    c.X = pose(0.5, 0.1, 1.3, M_PI, 0.05, -1.5);
    c.Z = pose(0.01, -0.02, 0.12, 0.1, -0.05, 0.3);
  }
  const auto object = board_points();
  const Eigen::Vector3d centre_board(0.035, 0.02, 0);
  for (int i = 0; i < n; ++i) {
    // cam_T_board: the board centre on the optical axis at distance d, tilted and turned.
    const double d = 0.5 + 0.1 * u(rng);
    Eigen::Isometry3d cam_T_board = pose(0.01 * u(rng), 0.01 * u(rng), d, 0.4 * u(rng), 0.4 * u(rng), 0.8 * u(rng));
    cam_T_board.translation() -= cam_T_board.linear() * centre_board;
    HandEyeView v;
    v.name = "view" + std::to_string(i);
    v.object = object;
    // eye-in-hand: Z = base_T_tool X cam_T_board; eye-to-hand: cam_T_board = X^-1 base_T_tool Z.
    v.base_T_tool = setup == HandEyeSetup::EyeInHand ? c.Z * cam_T_board.inverse() * c.X.inverse()
                                                     : c.X * cam_T_board * c.Z.inverse();
    cv::Mat R, t, rvec;
    cv::eigen2cv(Eigen::Matrix3d(cam_T_board.linear()), R);
    cv::eigen2cv(Eigen::Vector3d(cam_T_board.translation()), t);
    cv::Rodrigues(R, rvec);
    cv::projectPoints(object, rvec, t, K, dist, v.corners);
    for (cv::Point2f& p : v.corners) p += cv::Point2f(static_cast<float>(g(rng)), static_cast<float>(g(rng)));
    board_pose(v, K, dist);
    c.views.push_back(v);
  }
  return c;
}

struct Error {
  double mm, deg;
};
Error error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return {d.translation().norm() * 1000, rotation_deg(d.linear())};
}

// Exact chains: every method gives the truth. Noisy ones: the closed forms scatter (Andreff's and
// Li's linear solutions most), the reprojection refinement is chosen and is within the bar.
void check(HandEyeSetup setup, double noise, double max_mm, double max_deg) {
  const Chain c = make_chain(setup, 30, noise, 7);
  const HandEyeResult r = solve_hand_eye(c.views, setup, K, dist);
  ASSERT_EQ(r.solutions.size(), 8u);
  std::printf("%s, 30 views, corner noise %.2f px\n  %-11s %9s %9s %9s %9s %10s %10s\n", to_string(setup), noise, "method",
              "X mm", "X deg", "Z mm", "Z deg", "reproj px", "spread mm");
  double closed_form_best = 1e9;
  for (const HandEyeSolution& s : r.solutions) {
    ASSERT_TRUE(s.ok) << s.method << ": " << s.error;
    const Error ex = error(c.X, s.X), ez = error(c.Z, s.Z);
    std::printf("  %-11s %9.4f %9.4f %9.4f %9.4f %10.4f %10.4f\n", s.method.c_str(), ex.mm, ex.deg, ez.mm, ez.deg,
                s.reprojection_rms, s.spread_mm);
    if (noise == 0) {
      EXPECT_LT(ex.mm, 0.01) << s.method;
      EXPECT_LT(ex.deg, 0.001) << s.method;
      EXPECT_LT(ez.mm, 0.01) << s.method;
    }
    if (s.method != "refined") closed_form_best = std::min(closed_form_best, s.reprojection_rms);
  }
  const HandEyeSolution& chosen = r.chosen();
  std::printf("  chosen: %s\n", chosen.method.c_str());
  EXPECT_EQ(chosen.method, "refined");
  EXPECT_LE(chosen.reprojection_rms, closed_form_best + 1e-9);
  // Per-axis noise sigma: a corner's 2-D error has RMS sigma * sqrt(2).
  EXPECT_LT(chosen.reprojection_rms, noise * std::sqrt(2.0) * 1.1 + 0.01) << "the refined chain explains the corners to their noise";
  EXPECT_LT(error(c.X, chosen.X).mm, max_mm);
  EXPECT_LT(error(c.X, chosen.X).deg, max_deg);
  EXPECT_GT(r.rotation_range_deg, 20);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(HandEye, EyeInHandExactChainsGiveTheTruthByEveryMethod) { check(HandEyeSetup::EyeInHand, 0.0, 0.01, 0.001); }
TEST(HandEye, EyeToHandExactChainsGiveTheTruthByEveryMethod) { check(HandEyeSetup::EyeToHand, 0.0, 0.01, 0.001); }
TEST(HandEye, EyeInHandWithCornerNoiseIsWithinTheIssuesBar) { check(HandEyeSetup::EyeInHand, 0.15, 2.0, 0.2); }
TEST(HandEye, EyeToHandWithCornerNoiseIsWithinTheIssuesBar) { check(HandEyeSetup::EyeToHand, 0.15, 2.0, 0.2); }

TEST(HandEye, TooFewViewsAndAnUnknownMethodAreClearErrors) {
  const Chain c = make_chain(HandEyeSetup::EyeInHand, 2, 0, 1);
  try {
    solve_hand_eye(c.views, HandEyeSetup::EyeInHand, K, dist);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 views"), std::string::npos) << e.what();
  }
  const Chain d = make_chain(HandEyeSetup::EyeInHand, 5, 0, 1);
  HandEyeOptions o;
  o.method = "tsia";
  EXPECT_THROW(solve_hand_eye(d.views, HandEyeSetup::EyeInHand, K, dist, o), std::invalid_argument);
  o.method = "park";
  EXPECT_EQ(solve_hand_eye(d.views, HandEyeSetup::EyeInHand, K, dist, o).solutions.size(), 1u);
  EXPECT_THROW(parse_hand_eye_setup("eye_in_hand"), std::invalid_argument);
}

TEST(HandEye, PosesThatHardlyTurnAreWarnedAbout) {
  Chain c = make_chain(HandEyeSetup::EyeInHand, 6, 0, 3);
  // Same rotation at every view: translations only.
  for (HandEyeView& v : c.views) {
    v.base_T_tool.linear() = c.views.front().base_T_tool.linear();
    const Eigen::Isometry3d cam_T_board = (v.base_T_tool * c.X).inverse() * c.Z;
    cv::Mat R, t, rvec;
    cv::eigen2cv(Eigen::Matrix3d(cam_T_board.linear()), R);
    cv::eigen2cv(Eigen::Vector3d(cam_T_board.translation()), t);
    cv::Rodrigues(R, rvec);
    cv::projectPoints(v.object, rvec, t, K, dist, v.corners);
    board_pose(v, K, dist);
  }
  HandEyeOptions o;
  o.method = "andreff";
  const HandEyeResult r = solve_hand_eye(c.views, HandEyeSetup::EyeInHand, K, dist, o);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("at most"), std::string::npos);
}

}  // namespace
}  // namespace graspflow::calibration
