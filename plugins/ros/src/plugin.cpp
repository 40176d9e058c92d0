// ros: ROS 1 topics as graph sources and sinks, and the tf tree as a graph's changing frames.
// Also the bridges of graphs across processes and the recorders / players of rosbag files, and
// Barrett's WAM and BarrettHand through their ROS driver (wam_arm, barrett_hand).
#include "bag.hpp"
#include "ros_nodes.hpp"
#ifdef GRASPFLOW_ROS_WAM
#include "wam_resources.hpp"
#define GRASPFLOW_ROS_WAM_TYPES , graspflow::rosnode::wam::wam_arm_type(), graspflow::rosnode::wam::barrett_hand_type()
#else
#define GRASPFLOW_ROS_WAM_TYPES
#endif

namespace r = graspflow::rosnode;
namespace b = graspflow::ros_bridge;

GRASPFLOW_PLUGIN("ros", "0.1.0", r::image_source_type(), r::depth_source_type(), r::cloud_source_type(),
                 r::joint_state_source_type(), r::pose_publisher_type(), r::detections_publisher_type(),
                 r::image_publisher_type(), r::tf_resource_type(), b::bridge_types(), b::bag_types(),
                 GRASPFLOW_RESOURCE(b::BagWriterResource, "ros_bag_writer") GRASPFLOW_ROS_WAM_TYPES)
