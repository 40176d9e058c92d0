# The kernels are a static library so that the benchmark's plain-loop baseline runs the same code.
add_library(graspflow_imgproc_kernels STATIC src/kernels.cpp)
target_include_directories(graspflow_imgproc_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_imgproc_kernels PUBLIC opencv_core opencv_imgproc)
graspflow_warnings(graspflow_imgproc_kernels)

graspflow_add_plugin(imgproc SOURCES src/nodes.cpp LIBS graspflow_imgproc_kernels)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(imgproc_test SOURCES tests/imgproc_test.cpp LIBS graspflow_imgproc_kernels LABELS imgproc)
  add_dependencies(imgproc_test graspflow_imgproc)
endif()
