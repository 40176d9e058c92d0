// The SR4000's temporal filter of [ToF-handover] §II.A: "a simple averaging filter was used to
// remove the white noise. Any point that measured a variance higher than some threshold over
// three frames was removed." Per pixel of the organized cloud, the mean over the last N frames;
// a pixel whose z varies more than the threshold over them, or that is invalid in any of them,
// is dropped (NaN). A pixel that sees an object and then the background behind it (the object
// moved) has a large variance, so it is dropped rather than averaged to a depth between the two
// (no "ghost" at an intermediate depth).
#pragma once

#include <deque>
#include <string>

#include "graspflow/types/point_cloud.hpp"

namespace graspflow::tof {

struct VarianceFilterParams {
  int frames = 3;            // N ([ToF-handover] §II.A: three)
  double max_sigma_m = 0.02; // largest population standard deviation of z over the N frames, m (variance = sigma^2)
  // Before N frames exist: true, filter over the frames so far (the first frame passes as it is,
  // the variance needs two); false, drop every pixel until the window is full.
  bool warmup_average = true;
};

class VarianceFilter {
 public:
  explicit VarianceFilter(VarianceFilterParams params);

  // Adds an organized frame and returns the filtered one (same size and frame_id; intensity and
  // x, y, z the means over the window). std::invalid_argument for an unorganized cloud (height 1
  // or width x height != size). A frame of another size than the window's restarts the window
  // (restarted() tells).
  PointCloud add(const PointCloud& frame);

  int window_size() const { return int(window_.size()); }
  bool restarted() const { return restarted_; }

 private:
  VarianceFilterParams params_;
  std::deque<pcl::PointCloud<pcl::PointXYZI>> window_;
  bool restarted_ = false;
};

}  // namespace graspflow::tof
