// detections_to_grasps (see the .cpp for the example graph and the tool pose convention).
#pragma once

#include <string>
#include <vector>

#include "graspflow/node.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "pixel_to_world.hpp"

namespace graspflow::geometry {

class DetectionsToGrasps : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;

 private:
  bool jaws_blocked(const Detections& dets, std::size_t i, const GraspTarget& t, const CameraModel& K,
                    const Eigen::Isometry3d& target_T_camera) const;
  bool jaws_inside(const GraspTarget& t) const;

  std::string target_frame_, camera_frame_;
  PartGraspParams grasp_;
  double min_score_ = 0, jaw_opening_ = 0, jaw_margin_ = 0.01, jaw_length_ = 0.024, jaw_thickness_ = 0.01;
  bool skip_blocked_ = false;
  std::vector<double> keep_in_;
  OnceLog log_;
};

}  // namespace graspflow::geometry
