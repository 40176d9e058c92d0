# Loopback fakes of the UR controller and the Robotiq URCap socket (127.0.0.1 only).
add_library(graspflow_arms_fakes STATIC fakes/fake_ur.cpp)
target_include_directories(graspflow_arms_fakes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspflow_arms_fakes PUBLIC graspflow_arms_lib)
graspflow_warnings(graspflow_arms_fakes)

graspflow_add_test(arms_kinematics_test SOURCES kinematics_test.cpp LIBS graspflow_arms_lib LABELS arms)
graspflow_add_test(arms_protocol_test SOURCES protocol_test.cpp LIBS graspflow_arms_fakes LABELS arms)
graspflow_add_test(arms_sink_test SOURCES sink_test.cpp LIBS graspflow_arms_fakes LABELS arms)
add_dependencies(arms_sink_test graspflow_arms)

# MJCF models against the DH models (Debian libmujoco-dev).
find_package(mujoco QUIET)
if(mujoco_FOUND)
  graspflow_add_test(arms_mjcf_test SOURCES mjcf_test.cpp LIBS graspflow_arms_sim mujoco::mujoco LABELS arms)
endif()

# The sim backend and the scripted grasps of the four cells (physics only; grasp_outcome from the
# sim plugin judges them).
graspflow_add_test(arms_sim_test SOURCES sim_cell.cpp sim_grasp_test.cpp sim_handover_test.cpp LIBS graspflow_arms_sim LABELS arms sim)
add_dependencies(arms_sim_test graspflow_sim graspflow_arms)

# graphs/ur5_kinect_scripted_pick.yaml through the CLI (sim sensor -> truth_to_grasp -> the sink).
graspflow_add_test(arms_pick_graph_test SOURCES pick_graph_test.cpp LIBS nlohmann_json::nlohmann_json LABELS arms sim)
target_compile_definitions(arms_pick_graph_test PRIVATE GRASPFLOW_CLI="$<TARGET_FILE:graspflow>")
add_dependencies(arms_pick_graph_test graspflow graspflow_sim graspflow_arms)
