# One graspflow packet of a type without a ROS message of its own (object poses, grasp targets,
# ground truth, arm state, features, contours, disparity), as an edge between two processes of a
# graph or a rosbag stores it. header.stamp is the packet's timestamp; header.frame_id is empty.
# `type` names the graspflow type (e.g. graspflow::GraspTargets); `data` is its bytes in the
# layout of plugins/ros/src/packet_codec.hpp (format version first).
std_msgs/Header header
uint64 seq
string type
uint8[] data
