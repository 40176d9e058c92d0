# SIFT lives in OpenCV's main features2d module since 4.4 (the patent expired).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d)

# The extractor is a static library so that the view-clustering trainer and the benchmark compute
# exactly the features the node does.
add_library(graspflow_features_sift STATIC src/sift.cpp)
target_include_directories(graspflow_features_sift PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_features_sift PUBLIC graspflow_sdk opencv_core opencv_imgproc opencv_features2d)
graspflow_warnings(graspflow_features_sift)

graspflow_add_plugin(features SOURCES src/nodes.cpp LIBS graspflow_features_sift)

if(GRASPFLOW_BUILD_TESTS OR GRASPFLOW_BUILD_BENCHMARKS)
  # Procedural textures for the tests and benchmarks here and in the recognition plugin.
  add_library(graspflow_features_testdata STATIC tests/textures.cpp)
  target_include_directories(graspflow_features_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(graspflow_features_testdata PUBLIC opencv_core opencv_imgproc)
  graspflow_warnings(graspflow_features_testdata)
endif()

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(features_test SOURCES tests/features_test.cpp
    LIBS graspflow_features_sift graspflow_features_testdata LABELS features)
  add_dependencies(features_test graspflow_features)
endif()

if(GRASPFLOW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(sift_bench bench/sift_bench.cpp)
  target_link_libraries(sift_bench PRIVATE graspflow_features_sift graspflow_features_testdata benchmark::benchmark)
  graspflow_warnings(sift_bench)
endif()
