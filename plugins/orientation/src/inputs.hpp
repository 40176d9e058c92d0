// What the orientation plugin's nodes and algorithms read from the graph's types: an image as
// 8-bit grey, and the box a detection is searched in.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/image.hpp"
#include "orientation.hpp"

namespace graspflow::orientation {

// The image as 8-bit grey; empty when the image is empty. Other encodings are a graph error.
inline cv::Mat gray_of(const Image& img) {
  if (img.mat.empty()) return {};
  cv::Mat g;
  if ((img.encoding == "bgr8" || img.encoding == "rgb8") && img.mat.type() == CV_8UC3)
    cv::cvtColor(img.mat, g, img.encoding == "bgr8" ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  else if (img.encoding == "mono8" && img.mat.type() == CV_8UC1)
    g = img.mat;
  else if (img.encoding == "mono16" && img.mat.type() == CV_16UC1)
    img.mat.convertTo(g, CV_8U, 1.0 / 256.0);
  else
    throw std::invalid_argument("input 'image': needs bgr8, rgb8, mono8 or mono16, got encoding '" + img.encoding +
                                "' with a " + cv::typeToString(img.mat.type()) + " matrix");
  return g;
}

// The box a detection is searched in: its axis-aligned box, else the rotated one's bounds;
// an empty rectangle when it has neither.
inline cv::Rect2d search_box(const Detection& d) {
  if (d.box.width > 0 && d.box.height > 0) return d.box;
  if (d.rotated.size.width > 0 && d.rotated.size.height > 0) return cv::Rect2d(d.rotated.boundingRect2f());
  return {};
}

// The same grown by `margin_px` on each side and clipped to an image of `size`.
inline cv::Rect2d search_box(const Detection& d, double margin_px, cv::Size size) {
  return grown_box(search_box(d), margin_px, size);
}

// The head rule of a label: listed in `darker`, `brighter` (by shade) or `busier` (more lines),
// else §3.7's (fewer lines). Shade comes first.
inline HeadRule head_rule(const std::string& label, const std::vector<std::string>& darker,
                          const std::vector<std::string>& brighter, const std::vector<std::string>& busier) {
  auto in = [&](const std::vector<std::string>& v) { return std::find(v.begin(), v.end(), label) != v.end(); };
  return in(darker) ? HeadRule::Darker : in(brighter) ? HeadRule::Brighter : in(busier) ? HeadRule::MoreLines : HeadRule::FewerLines;
}

// The image edges are taken from: its grey, or with CannyParams::colour a bgr8 / rgb8 image
// itself (the channels' order does not matter to the strongest gradient).
inline cv::Mat edge_source(const Image& img, const CannyParams& c) {
  if (c.colour && (img.encoding == "bgr8" || img.encoding == "rgb8") && img.mat.type() == CV_8UC3) return img.mat;
  return gray_of(img);
}

}  // namespace graspflow::orientation
