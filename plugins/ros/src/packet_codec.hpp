// The bytes of graspflow values that have no ROS message of their own (object poses, grasp
// targets, ground truth, detections, arm state, features, contours, disparity): what a
// graspflow_msgs/Packet carries across processes and what a rosbag stores for them.
//
// Layout: little-endian, no padding; a value is its fields in declaration order; a string is a
// u32 length and its bytes; a vector a u32 count and its elements; a cv::Mat i32 rows, i32 cols,
// i32 type and rows*cols*elemSize bytes (continuous); an Eigen::Isometry3d its 4x4 matrix, 16
// f64 column-major; an optional a u8 (0/1) and the value. Every value starts with a u32 format
// version (kPacketFormat) so a reader rejects bytes of another version instead of misreading them.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/contours.hpp"
#include "graspflow/types/features.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"

namespace graspflow::ros_bridge {

constexpr std::uint32_t kPacketFormat = 1;

// Thrown for bytes that are short, of another format version, or malformed.
class CodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Bytes = std::vector<std::uint8_t>;

Bytes encode(const ObjectPoses& v);
Bytes encode(const GraspTargets& v);
Bytes encode(const GroundTruth& v);
Bytes encode(const Detections& v);
Bytes encode(const ArmState& v);
Bytes encode(const Features& v);
Bytes encode(const Contours& v);
Bytes encode(const Disparity& v);

// decode<T>(bytes): the value encode() wrote; CodecError otherwise.
template <class T>
T decode(const Bytes& bytes);

}  // namespace graspflow::ros_bridge
