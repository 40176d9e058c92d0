// Local image features (keypoints + descriptors), e.g. SIFT.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow {

struct Features {
  std::vector<cv::KeyPoint> keypoints;  // full-image pixel coordinates, also when searched in a ROI
  cv::Mat descriptors;                  // one row per keypoint
  cv::Size image_size;
  cv::Rect roi;  // the region that was searched; empty: the whole image
  std::string frame_id;
};

}  // namespace graspflow
