#include "lab_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <vector>

namespace graspflow::tof {

namespace {

bool has_distortion(const CameraModel& c) {
  return std::any_of(c.distortion.begin(), c.distortion.end(), [](double k) { return k != 0.0; });
}

cv::Matx33d camera_matrix(const CameraModel& c) { return cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1); }

// The normalised image coordinates (x/z, y/z) the image can show, widened by a fifth: OpenCV's
// distortion polynomial folds points far outside the field of view back into the image, so only
// points within these bounds are projected through it.
cv::Rect2d normalised_bounds(const CameraModel& c) {
  std::vector<cv::Point2d> border, undistorted;
  const int steps = 8;
  for (int i = 0; i <= steps; ++i) {
    const double u = (c.width - 1) * double(i) / steps, v = (c.height - 1) * double(i) / steps;
    border.insert(border.end(), {{u, 0}, {u, c.height - 1.0}, {0, v}, {c.width - 1.0, v}});
  }
  cv::undistortPoints(border, undistorted, camera_matrix(c), c.distortion);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& p : undistorted) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double wx = 0.2 * (x1 - x0), wy = 0.2 * (y1 - y0);
  return {x0 - wx / 2, y0 - wy / 2, (x1 - x0) + wx, (y1 - y0) + wy};
}

}  // namespace

LabProjection project_min_depth_cells(const pcl::PointCloud<pcl::PointXYZI>& cloud, const Eigen::Isometry3d& lab_T_cloud,
                                      const CameraModel& lab_camera, int cell, double near_band) {
  const CameraModel& cam = lab_camera;
  if (!cam.valid()) throw std::invalid_argument("the lab camera model needs a width, a height and focal lengths > 0");
  if (cell < 1) throw std::invalid_argument("cell must be at least 1 px");
  if (!(near_band >= 0)) throw std::invalid_argument("near_band must be >= 0 m");

  // Points in the lab optical frame, in front of the camera.
  std::vector<cv::Point3d> in_lab;
  in_lab.reserve(cloud.size());
  const bool distorted = has_distortion(cam);
  const cv::Rect2d bounds = distorted ? normalised_bounds(cam) : cv::Rect2d();
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = lab_T_cloud * Eigen::Vector3d(p.x, p.y, p.z);
    if (!(q.z() > 0)) continue;
    if (distorted && !bounds.contains(cv::Point2d(q.x() / q.z(), q.y() / q.z()))) continue;
    in_lab.emplace_back(q.x(), q.y(), q.z());
  }

  std::vector<cv::Point2d> pixels;
  if (distorted) {
    if (!in_lab.empty())
      cv::projectPoints(in_lab, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(cam), cam.distortion, pixels);
  } else {
    pixels.reserve(in_lab.size());
    for (const auto& q : in_lab) pixels.emplace_back(cam.fx * q.x / q.z + cam.cx, cam.fy * q.y / q.z + cam.cy);
  }

  // The minimum z per cell; cells of the last row and column are cut off by the image border.
  const int cols = (cam.width + cell - 1) / cell, rows = (cam.height + cell - 1) / cell;
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat cell_min(rows, cols, CV_32F, cv::Scalar(inf));
  std::vector<std::vector<float>> cell_z(near_band > 0 ? std::size_t(rows) * std::size_t(cols) : 0);
  LabProjection out;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const double u = std::floor(pixels[i].x + 0.5), v = std::floor(pixels[i].y + 0.5);
    if (!(u >= 0 && v >= 0 && u < cam.width && v < cam.height)) continue;
    ++out.points_in_view;
    const int r = int(v) / cell, c = int(u) / cell;
    float& m = cell_min.at<float>(r, c);
    m = std::min(m, float(in_lab[i].z));
    if (near_band > 0) cell_z[std::size_t(r) * std::size_t(cols) + std::size_t(c)].push_back(float(in_lab[i].z));
  }
  if (near_band > 0)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        float& m = cell_min.at<float>(r, c);
        if (m == inf) continue;
        std::vector<float>& z = cell_z[std::size_t(r) * std::size_t(cols) + std::size_t(c)];
        const float limit = m + float(near_band);
        z.erase(std::remove_if(z.begin(), z.end(), [limit](float d) { return d > limit; }), z.end());
        std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(z.size() / 2), z.end());
        m = z[z.size() / 2];
      }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(nan));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const float m = cell_min.at<float>(r, c);
      if (m == inf) continue;
      ++out.cells_filled;
      const cv::Rect block(c * cell, r * cell, std::min(cell, cam.width - c * cell), std::min(cell, cam.height - r * cell));
      out.depth(block).setTo(cv::Scalar(m));
    }
  return out;
}

}  // namespace graspflow::tof
