// From a region of the disparity map to a box and a top grasp ([Stereo-RT100] §4.4–4.5): the
// region's 3D points (eqs. 1–4), orientation and principal axes from second-order central moments
// (eqs. 9–11), height above the table, width across the minor axis, the grasp point with the z'
// rule (eq. 12), and the position bias correction fitted in simulation (replacing the paper's
// hand-fitted eqs. 13–16).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspflow/types/camera_model.hpp"

namespace graspflow::stereo {

// The region's points in the target frame: Z = f B / d along the ray of each pixel of `mask`
// (CV_8U, non-zero = in), carried by target_T_camera. Unknown disparities are skipped.
std::vector<Eigen::Vector3d> region_points(const cv::Mat& disparity, const cv::Mat& mask, const CameraModel& camera,
                                           double baseline_m, const Eigen::Isometry3d& target_T_camera);

struct BoxParams {
  double surface_z = 0;    // height of the table top in the target frame (z up), m
  // Where x, y come from: the middle of the top face's extents along the principal axes (default),
  // the middle of the whole footprint's extents, the mean of the top face's points, or the mean of
  // all points ([Stereo-RT100] eqs. 9–10: biased towards the side faces a tilted camera sees).
  enum class CentroidFrom { TopExtent, Extent, Top, All } centroid = CentroidFrom::TopExtent;
  double top_band = 0.005;  // m below the top that counts as the top face
  double trim = 0.02;      // share of points cut at each end for extents and the top (outliers)
  int min_points = 30;
  // Second-moment eigenvalue ratio below which the footprint counts as round or square: the axis
  // is then the narrowest direction (searched in 2 degree steps), not the moments' noise.
  double isotropy = 1.3;
};

struct Box {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // x, y of the footprint, z = surface + height / 2
  double yaw = 0;       // rad, the major principal axis about z, in (-pi/2, pi/2]
  double length = 0;    // m along the major axis
  double width = 0;     // m along the minor axis
  double height = 0;    // m above the surface
  int points = 0;
};

// nullopt (and *why) when the region has fewer than min_points points, or none above the surface.
std::optional<Box> fit_box(const std::vector<Eigen::Vector3d>& points, const BoxParams& p, std::string* why = nullptr);

// [Stereo-RT100] eq. 12: the grasp height above the surface for an object of height h whose
// centroid is z above it, for fingers `gripper_length` long: z when h - z < gripper_length (the
// fingers reach the centroid from above), else h - gripper_length (as deep as they reach).
double grasp_height(double h, double z, double gripper_length);

// Position bias of the estimates, fitted from known positions (graspflow stereo-errors --fit):
// e = estimate - truth = A [1, x, y]^T for each axis, x and y of the estimate in the target
// frame; corrected = estimate - e. Stored in an OpenCV FileStorage YAML file.
struct BiasModel {
  Eigen::Matrix3d coefficients = Eigen::Matrix3d::Zero();  // row per axis (x, y, z): [c0, cx, cy]
  std::string frame;  // the frame the model was fitted in
  int samples = 0;

  Eigen::Vector3d error_at(const Eigen::Vector3d& estimate) const {
    return coefficients * Eigen::Vector3d(1, estimate.x(), estimate.y());
  }
  Eigen::Vector3d correct(const Eigen::Vector3d& estimate) const { return estimate - error_at(estimate); }
};

// Least squares over pairs (estimate, truth); throws std::invalid_argument for fewer than 3.
BiasModel fit_bias(const std::vector<Eigen::Vector3d>& estimates, const std::vector<Eigen::Vector3d>& truths,
                   const std::string& frame);
void save_bias(const BiasModel& m, const std::string& path);
// Throws std::runtime_error naming the file for a missing, unreadable or malformed file.
BiasModel load_bias(const std::string& path);

}  // namespace graspflow::stereo
