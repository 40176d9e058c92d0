# ros: ROS 1 topics as graph sources and sinks, the tf tree as a resource, and the conversions
# between graspflow's types and ROS messages (a library of their own, for rosbag files and edges
# between processes). Optional: without the ROS packages the plugin is left out and everything
# else builds.
#
# Debian 12 packages: libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libgeometry-msgs-dev
# libimage-transport-dev libcv-bridge-dev libpcl-dev ros-std-msgs (Header.msg for our messages)
# python3-gencpp; the tests also use librosbag-dev, python3-rosmaster, python3-rostopic,
# python3-rosbag, python3-sensor-msgs, python3-geometry-msgs and python3-tf2-msgs.
#
# Their CMake configs come from catkin and pull in catkin's other packages, and image_transport.pc
# and rosbag.pc require a pluginlib.pc that Debian does not ship: what pkg-config can give comes
# through pkg-config, image_transport, cv_bridge and rosbag_storage are looked up directly.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(GRASPFLOW_ROS1 QUIET IMPORTED_TARGET roscpp tf2_ros sensor_msgs geometry_msgs std_msgs)
  pkg_get_variable(GRASPFLOW_STD_MSGS_PREFIX std_msgs prefix)
  pkg_get_variable(GRASPFLOW_GENCPP_PREFIX gencpp prefix)
endif()
# PointCloud (graspflow/types/point_cloud.hpp) is PCL's; its headers and common library.
find_package(PCL QUIET COMPONENTS common)
find_path(GRASPFLOW_IMAGE_TRANSPORT_INCLUDE_DIR image_transport/image_transport.h)
find_library(GRASPFLOW_IMAGE_TRANSPORT_LIBRARY image_transport)
find_path(GRASPFLOW_CV_BRIDGE_INCLUDE_DIR cv_bridge/cv_bridge.h)
find_library(GRASPFLOW_CV_BRIDGE_LIBRARY cv_bridge)

