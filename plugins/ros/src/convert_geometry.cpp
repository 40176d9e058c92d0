// Point clouds, joint states, poses and detections (convert.hpp).
#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "convert.hpp"

namespace graspflow::rosconv {

namespace {

using sensor_msgs::PointField;

int field_size(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8: case PointField::UINT8: return 1;
    case PointField::INT16: case PointField::UINT16: return 2;
    case PointField::INT32: case PointField::UINT32: case PointField::FLOAT32: return 4;
    case PointField::FLOAT64: return 8;
    default: return 0;
  }
}

// One numeric field of a point, whatever its type (memcpy: the data need not be aligned).
float read_as_float(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case PointField::UINT8: return *p;
    case PointField::INT16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case PointField::UINT16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case PointField::INT32: { std::int32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v); }
    case PointField::UINT32: { std::uint32_t v; std::memcpy(&v, p, 4); return static_cast<float>(v); }
    case PointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case PointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return static_cast<float>(v); }
    default: return 0;
  }
}

const PointField* find_field(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const auto& f : msg.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::string field_names(const sensor_msgs::PointCloud2& msg) {
  std::string s;
  for (const auto& f : msg.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

}  // namespace

PointCloud cloud_from_msg(const sensor_msgs::PointCloud2& msg) {
  if (msg.is_bigendian) throw ConvertError("sensor_msgs/PointCloud2: big-endian clouds are not supported");
  const PointField* xyz[3] = {find_field(msg, "x"), find_field(msg, "y"), find_field(msg, "z")};
  for (int i = 0; i < 3; ++i) {
    if (!xyz[i] || xyz[i]->datatype != PointField::FLOAT32)
      throw ConvertError(std::string("sensor_msgs/PointCloud2: needs a FLOAT32 field '") + "xyz"[i] + "' (fields: " + field_names(msg) + ")");
  }
  const PointField* intensity = find_field(msg, "intensity");
  if (intensity && field_size(intensity->datatype) == 0) intensity = nullptr;
  for (const PointField* f : {xyz[0], xyz[1], xyz[2], intensity})
    if (f && f->offset + static_cast<std::uint32_t>(field_size(f->datatype)) > msg.point_step)
      throw ConvertError("sensor_msgs/PointCloud2: field '" + f->name + "' at offset " + std::to_string(f->offset) +
                         " does not fit point_step " + std::to_string(msg.point_step));
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(msg.width) * msg.point_step;
  if (msg.row_step < row_bytes || msg.data.size() < static_cast<std::uint64_t>(msg.row_step) * msg.height)
    throw ConvertError("sensor_msgs/PointCloud2: " + std::to_string(msg.data.size()) + " bytes of data for " + std::to_string(msg.width) +
                       "x" + std::to_string(msg.height) + " points of " + std::to_string(msg.point_step) + " bytes, row_step " +
                       std::to_string(msg.row_step));
  PointCloud out;
  out.frame_id = msg.header.frame_id;
  out.cloud.width = msg.width;
  out.cloud.height = msg.height;
  out.cloud.is_dense = msg.is_dense;
  out.cloud.points.resize(static_cast<std::size_t>(msg.width) * msg.height);
  out.cloud.header.frame_id = msg.header.frame_id;
  out.cloud.header.stamp = msg.header.stamp.toNSec() / 1000;  // PCL stamps are microseconds
  std::size_t i = 0;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c, ++i) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * msg.point_step;
      auto& q = out.cloud.points[i];
      std::memcpy(&q.x, p + xyz[0]->offset, 4);
      std::memcpy(&q.y, p + xyz[1]->offset, 4);
      std::memcpy(&q.z, p + xyz[2]->offset, 4);
      q.intensity = intensity ? read_as_float(p + intensity->offset, intensity->datatype) : 0.0f;
    }
  }
  return out;
}

sensor_msgs::PointCloud2 to_cloud_msg(const PointCloud& cloud, Timestamp ts) {
  const auto& c = cloud.cloud;
  if (static_cast<std::size_t>(c.width) * c.height != c.points.size())
    throw ConvertError("PointCloud: width " + std::to_string(c.width) + " x height " + std::to_string(c.height) + " != " +
                       std::to_string(c.points.size()) + " points");
  sensor_msgs::PointCloud2 msg;
  msg.header = make_header(ts, cloud.frame_id);
  msg.height = c.height;
  msg.width = c.width;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::uint32_t k = 0; k < 4; ++k) {
    PointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = false;
  msg.point_step = 16;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = c.is_dense;
  msg.data.resize(static_cast<std::size_t>(msg.row_step) * msg.height);
  std::uint8_t* out = msg.data.data();
  for (const auto& p : c.points) {
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    std::memcpy(out, v, sizeof v);
    out += sizeof v;
  }
  return msg;
}

ArmState arm_from_joint_state(const sensor_msgs::JointState& msg, const std::vector<std::string>& joints) {
  ArmState arm;
  arm.frame_id = msg.header.frame_id;
  const std::size_t n = msg.position.size();
  if (!msg.name.empty() && msg.name.size() != n)
    throw ConvertError("sensor_msgs/JointState: " + std::to_string(msg.name.size()) + " names for " + std::to_string(n) + " positions");
  if (!msg.velocity.empty() && msg.velocity.size() != n)
    throw ConvertError("sensor_msgs/JointState: " + std::to_string(msg.velocity.size()) + " velocities for " + std::to_string(n) + " positions");
  auto velocity = [&](std::size_t i) { return msg.velocity.empty() ? 0.0 : msg.velocity[i]; };
  if (joints.empty()) {
    arm.q = msg.position;
    for (std::size_t i = 0; i < n; ++i) arm.qd.push_back(velocity(i));
    return arm;
  }
  for (const auto& j : joints) {
    const auto it = std::find(msg.name.begin(), msg.name.end(), j);
    if (it == msg.name.end()) {
      std::string have;
      for (const auto& name : msg.name) have += (have.empty() ? "" : ", ") + name;
      throw ConvertError("sensor_msgs/JointState has no joint '" + j + "' (it has: " + (have.empty() ? "no names" : have) + ")");
    }
    const auto i = static_cast<std::size_t>(it - msg.name.begin());
    arm.q.push_back(msg.position[i]);
    arm.qd.push_back(velocity(i));
  }
  return arm;
}

