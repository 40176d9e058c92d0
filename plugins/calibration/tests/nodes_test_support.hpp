// Shared by the node tests (nodes_test.cpp: undistort, rectify_test.cpp: rectify): the test
// lens and its rendered boards, calibration files in a temporary folder, corner residuals.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "board.hpp"
#include "calibration_file.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"
#include "synthetic_board.hpp"

namespace graspflow::calibration::nodes_test {

namespace fs = std::filesystem;
using graspflow::testing::NodeRunner;

inline const cv::Size kSize(320, 240);
inline const cv::Matx33d kK(300.0, 0, 161.3, 0, 302.0, 118.6, 0, 0, 1);
inline cv::Mat lens() { return (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0015, -0.001, 0.0); }

inline Board board_9x6() {
  Board b;
  b.grid = {9, 6};
  b.square = 0.02;
  return b;
}

// Board pose with the board's centre at `centre` (camera frame, m), rotated by `r`.
inline std::pair<cv::Vec3d, cv::Vec3d> pose_at(const Board& b, const cv::Vec3d& r, const cv::Vec3d& centre) {
  cv::Matx33d R;
  cv::Rodrigues(r, R);
  const cv::Vec3d mid((b.grid.width - 1) * b.square / 2, (b.grid.height - 1) * b.square / 2, 0);
  return {r, centre - R * mid};
}

// Near the centre, and tilted towards a corner of the image where the lens bends most.
inline std::vector<std::pair<cv::Vec3d, cv::Vec3d>> lens_poses(const Board& b) {
  return {pose_at(b, {0.15, -0.2, 0.05}, {0.005, 0.0, 0.28}), pose_at(b, {0.3, 0.25, -0.1}, {-0.025, -0.018, 0.31})};
}

// Rendered once per process (ctest runs each test in a process of its own).
inline const std::vector<cv::Mat>& lens_views() {
  static const std::vector<cv::Mat> views = [] {
    std::vector<cv::Mat> v;
    for (const auto& [r, t] : lens_poses(board_9x6()))
      v.push_back(testing::render_board(board_9x6(), kK, lens(), kSize, r, t));
    return v;
  }();
  return views;
}

inline std::string temp_dir() {
  const fs::path d = fs::path(::testing::TempDir()) / "graspflow_calibration_nodes";
  fs::create_directories(d);
  return d.string();
}

inline CameraCalibration lens_calibration() {
  CameraCalibration c;
  c.image_size = kSize;
  c.K = cv::Mat(kK).clone();
  c.dist = lens();
  return c;
}

inline std::string write_lens_file(const std::string& name, bool ros) {
  const CameraCalibration c = lens_calibration();
  const std::string path = temp_dir() + "/" + name;
  ros ? write_ros_camera_info(c, path) : write_opencv_yaml(c, path);
  return path;
}

inline std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

inline Image image_of(const cv::Mat& grey, const std::string& encoding) {
  Image img;
  img.encoding = encoding;
  img.frame_id = "lab_camera_optical";
  if (encoding == "bgr8")
    cv::cvtColor(grey, img.mat, cv::COLOR_GRAY2BGR);
  else
    img.mat = grey;
  return img;
}

struct Residual {
  double rms = 0, max = 0;
};

inline Residual residual(const std::vector<cv::Point2f>& found, const std::vector<cv::Point2f>& truth) {
  Residual r;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const double d = cv::norm(found[i] - truth[i]);
    r.rms += d * d;
    r.max = std::max(r.max, d);
  }
  r.rms = std::sqrt(r.rms / static_cast<double>(found.size()));
  return r;
}

inline std::vector<cv::Point2f> project(const Board& b, const cv::Vec3d& r, const cv::Vec3d& t, const cv::Matx33d& K,
                                        const cv::Mat& dist = cv::Mat()) {
  std::vector<cv::Point2f> p;
  cv::projectPoints(b.object_points(), r, t, K, dist, p);
  return p;
}

inline cv::Matx33d matrix_of(const CameraModel& m) { return {m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1}; }

inline std::string error_of(NodeRunner& runner) {
  try {
    const auto r = runner.run();
    return r.ok ? "" : r.error;
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

}  // namespace graspflow::calibration::nodes_test
