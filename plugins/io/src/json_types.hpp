// JSON form of the shared result types (ObjectPoses, Detections, GraspTargets, ArmState), for
// json_writer and for other plugins that publish results as JSON. Library graspflow_io_json.
//
// A pose is {"translation": [x, y, z], "quaternion": [x, y, z, w], "frame": "..."} (metres; the
// quaternion normalised, w >= 0); a box [x, y, width, height] in pixels; a rotated box
// {"center": [u, v], "size": [w, h], "angle_deg": a} or null when its size is 0. Non-finite
// numbers become null (JSON has no NaN).
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/object_poses.hpp"

namespace graspflow::io {

nlohmann::json pose_json(const Eigen::Isometry3d& pose, const std::string& frame);
nlohmann::json box_json(const cv::Rect2d& box);
nlohmann::json rotated_box_json(const cv::RotatedRect& box);

// {"frame_id", "objects": [{"id", "pose", "size", "confidence", "metric", "pixel" (null when the
// pose has no image evidence), "box", "angle_deg", "scale", "inliers"}]}
nlohmann::json objects_json(const ObjectPoses& objects);
// {"frame_id", "image_size": [w, h], "detections": [{"class_id", "label", "score", "box", "rotated"}]}
nlohmann::json detections_json(const Detections& detections);
// {"frame_id", "targets": [{"object_id", "pose", "approach": [x, y, z], "width", "score"}]}
nlohmann::json targets_json(const GraspTargets& targets);
// {"frame_id", "q", "qd", "tcp" (pose), "gripper_width", "moving", "holding"}
nlohmann::json arm_json(const ArmState& arm);

}  // namespace graspflow::io
