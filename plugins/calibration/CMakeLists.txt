# calibration: camera intrinsics (Zhang's method) from board pictures, calibration files (OpenCV
# YAML, ROS camera_info), and the `graspflow calibrate` verb. Stereo, ToF-to-camera and hand-eye
# calibration are still to come (see README.md).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

add_library(graspflow_calibration_lib STATIC src/board.cpp src/intrinsics.cpp src/calibration_file.cpp)
target_include_directories(graspflow_calibration_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_calibration_lib PUBLIC opencv_core opencv_calib3d PRIVATE opencv_imgproc yaml-cpp)
set_target_properties(graspflow_calibration_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspflow_warnings(graspflow_calibration_lib)

# `graspflow calibrate ...` runs this executable (found next to the graspflow CLI in bin/).
add_executable(graspflow-calibrate tools/calibrate.cpp tools/intrinsics_verb.cpp)
target_link_libraries(graspflow-calibrate PRIVATE graspflow_calibration_lib graspflow_sdk CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
graspflow_warnings(graspflow-calibrate)

if(GRASPFLOW_BUILD_TESTS)
  # Rendered boards with a known camera (and distortion), OpenCV's real chessboard photographs
  # (Debian's opencv-doc), the files, and the verb with bad input.
  graspflow_add_test(calibration_test SOURCES tests/intrinsics_test.cpp tests/calibrate_cli_test.cpp
                     LIBS graspflow_calibration_lib opencv_imgproc opencv_imgcodecs LABELS calibration)
  target_compile_definitions(calibration_test PRIVATE GRASPFLOW_CALIBRATE="$<TARGET_FILE:graspflow-calibrate>"
                             GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(calibration_test graspflow-calibrate)
endif()
