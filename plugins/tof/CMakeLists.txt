# tof: the SR4000 data path of the handover cell ([ToF-handover] §II.A): the cloud reprojected
# into a virtual camera at the cloud's origin (KNN over the projected points, PCL's KdTreeFLANN),
# the three-frame variance filter, and the cloud's depth in the lab camera's image by cells of
# minimum depth. Debian: libpcl-dev (common, kdtree), libopencv-dev (calib3d for projectPoints).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
# Only the libraries KdTreeFLANN needs: PCL's full package pulls in VTK (see plugins/io).
find_package(PCL REQUIRED COMPONENTS common kdtree)

add_library(graspflow_tof_core STATIC src/virtual_camera.cpp src/variance_filter.cpp src/lab_projection.cpp)
set_target_properties(graspflow_tof_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(graspflow_tof_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# PUBLIC: the library's headers take PCL clouds (graspflow/types/point_cloud.hpp).
target_include_directories(graspflow_tof_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(graspflow_tof_core PUBLIC graspflow_sdk opencv_core opencv_imgproc opencv_calib3d
  PRIVATE ${PCL_KDTREE_LIBRARIES} ${PCL_COMMON_LIBRARIES})
graspflow_warnings(graspflow_tof_core)

graspflow_add_plugin(tof SOURCES src/nodes.cpp LIBS graspflow_tof_core)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(tof_test SOURCES tests/tof_test.cpp LIBS graspflow_tof_core LABELS tof)
  # The nodes through the loader and the scheduler (the harness, and a graph for the frames).
  graspflow_add_test(tof_nodes_test SOURCES tests/nodes_test.cpp LIBS graspflow_tof_core LABELS tof)
  add_dependencies(tof_nodes_test graspflow_tof)
  # graphs/handover_tof_wam.yaml end to end: the sim, features, recognition, geometry, arms, eval
  # and tof plugins.
  graspflow_add_test(tof_handover_graph_test SOURCES tests/graph_test.cpp LABELS tof)
  add_dependencies(tof_handover_graph_test graspflow_tof graspflow_sim graspflow_arms graspflow_eval graspflow_recognition
                   graspflow_features graspflow_geometry)
endif()
