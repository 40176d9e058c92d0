# stereo: structure from stereo for the stereo_rt100 cell ([Stereo-RT100] §4): disparity (OpenCV
# SGBM/BM), M-frame averaging, ground removal (v-disparity line, or a PCL RANSAC plane), opening,
# region growing, SIFT database matching (the recognition plugin's library) and the box model with
# the z' grasp rule. Debian: libopencv-dev (calib3d), libpcl-dev (segmentation, sample_consensus).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
# Only the libraries SACSegmentation needs: PCL's full package pulls in VTK (see plugins/io).
find_package(PCL REQUIRED COMPONENTS common)
find_library(GRASPFLOW_PCL_SEGMENTATION_LIBRARY NAMES pcl_segmentation REQUIRED)
find_library(GRASPFLOW_PCL_SAC_LIBRARY NAMES pcl_sample_consensus REQUIRED)

add_library(graspflow_stereo_core STATIC src/segmentation.cpp src/box_model.cpp src/plane_removal.cpp)
set_target_properties(graspflow_stereo_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(graspflow_stereo_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(graspflow_stereo_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(graspflow_stereo_core PUBLIC graspflow_sdk opencv_core opencv_imgproc opencv_calib3d
  PRIVATE ${GRASPFLOW_PCL_SEGMENTATION_LIBRARY} ${GRASPFLOW_PCL_SAC_LIBRARY} ${PCL_COMMON_LIBRARIES})
graspflow_warnings(graspflow_stereo_core)

graspflow_add_plugin(stereo SOURCES src/nodes.cpp
  LIBS graspflow_stereo_core graspflow_recognition_core graspflow_features_sift graspflow_geometry_core)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(stereo_test SOURCES tests/stereo_test.cpp LIBS graspflow_stereo_core LABELS stereo)
  add_dependencies(stereo_test graspflow_stereo)
  # graphs/stereo_rt100.yaml end to end: the sim, arms, eval and stereo plugins.
  graspflow_add_test(stereo_graph_test SOURCES tests/graph_test.cpp LABELS stereo)
  add_dependencies(stereo_graph_test graspflow_stereo graspflow_sim graspflow_arms graspflow_eval)
  graspflow_add_test(stereo_nodes_test SOURCES tests/nodes_test.cpp LIBS graspflow_stereo_core LABELS stereo)
  add_dependencies(stereo_nodes_test graspflow_stereo)
endif()

# `graspflow stereo-figures` runs this executable, found next to the graspflow CLI in bin/.
add_executable(graspflow-stereo-figures tools/stereo_figures.cpp)
target_link_libraries(graspflow-stereo-figures PRIVATE graspflow_core opencv_imgproc opencv_imgcodecs CLI11::CLI11)
graspflow_warnings(graspflow-stereo-figures)
install(TARGETS graspflow-stereo-figures RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_dependencies(graspflow-stereo-figures graspflow_stereo)

# `graspflow stereo-errors`: the error analysis at the 21 board locations and the bias fit.
add_executable(graspflow-stereo-errors tools/stereo_errors.cpp)
target_link_libraries(graspflow-stereo-errors PRIVATE graspflow_core graspflow_stereo_core opencv_imgproc opencv_imgcodecs CLI11::CLI11)
graspflow_warnings(graspflow-stereo-errors)
install(TARGETS graspflow-stereo-errors RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_dependencies(graspflow-stereo-errors graspflow_stereo)
