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

  std::string target_frame_, camera_frame_;
  PartGraspParams grasp_;
  double min_score_ = 0;
  std::vector<double> head_known_in_;  // areas, 4 values each
  bool skip_blocked_ = false;
  GripParams grip_;  // the jaws, keep_in and the grip's place along the part
  OnceLog log_;
};

}  // namespace graspflow::geometry
