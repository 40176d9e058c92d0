# Sim tests: rendering accuracy (RGB-D, stereo), the ToF model, grasp outcome, parameter errors.
# They render through the real plugin (NodeRunner + the plugin directory) and compare against
# geometry computed here from the World (graspflow_sim_world).
graspflow_add_test(sim_test SOURCES rgbd_test.cpp tof_test.cpp stereo_test.cpp outcome_test.cpp world_test.cpp dataset_test.cpp
                   LIBS graspflow_sim_world nlohmann_json::nlohmann_json opencv_imgcodecs LABELS sim)
target_compile_definitions(sim_test PRIVATE SIM_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/../scenes"
                                            SIM_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
                                            SIM_DATASET_TOOL="$<TARGET_FILE:graspflow_sim_dataset>")
add_dependencies(sim_test graspflow_sim graspflow_sim_dataset)
