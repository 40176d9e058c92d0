#include "variance_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace graspflow::tof {

namespace {
bool valid(const pcl::PointXYZI& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
}  // namespace

VarianceFilter::VarianceFilter(VarianceFilterParams params) : params_(params) {
  if (params_.frames < 1) throw std::invalid_argument("frames must be at least 1");
  if (!(params_.max_sigma_m >= 0)) throw std::invalid_argument("max_sigma_m must be >= 0");
}

PointCloud VarianceFilter::add(const PointCloud& frame) {
  const auto& c = frame.cloud;
  if (c.height <= 1 || std::size_t(c.width) * c.height != c.size())
    throw std::invalid_argument("an organized cloud (width x height, height > 1) is needed, got " + std::to_string(c.width) + " x " +
                                std::to_string(c.height) + " with " + std::to_string(c.size()) + " points");
  restarted_ = !window_.empty() && (window_.back().width != c.width || window_.back().height != c.height);
  if (restarted_) window_.clear();
  window_.push_back(c);
  while (int(window_.size()) > params_.frames) window_.pop_front();

  PointCloud out;
  out.frame_id = frame.frame_id;
  out.cloud.width = c.width;
  out.cloud.height = c.height;
  out.cloud.is_dense = false;
  out.cloud.header = c.header;
  out.cloud.points.resize(c.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool full = int(window_.size()) == params_.frames;
  const bool drop_all = !full && !params_.warmup_average;
  const double max_var = params_.max_sigma_m * params_.max_sigma_m;
  const double n = double(window_.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    auto& o = out.cloud.points[i];
    o.x = o.y = o.z = nan;
    o.intensity = c.points[i].intensity;
    if (drop_all) continue;
    double sx = 0, sy = 0, sz = 0, sa = 0, szz = 0;
    bool all_valid = true;
    for (const auto& f : window_) {
      const auto& p = f.points[i];
      if (!valid(p)) {
        all_valid = false;
        break;
      }
      sx += p.x, sy += p.y, sz += p.z, sa += p.intensity, szz += double(p.z) * p.z;
    }
    if (!all_valid) continue;
    const double mean_z = sz / n;
    // Population variance of z over the window (the noise is along the pixel's ray, nearly z
    // for the SR4000's field of view); max(0, .) against rounding of nearly equal values.
    const double var_z = std::max(0.0, szz / n - mean_z * mean_z);
    if (var_z > max_var) continue;
    o.x = float(sx / n), o.y = float(sy / n), o.z = float(mean_z), o.intensity = float(sa / n);
  }
  return out;
}

}  // namespace graspflow::tof
