add_library(graspflow_color_hsv STATIC src/hsv.cpp)
target_include_directories(graspflow_color_hsv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_color_hsv PUBLIC opencv_core opencv_imgproc)
graspflow_warnings(graspflow_color_hsv)

graspflow_add_plugin(color SOURCES src/nodes.cpp LIBS graspflow_color_hsv)

if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(color_test SOURCES tests/color_test.cpp LIBS graspflow_color_hsv LABELS color)
  add_dependencies(color_test graspflow_color)
  # A real photograph (Debian's opencv-doc) through tests/graphs/hsv_in_photo.yaml and the CLI,
  # so also the io plugin (image_files, json_writer).
  graspflow_add_test(color_photos_test SOURCES tests/photos_test.cpp LIBS opencv_core nlohmann_json::nlohmann_json
                     LABELS color)
  target_compile_definitions(color_photos_test PRIVATE GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(color_photos_test graspflow_color graspflow_io)
endif()
