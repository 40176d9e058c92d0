// Closed contours found in an image (pixel coordinates).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow {

struct Contours {
  std::vector<std::vector<cv::Point>> items;
  cv::Size image_size;
  std::string frame_id;
};

}  // namespace graspflow