# graspflow_msgs is generated with gencpp, which needs std_msgs' .msg files and a Python that
# has genmsg (Debian's, not necessarily the first python3 on PATH).
find_file(GRASPFLOW_STD_MSGS_HEADER_MSG Header.msg HINTS ${GRASPFLOW_STD_MSGS_PREFIX}/share/std_msgs/msg)
find_file(GRASPFLOW_GENCPP_SCRIPT gen_cpp.py HINTS ${GRASPFLOW_GENCPP_PREFIX}/lib/gencpp)
find_path(GRASPFLOW_GENCPP_TEMPLATE_DIR msg.h.template HINTS ${GRASPFLOW_GENCPP_PREFIX}/share/gencpp)
if(NOT GRASPFLOW_GENMSG_PYTHON)
  find_program(_gf_python_path python3)
  foreach(candidate ${_gf_python_path} /usr/bin/python3)
    if(candidate AND NOT GRASPFLOW_GENMSG_PYTHON)
      execute_process(COMMAND ${candidate} -c "import genmsg.template_tools" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(GRASPFLOW_GENMSG_PYTHON ${candidate} CACHE FILEPATH "Python interpreter with genmsg (gencpp)")
      endif()
    endif()
  endforeach()
endif()

set(_gf_ros_missing "")
if(NOT GRASPFLOW_ROS1_FOUND)
  list(APPEND _gf_ros_missing "libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libgeometry-msgs-dev (pkg-config)")
endif()
if(NOT PCL_FOUND)
  list(APPEND _gf_ros_missing "libpcl-dev (common)")
endif()
if(NOT GRASPFLOW_IMAGE_TRANSPORT_INCLUDE_DIR OR NOT GRASPFLOW_IMAGE_TRANSPORT_LIBRARY)
  list(APPEND _gf_ros_missing libimage-transport-dev)
endif()
if(NOT GRASPFLOW_CV_BRIDGE_INCLUDE_DIR OR NOT GRASPFLOW_CV_BRIDGE_LIBRARY)
  list(APPEND _gf_ros_missing libcv-bridge-dev)
endif()
if(NOT GRASPFLOW_STD_MSGS_HEADER_MSG)
  list(APPEND _gf_ros_missing "ros-std-msgs (std_msgs/msg/Header.msg)")
endif()
if(NOT GRASPFLOW_GENCPP_SCRIPT OR NOT GRASPFLOW_GENCPP_TEMPLATE_DIR OR NOT GRASPFLOW_GENMSG_PYTHON)
  list(APPEND _gf_ros_missing "python3-gencpp python3-genmsg")
endif()
# rosbag's storage library writes and reads bags (run --record, replay); its bag.h includes
# pluginlib and class_loader, which Debian ships in folders of their own.
find_library(GRASPFLOW_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(GRASPFLOW_CONSOLE_BRIDGE_LIBRARY console_bridge)
find_path(GRASPFLOW_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(GRASPFLOW_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(GRASPFLOW_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(GRASPFLOW_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(GRASPFLOW_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
if(NOT GRASPFLOW_ROSBAG_STORAGE_LIBRARY OR NOT GRASPFLOW_CONSOLE_BRIDGE_LIBRARY OR NOT GRASPFLOW_PLUGINLIB_INCLUDE_DIR
   OR NOT GRASPFLOW_CLASS_LOADER_INCLUDE_DIR OR NOT GRASPFLOW_RCUTILS_INCLUDE_DIR OR NOT GRASPFLOW_RCPPUTILS_INCLUDE_DIR
   OR NOT GRASPFLOW_AMENT_INDEX_INCLUDE_DIR)
  list(APPEND _gf_ros_missing "librosbag-dev (rosbag_storage, pluginlib-dev)")
endif()
if(_gf_ros_missing)
  list(JOIN _gf_ros_missing ", " _gf_ros_missing)
  message(STATUS "ros plugin off: needs ${_gf_ros_missing}")
  return()
endif()
message(STATUS "ros plugin on")

# ---------------------------------------------------------------- graspflow_msgs (gencpp)
get_filename_component(_gf_std_msgs_dir ${GRASPFLOW_STD_MSGS_HEADER_MSG} DIRECTORY)
set(_gf_msg_dir ${CMAKE_CURRENT_SOURCE_DIR}/msg)
set(_gf_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_gf_msg_headers "")
foreach(msg Detection Detections Packet)
  set(out ${_gf_gen_dir}/graspflow_msgs/${msg}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GRASPFLOW_GENMSG_PYTHON} ${GRASPFLOW_GENCPP_SCRIPT} ${_gf_msg_dir}/${msg}.msg -p graspflow_msgs
            -o ${_gf_gen_dir}/graspflow_msgs -e ${GRASPFLOW_GENCPP_TEMPLATE_DIR}
            -Igraspflow_msgs:${_gf_msg_dir} -Istd_msgs:${_gf_std_msgs_dir}
    DEPENDS ${_gf_msg_dir}/Detection.msg ${_gf_msg_dir}/Detections.msg ${_gf_msg_dir}/Packet.msg
    COMMENT "gencpp graspflow_msgs/${msg}" VERBATIM)
  list(APPEND _gf_msg_headers ${out})
endforeach()
add_custom_target(graspflow_ros_msgs DEPENDS ${_gf_msg_headers})

# ---------------------------------------------------------------- wam_msgs / wam_srvs (gencpp)
# The types of Barrett's ROS 1 driver (barrett-ros-pkg's wam_node) under their real package
# names, field for field as published there, so that their MD5 sums are the real node's
# (README.md: "The WAM over ROS"). Only the ones the wam_arm and barrett_hand resources use.
set(_gf_barrett_dir ${CMAKE_CURRENT_SOURCE_DIR}/barrett)
set(GRASPFLOW_WAM_MSGS RTJointPos)
set(GRASPFLOW_WAM_SRVS JointMove Hold BHandFingerPos BHandSpreadPos)
set(_gf_wam_headers "")
foreach(msg ${GRASPFLOW_WAM_MSGS})
  set(out ${_gf_gen_dir}/wam_msgs/${msg}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GRASPFLOW_GENMSG_PYTHON} ${GRASPFLOW_GENCPP_SCRIPT} ${_gf_barrett_dir}/wam_msgs/msg/${msg}.msg -p wam_msgs
            -o ${_gf_gen_dir}/wam_msgs -e ${GRASPFLOW_GENCPP_TEMPLATE_DIR} -Iwam_msgs:${_gf_barrett_dir}/wam_msgs/msg
    DEPENDS ${_gf_barrett_dir}/wam_msgs/msg/${msg}.msg
    COMMENT "gencpp wam_msgs/${msg}" VERBATIM)
  list(APPEND _gf_wam_headers ${out})
endforeach()
foreach(srv ${GRASPFLOW_WAM_SRVS})
  set(out ${_gf_gen_dir}/wam_srvs/${srv}.h)
  add_custom_command(OUTPUT ${out} ${_gf_gen_dir}/wam_srvs/${srv}Request.h ${_gf_gen_dir}/wam_srvs/${srv}Response.h
    COMMAND ${GRASPFLOW_GENMSG_PYTHON} ${GRASPFLOW_GENCPP_SCRIPT} ${_gf_barrett_dir}/wam_srvs/srv/${srv}.srv -p wam_srvs
            -o ${_gf_gen_dir}/wam_srvs -e ${GRASPFLOW_GENCPP_TEMPLATE_DIR}
    DEPENDS ${_gf_barrett_dir}/wam_srvs/srv/${srv}.srv
    COMMENT "gencpp wam_srvs/${srv}" VERBATIM)
  list(APPEND _gf_wam_headers ${out})
endforeach()
add_custom_target(graspflow_wam_msgs DEPENDS ${_gf_wam_headers})

# ROS headers are third-party: no warnings from them.
add_library(graspflow_ros_deps INTERFACE)
target_include_directories(graspflow_ros_deps SYSTEM INTERFACE ${GRASPFLOW_IMAGE_TRANSPORT_INCLUDE_DIR}
                           ${GRASPFLOW_CV_BRIDGE_INCLUDE_DIR} ${_gf_gen_dir} ${PCL_INCLUDE_DIRS})
target_link_libraries(graspflow_ros_deps INTERFACE PkgConfig::GRASPFLOW_ROS1 ${GRASPFLOW_CV_BRIDGE_LIBRARY} ${PCL_COMMON_LIBRARIES})

# ---------------------------------------------------------------- the conversions (convert.hpp)
# Static, PIC and hidden, so that copies linked into several plugins never bind to each other.
add_library(graspflow_ros_convert STATIC src/convert_image.cpp src/convert_geometry.cpp)
target_include_directories(graspflow_ros_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_ros_convert PUBLIC graspflow_sdk graspflow_ros_deps opencv_core opencv_imgproc)
set_target_properties(graspflow_ros_convert PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
add_dependencies(graspflow_ros_convert graspflow_ros_msgs)
graspflow_warnings(graspflow_ros_convert)

# The process-wide ROS connection (connection.hpp), for the plugin and anything else that talks ROS.
add_library(graspflow_ros_connection STATIC src/connection.cpp)
target_include_directories(graspflow_ros_connection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_ros_connection PUBLIC graspflow_ros_deps)
set_target_properties(graspflow_ros_connection PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_ros_connection)

# The bytes of graspflow types without a ROS message (graspflow_msgs/Packet): no ROS needed.
add_library(graspflow_ros_packet STATIC src/packet_codec.cpp)
target_include_directories(graspflow_ros_packet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_ros_packet PUBLIC graspflow_sdk opencv_core)
target_include_directories(graspflow_ros_packet SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
set_target_properties(graspflow_ros_packet PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_ros_packet)

# rosbag (bag.hpp): its headers and libraries.
add_library(graspflow_rosbag_deps INTERFACE)
target_include_directories(graspflow_rosbag_deps SYSTEM INTERFACE ${GRASPFLOW_PLUGINLIB_INCLUDE_DIR}
                           ${GRASPFLOW_CLASS_LOADER_INCLUDE_DIR} ${GRASPFLOW_RCUTILS_INCLUDE_DIR} ${GRASPFLOW_RCPPUTILS_INCLUDE_DIR}
                           ${GRASPFLOW_AMENT_INDEX_INCLUDE_DIR})
target_link_libraries(graspflow_rosbag_deps INTERFACE ${GRASPFLOW_ROSBAG_STORAGE_LIBRARY} ${GRASPFLOW_CONSOLE_BRIDGE_LIBRARY})

# ---------------------------------------------------------------- the WAM and the BarrettHand
# Resources wam_arm and barrett_hand (src/wam_arm.hpp, src/barrett_hand.hpp): Barrett's wam_node
# behind the arms plugin's ArmBackend / GripperBackend (graspflow_arms_lib, added before this
# folder). Static, PIC and hidden like the other pieces, so that tests link it directly.
set(_gf_wam_libs "")
if(TARGET graspflow_arms_lib)
  add_library(graspflow_ros_wam STATIC src/wam_link.cpp src/wam_arm.cpp src/barrett_hand.cpp)
  target_include_directories(graspflow_ros_wam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(graspflow_ros_wam PUBLIC graspflow_sdk graspflow_arms_lib graspflow_ros_connection)
  set_target_properties(graspflow_ros_wam PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
  add_dependencies(graspflow_ros_wam graspflow_wam_msgs)
  graspflow_warnings(graspflow_ros_wam)
  set(_gf_wam_libs graspflow_ros_wam)
  set(_gf_wam_defs GRASPFLOW_ROS_WAM=1)
endif()

# ---------------------------------------------------------------- the plugin
# Topics as sources and sinks, tf; the bridges of graphs across processes (bridge.hpp) and the
# recorders and players of `run --record` / `replay` (bag.hpp).
graspflow_add_plugin(ros SOURCES src/plugin.cpp src/sources.cpp src/camera_sources.cpp src/sinks.cpp src/tf_resource.cpp
                     src/bridge_nodes.cpp src/bag_nodes.cpp
                     LIBS graspflow_ros_convert graspflow_ros_connection graspflow_ros_packet graspflow_rosbag_deps
                     ${GRASPFLOW_IMAGE_TRANSPORT_LIBRARY} ${_gf_wam_libs})
if(_gf_wam_defs)
  target_compile_definitions(graspflow_ros PRIVATE ${_gf_wam_defs})
endif()
# Never unloaded: roscpp's threads (spinner, tf listener, connection manager) may outlive a graph
# by a moment, and unloading libroscpp under them would crash the process.
target_link_options(graspflow_ros PRIVATE -Wl,-z,nodelete)

if(GRASPFLOW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
