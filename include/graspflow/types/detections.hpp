// 2D detections in an image.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow {

struct Detection {
  int class_id = -1;
  std::string label;
  double score = 0;
  cv::Rect2d box;          // axis-aligned, pixels
  cv::RotatedRect rotated;  // oriented box; size 0 when unknown
  cv::Mat mask;            // optional CV_8U mask of the image size
};

struct Detections {
  std::vector<Detection> items;
  cv::Size image_size;
  std::string frame_id;
};

}  // namespace graspflow
