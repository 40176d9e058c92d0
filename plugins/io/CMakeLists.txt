# io: files, videos and cameras in (image_files, depth_files, video_source, pcd_source) and
# results out (image_writer, json_writer, pcd_writer). Debian: libopencv-videoio-dev, libpcl-dev
# (io), nlohmann-json3-dev; the tests read Debian's opencv-doc samples.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
# PCL's io component would pull in VTK's CMake package (which fails without MPI); the library
# itself is all the plugin needs (its own dependencies come with it).
find_package(PCL REQUIRED COMPONENTS common)
find_library(GRASPFLOW_PCL_IO_LIBRARY NAMES pcl_io REQUIRED)

# JSON form of the result types: a library of its own, for other plugins that publish JSON.
add_library(graspflow_io_json STATIC src/json_types.cpp)
target_include_directories(graspflow_io_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_io_json PUBLIC graspflow_sdk nlohmann_json::nlohmann_json opencv_core)
set_target_properties(graspflow_io_json PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_io_json)

# The file list (every file source's order, timestamps, pairing) and file reading/naming: linked
# into the plugin and into the tests that check them directly.
add_library(graspflow_io_files STATIC src/file_list.cpp src/io_files.cpp)
target_include_directories(graspflow_io_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_io_files PUBLIC graspflow_sdk opencv_core PRIVATE graspflow_calibration_lib opencv_imgproc
                      opencv_imgcodecs)
set_target_properties(graspflow_io_files PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
graspflow_warnings(graspflow_io_files)

graspflow_add_plugin(io SOURCES src/plugin.cpp src/image_files.cpp src/depth_files.cpp src/video_source.cpp
                     src/pcd_source.cpp src/image_writer.cpp src/json_writer.cpp src/pcd_writer.cpp
                     LIBS graspflow_io_files graspflow_io_json opencv_imgproc opencv_imgcodecs opencv_videoio
                     ${GRASPFLOW_PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARIES})
target_include_directories(graspflow_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

if(GRASPFLOW_BUILD_TESTS)
  # Folders of written files (order, timestamps, pairs, bad files), OpenCV's real photographs,
  # video and Middlebury depth (Debian's opencv-doc), PCD and writer round trips, and the example
  # graph through the CLI (needs the imgproc plugin).
  graspflow_add_test(io_test SOURCES tests/file_sources_test.cpp tests/real_data_test.cpp tests/pcd_test.cpp
                     tests/writers_test.cpp tests/graph_test.cpp
                     LIBS graspflow_io_files opencv_imgproc opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json
                     ${PCL_COMMON_LIBRARIES} LABELS io)
  target_include_directories(io_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(io_test PRIVATE GRASPFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
  add_dependencies(io_test graspflow_io graspflow_imgproc)
endif()
