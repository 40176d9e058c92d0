# The conversions alone (no master), then the nodes against a private master per test
# (tests/support) with `rostopic pub/echo`, `rosbag play` and a roscpp helper as peers.
graspflow_add_test(ros_convert_test SOURCES convert_test.cpp image_wire_test.cpp LIBS graspflow_ros_convert LABELS ros)
graspflow_add_test(ros_packet_test SOURCES packet_codec_test.cpp LIBS graspflow_ros_packet LABELS ros)

# The roscpp peer: a process of its own (one ROS node per process; the plugin is the tests').
add_executable(ros_test_peer ros_test_peer.cpp)
target_link_libraries(ros_test_peer PRIVATE graspflow_ros_deps)
add_dependencies(ros_test_peer graspflow_ros_msgs)
graspflow_warnings(ros_test_peer)

find_program(GRASPFLOW_ROSTOPIC rostopic)
find_program(GRASPFLOW_ROSBAG rosbag)
find_program(GRASPFLOW_ROSMASTER rosmaster)
if(GRASPFLOW_ROSTOPIC AND GRASPFLOW_ROSBAG AND GRASPFLOW_ROSMASTER)
  set(_support ${PROJECT_SOURCE_DIR}/tests/support)
  graspflow_add_test(ros_nodes_test SOURCES sources_test.cpp rgbd_test.cpp sinks_test.cpp graphs_test.cpp
                     ${_support}/ros_master.cpp ${_support}/ros_peer.cpp
                     LIBS ${PCL_COMMON_LIBRARIES} LABELS ros)
  # No roscpp here: the plugin is this process's ROS node. PCL for PointCloud.
  target_include_directories(ros_nodes_test PRIVATE ${_support})
  target_include_directories(ros_nodes_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(ros_nodes_test PRIVATE GRASPFLOW_ROS_TEST_PEER="$<TARGET_FILE:ros_test_peer>")
  add_dependencies(ros_nodes_test graspflow_ros ros_test_peer)
  # Graphs across processes and record / replay, through the CLI (needs the imgproc plugin).
  graspflow_add_test(ros_processes_test SOURCES processes_test.cpp ${_support}/ros_master.cpp ${_support}/ros_peer.cpp
                     LIBS nlohmann_json::nlohmann_json LABELS ros)
  target_include_directories(ros_processes_test PRIVATE ${_support})
  add_dependencies(ros_processes_test graspflow_ros graspflow_imgproc)
  # The UR5 + Kinect SIFT graph in two processes (needs the cell's plugins).
  graspflow_add_test(ros_ur5_split_test SOURCES ur5_split_test.cpp ${_support}/ros_master.cpp ${_support}/ros_peer.cpp
                     LIBS nlohmann_json::nlohmann_json LABELS "ros;graphs")
  target_include_directories(ros_ur5_split_test PRIVATE ${_support})
  add_dependencies(ros_ur5_split_test graspflow_ros graspflow_sim graspflow_features graspflow_recognition
                   graspflow_geometry graspflow_eval graspflow_arms graspflow_io)
else()
  message(STATUS "ros plugin: node tests off (need python3-rostopic, python3-rosbag, python3-rosmaster)")
endif()
