# sim: MuJoCo cells with headless (OSMesa) rendering; sensors that emit ground truth.
# Debian: libmujoco-dev (MuJoCo 2.2), libosmesa6-dev, libpcl-dev (PointCloud type).
find_package(mujoco REQUIRED)
find_package(PCL REQUIRED COMPONENTS common)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# World, renderer, ground truth, sensor models and the sim arm and gripper backends: a static
# library linked into the plugin and into the tests. Sensors and arms of one graph share a World
# through the graph's sim_world resource, not through anything global.
add_library(graspflow_sim_world STATIC src/world.cpp src/render.cpp src/ground_truth.cpp src/tof_model.cpp src/kinect_model.cpp src/sim_arm.cpp src/board_motion.cpp src/sim_frames.cpp)
target_include_directories(graspflow_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${OSMESA_INCLUDE_DIR})
target_include_directories(graspflow_sim_world SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(graspflow_sim_world PUBLIC graspflow_sdk graspflow_arms_lib mujoco::mujoco ${OSMESA_LIBRARY} opencv_imgproc opencv_calib3d
                      ${PCL_COMMON_LIBRARIES})
set_target_properties(graspflow_sim_world PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_sim_world)

graspflow_add_plugin(sim SOURCES src/plugin.cpp src/sensor_node.cpp src/cameras.cpp src/tof.cpp src/grasp_outcome.cpp src/view_stats.cpp
                     src/truth_to_grasp.cpp src/resources.cpp src/placement_outcome.cpp
                     LIBS graspflow_sim_world)

if(GRASPFLOW_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()

# Regenerates the committed procedural textures (not part of the default build).
add_executable(graspflow_sim_make_textures EXCLUDE_FROM_ALL tools/make_textures.cpp)
target_link_libraries(graspflow_sim_make_textures PRIVATE opencv_imgproc opencv_imgcodecs)

# Labelled data sets (images, depth, JSON ground truth, YOLO labels) rendered by the camera nodes.
add_executable(graspflow_sim_dataset tools/sim_dataset.cpp)
# graspflow_labels (web/): the oriented-box label files the labelling page and the evaluations read;
# graspflow_sim_world for the arm models, their IK and MJCF joint names (--shot-tcp).
target_link_libraries(graspflow_sim_dataset PRIVATE graspflow_core graspflow_labels graspflow_sim_world CLI11::CLI11 nlohmann_json::nlohmann_json
                      opencv_imgcodecs)
add_dependencies(graspflow_sim_dataset graspflow_sim)
graspflow_warnings(graspflow_sim_dataset)

# Camera nodes read calibration files (`calibration` parameter) with the calibration plugin's reader.
target_link_libraries(graspflow_sim PRIVATE graspflow_calibration_lib)

# The ideal / realistic picture of docs/simulator.md (not part of the default build).
add_executable(graspflow_sim_realism_figure EXCLUDE_FROM_ALL tools/realism_figure.cpp)
target_link_libraries(graspflow_sim_realism_figure PRIVATE graspflow_core CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
add_dependencies(graspflow_sim_realism_figure graspflow_sim)
