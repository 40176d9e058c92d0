#include "hsv.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace graspflow::color {

HsvRange make_range(const std::vector<std::int64_t>& lower, const std::vector<std::int64_t>& upper) {
  const std::pair<const char*, const std::vector<std::int64_t>*> both[] = {{"lower", &lower}, {"upper", &upper}};
  for (const auto& [name, v] : both) {
    if (v->size() != 3)
      throw std::invalid_argument(std::string("parameter '") + name + "' needs 3 values [H, S, V], got " +
                                  std::to_string(v->size()));
    if ((*v)[0] < 0 || (*v)[0] > 179)
      throw std::invalid_argument(std::string("parameter '") + name + "': hue must be 0..179 (OpenCV's H = degrees / 2), got " +
                                  std::to_string((*v)[0]));
    for (int c = 1; c < 3; ++c)
      if ((*v)[static_cast<std::size_t>(c)] < 0 || (*v)[static_cast<std::size_t>(c)] > 255)
        throw std::invalid_argument(std::string("parameter '") + name + "': saturation and value must be 0..255");
  }
  for (int c = 1; c < 3; ++c)
    if (lower[static_cast<std::size_t>(c)] > upper[static_cast<std::size_t>(c)])
      throw std::invalid_argument(std::string("parameters 'lower'/'upper': ") + (c == 1 ? "saturation" : "value") +
                                  " lower bound is above the upper one (only hue may wrap)");
  HsvRange r;
  r.lower = cv::Scalar(static_cast<double>(lower[0]), static_cast<double>(lower[1]), static_cast<double>(lower[2]));
  r.upper = cv::Scalar(static_cast<double>(upper[0]), static_cast<double>(upper[1]), static_cast<double>(upper[2]));
  return r;
}

cv::Mat in_range(const cv::Mat& hsv, const HsvRange& r) {
  cv::Mat mask;
  if (r.lower[0] <= r.upper[0]) {
    cv::inRange(hsv, r.lower, r.upper, mask);
    return mask;
  }
  // Hue wraps: [lower_h, 179] or [0, upper_h], with the same saturation and value bounds.
  cv::Mat a, b;
  cv::inRange(hsv, r.lower, cv::Scalar(179, r.upper[1], r.upper[2]), a);
  cv::inRange(hsv, cv::Scalar(0, r.lower[1], r.lower[2]), r.upper, b);
  return a | b;
}

std::vector<Blob> segment(const cv::Mat& bgr, const SegmentParams& p, cv::Mat& mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat m = in_range(hsv, p.range);
  if (p.open_kernel > 0)
    cv::morphologyEx(m, m, cv::MORPH_OPEN, cv::getStructuringElement(p.kernel_shape, {p.open_kernel, p.open_kernel}));
  if (p.close_kernel > 0)
    cv::morphologyEx(m, m, cv::MORPH_CLOSE, cv::getStructuringElement(p.kernel_shape, {p.close_kernel, p.close_kernel}));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  std::vector<int> keep;
  for (int l = 1; l < n; ++l)
    if (stats.at<int>(l, cv::CC_STAT_AREA) >= p.min_area) keep.push_back(l);
  std::sort(keep.begin(), keep.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  if (!p.keep_all && keep.size() > 1) keep.resize(1);
  mask = cv::Mat::zeros(m.size(), CV_8UC1);
  std::vector<Blob> blobs;
  for (int l : keep) {
    const cv::Mat component = labels == l;
    mask |= component;
    const cv::Moments mo = cv::moments(component, true);
    Blob b;
    b.area = mo.m00;
    b.centroid = {mo.m10 / mo.m00, mo.m01 / mo.m00};
    // Orientation of the equivalent ellipse: 0.5 atan2(2 mu11, mu20 - mu02).
    b.angle_deg = 0.5 * std::atan2(2 * mo.mu11, mo.mu20 - mo.mu02) * 180.0 / CV_PI;
    b.box = cv::Rect(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                     stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    blobs.push_back(b);
  }
  return blobs;
}

}  // namespace graspflow::color
