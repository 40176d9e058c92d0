// The second ground-removal method, for comparison with the v-disparity line: a RANSAC plane on
// the 3D points with PCL (pcl::SACSegmentation, SACMODEL_PLANE), the way a PCL user removes a
// table. Kept in its own file: PCL's headers are slow to compile.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "graspflow/types/camera_model.hpp"

namespace graspflow::stereo {

struct PlaneParams {
  double distance = 0.01;  // m: points this close to the plane are ground
  int max_iterations = 200;
  int step = 2;            // every step-th pixel in x and y is used for the fit (all are classified)
  double min_support = 0.2;
};

struct GroundPlane {
  bool found = false;
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();  // a x + b y + c z + d = 0, camera frame, unit normal
  double support = 0;  // share of the fitted points on the plane
  std::string why;
};

GroundPlane fit_ground_plane(const cv::Mat& disparity, const CameraModel& camera, double baseline_m, const PlaneParams& p);

// A copy with the pixels whose points lie within `distance` of the plane, or beyond it as seen
// from the camera (under the table), set to NaN.
cv::Mat remove_plane(const cv::Mat& disparity, const CameraModel& camera, double baseline_m, const GroundPlane& plane,
                     double distance);

}  // namespace graspflow::stereo
