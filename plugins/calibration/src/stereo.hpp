// Stereo calibration of two cameras that see the same board (a stereo head, or the ToF camera's
// amplitude image and the lab camera of [ToF-handover]): each camera's intrinsics (given, or by
// Zhang's method from its own images), then cv::stereoCalibrate for the right camera's pose in
// the left one's frame, cv::stereoRectify when both images have the same size, and the epipolar
// error of the board corners.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "board.hpp"
#include "calibration_file.hpp"
#include "intrinsics.hpp"

namespace graspflow::calibration {

// One camera's image of a pair: its file name (for the messages) and the board points found in
// it (nullopt: no board).
struct BoardImage {
  std::string name;
  std::optional<BoardPoints> points;
};

// The board points seen in both images of a pair, matched by their ids.
struct StereoPair {
  std::string left_name, right_name;
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> left, right;
};

// nullopt when either image has no board or they share fewer than kMinCharucoCorners points.
std::optional<StereoPair> match_pair(const BoardImage& left, const BoardImage& right);

struct StereoOptions {
  // Intrinsics to keep (read_calibration of a file); without them each camera is first
  // calibrated on its own from every one of its images that shows the board.
  std::optional<CameraCalibration> left_intrinsics, right_intrinsics;
  IntrinsicsOptions intrinsics;  // for the cameras calibrated here
  int min_pairs = 5;
  // Called for each pair left out (also when the calibration then fails), with the reason.
  std::function<void(const std::string&)> on_skipped;
  // After stereoCalibrate with the intrinsics fixed, a second run that refines both cameras'
  // intrinsics with the extrinsics (CALIB_USE_INTRINSIC_GUESS), when neither camera's are given
  // (stereoCalibrate fixes both or neither). Measured (tests/stereo_test.cpp): on rendered pairs
  // the rotation error fell from 0.107 to 0.063 deg; on OpenCV's real photographs the epipolar
  // error of each pair left out of the calibration fell from 0.136 to 0.131 px.
  bool refine_intrinsics = true;
};

struct EpipolarError {
  double mean = 0, max = 0;  // px
  int points = 0;
};

struct StereoResult {
  StereoCalibration calibration;           // what write_stereo_calibration() writes
  std::optional<Intrinsics> left, right;   // each camera's own calibration, when it was not given
  std::vector<StereoPair> pairs;           // the pairs used, in input order
  std::vector<EpipolarError> pair_errors;  // per used pair
  std::vector<std::string> skipped;        // pairs left out, each with the image and the reason
  std::vector<std::string> notes;          // warnings (per-camera calibration, no rectification)
  double rms_fixed = 0;                    // px, stereoCalibrate with the intrinsics fixed
  bool refined = false;                    // the intrinsics were refined in a second run
  double rotation_deg = 0;                 // angle of R
};

// std::invalid_argument naming both counts when they differ (pairs are taken by position).
void check_pair_counts(std::size_t left, std::size_t right);

// `left[i]` and `right[i]` are a pair. std::invalid_argument when the counts differ (naming
// both) or given intrinsics do not fit the images; std::runtime_error with too few images with
// the board in one camera, or fewer than min_pairs pairs with it in both.
StereoResult calibrate_stereo(const std::vector<BoardImage>& left, const std::vector<BoardImage>& right,
                              cv::Size left_size, cv::Size right_size, const Board& board,
                              const StereoOptions& options = {});

// Epipolar error of the pairs' corners under `c`. Rectified: |y_left - y_right| of the corners
// undistorted and rectified with R1, P1 and R2, P2. Otherwise (images of different sizes): the
// distance of each undistorted corner to the epipolar line of its match (F), in both images.
EpipolarError epipolar_error(const StereoCalibration& c, const std::vector<StereoPair>& pairs);

double rotation_angle_deg(const cv::Mat& R);
// The 4x4 rigid transform taking points in the right optical frame into the left's, from
// stereoCalibrate's x_right = R x_left + T.
cv::Mat left_T_right(const cv::Mat& R, const cv::Mat& T);

// OpenCV FileStorage YAML with the keys read_stereo_calibration() reads, through a temporary
// file and a rename. std::runtime_error naming the path.
void write_stereo_calibration(const StereoCalibration& c, const std::string& path);

}  // namespace graspflow::calibration
