# Sim tests: rendering accuracy (RGB-D, stereo), the ToF model, grasp outcome, parameter errors.
# They render through the real plugin (NodeRunner + the plugin directory) and compare against
# geometry computed here from the World (graspflow_sim_world).
graspflow_add_test(sim_test SOURCES rgbd_test.cpp tof_test.cpp stereo_test.cpp outcome_test.cpp world_test.cpp dataset_test.cpp frames_test.cpp
                   kinect_test.cpp
                   LIBS graspflow_sim_world nlohmann_json::nlohmann_json opencv_imgcodecs opencv_calib3d LABELS sim)
target_compile_definitions(sim_test PRIVATE SIM_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/../scenes"
                                            SIM_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
                                            SIM_DATASET_TOOL="$<TARGET_FILE:graspflow_sim_dataset>")
add_dependencies(sim_test graspflow_sim graspflow_sim_dataset)

# The MJCF arm models against the DH models, and the scripted grasps of the four cells on the sim
# arm and gripper (physics only; grasp_outcome from this plugin judges them).
graspflow_add_test(sim_arm_mjcf_test SOURCES mjcf_test.cpp LIBS graspflow_sim_world LABELS sim arms)
graspflow_add_test(sim_arm_test SOURCES sim_cell.cpp sim_grasp_test.cpp sim_handover_test.cpp sim_binpick_test.cpp LIBS graspflow_sim_world opencv_imgcodecs
                   LABELS sim arms)
add_dependencies(sim_arm_test graspflow_sim)
