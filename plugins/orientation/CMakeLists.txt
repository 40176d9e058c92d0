# The algorithms are a static library so that the tests (and later tools, e.g. an orientation
# evaluation over a rendered test set) call the same functions as the nodes.
# features2d: SIFT/ORB matches of two_shot_depth; calib3d: undistorting its points.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d)
add_library(graspflow_orientation_algo STATIC src/orientation.cpp src/two_shot.cpp)
target_include_directories(graspflow_orientation_algo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_orientation_algo PUBLIC graspflow_sdk opencv_core opencv_imgproc opencv_features2d opencv_calib3d)
set_target_properties(graspflow_orientation_algo PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_orientation_algo)

graspflow_add_plugin(orientation SOURCES src/nodes.cpp src/two_shot_node.cpp LIBS graspflow_orientation_algo)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(orientation_test SOURCES tests/orientation_test.cpp tests/nodes_test.cpp
                     LIBS graspflow_orientation_algo LABELS orientation)
  add_dependencies(orientation_test graspflow_orientation)
  graspflow_add_test(orientation_verb_test SOURCES tests/orient_verb_test.cpp LIBS graspflow_labels opencv_imgcodecs opencv_imgproc
                     LABELS orientation)
  target_compile_definitions(orientation_verb_test PRIVATE ORIENT_TOOL="$<TARGET_FILE:graspflow-orient>")
  add_dependencies(orientation_verb_test graspflow-orient)
  # two_shot_depth: drawn textured pairs (algorithm) and the node in a graph whose frames move.
  graspflow_add_test(two_shot_test SOURCES tests/two_shot_test.cpp tests/two_shot_node_test.cpp
                     LIBS graspflow_orientation_algo LABELS orientation)
  add_dependencies(two_shot_test graspflow_orientation)
  # The binpick cell rendered by the sim plugin's world (its parts' true depths from the world).
  # (plugins/ are added in name order: sim comes after orientation, so test for its folder.)
  if(EXISTS ${PROJECT_SOURCE_DIR}/plugins/sim/CMakeLists.txt)
    graspflow_add_test(two_shot_sim_test SOURCES tests/two_shot_sim_test.cpp
                       LIBS graspflow_orientation_algo graspflow_sim_world yaml-cpp LABELS orientation sim)
  endif()
endif()

# `graspflow orient`: the chain over a folder, inside boxes from label files, for eval-orientation.
add_executable(graspflow-orient tools/orient.cpp)
target_link_libraries(graspflow-orient PRIVATE graspflow_orientation_algo graspflow_labels graspflow_io_files CLI11::CLI11
                      opencv_imgcodecs opencv_imgproc)
graspflow_warnings(graspflow-orient)
install(TARGETS graspflow-orient RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
