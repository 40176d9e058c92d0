// 2D detections in an image.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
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

// Where the line p + t u crosses `box`: the interval [t0, t1] of t (in units of |u|); t0 > t1 when
// the line misses the box. An oriented detection's box chord through its picking point is the
// part's extent along its axis.
inline std::pair<double, double> box_chord(const cv::Rect2d& box, const cv::Point2d& p, const cv::Point2d& u) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  const double lo[2] = {box.x, box.y}, hi[2] = {box.x + box.width, box.y + box.height}, pp[2] = {p.x, p.y},
               uu[2] = {u.x, u.y};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(uu[k]) < 1e-12) {
      if (pp[k] < lo[k] || pp[k] > hi[k]) return {1, 0};
      continue;
    }
    double a = (lo[k] - pp[k]) / uu[k], b = (hi[k] - pp[k]) / uu[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return {t0, t1};
}

}  // namespace graspflow
