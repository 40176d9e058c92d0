# Did the cube really leave the table? grasp_outcome asks the physics, through the simulated
# Kinect's ground truth (cells/ur5_arm.yaml, truth=sim); it runs where the world is (process
# cell, with the simulated Kinect and the arm). With recorded frames there is no ground truth:
# truth=none (the default of camera=files) takes cells/ur5_outcome_none.yaml instead.
description: ur5_kinect cell - the grasp outcome in the physics
nodes:
  lifted: {type: grasp_outcome, process: cell, params: {object: wood_cube, lift_height: 0.05, hold_time: 1.0}}
edges:
  - kinect.ground_truth -> lifted.ground_truth
