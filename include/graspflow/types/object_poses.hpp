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
  // True when `pose` (and `size`) are metric 3D; false for image-plane results, where only the
  // image fields below are set and `pose` is the identity.
  bool metric = false;
  // Image evidence, when the pose came from an image (else pixel < 0).
  cv::Point2d pixel{-1, -1};
  double scale = 0, angle_deg = 0;
  cv::Rect2d box;
  int inliers = 0;
  // Per matched model feature (recognisers that vote, [ToF-handover] §II.D): the pixel where it puts the
  // object centre, its depth relative to that centre in metres (NaN when the model has none), and
  // the pixel where the feature itself was seen (negative when unknown): the depth measured there
  // minus the relative depth is this feature's estimate of the centre's depth.
  struct Vote {
    cv::Point2d centre;
    double relative_depth = 0;
    cv::Point2d feature{-1, -1};
  };
  std::vector<Vote> votes;
};

struct ObjectPoses {
  std::vector<ObjectPose> objects;
  std::string frame_id;  // a 3D frame, or an image's optical frame for image-plane poses
};

}  // namespace graspflow
