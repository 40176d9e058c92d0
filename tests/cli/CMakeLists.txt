graspflow_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(cli_test graspflow_imgproc)
