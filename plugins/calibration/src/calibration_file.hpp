// Camera calibration files: OpenCV FileStorage YAML (what `graspflow calibrate` writes, with the
// board, RMS and date) and ROS camera_info YAML (camera_calibration_parsers' layout: image_width,
// image_height, camera_name, camera_matrix, distortion_model, distortion_coefficients,
// rectification_matrix, projection_matrix). Both are read back into the same struct.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "graspflow/types/camera_model.hpp"

namespace graspflow::calibration {

struct CameraCalibration {
  std::string camera_name = "camera";
  cv::Size image_size;
  cv::Mat K;     // 3x3 CV_64F
  cv::Mat dist;  // 1xN CV_64F (N = 4, 5, 8, 12 or 14)
  double rms = -1;       // px; -1: unknown (a ROS file has none)
  std::string board;     // Board::describe(); "" when unknown
  int views = 0;         // views used
  std::string date;      // ISO 8601, UTC
};

// Written to a temporary file next to `path`, then renamed: a failure leaves no file, or the old
// one. std::runtime_error naming the path.
void write_opencv_yaml(const CameraCalibration& c, const std::string& path);
void write_ros_camera_info(const CameraCalibration& c, const std::string& path);

// Reads either format (ROS when the file has `camera_matrix:` with `data:`, else OpenCV
// FileStorage). std::runtime_error naming the path and the missing or malformed key.
CameraCalibration read_calibration(const std::string& path);

// The pinhole model graph nodes attach to their images: K and distortion of the file.
CameraModel to_camera_model(const CameraCalibration& c);

// A stereo pair, as `graspflow calibrate stereo` writes it (OpenCV FileStorage YAML): both
// cameras, the right camera's pose in the left one's frame (x_right = R x_left + T) and, when
// the two images have the same size, cv::stereoRectify's rectification.
struct StereoCalibration {
  cv::Size left_size, right_size;
  cv::Mat K_left, dist_left, K_right, dist_right;  // 3x3, 1xN CV_64F
  cv::Mat R, T;                                    // 3x3, 3x1
  cv::Mat E, F;                                    // 3x3; empty when the file has none
  cv::Mat left_T_right;                            // 4x4; empty when the file has none
  // Rectification: R1, R2 (3x3) rotate each camera into the common rectified frame, P1, P2
  // (3x4) project into the rectified images, Q (4x4) maps (u, v, disparity) to 3D. All empty
  // when the file has none (cameras of different sizes).
  cv::Mat R1, R2, P1, P2, Q;
  double rms = -1, epipolar_error_mean = -1, epipolar_error_max = -1;  // px; -1: unknown
  double baseline = 0;                                                 // m (|T|); 0: unknown
  std::string board, date;
  int views = 0;
  bool rectified() const { return !P1.empty(); }
};

// std::runtime_error naming the path and the missing or malformed key.
StereoCalibration read_stereo_calibration(const std::string& path);

// The camera of a rectified image: P1 or P2's focal lengths and principal point, no distortion.
CameraModel rectified_camera_model(const cv::Mat& P, cv::Size size);

std::string utc_now_iso8601();

}  // namespace graspflow::calibration
