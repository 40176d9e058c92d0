find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d flann)

# View clustering, matching and recognition: one static library for the node, the trainer and
# the tests. SIFT extraction comes from the features plugin's library, so that training and
# recognition compute identical features.
add_library(graspflow_recognition_core STATIC
  src/similarity.cpp src/model.cpp src/matching.cpp src/clustering.cpp src/recognizer.cpp)
target_include_directories(graspflow_recognition_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_recognition_core PUBLIC graspflow_sdk graspflow_features_sift
  opencv_core opencv_imgproc opencv_features2d opencv_flann)
graspflow_warnings(graspflow_recognition_core)

graspflow_add_plugin(recognition SOURCES src/nodes.cpp LIBS graspflow_recognition_core)

# `graspflow train-views ...` runs this executable, found next to the graspflow CLI in bin/.
add_executable(graspflow-train-views src/train_views.cpp)
target_link_libraries(graspflow-train-views PRIVATE graspflow_recognition_core opencv_imgcodecs CLI11::CLI11)
graspflow_warnings(graspflow-train-views)
install(TARGETS graspflow-train-views RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(GRASPFLOW_BUILD_TESTS)
  add_library(graspflow_recognition_testdata STATIC tests/cube_scene.cpp)
  target_include_directories(graspflow_recognition_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(graspflow_recognition_testdata PUBLIC graspflow_features_testdata opencv_imgproc opencv_imgcodecs)
  graspflow_warnings(graspflow_recognition_testdata)
  foreach(t similarity clustering recognition model_io nodes graph)
    graspflow_add_test(recognition_${t}_test SOURCES tests/${t}_test.cpp
      LIBS graspflow_recognition_core graspflow_recognition_testdata LABELS recognition)
    add_dependencies(recognition_${t}_test graspflow_recognition graspflow-train-views)
  endforeach()
  # Real photographs (Debian's opencv-doc): train-views and tests/graphs/find_in_photos.yaml
  # through the CLI, so also the io (image_files, json_writer) and features plugins.
  graspflow_add_test(recognition_photos_test SOURCES tests/photos_test.cpp
    LIBS opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json LABELS recognition)
  target_compile_definitions(recognition_photos_test PRIVATE GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(recognition_photos_test graspflow_recognition graspflow-train-views graspflow_features graspflow_io)
endif()
