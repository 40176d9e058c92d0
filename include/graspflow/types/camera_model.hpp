// Pinhole camera with optional distortion (OpenCV's model and coefficient order).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace graspflow {

struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  // k1 k2 p1 p2 [k3 ...]; empty: none (or already rectified)

  bool valid() const { return width > 0 && height > 0 && fx > 0 && fy > 0; }

  // Pixel (u, v) of a point in the camera's optical frame (z forward); nullopt behind the camera.
  // Distortion is not applied: use rectified images, or undistort first.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p) const {
    if (!(p.z() > 0)) return std::nullopt;
    return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }
  // The point at metric depth z along the ray through pixel (u, v).
  Eigen::Vector3d unproject(double u, double v, double z) const {
    return Eigen::Vector3d((u - cx) / fx * z, (v - cy) / fy * z, z);
  }
};

}  // namespace graspflow
