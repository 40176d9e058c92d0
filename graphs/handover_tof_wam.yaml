graph: handover_tof_wam
description: The Barrett WAM takes the printed box from the user's moving hand, located by SIFT in the lab image with depth from the SR4000 ToF ([ToF-handover])
# Simulated: the cell's SR4000 + lab camera, the perception of [ToF-handover] §II.A-D, the WAM in
# the physics closing in on the box a fixed fraction per loop and grasping once it is above it and
# the box has stayed put for T loops (§II.D). `seed` and `path_jitter` move the hand's path (20
# seeded runs: docs/setups/handover.md), `path_start: 20` starts with the box held still;
# `filter_frames: 1` and `cell: 1` switch off the variance
# filter and the occlusion cells (the ablation). The real arm: --set robot=wam. Pictures of the
# cell from its overview camera: --set overview=pictures --set pictures=DIR.
args: {seed: 0, path_jitter: 0.0, path_start: 0.0, robot: sim, filter_frames: 3, cell: 10, near_band: 0.03, max_gap_ms: 50,
       overview: none}
include: [handover/cell.yaml, handover/perception.yaml, "handover/arm_${robot}.yaml", "handover/overview_${overview}.yaml"]
resources:
  # Step 1 starts upright in the paper; here from a palm-down pose 25-30 cm above and behind the
  # hand-over area, so that each loop's nearest IK solution stays on the elbow-up, palm-down
  # branch and the fingers come to the box from above (a start in front of the box at its height
  # put a finger into it on 4 of 15 seeded paths). The fingers close
  # along the tool x axis (the thumb F3 against F1 + F2) across the box's 6 cm side, which the
  # user presents to the robot: a side camera gives no reliable yaw of the box (closing: fixed).
  servo: {type: servo_pick, params: {start: [0, -0.3, 0, 2.5, 0, 0.9, 0], above: 0.04, fraction: 0.3,
                                     stable_loops: 5, stable_tolerance: 0.01, arrive_tolerance: 0.015,
                                     closing_axis: x, closing: fixed, closing_yaw_deg: 0,
                                     open_width: 0.17, lift: 0.15, speed: 0.5, acceleration: 0.5}}
nodes:
  arm:     {type: arm_pick_sink, params: {arm: wam, gripper: hand, strategy: servo, base_frame: wam_base,
                                          max_age: 1.0, max_grasps: 1}}
  # Every frame until the box is taken (rest_tolerance 0: the hand carries it), split by its true
  # speed: still (< 5 mm/s, the hand holding it) or moving.
  error:   {type: pose_error, params: {object: box, rest_tolerance: 0, split_speed: 0.005, until_lifted: true,
                                       lift_height: 0.08}}
  taken:   {type: grasp_outcome, params: {object: box, lift_height: 0.08, hold_time: 1.0}}
edges:
  - {from: locate.targets, to: arm.target, queue: 1, policy: latest}
  - locate.objects -> error.objects
  - lab.ground_truth -> error.ground_truth
  - lab.ground_truth -> taken.ground_truth
