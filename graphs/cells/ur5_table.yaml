# The ur5_kinect cell ([UR5-Kinect], docs/references.md): UR5 + Robotiq 2F-85 on its bench, Kinect
# v2 looking straight down at the cafe table. Shared by graphs/ur5_kinect_*.yaml.
#
# The camera node `kinect` comes from one of two fragments, chosen by the argument `camera`:
#   sim (default)  the simulated Kinect v2 in the cell's world, with ground truth   cells/ur5_camera_sim.yaml
#   files          a folder of recorded frames: --set camera=files --set frames=DIR   cells/ur5_camera_files.yaml
# Both emit `image` (bgr8) and registered `depth` in the frame kinect_optical below; only the
# simulator has `ground_truth`, so the argument `truth` (declared by the camera fragment: sim with
# the simulator, none with files) switches the nodes that evaluate against it
# (docs/setups/ur5_kinect.md, "Running on recorded frames").
#
# Frames, from the thesis' xacro as the scene (plugins/sim/scenes/ur5_kinect.xml) builds it:
# the world frame is the UR5 base frame; the Kinect sits at (0.4, 0, 1) looking down with image
# up = world +x and image right = world -y. Its optical frame (z forward, x right, y down) has
# x = world -y, y = world -x, z = world -z: a half turn about (1, -1, 0)/sqrt(2), the quaternion
# below. (The thesis' extrinsics, Figure 41, belong to its real mount; on the real cell replace
# this entry by the calibrated one, see docs/setups/ur5_kinect.md.)
description: ur5_kinect cell - the world, frames and the Kinect v2 (simulated or recorded)
args: {camera: sim}
include: ["ur5_camera_${camera}.yaml"]
resources:
  # The cell's physics, shared by the simulated Kinect, arm and gripper (cells/ur5_arm_sim.yaml).
  # Kept with recorded frames too, so that robot=sim can still pick in the simulated cell.
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/ur5_kinect.xml}}
frames:
  - {parent: world, child: base_link}
  - {parent: base_link, child: kinect_optical, translation: [0.4, 0, 1.0],
     quaternion: [0.7071067811865476, -0.7071067811865476, 0, 0]}
