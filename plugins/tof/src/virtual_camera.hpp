// The ToF cloud seen by a virtual pinhole camera at the cloud's origin ([ToF-handover] §II.A):
// the SR4000's cloud has its origin "just in front of the lens", not at the centre of its
// infrared image, which "would thwart any attempt to calibrate the two images directly" with a
// stereo calibration. So the amplitude-labelled points are reprojected into a virtual camera
// that shares the cloud's origin and axes (focal length 260 px, 176x144), the pixel values
// interpolated over the k nearest projected points (KNN); a stereo calibration of that image
// against the lab camera then gives lab_T_origin, the transform the cloud needs.
#pragma once

#include <opencv2/core.hpp>

#include "graspflow/types/camera_model.hpp"
#include "graspflow/types/point_cloud.hpp"

namespace graspflow::tof {

enum class Weighting { InverseDistance, Uniform };

struct VirtualCameraParams {
  CameraModel camera;           // the virtual pinhole (no distortion); width, height, fx, fy, cx, cy
  int k = 4;                    // neighbours interpolated per pixel
  Weighting weighting = Weighting::InverseDistance;
  double max_distance_px = 1.5; // a neighbour farther from the pixel centre is not used
  // m: neighbours whose z differs from the nearest neighbour's by more lie on another surface
  // (across a depth edge) and are left out of both the amplitude and the depth.
  double edge_gap_m = 0.03;
};

// The virtual camera's model: fx = fy = f, (cx, cy) = the given centre, or the image centre
// ((w - 1) / 2, (h - 1) / 2) for a negative value.
CameraModel virtual_camera_model(int width, int height, double f, double cx = -1, double cy = -1);

struct VirtualImages {
  cv::Mat amplitude;  // CV_32F interpolated amplitude (the points' intensity); NaN = no neighbour
  cv::Mat depth;      // CV_32F z in the virtual camera (= the cloud's frame), m; NaN = no neighbour
  int points_used = 0;  // valid points (finite, z > 0) that were projected
};

// Projects every valid point (finite, z > 0) of the cloud (in its own frame, which is the virtual
// camera's optical frame) to the virtual image plane, indexes the 2D projections in a
// pcl::KdTreeFLANN and, for each pixel centre, takes its k nearest projections within
// max_distance_px. The nearest one decides the surface the pixel sees; of the k, those within
// edge_gap_m of its z give the amplitude and the depth as their weighted mean, so that no pixel
// blends a foreground with the background behind it. Any cloud layout works (organized or not).
// An empty or all-invalid cloud gives all-NaN images. std::invalid_argument for an invalid model,
// k < 1 or max_distance_px <= 0.
VirtualImages reproject_to_virtual_camera(const pcl::PointCloud<pcl::PointXYZI>& cloud, const VirtualCameraParams& params);

// mono8 for the chessboard detector: 0 where no point (NaN), else amplitude * 255 / the given
// percentile of the valid amplitudes, saturated. A high percentile rather than the maximum: the
// SR4000's amplitude falls as 1/r^2, so a few near, bright pixels would otherwise darken the board.
cv::Mat amplitude_to_mono8(const cv::Mat& amplitude, double percentile = 99.0);

}  // namespace graspflow::tof
