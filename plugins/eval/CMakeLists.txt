# eval: accuracy against ground truth (DESIGN §8), pictures of what a graph found, and the
# seed 001 Table 3 benchmark.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(graspflow_eval_core STATIC src/pose_error.cpp)
target_include_directories(graspflow_eval_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_eval_core PUBLIC graspflow_sdk opencv_core)
set_target_properties(graspflow_eval_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspflow_warnings(graspflow_eval_core)

graspflow_add_plugin(eval SOURCES src/plugin.cpp src/pose_error_node.cpp src/draw_detections.cpp
                     LIBS graspflow_eval_core opencv_imgproc opencv_imgcodecs)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(eval_test SOURCES tests/eval_test.cpp LIBS graspflow_eval_core opencv_imgcodecs LABELS eval)
  add_dependencies(eval_test graspflow_eval)
endif()

# Training views (image, mask, depth) of one sim object for `graspflow train-views`
# (tools/train_wood_cube.sh).
add_executable(graspflow_render_views tools/render_views.cpp)
target_link_libraries(graspflow_render_views PRIVATE graspflow_core CLI11::CLI11 opencv_imgcodecs)
graspflow_warnings(graspflow_render_views)
