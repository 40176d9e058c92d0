#include "pixel_to_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace graspflow::geometry {

std::optional<DepthSample> window_median_depth(const cv::Mat& depth, cv::Point2d px, int window) {
  if (depth.empty() || depth.type() != CV_32FC1) throw std::invalid_argument("depth must be a non-empty CV_32FC1 image");
  if (window < 1 || window % 2 == 0) throw std::invalid_argument("window must be odd and >= 1");
  if (!std::isfinite(px.x) || !std::isfinite(px.y)) return std::nullopt;
  const int cu = static_cast<int>(std::lround(px.x)), cv_ = static_cast<int>(std::lround(px.y)), h = window / 2;
  const int u0 = std::max(0, cu - h), u1 = std::min(depth.cols - 1, cu + h);
  const int v0 = std::max(0, cv_ - h), v1 = std::min(depth.rows - 1, cv_ + h);
  if (u0 > u1 || v0 > v1) return std::nullopt;  // the window lies outside the image
  std::vector<float> vals;
  vals.reserve(static_cast<std::size_t>(window) * static_cast<std::size_t>(window));
  DepthSample s;
  for (int v = v0; v <= v1; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      ++s.total;
      if (std::isfinite(row[u]) && row[u] > 0) vals.push_back(row[u]);
    }
  }
  if (vals.empty()) return std::nullopt;
  s.valid = static_cast<int>(vals.size());
  // Median: the upper middle for an odd count, the mean of the two middles for an even one.
  const std::size_t m = vals.size() / 2;
  std::nth_element(vals.begin(), vals.begin() + static_cast<std::ptrdiff_t>(m), vals.end());
  double med = vals[m];
  if (vals.size() % 2 == 0) med = 0.5 * (med + *std::max_element(vals.begin(), vals.begin() + static_cast<std::ptrdiff_t>(m)));
  s.depth = med;
  return s;
}

std::optional<double> centre_depth_from_features(const cv::Mat& depth, const std::vector<FeatureDepth>& features,
                                                 int window, int min_features) {
  std::vector<double> centres;
  for (const auto& f : features) {
    if (!std::isfinite(f.relative_depth)) continue;
    const auto d = window_median_depth(depth, f.feature, window);
    if (d) centres.push_back(d->depth - f.relative_depth);
  }
  if (centres.empty() || static_cast<int>(centres.size()) < min_features) return std::nullopt;
  const std::size_t m = centres.size() / 2;
  std::nth_element(centres.begin(), centres.begin() + static_cast<std::ptrdiff_t>(m), centres.end());
  double med = centres[m];
  if (centres.size() % 2 == 0)
    med = 0.5 * (med + *std::max_element(centres.begin(), centres.begin() + static_cast<std::ptrdiff_t>(m)));
  return med;
}

Eigen::Vector3d pixel_to_point(const CameraModel& K, cv::Point2d px, double depth, const Eigen::Isometry3d& target_T_camera) {
  return target_T_camera * K.unproject(px.x, px.y, depth);
}

