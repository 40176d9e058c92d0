# calibration: camera intrinsics (Zhang's method), stereo / ToF-to-camera extrinsics and hand-eye
# calibration from board pictures, calibration files (OpenCV YAML, ROS camera_info), the
# `graspflow calibrate` verbs, and the plugin's nodes (undistort, rectify, board_capture,
# hand_eye_capture). Debian: libopencv-contrib-dev (aruco, for ChArUco boards).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)

add_library(graspflow_calibration_lib STATIC src/board.cpp src/intrinsics.cpp src/calibration_file.cpp src/stereo.cpp)
target_include_directories(graspflow_calibration_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_calibration_lib PUBLIC opencv_core opencv_calib3d PRIVATE opencv_imgproc opencv_imgcodecs opencv_aruco yaml-cpp)
set_target_properties(graspflow_calibration_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
graspflow_warnings(graspflow_calibration_lib)

# `graspflow calibrate ...` runs this executable (found next to the graspflow CLI in bin/).
add_executable(graspflow-calibrate tools/calibrate.cpp tools/board_options.cpp tools/intrinsics_verb.cpp tools/stereo_verb.cpp)
target_link_libraries(graspflow-calibrate PRIVATE graspflow_calibration_lib graspflow_sdk CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
graspflow_warnings(graspflow-calibrate)

if(GRASPFLOW_BUILD_TESTS)
  # Rendered boards with a known camera (and distortion), OpenCV's real chessboard photographs
  # (Debian's opencv-doc), the files, and the verb with bad input.
  graspflow_add_test(calibration_test SOURCES tests/intrinsics_test.cpp tests/calibrate_cli_test.cpp
                     tests/stereo_test.cpp tests/charuco_test.cpp
                     LIBS graspflow_calibration_lib opencv_imgproc opencv_imgcodecs opencv_aruco LABELS calibration)
  target_compile_definitions(calibration_test PRIVATE GRASPFLOW_CALIBRATE="$<TARGET_FILE:graspflow-calibrate>"
                             GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(calibration_test graspflow-calibrate)
endif()

# The library's CameraModel conversion uses the SDK's types; hidden symbols so that the copies
# linked into several plugins (calibration, sim) never bind to each other.
target_link_libraries(graspflow_calibration_lib PUBLIC graspflow_sdk)
set_target_properties(graspflow_calibration_lib PROPERTIES CXX_VISIBILITY_PRESET hidden)

# The plugin: undistort and rectify nodes that apply calibration files to images.
graspflow_add_plugin(calibration SOURCES src/nodes/plugin.cpp src/nodes/undistort.cpp src/nodes/rectify.cpp
                     LIBS graspflow_calibration_lib opencv_imgproc opencv_calib3d)

if(GRASPFLOW_BUILD_TESTS)
  # The nodes through the real plugin (NodeRunner): rendered boards with known distortion and a
  # rendered stereo pair against their true geometry, OpenCV's real stereo photographs.
  graspflow_add_test(calibration_nodes_test SOURCES tests/nodes_test.cpp tests/rectify_test.cpp
                     LIBS graspflow_calibration_lib opencv_imgproc opencv_imgcodecs opencv_calib3d LABELS calibration)
  target_compile_definitions(calibration_nodes_test PRIVATE GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(calibration_nodes_test graspflow_calibration)
endif()

# Hand-eye calibration (eye-in-hand AX = XB, robot-world AX = ZB): the library part, the verb, and
# its tests (exact and noisy synthetic chains).
target_sources(graspflow_calibration_lib PRIVATE src/hand_eye.cpp src/hand_eye_file.cpp)
target_sources(graspflow-calibrate PRIVATE tools/hand_eye_verb.cpp)
# The automatic capture drives an arm (graspflow_arms_lib's ArmBackend, every motion through its guard).
target_sources(graspflow_calibration PRIVATE src/nodes/hand_eye_capture.cpp src/nodes/board_capture.cpp)
target_link_libraries(graspflow_calibration PRIVATE graspflow_arms_lib opencv_imgcodecs)
if(GRASPFLOW_BUILD_TESTS)
  graspflow_add_test(calibration_hand_eye_test SOURCES tests/hand_eye_test.cpp
                     LIBS graspflow_calibration_lib LABELS calibration)
  # The captures on simulated cells through the CLI, then the offline verbs: the binpick_ur10e
  # wrist camera's automatic hand-eye, the handover rig's ToF <-> lab camera.
  graspflow_add_test(calibration_sim_test SOURCES tests/hand_eye_capture_test.cpp tests/rig_capture_test.cpp
                     LIBS opencv_core opencv_calib3d opencv_imgcodecs nlohmann_json::nlohmann_json LABELS calibration sim)
  target_compile_definitions(calibration_sim_test PRIVATE GRASPFLOW_CALIBRATE="$<TARGET_FILE:graspflow-calibrate>")
  add_dependencies(calibration_sim_test graspflow-calibrate graspflow_calibration graspflow_sim)
endif()
