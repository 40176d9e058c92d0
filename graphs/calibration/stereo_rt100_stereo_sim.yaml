graph: stereo_rt100_stereo_sim
description: A calibration board waved in front of the stereo_rt100 cell's Triclops head; 30 pairs with the board in both views are kept for `graspflow calibrate stereo`
# graspflow run graphs/calibration/stereo_rt100_stereo_sim.yaml
# graspflow calibrate stereo --left /tmp/graspflow_calibration/triclops_pictures/left_*.png \
#     --right /tmp/graspflow_calibration/triclops_pictures/right_*.png --board 8x5 --square 0.025 --out triclops.yaml
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/stereo_rt100.xml}}
  # Half a metre along the Triclops' view (it sits at (0.35, -0.45, 1.15) looking down at the table), facing it.
  board: {type: sim_board_motion, params: {world: world, center: [0.35, -0.08, 0.82], facing: [0.40, -0.45, 1.15],
                                           spread: 0.08, max_tilt: 35, hold: 1.0, count: 60}}
nodes:
  triclops: {type: sim_stereo_camera, params: {world: world, camera: triclops, baseline: 0.10, fps: 4, noise: 2, masks: false,
                                               visibility: false}}
  capture: {type: board_capture, params: {board: 8x5, count: 30, min_interval: 0.9, min_motion: 10,
                                          pictures: /tmp/graspflow_calibration/triclops_pictures, name: left, name2: right}}
edges:
  - triclops.left -> capture.image
  - triclops.right -> capture.image2
