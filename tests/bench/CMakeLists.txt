# Benchmark graphs (the YAML files here) and the Google Benchmark binary that times them
# against baselines measured in the same run. `graph_bench` prints the ratio table; the ctest
# entry runs a quick pass only to keep it working (no timing is asserted anywhere).
add_executable(graph_bench graph_bench.cpp)
target_link_libraries(graph_bench PRIVATE graspflow_core graspflow_imgproc_kernels benchmark::benchmark)
target_compile_definitions(graph_bench PRIVATE
  GRASPFLOW_PLUGIN_DIR="${GRASPFLOW_PLUGIN_OUTPUT_DIR}"
  GRASPFLOW_TEST_PLUGIN_DIR="${GRASPFLOW_TEST_PLUGIN_DIR}"
  GRASPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(graph_bench graspflow_imgproc graspflow_test_nodes)
graspflow_warnings(graph_bench)
if(GRASPFLOW_BUILD_TESTS)
  add_test(NAME graph_bench_quick COMMAND graph_bench --quick)
  set_tests_properties(graph_bench_quick PROPERTIES LABELS bench TIMEOUT 300)
endif()
