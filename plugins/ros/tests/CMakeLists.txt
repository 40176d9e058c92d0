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

# wam_arm and barrett_hand against a fake wam_node (fake_wam/fake_wam_node.py, rospy) on a private
# master. The fake's Python message classes are generated with genpy from the same .msg/.srv
# files (plugins/ros/barrett) plus std_srvs/Empty, which Debian ships for C++ only.
find_file(GRASPFLOW_GENPY_MSG_SCRIPT genmsg_py.py HINTS ${GRASPFLOW_GENCPP_PREFIX}/lib/genpy /usr/lib/genpy)
find_file(GRASPFLOW_GENPY_SRV_SCRIPT gensrv_py.py HINTS ${GRASPFLOW_GENCPP_PREFIX}/lib/genpy /usr/lib/genpy)
if(NOT GRASPFLOW_ROSPY_PYTHON)
  foreach(candidate ${GRASPFLOW_GENMSG_PYTHON} /usr/bin/python3)
    if(NOT GRASPFLOW_ROSPY_PYTHON)
      execute_process(COMMAND ${candidate} -c "import rospy, genpy, sensor_msgs.msg" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(GRASPFLOW_ROSPY_PYTHON ${candidate} CACHE FILEPATH "Python interpreter with rospy and genpy (the fake wam_node)")
      endif()
    endif()
  endforeach()
endif()
if(TARGET graspflow_ros_wam AND GRASPFLOW_ROSMASTER AND GRASPFLOW_ROSPY_PYTHON AND GRASPFLOW_GENPY_MSG_SCRIPT
   AND GRASPFLOW_GENPY_SRV_SCRIPT)
  set(_py ${CMAKE_CURRENT_BINARY_DIR}/fake_wam_types)
  set(_barrett ${CMAKE_CURRENT_SOURCE_DIR}/../barrett)
  set(_std_srvs ${CMAKE_CURRENT_SOURCE_DIR}/fake_wam/std_srvs/srv)
  set(_gen "")
  set(_inputs ${_std_srvs}/Empty.srv)
  foreach(msg ${GRASPFLOW_WAM_MSGS})
    list(APPEND _gen COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_MSG_SCRIPT} -p wam_msgs -Iwam_msgs:${_barrett}/wam_msgs/msg
         -o ${_py}/wam_msgs/msg ${_barrett}/wam_msgs/msg/${msg}.msg)
    list(APPEND _inputs ${_barrett}/wam_msgs/msg/${msg}.msg)
  endforeach()
  foreach(srv ${GRASPFLOW_WAM_SRVS})
    list(APPEND _gen COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_SRV_SCRIPT} -p wam_srvs -o ${_py}/wam_srvs/srv
         ${_barrett}/wam_srvs/srv/${srv}.srv)
    list(APPEND _inputs ${_barrett}/wam_srvs/srv/${srv}.srv)
  endforeach()
  add_custom_command(OUTPUT ${_py}/generated.stamp
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_py}/wam_msgs ${_py}/wam_srvs ${_py}/std_srvs
    ${_gen}
    COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_SRV_SCRIPT} -p std_srvs -o ${_py}/std_srvs/srv ${_std_srvs}/Empty.srv
    COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_MSG_SCRIPT} --initpy -p wam_msgs -o ${_py}/wam_msgs/msg
    COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_SRV_SCRIPT} --initpy -p wam_srvs -o ${_py}/wam_srvs/srv
    COMMAND ${GRASPFLOW_ROSPY_PYTHON} ${GRASPFLOW_GENPY_SRV_SCRIPT} --initpy -p std_srvs -o ${_py}/std_srvs/srv
    COMMAND ${CMAKE_COMMAND} -E touch ${_py}/wam_msgs/__init__.py ${_py}/wam_srvs/__init__.py ${_py}/std_srvs/__init__.py
            ${_py}/generated.stamp
    DEPENDS ${_inputs} COMMENT "genpy wam_msgs, wam_srvs, std_srvs/Empty for the fake wam_node" VERBATIM)
  add_custom_target(ros_wam_fake_types DEPENDS ${_py}/generated.stamp)

  set(_support ${PROJECT_SOURCE_DIR}/tests/support)
  graspflow_add_test(ros_wam_test SOURCES wam_test.cpp ${_support}/ros_master.cpp ${_support}/ros_peer.cpp
                     LIBS graspflow_ros_wam nlohmann_json::nlohmann_json LABELS ros)
  target_compile_definitions(ros_wam_test PRIVATE GRASPFLOW_WAM_PYTHON="${GRASPFLOW_ROSPY_PYTHON}"
                             GRASPFLOW_WAM_FAKE="${CMAKE_CURRENT_SOURCE_DIR}/fake_wam/fake_wam_node.py"
                             GRASPFLOW_WAM_FAKE_TYPES="${_py}")
  add_dependencies(ros_wam_test ros_wam_fake_types)
else()
  message(STATUS "ros plugin: wam tests off (need the arms plugin, rosmaster, rospy and genpy)")
endif()
