// Ground truth emitted by simulated sensors, to measure accuracy against.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow {

struct GroundTruthObject {
  std::string id;
  Eigen::Isometry3d pose_world = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pose_sensor = Eigen::Isometry3d::Identity();  // in the sensor's optical frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  cv::Rect2d box;            // axis-aligned image box
  cv::RotatedRect obb;       // oriented image box
  double angle_deg = 0;      // in-plane angle in the image
  double visible_fraction = 0;
  cv::Mat mask;              // CV_8U, 255 where the object is visible
};

struct GroundTruth {
  std::vector<GroundTruthObject> objects;
  std::string sensor_frame;
  std::string world_frame = "world";
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();  // the sensor's optical frame in the world
};

}  // namespace graspflow
