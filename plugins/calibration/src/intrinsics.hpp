// Camera intrinsics by Zhang's method (cv::calibrateCamera over views of a planar board), with
// per-view residuals, outlier views rejected, and a check that the views cover the image.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "board.hpp"

namespace graspflow::calibration {

struct View {
  std::string name;                  // the image file, for the messages
  std::vector<cv::Point2f> corners;  // find_board()'s corners, or the points detect_board() found
  // The board point of each corner. Empty: every corner of the board, in object_points() order
  // (a chessboard or circle grid); a partial view (ChArUco) names its own, at least 6.
  std::vector<cv::Point3f> object = {};
};

// A view's board points: its own, or the whole board's.
std::vector<cv::Point3f> view_object_points(const View& v, const Board& board);

struct IntrinsicsOptions {
  int min_views = 5;
  // Distortion: 5 coefficients (k1 k2 p1 p2 k3, ROS plumb_bob) or the rational model's 8.
  bool rational = false;
  // A view whose RMS is over outlier_factor x the median view RMS (and over min_outlier_px) is
  // dropped and the calibration run again without it (bad detections, motion blur).
  double outlier_factor = 3.0;
  double min_outlier_px = 0.5;
  // The image is split into coverage_grid x coverage_grid cells; fewer than min_coverage of them
  // with a corner is a warning (the distortion far from the corners seen is extrapolated).
  int coverage_grid = 4;
  double min_coverage = 0.75;
};

struct ViewResidual {
  std::string name;
  double rms = 0;         // px, this view's reprojection error
  bool rejected = false;  // an outlier, not in the final calibration
};

struct Intrinsics {
  cv::Size image_size;
  cv::Mat K;     // 3x3 CV_64F
  cv::Mat dist;  // 1x5 or 1x8 CV_64F
  double rms = 0;  // px, over every corner of the views used
  std::vector<ViewResidual> views;
  double coverage = 0;  // fraction of the coverage cells with a corner
  std::vector<std::string> warnings;
  std::vector<cv::Mat> rvecs, tvecs;  // board poses of the views used, in views order
  int views_used() const;
};

// std::runtime_error (naming the numbers) with fewer than min_views views, or too few left
// after rejecting outliers; std::invalid_argument naming a view whose corners do not match its
// board points.
Intrinsics calibrate_intrinsics(const std::vector<View>& views, cv::Size image_size, const Board& board,
                                const IntrinsicsOptions& options = {});

// Reprojection RMS (px) of one view's corners for the given pose.
double view_rms(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& corners, const cv::Mat& rvec,
                const cv::Mat& tvec, const cv::Mat& K, const cv::Mat& dist);

}  // namespace graspflow::calibration
