// Recognised objects with 6-DoF poses in a named frame.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspflow {

struct ObjectPose {
  std::string id;  // object/model name
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object in `ObjectPoses::frame_id`
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // bounding box extents, metres
  double confidence = 0;
  // Image evidence, when the pose came from an image (else pixel < 0).
  cv::Point2d pixel{-1, -1};
  double scale = 0, angle_deg = 0;
  cv::Rect2d box;
  int inliers = 0;
};

struct ObjectPoses {
  std::vector<ObjectPose> objects;
  std::string frame_id;  // a 3D frame, or an image's optical frame for image-plane poses
};

}  // namespace graspflow
