# The installed SDK end to end: install this build tree, build examples/hello_plugin against it
# out of tree, run its unit test and its graph with the installed CLI. A shell script rather than
# a GoogleTest, because it drives cmake, the compiler and the CLI as a user would.
# cmake --install copies the build's outputs without building, so it needs the whole tree built:
# run ctest after `ninja` (the script says so when something is missing).
add_test(NAME sdk_out_of_tree
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk_out_of_tree.sh
    "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/out_of_tree"
    "${CMAKE_COMMAND}" "${CMAKE_CTEST_COMMAND}" "${CMAKE_GENERATOR}" "${CMAKE_MAKE_PROGRAM}" "${CMAKE_CXX_COMPILER}"
    "${CMAKE_INSTALL_LIBDIR}" "${GRASPFLOW_SANITIZE}")
set_tests_properties(sdk_out_of_tree PROPERTIES LABELS sdk TIMEOUT 600)
