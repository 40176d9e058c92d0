# The ur5_kinect cell's arm: UR5 + Robotiq 2F-85 running the thesis' pick (ready -> open ->
# Cartesian 1 cm steps to z + 0.27 -> descend -> close -> ready), and the check that the cube
# really left the table in the physics (DESIGN §8). Targets come in on arm.target.
#
# Simulated by default: the arm joins the world of the cell's sim sensors (the same scene file).
# Real robot: --set arm.backend=ur --set arm.host=<controller IP> (docs/setups/ur5_kinect.md).
description: ur5_kinect cell - the arm and the grasp outcome
nodes:
  arm:    {type: ur5_robotiq_sink, params: {backend: sim, scene: ../../plugins/sim/scenes/ur5_kinect.xml,
                                          pregrasp_height: 0.27}}
  lifted: {type: grasp_outcome, params: {object: wood_cube, lift_height: 0.05, hold_time: 1.0}}
edges:
  - kinect.ground_truth -> lifted.ground_truth
