// Reading the files the sources emit (images, depth images, calibrations) and naming the files
// the writers write: shared by the nodes, so every node reports a bad file the same way.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspflow/node.hpp"
#include "graspflow/types/camera_model.hpp"

namespace graspflow::io {

// A file that exists but cannot be decoded (corrupt, truncated, unsupported pixel type); the
// sources skip it with on_bad_file: skip. The message names the file.
class BadFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An image as stored: CV_8UC1 -> mono8, CV_16UC1 -> mono16, CV_8UC3 -> bgr8 (an alpha channel
// is dropped; 16-bit colour is scaled to 8 bits). mode "mono8" / "bgr8" converts. BadFile.
cv::Mat read_image(const std::string& path, const std::string& mode, std::string& encoding);

// Metric depth (CV_32F metres, NaN where unknown) from a one-channel file: 16-bit (PNG, TIFF)
// in millimetres with 0 = unknown, or 32-bit float (TIFF, EXR) in metres, unless `units` says
// "mm" or "m"; `scale` multiplies the result. Non-positive and non-finite values are unknown. BadFile.
cv::Mat read_depth_metres(const std::string& path, const std::string& units, double scale);

// The CameraModel of a calibration file (OpenCV FileStorage or ROS camera_info YAML);
// std::runtime_error naming the file and what is wrong with it.
CameraModel load_camera(const std::string& path);
// std::runtime_error when `size` (of the file `what`) is not the calibration's image size.
void check_camera_size(const CameraModel& cam, cv::Size size, const std::string& what, const std::string& calibration);

// Output file names: {frame} (the writer's frame counter, {frame:6} zero-padded to 6 digits),
// {timestamp} (ns; {timestamp:19} padded), {node} (the writer's node name). std::invalid_argument
// naming the pattern on an unknown or malformed placeholder.
class PathPattern {
 public:
  PathPattern() = default;
  explicit PathPattern(std::string pattern);
  std::string format(std::int64_t frame, Timestamp ts, const std::string& node) const;
  // True when the name changes per frame ({frame} or {timestamp}).
  bool per_frame() const { return per_frame_; }
  const std::string& text() const { return pattern_; }

 private:
  std::string pattern_;
  bool per_frame_ = false;
};

// Creates the parent folders of `file`; std::runtime_error naming the folder.
void make_parent_dirs(const std::string& file);
// Writes `bytes` to `file` through a temporary file in the same folder and a rename, so that a
// reader never sees half a file. std::runtime_error naming the file.
void write_file_atomically(const std::string& file, const std::vector<unsigned char>& bytes);

std::string lower_extension(const std::string& path);  // ".png"

}  // namespace graspflow::io
