// The io plugin's node types, one file each, registered together in plugin.cpp.
#pragma once

#include "graspflow/plugin.hpp"

namespace graspflow::io {
NodeType image_files_type();
NodeType depth_files_type();
NodeType video_source_type();
NodeType pcd_source_type();
NodeType image_writer_type();
NodeType json_writer_type();
NodeType pcd_writer_type();
}  // namespace graspflow::io
