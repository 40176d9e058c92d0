#include "virtual_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <pcl/kdtree/kdtree_flann.h>
#include <stdexcept>
#include <vector>

namespace graspflow::tof {

CameraModel virtual_camera_model(int width, int height, double f, double cx, double cy) {
  CameraModel c;
  c.width = width, c.height = height;
  c.fx = c.fy = f;
  c.cx = cx < 0 ? (width - 1) / 2.0 : cx;
  c.cy = cy < 0 ? (height - 1) / 2.0 : cy;
  return c;
}

VirtualImages reproject_to_virtual_camera(const pcl::PointCloud<pcl::PointXYZI>& cloud, const VirtualCameraParams& params) {
  const CameraModel& cam = params.camera;
  if (!cam.valid()) throw std::invalid_argument("the virtual camera needs a width, a height and a focal length > 0");
  if (params.k < 1) throw std::invalid_argument("k must be at least 1");
  if (!(params.max_distance_px > 0)) throw std::invalid_argument("max_distance_px must be > 0");

  const float nan = std::numeric_limits<float>::quiet_NaN();
  VirtualImages out;
  out.amplitude = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(nan));
  out.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(nan));

  // The projections that can be a neighbour of some pixel centre, and the point each came from.
  const double margin = params.max_distance_px;
  auto projected = std::make_shared<pcl::PointCloud<pcl::PointXY>>();
  std::vector<float> z, amplitude;
  projected->reserve(cloud.size());
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !(p.z > 0)) continue;
    const double u = cam.fx * p.x / p.z + cam.cx, v = cam.fy * p.y / p.z + cam.cy;
    if (u < -margin || v < -margin || u > cam.width - 1 + margin || v > cam.height - 1 + margin) continue;
    pcl::PointXY q;
    q.x = float(u), q.y = float(v);
    projected->push_back(q);
    z.push_back(p.z);
    amplitude.push_back(std::isfinite(p.intensity) ? p.intensity : 0.0f);
  }
  out.points_used = int(projected->size());
  if (projected->empty()) return out;

  pcl::KdTreeFLANN<pcl::PointXY> tree;  // sorted results: the nearest first
  tree.setInputCloud(projected);
  const int k = std::min<int>(params.k, int(projected->size()));
  const double max_sq = params.max_distance_px * params.max_distance_px;
  std::vector<int> index(std::size_t(k), 0);
  std::vector<float> sq(std::size_t(k), 0.0f);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      pcl::PointXY centre;
      centre.x = float(x), centre.y = float(y);
      const int found = tree.nearestKSearch(centre, k, index, sq);
      if (found < 1 || sq[0] > max_sq) continue;
      // The nearest projection says which surface this pixel sees; the others count only when
      // they lie on it too (§II.A: the virtual image is for calibration; blending the board with
      // the wall behind it would move its corners).
      const float z_front = z[std::size_t(index[0])];
      double w_sum = 0, a_sum = 0, z_sum = 0;
      for (int n = 0; n < found; ++n) {
        if (sq[std::size_t(n)] > max_sq) break;  // sorted: the rest are farther
        const std::size_t i = std::size_t(index[std::size_t(n)]);
        if (std::abs(z[i] - z_front) > params.edge_gap_m) continue;
        // A floor of 1e-3 px: a projection on the pixel centre dominates without dividing by 0.
        const double w = params.weighting == Weighting::Uniform ? 1.0 : 1.0 / std::max(1e-3, std::sqrt(double(sq[std::size_t(n)])));
        w_sum += w;
        a_sum += w * amplitude[i];
        z_sum += w * z[i];
      }
      out.amplitude.at<float>(y, x) = float(a_sum / w_sum);
      out.depth.at<float>(y, x) = float(z_sum / w_sum);
    }
  return out;
}

cv::Mat amplitude_to_mono8(const cv::Mat& amplitude, double percentile) {
  CV_Assert(amplitude.type() == CV_32F);
  std::vector<float> valid;
  valid.reserve(amplitude.total());
  for (int y = 0; y < amplitude.rows; ++y)
    for (int x = 0; x < amplitude.cols; ++x)
      if (const float a = amplitude.at<float>(y, x); std::isfinite(a)) valid.push_back(a);
  cv::Mat out = cv::Mat::zeros(amplitude.size(), CV_8U);
  if (valid.empty()) return out;
  const std::size_t at = std::min(valid.size() - 1, std::size_t(std::clamp(percentile, 0.0, 100.0) / 100.0 * double(valid.size() - 1) + 0.5));
  std::nth_element(valid.begin(), valid.begin() + long(at), valid.end());
  const double top = valid[at];
  if (!(top > 0)) return out;
  for (int y = 0; y < amplitude.rows; ++y)
    for (int x = 0; x < amplitude.cols; ++x)
      if (const float a = amplitude.at<float>(y, x); std::isfinite(a))
        out.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(a * 255.0 / top);
  return out;
}

}  // namespace graspflow::tof
