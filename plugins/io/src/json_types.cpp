#include "json_types.hpp"

#include <cmath>

namespace graspflow::io {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json vec(const Eigen::Vector3d& v) { return {num(v.x()), num(v.y()), num(v.z())}; }

}  // namespace

nlohmann::json pose_json(const Eigen::Isometry3d& pose, const std::string& frame) {
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  // q and -q are the same rotation: one sign, so that equal poses give equal text.
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {{"translation", vec(pose.translation())},
          {"quaternion", {num(q.x()), num(q.y()), num(q.z()), num(q.w())}},
          {"frame", frame}};
}

nlohmann::json box_json(const cv::Rect2d& b) { return {num(b.x), num(b.y), num(b.width), num(b.height)}; }

nlohmann::json rotated_box_json(const cv::RotatedRect& r) {
  if (!(r.size.width > 0 && r.size.height > 0)) return nullptr;
  return {{"center", {num(r.center.x), num(r.center.y)}},
          {"size", {num(r.size.width), num(r.size.height)}},
          {"angle_deg", num(r.angle)}};
}

nlohmann::json objects_json(const ObjectPoses& objects) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& o : objects.objects) {
    const bool has_pixel = o.pixel.x >= 0 && o.pixel.y >= 0;
    items.push_back({{"id", o.id},
                     {"pose", pose_json(o.pose, objects.frame_id)},
                     {"size", vec(o.size)},
                     {"confidence", num(o.confidence)},
                     {"metric", o.metric},
                     {"pixel", has_pixel ? nlohmann::json{num(o.pixel.x), num(o.pixel.y)} : nlohmann::json(nullptr)},
                     {"box", box_json(o.box)},
                     {"angle_deg", num(o.angle_deg)},
                     {"scale", num(o.scale)},
                     {"inliers", o.inliers}});
  }
  return {{"frame_id", objects.frame_id}, {"objects", items}};
}

nlohmann::json detections_json(const Detections& detections) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& d : detections.items)
    items.push_back({{"class_id", d.class_id},
                     {"label", d.label},
                     {"score", num(d.score)},
                     {"box", box_json(d.box)},
                     {"rotated", rotated_box_json(d.rotated)}});
  return {{"frame_id", detections.frame_id},
          {"image_size", {detections.image_size.width, detections.image_size.height}},
          {"detections", items}};
}

nlohmann::json targets_json(const GraspTargets& targets) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& t : targets.targets)
    items.push_back({{"object_id", t.object_id},
                     {"pose", pose_json(t.pose, targets.frame_id)},
                     {"approach", vec(t.approach)},
                     {"width", num(t.width)},
                     {"score", num(t.score)}});
  return {{"frame_id", targets.frame_id}, {"targets", items}};
}

nlohmann::json arm_json(const ArmState& arm) {
  nlohmann::json q = nlohmann::json::array(), qd = nlohmann::json::array();
  for (double v : arm.q) q.push_back(num(v));
  for (double v : arm.qd) qd.push_back(num(v));
  return {{"frame_id", arm.frame_id}, {"q", q}, {"qd", qd}, {"tcp", pose_json(arm.tcp, arm.frame_id)},
          {"gripper_width", num(arm.gripper_width)}, {"moving", arm.moving}, {"holding", arm.holding}};
}

}  // namespace graspflow::io
