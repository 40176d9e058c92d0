# Test helpers shared by the framework's tests and every plugin's tests/ folder.
include(GoogleTest)
set(GRASPFLOW_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/graspflow/test-plugins)
set(GRASPFLOW_BROKEN_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/graspflow/broken-plugins)

# graspflow_add_test(NAME SOURCES... [LIBS ...] [LABELS ...])
# A GoogleTest binary linked with the core (and so the node harness); the test plugin
# directories and the tests' data directory are passed as compile definitions.
function(graspflow_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE graspflow_core GTest::gtest GTest::gtest_main ${T_LIBS})
  # Helpers shared by the tests of several folders (a private master, peers, shell runs).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    GRASPFLOW_TEST_PLUGIN_DIR="${GRASPFLOW_TEST_PLUGIN_DIR}"
    GRASPFLOW_BROKEN_PLUGIN_DIR="${GRASPFLOW_BROKEN_PLUGIN_DIR}"
    GRASPFLOW_PLUGIN_DIR="${GRASPFLOW_PLUGIN_OUTPUT_DIR}"
    GRASPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPFLOW_CLI="$<TARGET_FILE:graspflow>")
  add_dependencies(${name} graspflow graspflow_test_nodes graspflow_bad_abi graspflow_duplicate graspflow_not_a_plugin)
  graspflow_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