sensor_msgs::JointState to_joint_state(const ArmState& arm, Timestamp ts, const std::vector<std::string>& joints) {
  if (!joints.empty() && joints.size() != arm.q.size())
    throw ConvertError(std::to_string(joints.size()) + " joint names for an arm state of " + std::to_string(arm.q.size()) + " joints");
  if (!arm.qd.empty() && arm.qd.size() != arm.q.size())
    throw ConvertError("ArmState: " + std::to_string(arm.qd.size()) + " velocities for " + std::to_string(arm.q.size()) + " joints");
  sensor_msgs::JointState msg;
  msg.header = make_header(ts, arm.frame_id);
  for (std::size_t i = 0; i < arm.q.size(); ++i) msg.name.push_back(joints.empty() ? "joint_" + std::to_string(i + 1) : joints[i]);
  msg.position = arm.q;
  msg.velocity = arm.qd;
  return msg;
}

geometry_msgs::Pose to_pose_msg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose m;
  m.position.x = pose.translation().x();
  m.position.y = pose.translation().y();
  m.position.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  m.orientation.w = q.w();
  return m;
}

Eigen::Isometry3d pose_from_msg(const geometry_msgs::Pose& msg) {
  Eigen::Quaterniond q(msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z);
  if (!(q.norm() > 1e-9)) throw ConvertError("geometry_msgs/Pose: zero quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(msg.position.x, msg.position.y, msg.position.z);
  return T;
}

std::optional<geometry_msgs::PoseStamped> first_pose_msg(const ObjectPoses& poses, Timestamp ts, const std::string& object) {
  for (const auto& o : poses.objects) {
    if (!o.metric || (!object.empty() && o.id != object)) continue;
    geometry_msgs::PoseStamped m;
    m.header = make_header(ts, poses.frame_id);
    m.pose = to_pose_msg(o.pose);
    return m;
  }
  return std::nullopt;
}

std::optional<geometry_msgs::PoseStamped> best_pose_msg(const GraspTargets& grasps, Timestamp ts) {
  if (grasps.targets.empty()) return std::nullopt;
  geometry_msgs::PoseStamped m;
  m.header = make_header(ts, grasps.frame_id);
  m.pose = to_pose_msg(grasps.targets.front().pose);
  return m;
}

geometry_msgs::PoseArray to_pose_array(const ObjectPoses& poses, Timestamp ts) {
  geometry_msgs::PoseArray m;
  m.header = make_header(ts, poses.frame_id);
  for (const auto& o : poses.objects)
    if (o.metric) m.poses.push_back(to_pose_msg(o.pose));
  return m;
}

geometry_msgs::PoseArray to_pose_array(const GraspTargets& grasps, Timestamp ts) {
  geometry_msgs::PoseArray m;
  m.header = make_header(ts, grasps.frame_id);
  for (const auto& g : grasps.targets) m.poses.push_back(to_pose_msg(g.pose));
  return m;
}

graspflow_msgs::Detections to_detections_msg(const Detections& detections, Timestamp ts) {
  graspflow_msgs::Detections m;
  m.header = make_header(ts, detections.frame_id);
  m.image_width = static_cast<std::uint32_t>(std::max(0, detections.image_size.width));
  m.image_height = static_cast<std::uint32_t>(std::max(0, detections.image_size.height));
  for (const auto& d : detections.items) {
    graspflow_msgs::Detection o;
    o.class_id = d.class_id;
    o.label = d.label;
    o.score = d.score;
    o.x = d.box.x;
    o.y = d.box.y;
    o.width = d.box.width;
    o.height = d.box.height;
    o.rotated_cx = d.rotated.center.x;
    o.rotated_cy = d.rotated.center.y;
    o.rotated_width = d.rotated.size.width;
    o.rotated_height = d.rotated.size.height;
    o.rotated_angle = d.rotated.angle;
    m.items.push_back(std::move(o));
  }
  return m;
}

Detections detections_from_msg(const graspflow_msgs::Detections& msg) {
  Detections out;
  out.frame_id = msg.header.frame_id;
  out.image_size = cv::Size(static_cast<int>(msg.image_width), static_cast<int>(msg.image_height));
  for (const auto& o : msg.items) {
    Detection d;
    d.class_id = o.class_id;
    d.label = o.label;
    d.score = o.score;
    d.box = cv::Rect2d(o.x, o.y, o.width, o.height);
    d.rotated = cv::RotatedRect(cv::Point2f(static_cast<float>(o.rotated_cx), static_cast<float>(o.rotated_cy)),
                                cv::Size2f(static_cast<float>(o.rotated_width), static_cast<float>(o.rotated_height)),
                                static_cast<float>(o.rotated_angle));
    out.items.push_back(std::move(d));
  }
  return out;
}

}  // namespace graspflow::rosconv
