#include "sift.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace graspflow::features {

cv::Mat to_grey(const cv::Mat& image, const std::string& encoding, const std::string& what) {
  if (image.empty()) throw std::invalid_argument(what + " is empty");
  auto expect = [&](int type) {
    if (image.type() != type)
      throw std::invalid_argument(what + ": encoding '" + encoding + "' needs a " +
                                  cv::typeToString(type) + " matrix, got " + cv::typeToString(image.type()));
  };
  cv::Mat grey;
  if (encoding == "bgr8" || encoding == "rgb8") {
    expect(CV_8UC3);
    // Luma weights are symmetric enough in R and B for SIFT not to care, but use the right ones.
    cv::cvtColor(image, grey, encoding == "bgr8" ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  } else if (encoding == "bgra8" || encoding == "rgba8") {
    expect(CV_8UC4);
    cv::cvtColor(image, grey, encoding == "bgra8" ? cv::COLOR_BGRA2GRAY : cv::COLOR_RGBA2GRAY);
  } else if (encoding == "mono8") {
    expect(CV_8UC1);
    grey = image;
  } else if (encoding == "mono16") {
    expect(CV_16UC1);
    image.convertTo(grey, CV_8U, 1.0 / 256.0);
  } else {
    throw std::invalid_argument(what + ": encoding '" + encoding +
                                "' is not supported (bgr8, rgb8, bgra8, rgba8, mono8, mono16)");
  }
  return grey;
}

SiftExtractor::SiftExtractor(const SiftParams& p)
    : params_(p),
      sift_(cv::SIFT::create(p.nfeatures, p.octave_layers, p.contrast_threshold, p.edge_threshold, p.sigma)) {}

Features SiftExtractor::detect(const cv::Mat& grey, cv::Rect roi, const cv::Mat& mask) {
  CV_Assert(grey.type() == CV_8UC1);
  Features out;
  out.image_size = grey.size();
  const cv::Rect full(0, 0, grey.cols, grey.rows);
  roi &= full;
  const bool whole = roi.empty() || roi == full;
  const cv::Rect r = whole ? full : roi;
  cv::Mat sub_mask;
  if (!mask.empty()) sub_mask = mask(r);
  sift_->detectAndCompute(grey(r), sub_mask, out.keypoints, out.descriptors);
  // Keypoints come back in the sub-image's coordinates; Features promises full-image ones.
  if (!whole)
    for (auto& k : out.keypoints) k.pt += cv::Point2f(static_cast<float>(r.x), static_cast<float>(r.y));
  out.roi = whole ? cv::Rect() : r;
  return out;
}

cv::Rect RoiTracker::next(const std::optional<std::vector<cv::Rect2d>>& seen, cv::Size size) {
  const cv::Rect full(0, 0, size.width, size.height);
  cv::Rect region;  // empty: whole image
  if (!seen) {
    region = cv::Rect();  // nothing known yet: search everything
  } else if (!seen->empty()) {
    cv::Rect2d box = seen->front();
    for (const auto& b : *seen) box |= b;
    const int x0 = static_cast<int>(std::floor(box.x)) - border_, y0 = static_cast<int>(std::floor(box.y)) - border_;
    const int x1 = static_cast<int>(std::ceil(box.x + box.width)) + border_;
    const int y1 = static_cast<int>(std::ceil(box.y + box.height)) + border_;
    region = cv::Rect(x0, y0, x1 - x0, y1 - y0) & full;
  } else if (grow_px_ > 0 && !last_.empty()) {
    // Lost: widen the last region step by step until it covers the frame.
    region = cv::Rect(last_.x - grow_px_, last_.y - grow_px_, last_.width + 2 * grow_px_,
                      last_.height + 2 * grow_px_) & full;
  }
  if (region == full) region = cv::Rect();
  last_ = region;
  return region;
}

}  // namespace graspflow::features
