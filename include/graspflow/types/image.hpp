// Images: colour/grey (Image), metric depth (DepthImage) and stereo disparity (Disparity).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "graspflow/types/camera_model.hpp"

namespace graspflow {

struct Image {
  cv::Mat mat;                 // shared with every receiver: never write into it
  std::string encoding = "bgr8";  // bgr8, rgb8, mono8, mono16
  std::string frame_id;        // optical frame of the camera that took it
  std::optional<CameraModel> camera;
};

// Depth in metres along the optical axis, CV_32F; NaN or 0 where unknown.
struct DepthImage {
  cv::Mat depth;
  std::string frame_id;
  std::optional<CameraModel> camera;
};

// Disparity in pixels, CV_32F, of the left rectified image; NaN or <= 0 where unknown.
// Depth is Z = focal_px * baseline_m / d.
struct Disparity {
  cv::Mat disparity;
  double focal_px = 0;
  double baseline_m = 0;
  std::string frame_id;
  std::optional<CameraModel> camera;
};

}  // namespace graspflow
