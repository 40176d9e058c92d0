graph: handover_lab_intrinsics_sim
description: The calibration board waved before the handover cell's lab camera, over its whole image; 30 views with the whole board are kept for `graspflow calibrate intrinsics`
# [ToF-handover] §II.A: the lab camera's intrinsics are determined first, then the stereo
# calibration against the ToF's virtual camera (handover_tof_lab_sim.yaml). The pairs of that
# capture keep the board where both cameras see it, about 70 % of the lab image; the lens
# (sim_mono_camera's default, k1 -0.28) bends most at the corners, so this capture spreads the
# board wider (0.2 m about the same centre, 0.55-0.75 m from the rig) for the lab camera alone.
# graspflow run graphs/calibration/handover_lab_intrinsics_sim.yaml
# graspflow calibrate intrinsics /tmp/graspflow_calibration/handover_lab_pictures/lab_*.png --board 8x5 \
#     --square 0.040 --camera-name handover_lab --out handover_lab_camera.yaml
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/handover.xml}}
  board: {type: sim_board_motion, params: {world: world, center: [0.72, -0.36, 1.16], facing: [0.93, -0.89, 1.4],
                                           spread: 0.2, max_tilt: 35, hold: 1.0, count: 80}}
nodes:
  # The lab camera as the cell runs it: realistic, through its lens (graphs/handover/cell.yaml).
  lab: {type: sim_mono_camera, params: {world: world, camera: lab_camera, fps: 1, noise: 2, masks: false, visibility: false,
                                        realism: realistic}}
  capture: {type: board_capture, params: {board: 8x5, count: 30, min_interval: 0.9, min_motion: 10,
                                          pictures: /tmp/graspflow_calibration/handover_lab_pictures, name: lab}}
edges:
  - lab.image -> capture.image
