#include "box_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core/eigen.hpp>
#include <stdexcept>

#include "segmentation.hpp"

namespace graspflow::stereo {

std::vector<Eigen::Vector3d> region_points(const cv::Mat& disparity, const cv::Mat& mask, const CameraModel& camera,
                                           double baseline_m, const Eigen::Isometry3d& target_T_camera) {
  if (disparity.type() != CV_32FC1) throw std::invalid_argument("disparity must be CV_32F");
  if (mask.size() != disparity.size() || mask.type() != CV_8UC1)
    throw std::invalid_argument("the region's mask must be CV_8U of the disparity's size");
  if (!camera.valid()) throw std::invalid_argument("the disparity's camera model is not valid (no focal length)");
  if (!(baseline_m > 0)) throw std::invalid_argument("the disparity's baseline must be positive");
  std::vector<Eigen::Vector3d> points;
  const double fb = camera.fx * baseline_m;
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    const float* d = disparity.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (m[x] && valid_disparity(d[x])) points.push_back(target_T_camera * camera.unproject(x, y, fb / d[x]));
  }
  return points;
}

namespace {
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(std::max(0.0, q) * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}
}  // namespace

std::optional<Box> fit_box(const std::vector<Eigen::Vector3d>& points, const BoxParams& p, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<Box> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (int(points.size()) < p.min_points)
    return fail(std::to_string(points.size()) + " points with a disparity (min_points " + std::to_string(p.min_points) + ")");
  std::vector<double> zs;
  zs.reserve(points.size());
  for (const auto& q : points) zs.push_back(q.z());
  const double top = quantile(zs, 1.0 - p.trim);
  const double height = top - p.surface_z;
  if (!(height > 0)) return fail("the region lies on or below the surface (top " + std::to_string(top) + " m)");

  // Footprint moments over the points above the surface ([Stereo-RT100] eqs. 9–11, f(x, y) = 1).
  double n = 0, sx = 0, sy = 0;
  for (const auto& q : points) n += 1, sx += q.x(), sy += q.y();
  const double mx = sx / n, my = sy / n;
  double mu20 = 0, mu02 = 0, mu11 = 0;
  for (const auto& q : points) {
    const double dx = q.x() - mx, dy = q.y() - my;
    mu20 += dx * dx, mu02 += dy * dy, mu11 += dx * dy;
  }
  double yaw = 0.5 * std::atan2(2 * mu11, mu20 - mu02);
  auto extents = [&](double a, double* length, double* width, Eigen::Vector2d* mid = nullptr) {
    const Eigen::Vector2d major(std::cos(a), std::sin(a)), minor(-std::sin(a), std::cos(a));
    std::vector<double> along, across;
    along.reserve(points.size());
    across.reserve(points.size());
    for (const auto& q : points) {
      const Eigen::Vector2d r(q.x() - mx, q.y() - my);
      along.push_back(r.dot(major));
      across.push_back(r.dot(minor));
    }
    const double a0 = quantile(along, p.trim), a1 = quantile(along, 1 - p.trim);
    const double c0 = quantile(across, p.trim), c1 = quantile(across, 1 - p.trim);
    *length = a1 - a0;
    *width = c1 - c0;
    if (mid) *mid = Eigen::Vector2d(mx, my) + major * (a0 + a1) / 2 + minor * (c0 + c1) / 2;
  };
  // Nearly equal second moments (a square or round footprint) leave the axis to noise: a cube's
  // moments cannot tell its sides from its diagonals. There the axis is the direction across
  // which the footprint is narrowest, so the gripper opens to the side, not the diagonal.
  const double root = std::sqrt((mu20 - mu02) * (mu20 - mu02) + 4 * mu11 * mu11);
  const double l1 = (mu20 + mu02 + root) / 2, l2 = (mu20 + mu02 - root) / 2;
  double length = 0, width = 0;
  if (l2 > 0 && l1 / l2 < p.isotropy) {
    double best = 1e18;
    for (int deg = 0; deg < 180; deg += 2) {
      double len, wid;
      extents(deg * M_PI / 180, &len, &wid);
      if (wid < best) best = wid, yaw = deg * M_PI / 180;
    }
  }
  while (yaw <= -M_PI / 2) yaw += M_PI;
  while (yaw > M_PI / 2) yaw -= M_PI;
  Eigen::Vector2d middle;
  extents(yaw, &length, &width, &middle);
  if (width > length) {  // the narrowest direction found is the minor axis by definition
    std::swap(width, length);
    yaw += yaw > 0 ? -M_PI / 2 : M_PI / 2;
  }
  Box b;
  b.yaw = yaw;
  b.length = length;
  b.width = width;
  b.height = height;
  b.points = int(points.size());
  Eigen::Vector2d xy(mx, my);
  if (p.centroid == BoxParams::CentroidFrom::TopExtent) {
    // The middle of the top face's extents along the same axes: what sticks out below the top
    // (side faces, a smear of foreground disparity over the table beside the object) moves
    // neither end.
    std::vector<double> along, across;
    const Eigen::Vector2d major(std::cos(yaw), std::sin(yaw)), minor(-std::sin(yaw), std::cos(yaw));
    for (const auto& q : points)
      if (q.z() >= top - p.top_band && q.z() <= top + p.top_band) {
        const Eigen::Vector2d r(q.x() - mx, q.y() - my);
        along.push_back(r.dot(major));
        across.push_back(r.dot(minor));
      }
    if (int(along.size()) >= std::max(5, p.min_points / 4)) {
      const double a = (quantile(along, p.trim) + quantile(along, 1 - p.trim)) / 2;
      const double c = (quantile(across, p.trim) + quantile(across, 1 - p.trim)) / 2;
      xy = Eigen::Vector2d(mx, my) + major * a + minor * c;
    } else {
      xy = middle;
    }
  } else if (p.centroid == BoxParams::CentroidFrom::Extent) {
    // The middle of the footprint's extents along its axes: the faces seen from the side project
    // onto the footprint's edges, so they move neither end.
    xy = middle;
  } else if (p.centroid == BoxParams::CentroidFrom::Top) {
    // The top face of a box or a standing cylinder is centred over its footprint; the side faces
    // that the tilted camera also sees pull the mean of all points towards the camera.
    Eigen::Vector2d s(0, 0);
    int k = 0;
    for (const auto& q : points)
      if (q.z() >= top - p.top_band && q.z() <= top + p.top_band) s += q.head<2>(), ++k;
    if (k >= std::max(5, p.min_points / 4)) xy = s / k;
  }
  b.centroid = Eigen::Vector3d(xy.x(), xy.y(), p.surface_z + height / 2);
  return b;
}