cv::Point2d undistort_pixel(const CameraModel& K, cv::Point2d px) {
  if (K.distortion.empty()) return px;
  const cv::Matx33d M(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  std::vector<cv::Point2d> in{px}, out;
  cv::undistortPoints(in, out, M, K.distortion, cv::noArray(), M);
  return out.front();
}

std::optional<Eigen::Vector3d> pixel_on_plane(const CameraModel& K, cv::Point2d px, double plane_z,
                                              const Eigen::Isometry3d& target_T_camera) {
  const cv::Point2d u = undistort_pixel(K, px);
  const Eigen::Vector3d origin = target_T_camera.translation();
  const Eigen::Vector3d ray = target_T_camera.linear() * K.unproject(u.x, u.y, 1.0);
  if (std::abs(ray.z()) < 1e-9) return std::nullopt;
  const double s = (plane_z - origin.z()) / ray.z();
  if (!(s > 0)) return std::nullopt;
  return origin + s * ray;
}

double per_class(const std::vector<double>& v, int class_id, double fallback) {
  return class_id >= 0 && static_cast<std::size_t>(class_id) < v.size() ? v[static_cast<std::size_t>(class_id)] : fallback;
}

PartGrasp part_grasp(const Detection& d, std::size_t index, const CameraModel& K,
                     const Eigen::Isometry3d& target_T_camera, double depth, const PartGraspParams& p) {
  PartGrasp out;
  const cv::Point2d px(d.rotated.center.x, d.rotated.center.y);
  if (d.rotated.size.area() <= 0 || !std::isfinite(px.x) || !std::isfinite(px.y) || !std::isfinite(d.rotated.angle)) {
    out.failure = PartGrasp::Failure::NoOrientation;
    return out;
  }
  const double height = per_class(p.heights, d.class_id, p.default_height);
  out.width = per_class(p.widths, d.class_id, p.default_width) + p.width_margin;
  if (out.width > p.max_width) {
    out.failure = PartGrasp::Failure::TooWide;
    return out;
  }
  std::optional<Eigen::Vector3d> centre;
  if (std::isfinite(depth) && depth > 0) {
    // The measured depth is the part's top, seen along the picking point's ray; its axis lies
    // `height` lower, on the same ray (the picking point is the axis's image).
    const cv::Point2d u = undistort_pixel(K, px);
    const Eigen::Vector3d top = target_T_camera * K.unproject(u.x, u.y, depth);
    // Nothing lies below the surface: a depth that would put the axis lower than a part lying on
    // it is the measurement's error (a few mm at 85 cm), and the jaws would come down on the floor.
    centre = pixel_on_plane(K, px, std::max(top.z() - height, p.surface_z + height), target_T_camera);
  } else {
    centre = pixel_on_plane(K, px, p.surface_z + height, target_T_camera);
  }
  if (!centre) {
    out.failure = PartGrasp::Failure::NoPoint;
    return out;
  }
  const double yaw = image_angle_to_yaw(d.rotated.angle, target_T_camera);
  GraspTarget g;
  g.object_id = (d.label.empty() ? "class" + std::to_string(d.class_id) : d.label) + "_" + std::to_string(index);
  g.pose = Eigen::Translation3d(*centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  g.approach = -Eigen::Vector3d::UnitZ();
  g.width = out.width;
  g.score = d.score;
  out.target = std::move(g);
  return out;
}

bool OnceLog::first(const std::string& msg, std::size_t limit) {
  if (std::find(said_.begin(), said_.end(), msg) != said_.end() || said_.size() >= limit) return false;
  said_.push_back(msg);
  return true;
}

double image_angle_to_yaw(double angle_deg, const Eigen::Isometry3d& target_T_camera) {
  const double a = angle_deg * M_PI / 180.0;
  const Eigen::Vector3d d = target_T_camera.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  if (std::hypot(d.x(), d.y()) < 1e-9) return 0;
  return std::atan2(d.y(), d.x());
}

std::optional<GraspTarget> top_grasp(const std::string& id, const Eigen::Vector3d& centre, double yaw,
                                     const Eigen::Vector3d& size, double score, const GraspParams& p) {
  // Close across the narrower horizontal side; a square footprint (the cube) closes along x.
  double close_yaw = yaw;
  double width = size.x();
  if (size.y() < size.x()) {
    close_yaw = yaw + M_PI / 2;
    width = size.y();
  }
  width += p.width_margin;
  if (!(width <= p.max_width)) return std::nullopt;
  // Wrap to (-pi/2, pi/2]: the fingers are symmetric under a half turn, and the smaller turn of
  // the wrist keeps the last joint away from its limits.
  close_yaw = std::remainder(close_yaw, M_PI);
  if (close_yaw <= -M_PI / 2) close_yaw += M_PI;
  // Tool frame: z down (the approach), y along the closing direction, x = y x z.
  const Eigen::Vector3d z(0, 0, -1);
  const Eigen::Vector3d y(std::cos(close_yaw), std::sin(close_yaw), 0);
  const Eigen::Vector3d x = y.cross(z);
  GraspTarget t;
  t.object_id = id;
  t.pose.linear().col(0) = x;
  t.pose.linear().col(1) = y;
  t.pose.linear().col(2) = z;
  t.pose.translation() = centre;
  t.approach = z;
  t.width = width;
  t.score = score;
  return t;
}

namespace {

// An oriented detection's axis (unit, the way its angle points) and its box's chord [lo, hi] along
// it through the picking point (the part's extent; lo > hi when there is none).
struct AxisChord {
  cv::Point2d u;
  double lo, hi;
};
AxisChord axis_chord(const Detection& d) {
  const double a = d.rotated.angle * M_PI / 180.0;
  const cv::Point2d u(std::cos(a), std::sin(a));
  const auto [lo, hi] = box_chord(d.box, cv::Point2d(d.rotated.center), u);
  return {u, lo, hi};
}

// A detection's extent in the image: where orientation gave an axis, its box's chord along it
// (the rotated rect is centred on the picking point, which a screw has on its thread, off its
// middle) as long and as wide as the rotated rect; else its box.
cv::RotatedRect extent(const Detection& d) {
  if (d.rotated.size.width > 0 && d.rotated.size.height > 0) {
    const auto [u, lo, hi] = axis_chord(d);
    if (!(d.box.area() > 0) || !(hi > lo)) return d.rotated;
    return {cv::Point2f(cv::Point2d(d.rotated.center) + 0.5 * (lo + hi) * u),
            cv::Size2f(static_cast<float>(hi - lo), d.rotated.size.height), d.rotated.angle};
  }
  return {cv::Point2f(static_cast<float>(d.box.x + d.box.width / 2), static_cast<float>(d.box.y + d.box.height / 2)),
          cv::Size2f(static_cast<float>(d.box.width), static_cast<float>(d.box.height)), 0.f};
}

}  // namespace

// What the jaws sweep at detection i: jaw_length_m along the part's axis, the opening and both
// jaws across it (in pixels at the part's distance), against the other detections' extents: a
// part there is either under a jaw or closed on with this one.
bool jaws_blocked(const Detections& dets, std::size_t i, const GraspTarget& t, const CameraModel& K,
                  const Eigen::Isometry3d& target_T_camera, const JawParams& jaws) {
  return jaws_blocked(dets, i, dets.items[i].rotated.center, t, K, target_T_camera, jaws);
}

bool jaws_blocked(const Detections& dets, std::size_t i, const cv::Point2f& at, const GraspTarget& t,
                  const CameraModel& K, const Eigen::Isometry3d& target_T_camera, const JawParams& jaws) {
  const Detection& d = dets.items[i];
  const double px_per_m = px_per_m_at(t, K, target_T_camera);
  if (!(px_per_m > 0)) return false;
  const double opening = jaws.opening_for(t.width);
  const cv::RotatedRect swept(at,
                              cv::Size2f(static_cast<float>(jaws.length * px_per_m),
                                         static_cast<float>((opening + 2 * jaws.thickness) * px_per_m)),
                              d.rotated.angle);
  for (std::size_t j = 0; j < dets.items.size(); ++j) {
    if (j == i) continue;
    std::vector<cv::Point2f> overlap;
    if (cv::rotatedRectangleIntersection(swept, extent(dets.items[j]), overlap) != cv::INTERSECT_NONE) return true;
  }
  return false;
}

double px_per_m_at(const GraspTarget& t, const CameraModel& K, const Eigen::Isometry3d& target_T_camera) {
  const double z = (target_T_camera.inverse() * t.pose.translation()).z();
  return z > 0 ? 0.5 * (K.fx + K.fy) / z : 0.0;
}

cv::Point2f point_from_head(const Detection& d, double from_head_px) {
  if (!(d.rotated.size.area() > 0) || !(d.box.area() > 0)) return d.rotated.center;
  const auto [u, lo, hi] = axis_chord(d);
  if (!(hi > lo) || !(hi - lo > from_head_px)) return d.rotated.center;
  return cv::Point2f(cv::Point2d(d.rotated.center) + (hi - from_head_px) * u);
}

std::vector<double> grip_shifts_px(const Detection& d, double max_px, double step_px, double pad_px,
                                   double head_clearance_px, bool both_ends) {
  std::vector<double> out{0.0};
  if (!(d.rotated.size.area() > 0) || !(d.box.area() > 0) || !(max_px > 0) || !(step_px > 0)) return out;
  const auto [u, lo, hi] = axis_chord(d);  // the part's extent along its axis
  if (!(lo < 0 && hi > 0)) return out;
  // The pads stay on the part, and off the end farther from the picking point (the head).
  double from = lo + pad_px / 2, to = hi - pad_px / 2;
  const double clear = std::max(0.0, head_clearance_px);
  if (both_ends || hi > -lo) to -= clear;
  if (both_ends || hi <= -lo) from += clear;
  for (int k = 1; k * step_px <= max_px + 1e-9; ++k)
    for (const double s : {k * step_px, -k * step_px})
      if (s >= from && s <= to) out.push_back(s);
  return out;
}

namespace {
bool in_area(const std::vector<double>& areas, std::size_t k, const Eigen::Vector3d& q) {
  return q.x() >= areas[k] && q.x() <= areas[k + 2] && q.y() >= areas[k + 1] && q.y() <= areas[k + 3];
}
}  // namespace

bool in_areas(const std::vector<double>& areas, const Eigen::Vector3d& p) {
  for (std::size_t k = 0; k + 3 < areas.size(); k += 4)
    if (in_area(areas, k, p)) return true;
  return false;
}

// The corners of the jaws' sweep (jaw_length_m along the part, the opening and both jaws across)
// in target_frame, all inside one keep_in area.
bool jaws_inside(const GraspTarget& t, const std::vector<double>& areas, const JawParams& jaws) {
  const Eigen::Vector3d c = t.pose.translation(), x = t.pose.linear().col(0), y = t.pose.linear().col(1);
  const double a = jaws.length / 2, b = jaws.opening_for(t.width) / 2 + jaws.thickness;
  for (std::size_t k = 0; k + 3 < areas.size(); k += 4) {
    bool in = true;
    for (const double sa : {-a, a})
      for (const double sb : {-b, b}) in = in && in_area(areas, k, c + sa * x + sb * y);
    if (in) return true;
  }
  return false;
}

GripChoice choose_grip(const Detections& dets, std::size_t i, const CameraModel& K, const Eigen::Isometry3d& T,
                       double depth, const PartGraspParams& grasp, const GripParams& grip) {
  const Detection& d = dets.items[i];
  GripChoice out;
  out.grasp = part_grasp(d, i, K, T, depth, grasp);
  if (!out.grasp.target) return out;
  const double ppm = px_per_m_at(*out.grasp.target, K, T);
  const double from_head = per_class(grip.from_head, d.class_id, 0.0);
  std::vector<std::pair<Detection, bool>> bases;  // (the detection at that place, held by its middle)
  if (from_head > 0 && ppm > 0) {
    bases.emplace_back(d, true);
    bases.back().first.rotated.center = point_from_head(d, from_head * ppm);
  }
  bases.emplace_back(d, false);
  const cv::Point2f along(axis_chord(d).u);
  std::optional<GraspTarget> first;
  for (std::size_t b = 0; b < bases.size(); ++b) {
    const auto& [base, middle] = bases[b];
    const std::vector<double> shifts =
        grip.slide > 0 && ppm > 0 ? grip_shifts_px(base, grip.slide * ppm, grip.slide_step * ppm, grip.jaws.length * ppm,
                                                   per_class(grip.head_clearance, d.class_id, 0.0) * ppm, middle)
                                  : std::vector<double>{0.0};
    for (const double s : shifts) {
      Detection moved = base;
      moved.rotated.center += static_cast<float>(s) * along;
      std::optional<GraspTarget> here = part_grasp(moved, i, K, T, depth, grasp).target;
      if (!here) continue;
      const bool blocked = grip.jaws.opening > 0 && jaws_blocked(dets, i, moved.rotated.center, *here, K, T, grip.jaws);
      const bool inside = grip.keep_in.empty() || jaws_inside(*here, grip.keep_in, grip.jaws);
      const bool clear = !blocked && inside;
      if (!first || clear) {
        out.blocked = blocked;
        out.inside = inside;
        out.slid = b > 0 || s != 0;
        first = std::move(here);
      }
      if (clear) {
        out.grasp.target = std::move(first);
        return out;
      }
    }
  }
  if (!first) out.grasp.failure = PartGrasp::Failure::NoPoint;
  out.grasp.target = std::move(first);
  return out;
}

}  // namespace graspflow::geometry
