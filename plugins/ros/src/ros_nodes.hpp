// The ros plugin's node and resource types, one file per group, registered together in plugin.cpp.
#pragma once

#include "graspflow/plugin.hpp"

namespace graspflow::rosnode {
NodeType image_source_type();         // ros_image
NodeType depth_source_type();         // ros_depth
NodeType cloud_source_type();         // ros_cloud
NodeType joint_state_source_type();   // ros_joint_state
NodeType pose_publisher_type();       // ros_pose_publisher
NodeType detections_publisher_type(); // ros_detections
NodeType image_publisher_type();      // ros_image_publisher
ResourceType tf_resource_type();      // ros_tf
}  // namespace graspflow::rosnode