double grasp_height(double h, double z, double gripper_length) { return h - z < gripper_length ? z : h - gripper_length; }

BiasModel fit_bias(const std::vector<Eigen::Vector3d>& estimates, const std::vector<Eigen::Vector3d>& truths,
                   const std::string& frame) {
  if (estimates.size() != truths.size()) throw std::invalid_argument("as many estimates as truths are needed");
  if (estimates.size() < 3) throw std::invalid_argument("a bias model needs 3 positions or more");
  const Eigen::Index n = Eigen::Index(estimates.size());
  Eigen::MatrixXd A(n, 3), E(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    A.row(i) << 1, estimates[std::size_t(i)].x(), estimates[std::size_t(i)].y();
    E.row(i) = (estimates[std::size_t(i)] - truths[std::size_t(i)]).transpose();
  }
  BiasModel m;
  m.coefficients = A.colPivHouseholderQr().solve(E).transpose();
  m.frame = frame;
  m.samples = int(n);
  return m;
}

void save_bias(const BiasModel& m, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error("cannot write the bias model '" + path + "'");
  fs << "format" << "graspflow-stereo-bias" << "version" << 1;
  fs.writeComment("estimate - truth = coefficients * [1, x, y]^T per axis (rows x, y, z), x and y of the estimate, m");
  cv::Mat c;
  cv::eigen2cv(m.coefficients, c);
  fs << "frame" << m.frame << "samples" << m.samples << "coefficients" << c;
}

BiasModel load_bias(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("bias model '" + path + "' does not exist");
  BiasModel m;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw std::runtime_error("cannot be read");
    if (std::string(fs["format"]) != "graspflow-stereo-bias") throw std::runtime_error("is not a graspflow-stereo-bias file");
    cv::Mat c;
    fs["coefficients"] >> c;
    if (c.rows != 3 || c.cols != 3) throw std::runtime_error("'coefficients' must be a 3x3 matrix");
    c.convertTo(c, CV_64F);
    cv::cv2eigen(c, m.coefficients);
    m.frame = std::string(fs["frame"]);
    m.samples = int(fs["samples"]);
    if (!m.coefficients.allFinite()) throw std::runtime_error("'coefficients' are not all finite");
  } catch (const cv::Exception& e) {
    throw std::runtime_error("bias model '" + path + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("bias model '" + path + "' " + e.what());
  }
  return m;
}

}  // namespace graspflow::stereo
