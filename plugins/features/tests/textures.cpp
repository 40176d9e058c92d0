#include "textures.hpp"

#include <opencv2/imgproc.hpp>

namespace graspflow::testdata {

cv::Mat procedural_texture(int width, int height, std::uint64_t seed) {
  cv::RNG rng(seed * 2654435761ULL + 12345);
  // Background: a few large soft blobs, so that flat areas are not perfectly flat.
  cv::Mat small(4, 4, CV_8UC3);
  rng.fill(small, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::Mat img;
  cv::resize(small, img, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  const int scale = std::max(8, std::min(width, height));
  auto colour = [&] { return cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)); };
  auto point = [&] { return cv::Point(rng.uniform(0, width), rng.uniform(0, height)); };
  const int shapes = std::max(20, width * height / 900);
  for (int i = 0; i < shapes; ++i) {
    const int kind = rng.uniform(0, 4);
    const int r = rng.uniform(scale / 80 + 2, scale / 12 + 4);
    if (kind == 0) {
      cv::ellipse(img, point(), cv::Size(r, rng.uniform(r / 3 + 1, r + 1)), rng.uniform(0, 180), 0, 360, colour(),
                  cv::FILLED, cv::LINE_AA);
    } else if (kind == 1) {
      const cv::Point p = point();
      cv::rectangle(img, p, p + cv::Point(r, rng.uniform(r / 2 + 1, 2 * r + 2)), colour(), cv::FILLED, cv::LINE_AA);
    } else if (kind == 2) {
      std::vector<cv::Point> poly;
      const cv::Point c = point();
      for (int k = 0; k < 3 + rng.uniform(0, 3); ++k) poly.push_back(c + cv::Point(rng.uniform(-r, r), rng.uniform(-r, r)));
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, colour(), cv::LINE_AA);
    } else {
      cv::line(img, point(), point(), colour(), rng.uniform(1, 4), cv::LINE_AA);
    }
  }
  return img;
}

void add_noise(cv::Mat& bgr, double sigma, std::uint64_t seed) {
  cv::RNG rng(seed + 99991);
  cv::Mat noise(bgr.size(), CV_16SC(bgr.channels()));
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
  cv::Mat sum;
  bgr.convertTo(sum, CV_16S);
  sum += noise;
  sum.convertTo(bgr, bgr.type());
}

}  // namespace graspflow::testdata
