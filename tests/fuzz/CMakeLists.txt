# libFuzzer target for the graph loader (GRASPFLOW_FUZZ=ON; needs clang). tools/run-fuzz.sh
# configures a separate build with the sanitizers and runs it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRASPFLOW_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

add_executable(graph_loader_fuzz graph_loader_fuzz.cpp)
target_link_libraries(graph_loader_fuzz PRIVATE graspflow_core)
target_compile_options(graph_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(graph_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
# Includes in fuzz inputs resolve against the corpus' own directory, so that the seeds'
# `include: ../fragments/...` reach real fragments.
target_compile_definitions(graph_loader_fuzz PRIVATE
  GRASPFLOW_TEST_PLUGIN_DIR="${GRASPFLOW_TEST_PLUGIN_DIR}"
  GRASPFLOW_FUZZ_BASE_DIR="${PROJECT_SOURCE_DIR}/tests/graphs/broken")
add_dependencies(graph_loader_fuzz graspflow_test_nodes)
graspflow_warnings(graph_loader_fuzz)

# Coverage feedback must come from the loader, which lives in the core library: instrument it
# for libFuzzer too (without linking libFuzzer's main into it).
target_compile_options(graspflow_core PRIVATE -fsanitize=fuzzer-no-link)
