graph: ur5_kinect_intrinsics_sim
description: A calibration board waved under the ur5_kinect cell's Kinect v2; 30 views with the whole board are kept for `graspflow calibrate intrinsics`
# graspflow run graphs/calibration/ur5_kinect_intrinsics_sim.yaml
# graspflow calibrate intrinsics /tmp/graspflow_calibration/kinect_pictures/kinect_*.png --board 8x5 --square 0.025 --out kinect.yaml
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/ur5_kinect.xml}}
  # Half a metre under the Kinect (at (0.4, 0, 1) looking down), facing it.
  board: {type: sim_board_motion, params: {world: world, center: [0.4, 0, 0.5], facing: [0.4, 0, 1.0],
                                           spread: 0.12, max_tilt: 35, hold: 1.0, count: 60}}
nodes:
  kinect: {type: sim_rgbd_camera, params: {world: world, camera: kinect, fps: 4, noise: 0.0015, rgb_noise: 2, masks: false,
                                           visibility: false}}
  capture: {type: board_capture, params: {board: 8x5, count: 30, min_interval: 0.9, min_motion: 10,
                                          pictures: /tmp/graspflow_calibration/kinect_pictures, name: kinect}}
edges:
  - kinect.image -> capture.image
