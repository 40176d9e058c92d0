// Conversions between graspflow's packet types and ROS 1 messages, both ways. No ROS connection
// is needed: they only fill or read message structs, so they serve the plugin's nodes, rosbag
// files and any edge that crosses a process boundary alike.
//
// Timestamps: graspflow timestamps are int64 nanoseconds, header.stamp is sec + nsec; they map
// one to one for 0 <= t < 2^32 s (ros::Time's range). frame_id is copied as it is.
// Every function throws ConvertError (naming the field and the value) on input it cannot map.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <graspflow_msgs/Detections.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspflow/packet.hpp"
#include "graspflow/types/camera_model.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "graspflow/types/point_cloud.hpp"

namespace graspflow::rosconv {

class ConvertError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------- time and headers
// Throws ConvertError for a negative timestamp or one past ros::Time's range.
ros::Time to_ros_time(Timestamp ns);
Timestamp from_ros_time(const ros::Time& t);
std_msgs::Header make_header(Timestamp ns, const std::string& frame_id);

// ---------------------------------------------------------------- images and cameras
// Image encodings kept as they are: bgr8, rgb8, mono8, mono16 (16UC1 reads as mono16, 8UC1 as
// mono8, 8UC3 as bgr8). Other colour encodings cv_bridge knows (bgra8, rgba8, yuv422, bayer_*)
// are converted to bgr8. The pixels are copied out of the message.
Image image_from_msg(const sensor_msgs::Image& msg);
// The Mat's type must fit the encoding (CV_8UC3 for bgr8/rgb8, CV_8UC1 mono8, CV_16UC1 mono16).
sensor_msgs::Image to_image_msg(const Image& image, Timestamp ts);
// The same into `out`, reusing its pixel buffer (a stream of equal frames allocates once).
void to_image_msg(const Image& image, Timestamp ts, sensor_msgs::Image& out);
// What to_image_msg checks (a Mat that fits one of those encodings): ConvertError otherwise.
void check_image(const Image& image);

// K, D, width and height. D is read for plumb_bob and rational_polynomial (OpenCV's coefficient
// order); all zeros, or an empty D, is "no distortion" (an empty CameraModel::distortion).
// Other distortion models (equidistant, ...) have no CameraModel equivalent: ConvertError.
CameraModel camera_from_info(const sensor_msgs::CameraInfo& info);
// plumb_bob with D = k1 k2 p1 p2 k3 (zeros when the model has none), rational_polynomial for 8
// coefficients; R = identity, P = [K | 0].
sensor_msgs::CameraInfo to_camera_info(const CameraModel& camera, Timestamp ts, const std::string& frame_id);

// Depth: 32FC1 in metres (copied; 0 and NaN stay what they are) or 16UC1 in millimetres
// (-> metres, 0 -> NaN). Anything else: ConvertError naming the encoding.
DepthImage depth_from_msg(const sensor_msgs::Image& msg);
enum class DepthEncoding { Metres32F, Millimetres16U };
// Metres32F: 32FC1 as it is. Millimetres16U: 16UC1, NaN / <= 0 / beyond 65.535 m -> 0.
sensor_msgs::Image to_depth_msg(const DepthImage& depth, Timestamp ts, DepthEncoding encoding = DepthEncoding::Metres32F);
void to_depth_msg(const DepthImage& depth, Timestamp ts, sensor_msgs::Image& out,
                  DepthEncoding encoding = DepthEncoding::Metres32F);
// What to_depth_msg checks (a non-empty CV_32FC1 Mat): ConvertError otherwise.
void check_depth(const DepthImage& depth);

// ---------------------------------------------------------------- point clouds
// Fields x y z (FLOAT32, required) and intensity (any numeric type, read as float; 0 when the
// cloud has none). Organized clouds (height > 1) keep width x height; NaN points are kept.
PointCloud cloud_from_msg(const sensor_msgs::PointCloud2& msg);
// x y z intensity, FLOAT32 each, point_step 16, little-endian; is_dense from the PCL cloud.
sensor_msgs::PointCloud2 to_cloud_msg(const PointCloud& cloud, Timestamp ts);

// ---------------------------------------------------------------- arm
// q = position, qd = velocity (zeros when the message has none). With `joints` given, those
// joints in that order (a name missing from the message: ConvertError listing what it has);
// empty: the message's order.
ArmState arm_from_joint_state(const sensor_msgs::JointState& msg, const std::vector<std::string>& joints = {});
// Names from `joints` (its size must match q) or joint_1 ... joint_N when empty.
sensor_msgs::JointState to_joint_state(const ArmState& arm, Timestamp ts, const std::vector<std::string>& joints = {});

// ---------------------------------------------------------------- poses
geometry_msgs::Pose to_pose_msg(const Eigen::Isometry3d& pose);
// The quaternion is normalised; a zero quaternion is ConvertError.
Eigen::Isometry3d pose_from_msg(const geometry_msgs::Pose& msg);

// The first metric pose (ObjectPose::metric; optionally only the object with id `object`), in
// the poses' frame; nullopt when there is none. Image-plane results have no 3D pose to send.
std::optional<geometry_msgs::PoseStamped> first_pose_msg(const ObjectPoses& poses, Timestamp ts,
                                                         const std::string& object = "");
// The best grasp (targets[0]) as the tool pose; nullopt when there is none.
std::optional<geometry_msgs::PoseStamped> best_pose_msg(const GraspTargets& grasps, Timestamp ts);
// Every metric pose / every grasp, in order.
geometry_msgs::PoseArray to_pose_array(const ObjectPoses& poses, Timestamp ts);
geometry_msgs::PoseArray to_pose_array(const GraspTargets& grasps, Timestamp ts);

// ---------------------------------------------------------------- detections
// graspflow_msgs/Detections (plugins/ros/msg): boxes, scores, labels, oriented boxes and the image
// size; masks are not carried.
graspflow_msgs::Detections to_detections_msg(const Detections& detections, Timestamp ts);
Detections detections_from_msg(const graspflow_msgs::Detections& msg);

}  // namespace graspflow::rosconv
