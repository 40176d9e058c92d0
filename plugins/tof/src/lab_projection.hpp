// ToF depth in the lab camera's image ([ToF-handover] §II.A): "depth-labeled point cloud data is
// projected onto the Point Grey camera image plane. Because the ToF camera may see points behind
// objects in the lab camera image, it is necessary to remove points that are occluded from the
// perspective of the lab camera. This is done by dividing the lab camera image into cells (10x10
// in the experiments) and assigning all pixels within a cell with the minimum depth of a point
// from the ToF camera that project into the cell."
//
// Why cells and not a per-pixel z-buffer: the ToF's 176x144 points are about 3 lab pixels apart,
// so in a plain z-buffer most lab pixels of a near object receive no point of it, and a point of
// the background the ToF sees past the object's edge (but the lab camera does not) lands alone
// in such a pixel: background depth "leaks" through the object. A cell holds several of the
// object's points, so its minimum is the object's.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "graspflow/types/camera_model.hpp"
#include "graspflow/types/point_cloud.hpp"

namespace graspflow::tof {

struct LabProjection {
  cv::Mat depth;          // CV_32F lab_camera.height x width; z in the lab optical frame, m; NaN = no point
  int points_in_view = 0; // valid points that landed in the image
  int cells_filled = 0;
};

// Carries each valid point (finite) of `cloud` into the lab optical frame with lab_T_cloud,
// projects the ones in front of the camera (z > 0) with the lab camera's model (cv::projectPoints
// with its distortion when it has any, so the depth registers to the raw, unrectified image),
// and fills each `cell` x `cell` block of the image (the last row and column of blocks clipped to
// the image) with the minimum z of the points whose pixel (rounded to the nearest) falls into it.
// cell = 1 is a plain z-buffer. near_band > 0 (m): the cell takes the median z of its points within
// near_band of the cell's minimum instead of the minimum itself — still the nearest surface (the
// background behind is further than the band), but not its single nearest noisy point: the
// minimum of n noisy returns sits ~1.5 sigma in front of the surface for n ~ 12 (a bias the
// paper's rule has). std::invalid_argument for an invalid camera model, cell < 1 or near_band < 0.
LabProjection project_min_depth_cells(const pcl::PointCloud<pcl::PointXYZI>& cloud, const Eigen::Isometry3d& lab_T_cloud,
                                      const CameraModel& lab_camera, int cell, double near_band = 0);

}  // namespace graspflow::tof
