graph: ur5_kinect_scripted_pick
description: UR5 + Robotiq 2F-85 picks the wood cube at its true pose (sim ground truth instead of perception) - the arm, the physics and grasp_outcome end to end
# The cell's Kinect (for its ground truth), the arm and grasp_outcome come from the cell
# fragments; truth_to_grasp stands in for recognition + pixel_to_world. A perception graph
# (ur5_kinect_sift/hsv) that fails while this one lifts the cube points at perception.
# Its targets are the simulator's truth, so it runs with the simulated Kinect only (camera=sim,
# the default); recorded frames have none.
include: [cells/ur5_table.yaml, cells/ur5_arm.yaml]
nodes:
  truth: {type: truth_to_grasp, params: {object: wood_cube, target_frame: base_link}}
edges:
  - kinect.ground_truth -> truth.ground_truth
  # queue 1, latest: the arm takes the newest target when it is ready, never a backlog
  - {from: truth.targets, to: arm.target, queue: 1, policy: latest}
