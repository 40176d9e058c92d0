// Reads one `frames:` entry of a graph into the transform tree.
//
//   - {parent: world, child: base_link, translation: [0, 0, 0.775], rpy: [0, 0, 1.57]}
//   - {parent: base_link, child: camera, translation: [...], quaternion: [x, y, z, w]}
//   - {parent: tool0, child: camera, file: calib/hand_eye.yml, key: T}   # OpenCV FileStorage 4x4
#pragma once

#include "yaml_source.hpp"

namespace graspflow::detail {

void add_frame(const SourceFile& file, const YAML::Node& entry, FrameTree& tree, DiagnosticSink& sink);

}  // namespace graspflow::detail
