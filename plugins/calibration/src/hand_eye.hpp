// Hand-eye calibration: where a camera sits relative to the robot, from robot poses and the board
// poses the camera saw at them.
//
// eye-in-hand (the camera on the tool, the board fixed in the cell; [UR10e-binpick] §3.3):
//   base_T_tool_i * X * cam_T_board_i = Z for every view, X = tool_T_camera, Z = base_T_board.
// eye-to-hand (the camera fixed, the board held by the tool):
//   X^-1 * base_T_tool_i * Z = cam_T_board_i,  X = base_T_camera, Z = tool_T_board.
// Both are solved by the five AX = XB methods of cv::calibrateHandEye (X only; Z is then the mean
// of the per-view estimates) and by the two robot-world methods of cv::calibrateRobotWorldHandEye
// (AX = ZB: X and Z together), and "refined": the best of those polished by Levenberg-Marquardt on
// the reprojection error of every corner. Every solution is scored the same way, by how well it
// predicts the board in each image (reprojection RMS of the board's corners through X, Z and the
// robot pose) and by how much the per-view Z spread; the best is the one with the lowest
// reprojection. (On 30 synthetic views with 0.15 px corner noise the closed forms are 0.7-18 mm
// off, the refined one 0.03 mm: tests/hand_eye_test.cpp.)
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow::calibration {

enum class HandEyeSetup { EyeInHand, EyeToHand };
HandEyeSetup parse_hand_eye_setup(const std::string& text);  // "eye-in-hand" | "eye-to-hand"
const char* to_string(HandEyeSetup s);

struct HandEyeView {
  std::string name;                           // image, for messages
  Eigen::Isometry3d base_T_tool;              // robot pose at the picture (forward kinematics)
  std::vector<cv::Point3f> object;            // board points seen (board frame)
  std::vector<cv::Point2f> corners;           // and where (px)
  Eigen::Isometry3d cam_T_board;              // filled by board_pose()
  double pnp_rms = 0;                         // px
};

// The board's pose in the camera by PnP (iterative, refined by Levenberg-Marquardt); sets
// view.cam_T_board and view.pnp_rms.
void board_pose(HandEyeView& view, const cv::Mat& K, const cv::Mat& dist);

struct HandEyeSolution {
  std::string method;  // tsai, park, horaud, andreff, daniilidis, shah, li, refined
  bool ok = false;
  std::string error;   // when !ok
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
  double reprojection_rms = 0;  // px, board corners predicted through X, Z and the robot poses
  double spread_mm = 0, spread_deg = 0;  // RMS deviation of the per-view Z from Z
};

struct HandEyeResult {
  HandEyeSetup setup = HandEyeSetup::EyeInHand;
  std::vector<HandEyeSolution> solutions;  // every method, in the order above
  int best = -1;                           // index of the lowest reprojection RMS
  double rotation_range_deg = 0;           // largest rotation between two robot poses
  std::vector<std::string> warnings;
  const HandEyeSolution& chosen() const { return solutions.at(static_cast<std::size_t>(best)); }
};

struct HandEyeOptions {
  int min_views = 3;
  // Under this largest rotation between two views the problem is nearly degenerate (the
  // translation along the rotation axes is not observable): a warning.
  double min_rotation_range_deg = 20;
  // Only this method ("" or "auto": all, pick the best; "refined": all, then refined).
  std::string method;
};

// Views must have cam_T_board (board_pose). std::runtime_error with too few views or when no
// method gives a solution; std::invalid_argument for an unknown method.
HandEyeResult solve_hand_eye(const std::vector<HandEyeView>& views, HandEyeSetup setup, const cv::Mat& K, const cv::Mat& dist,
                             const HandEyeOptions& options = {});

// Rotation angle of a rotation, deg.
double rotation_deg(const Eigen::Matrix3d& R);

}  // namespace graspflow::calibration
