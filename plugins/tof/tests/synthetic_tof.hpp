// Synthetic SR4000 frames for the tof tests: planes ray-cast from the ToF's optical centre at the
// native 176x144 model, the points then given in the cloud's origin frame, 2 cm in front of the
// lens (as plugins/sim's tof_model does), so every answer is known analytically.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "graspflow/types/camera_model.hpp"
#include "graspflow/types/point_cloud.hpp"

namespace tof_test {

constexpr double kOriginOffset = 0.02;  // cloud origin in the optical frame, m (along z)

// SR4000 at fovy 34.6 deg (plugins/sim/scenes/handover.xml): f = 72 / tan(17.3 deg).
inline graspflow::CameraModel native_tof() {
  graspflow::CameraModel c;
  c.width = 176, c.height = 144;
  c.fx = c.fy = 72.0 / std::tan(17.3 * M_PI / 180.0);
  c.cx = 87.5, c.cy = 71.5;
  return c;
}

// A surface: n . p = d in the ToF optical frame, limited to a window of x, y (optional), with an
// amplitude pattern over its points.
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d(0, 0, 1);
  double d = 1.0;
  double x_min = -1e9, x_max = 1e9, y_min = -1e9, y_max = 1e9;  // window on the hit point, optical frame
  std::function<double(const Eigen::Vector3d&)> amplitude = [](const Eigen::Vector3d&) { return 1000.0; };
};

struct Hit {
  Eigen::Vector3d point;  // optical frame
  double amplitude = 0;
};

// The nearest plane along the ray o + t r (t > 0).
inline std::optional<Hit> cast(const std::vector<Plane>& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& r) {
  std::optional<Hit> best;
  double best_t = std::numeric_limits<double>::infinity();
  for (const Plane& p : scene) {
    const double den = p.n.dot(r);
    if (std::abs(den) < 1e-12) continue;
    const double t = (p.d - p.n.dot(o)) / den;
    if (!(t > 0) || t >= best_t) continue;
    const Eigen::Vector3d q = o + t * r;
    if (q.x() < p.x_min || q.x() > p.x_max || q.y() < p.y_min || q.y() > p.y_max) continue;
    best_t = t;
    best = Hit{q, p.amplitude(q)};
  }
  return best;
}

// The organized cloud the ToF measures of `scene`: pixel rays from the optical centre, points in
// the origin frame; optional range noise along the ray (sigma, m).
inline graspflow::PointCloud tof_cloud(const std::vector<Plane>& scene, double noise_sigma = 0, std::mt19937_64* rng = nullptr,
                                       const std::string& frame = "tof_optical_origin") {
  const graspflow::CameraModel cam = native_tof();
  graspflow::PointCloud out;
  out.frame_id = frame;
  auto& c = out.cloud;
  c.width = std::uint32_t(cam.width), c.height = std::uint32_t(cam.height);
  c.is_dense = false;
  c.points.resize(std::size_t(cam.width) * cam.height);
  std::normal_distribution<double> normal(0, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      auto& pt = c.points[std::size_t(v) * cam.width + u];
      const Eigen::Vector3d ray = Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1).normalized();
      const auto hit = cast(scene, Eigen::Vector3d::Zero(), ray);
      if (!hit) {
        pt.x = pt.y = pt.z = nan;
        pt.intensity = 0;
        continue;
      }
      Eigen::Vector3d p = hit->point;
      if (noise_sigma > 0 && rng) p += noise_sigma * normal(*rng) * ray;
      p.z() -= kOriginOffset;
      pt.x = float(p.x()), pt.y = float(p.y()), pt.z = float(p.z());
      pt.intensity = float(hit->amplitude);
    }
  return out;
}

// A fronto-parallel plate at depth z (optical frame) over a window of x, y.
inline Plane plate(double z, double x_min, double x_max, double y_min, double y_max, double amplitude = 1000) {
  Plane p;
  p.n = Eigen::Vector3d(0, 0, 1);
  p.d = z;
  p.x_min = x_min, p.x_max = x_max, p.y_min = y_min, p.y_max = y_max;
  p.amplitude = [amplitude](const Eigen::Vector3d&) { return amplitude; };
  return p;
}

}  // namespace tof_test
