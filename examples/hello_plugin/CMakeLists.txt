# An out-of-tree graspflow plugin: everything it needs comes from the installed SDK.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<graspflow prefix> [-DHELLO_BUILD_TESTS=ON]
#   cmake --build build
#   <graspflow prefix>/bin/graspflow --plugin-path build run hello.yaml
cmake_minimum_required(VERSION 3.22)
project(hello_plugin VERSION 1.0.0 LANGUAGES CXX)

option(HELLO_BUILD_TESTS "Build the unit test of the hello nodes (needs GoogleTest)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(graspflow 0.1 REQUIRED)

# libgraspflow_hello.so, in this build directory: pass it to the CLI with --plugin-path.
graspflow_add_plugin(hello SOURCES src/hello_nodes.cpp)

if(HELLO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(hello_nodes_test tests/hello_nodes_test.cpp)
  # The harness lives in the core library; the nodes are loaded from the plugin just built, so
  # the test covers the library the CLI will load, descriptor and all.
  target_link_libraries(hello_nodes_test PRIVATE graspflow::core GTest::gtest GTest::gtest_main)
  target_compile_definitions(hello_nodes_test PRIVATE HELLO_PLUGIN_DIR="$<TARGET_FILE_DIR:graspflow_hello>")
  add_dependencies(hello_nodes_test graspflow_hello)
  gtest_discover_tests(hello_nodes_test DISCOVERY_TIMEOUT 60)
endif()
