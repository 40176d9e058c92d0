# arms: robot models, kinematics, motion guard and arm backends (graspflow_arms_lib), and the
# arm sink nodes (the plugin). Debian: libboost-dev (Asio, header-only).
add_library(graspflow_arms_lib STATIC
  src/robot_model.cpp src/ik.cpp src/trajectory.cpp src/safety.cpp src/arm_backend.cpp
  src/tcp.cpp src/rtde.cpp src/ur_script.cpp src/robotiq.cpp src/ur_backend.cpp src/pick_sequence.cpp)
# PIC: linked into the plugin .so and into other plugins (the simulator's arm backend).
set_target_properties(graspflow_arms_lib PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
target_include_directories(graspflow_arms_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspflow_arms_lib PUBLIC graspflow_sdk Threads::Threads)
graspflow_warnings(graspflow_arms_lib)

# The `sim` backend over the MuJoCo world of plugins/sim. It links the shared
# libgraspflow_sim_world.so (defined in plugins/sim; CMake resolves the target at generate time),
# so the arm and the sim sensors of one graph run share one World registry and one physics.
add_library(graspflow_arms_sim STATIC src/sim_backend.cpp)
set_target_properties(graspflow_arms_sim PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
target_link_libraries(graspflow_arms_sim PUBLIC graspflow_arms_lib graspflow_sim_world)
graspflow_warnings(graspflow_arms_sim)

graspflow_add_plugin(arms SOURCES src/ur5_robotiq_sink.cpp LIBS graspflow_arms_sim)
# Installed into <libdir>/graspflow/plugins: the world library is two levels up.
set_target_properties(graspflow_arms PROPERTIES INSTALL_RPATH "$ORIGIN/../..")

if(GRASPFLOW_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()

if(GRASPFLOW_BUILD_BENCHMARKS)
  # The top level finds benchmark after the plugins are added.
  find_package(benchmark REQUIRED)
  add_executable(arms_ik_bench bench/ik_bench.cpp)
  target_link_libraries(arms_ik_bench PRIVATE graspflow_arms_lib benchmark::benchmark)
  graspflow_warnings(arms_ik_bench)
endif()
