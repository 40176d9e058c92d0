#include "pose_error.hpp"

namespace graspflow::eval {

Eigen::Isometry3d frame_T_world(const FrameTree& frames, const std::string& frame, const GroundTruth& gt) {
  if (auto T = frames.find(frame, gt.world_frame)) return *T;
  if (frame == gt.sensor_frame) return gt.world_T_sensor.inverse();
  if (auto T = frames.find(frame, gt.sensor_frame)) return *T * gt.world_T_sensor.inverse();
  throw FrameError("cannot compare poses in frame '" + frame + "' with ground truth in '" + gt.world_frame +
                   "' (sensor '" + gt.sensor_frame + "'): the graph's frames connect '" + frame +
                   "' to neither");
}

std::vector<PositionError> position_errors(const ObjectPoses& poses, const GroundTruth& gt,
                                           const Eigen::Isometry3d& frame_T_world) {
  std::vector<PositionError> out;
  for (const auto& o : poses.objects) {
    if (!o.metric) continue;
    for (const auto& g : gt.objects) {
      if (g.id != o.id) continue;
      out.push_back({o.id, o.pose.translation(), frame_T_world * g.pose_world.translation()});
      break;
    }
  }
  return out;
}

}  // namespace graspflow::eval
