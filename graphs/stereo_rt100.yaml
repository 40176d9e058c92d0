graph: stereo_rt100
description: UMI RT100 + two-finger gripper picks the object the Triclops stereo head finds on the table (disparity, ground removal, opening, region growing, SIFT database, box model; [Stereo-RT100])
# Simulated: the scene's Triclops pair (320x240), the chain of [Stereo-RT100] §4, the RT100 in the
# physics. `object` picks which database object is grasped (cube or cylinder); `bias` the position
# correction fitted by `graspflow stereo-errors --fit` (docs/setups/stereo_rt100.md).
# The real RT100 on its controller's serial line instead of the simulated one:
# --set robot=rt100 --set device=/dev/ttyUSB0 (stereo_rt100/arm_rt100.yaml; the camera stays
# simulated until a Triclops source replaces the `triclops` node).
args: {object: cube, bias: stereo_rt100/bias.yml, seed: 0, pose_jitter: 0.0, yaw_jitter: 0.0, robot: sim}
include: [stereo_rt100/cell.yaml, stereo_rt100/perception.yaml, "stereo_rt100/arm_${robot}.yaml"]
resources:
  # ready: the column at 0.4 m (a held object 10 cm and more above the table), the arm stretched along -y beside the camera, out of its view; a
  # straight line from there to the board stays clear of the column (the elbow cannot fold past
  # 150 deg: the 0.14 m around the column are out of reach)
  pick:    {type: top_pick, params: {ready: [0.4, -1.5, 0, 0, 0, 0], pregrasp_height: 0.10, open_width: 0.1,
                                     grasp_width: 0.0, gripper_force: 40, speed: 0.5, acceleration: 0.5,
                                     orientation: target, jump_threshold: 0.5,
                                     approach_path: joint}}
nodes:
  # trim 5%: the extents ignore the outermost 5% of the points each side (smeared disparity at
  # the region's edges); measured against 2% on the 42 placements (docs/setups/stereo_rt100.md)
  box:     {type: box_model, params: {target_frame: rt100_base, surface_z: 0.0, gripper_length: 0.06, trim: 0.05,
                                      max_width: 0.1, bias: "${bias}", labels: ["${object}"]}}
  arm:     {type: arm_pick_sink, params: {arm: rt100, gripper: gripper, strategy: pick, base_frame: rt100_base}}
  error:   {type: pose_error, params: {object: "${object}"}}
  lifted:  {type: grasp_outcome, params: {object: "${object}", lift_height: 0.05, hold_time: 1.0}}
edges:
  - find.regions -> box.regions
  - open.disparity -> box.disparity
  - {from: box.targets, to: arm.target, queue: 1, policy: latest}
  - box.objects -> error.objects
  - triclops.ground_truth -> error.ground_truth
  - triclops.ground_truth -> lifted.ground_truth
