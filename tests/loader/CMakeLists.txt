# Graph loader tests: the broken-graph corpus (tests/graphs/broken, one file per error class),
# parameters, includes, frames, did-you-mean and the plugin registry.
graspflow_add_test(loader_test
  SOURCES broken_graphs_test.cpp params_test.cpp includes_test.cpp frames_test.cpp registry_test.cpp
          diagnostics_test.cpp processes_test.cpp
  LABELS loader)

# The libFuzzer target lives beside the tests it complements; tests/CMakeLists.txt only lists
# the test folders, so it is reached from here.
if(GRASPFLOW_FUZZ)
  add_subdirectory(../fuzz ${CMAKE_CURRENT_BINARY_DIR}/../fuzz)
endif()
