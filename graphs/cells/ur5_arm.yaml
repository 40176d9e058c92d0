# The ur5_kinect cell's arm: UR5 + Robotiq 2F-85 running the [UR5-Kinect] top pick (ready -> open
# -> Cartesian 1 cm steps to z + 0.27 -> descend -> close -> ready), and the check that the cube
# really left the table in the physics (grasp_outcome). Targets come in on arm.target.
#
# The arm and gripper are resources from one of three fragments, chosen by the argument `robot`:
#   sim (default)  the simulated UR5 and 2F-85 in the cell's world     cells/ur5_arm_sim.yaml
#   ideal          kinematic arm and gripper: a dry run of the motions  cells/ur5_arm_ideal.yaml
#   ur             the real controller:  --set robot=ur --set ur_host=<controller IP>   cells/ur5_arm_ur.yaml
#   ursim          UR's offline simulator, kinematic gripper               cells/ur5_arm_ursim.yaml
# (docs/setups/ur5_kinect.md).
#
# grasp_outcome reads the simulator's ground truth, so it comes from cells/ur5_outcome_${truth}.yaml:
# `truth` is declared by the camera fragment that cells/ur5_table.yaml (included before this file)
# chose: sim with the simulated Kinect, none with recorded frames.
#
# `process: cell`: split across processes (`graspflow run G --process cell` beside `--process
# main` for the perception), the arm, its resources and the grasp outcome run on their own and
# the targets reach them as a ROS topic (docs/setups/ur5_kinect.md, "Across processes"). The
# simulated Kinect is in that process too: it must see the physics the arm moves.
description: ur5_kinect cell - the arm, its pick strategy and the grasp outcome
args: {robot: sim, ur_host: ~}
include: ["ur5_arm_${robot}.yaml", "ur5_outcome_${truth}.yaml"]
resources:
  # The thesis' pre-grasp height; its SRDF's open and grasp widths and its ready pose are the defaults.
  pick: {type: top_pick, params: {pregrasp_height: 0.27}}
nodes:
  arm:    {type: arm_pick_sink, process: cell, params: {arm: ur5, gripper: gripper, strategy: pick}}
