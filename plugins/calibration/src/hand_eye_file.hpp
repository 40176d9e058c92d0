// The files of hand-eye calibration: robot poses (one per picture, what the automatic capture
// writes and `graspflow calibrate hand-eye --poses` reads) and the result (OpenCV FileStorage
// YAML with the 4x4 `T` a graph's `frames:` entry reads: {parent, child, file, key: T}).
//
// Robot poses, YAML:
//   poses:
//     - {image: shot_00.png, translation: [0.61, -0.25, 0.86], quaternion: [1, 0, 0, 0]}   # x y z w
//     - {image: shot_01.png, matrix: [r00, r01, r02, tx, r10, ..., 0, 0, 0, 1]}           # row-major 4x4
//     - {image: shot_02.png, joints: [...]}   # also kept when known (the capture writes both)
// base_T_tool: the tool (flange) frame in the robot base frame, metres.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hand_eye.hpp"

namespace graspflow::calibration {

struct RobotPose {
  std::string image;  // file name the pose belongs to ("" when the file pairs by order)
  Eigen::Isometry3d base_T_tool = Eigen::Isometry3d::Identity();
  std::vector<double> joints;  // optional
};

// std::runtime_error naming the file and line: not YAML, no `poses` list, an entry without a
// pose, a quaternion that is not unit length, a matrix that is not rigid.
std::vector<RobotPose> read_robot_poses(const std::string& path);
void write_robot_poses(const std::vector<RobotPose>& poses, const std::string& path);

struct HandEyeFileInfo {
  std::string parent_frame, child_frame;  // T = parent_T_child
  std::string board, intrinsics, date;
  int views = 0;
};

// T = the chosen solution's X; also every method's numbers, Z (`base_T_board` or
// `tool_T_board`), the setup. Written atomically (temporary file + rename).
void write_hand_eye(const HandEyeResult& r, const HandEyeFileInfo& info, const std::string& path);

}  // namespace graspflow::calibration
