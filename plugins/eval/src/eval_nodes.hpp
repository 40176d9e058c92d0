// The eval plugin's node types, one file each, registered together in plugin.cpp.
#pragma once

#include "graspflow/plugin.hpp"

namespace graspflow::eval {
NodeType pose_error_type();
NodeType draw_detections_type();
}  // namespace graspflow::eval
