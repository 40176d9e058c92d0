graph: handover_tof_lab_sim
description: The handover cell's ToF and lab camera see a calibration board moved in front of the rig; the pairs with the board in both the lab image and the ToF's virtual infrared image are kept for `graspflow calibrate stereo`
# [ToF-handover] §II.A: the ToF's infrared image is not centred on the cloud's origin, so the
# cloud (intensity = amplitude) is reprojected into a virtual camera at the origin (f = 260 px,
# 176x144, plugins/tof), and that image is calibrated against the lab camera: the result is
# lab_T_origin, the transform the cloud itself needs (frame tof_optical_origin).
# graspflow run graphs/calibration/handover_tof_lab_sim.yaml
# graspflow calibrate intrinsics /tmp/graspflow_calibration/handover_pictures/lab_*.png --board 8x5 \
#     --square 0.040 --camera-name handover_lab --out handover_lab_camera.yaml
# graspflow calibrate stereo --left /tmp/graspflow_calibration/handover_pictures/lab_*.png \
#     --right /tmp/graspflow_calibration/handover_pictures/tof_*.png --left-intrinsics handover_lab_camera.yaml \
#     --right-intrinsics VIRTUAL.yaml --board 8x5 --square 0.040 --out handover_tof_lab.yaml
# (tools/calibrate_sim_cells.sh writes VIRTUAL.yaml: the virtual camera's exact intrinsics)
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/handover.xml}}
  # 0.55-0.75 m in front of the rig (at (0.9, -0.9, 1.4), looking at the hand-over area), facing it.
  board: {type: sim_board_motion, params: {world: world, center: [0.72, -0.36, 1.16], facing: [0.93, -0.89, 1.4],
                                           spread: 0.08, max_tilt: 35, hold: 1.0, count: 60}}
nodes:
  # Both at 4 fps (each ToF frame has its lab frame at the same timestamp; the board holds each pose 1 s).
  # The lab camera as the cell runs it: realistic, through its lens (graphs/handover/cell.yaml).
  lab: {type: sim_mono_camera, params: {world: world, camera: lab_camera, fps: 4, noise: 2, masks: false, visibility: false,
                                        realism: realistic}}
  tof: {type: sim_tof_camera, params: {world: world, camera: tof, fps: 4, masks: false, visibility: false}}
  # The virtual camera's mono8 infrared image; its frame is the cloud's (tof_optical_origin).
  virtual: {type: tof_virtual_camera, params: {f: 260, width: 176, height: 144, k: 4}}
  capture: {type: board_capture, params: {board: 8x5, count: 30, min_interval: 0.9, min_motion: 10,
                                          pictures: /tmp/graspflow_calibration/handover_pictures, name: lab, name2: tof}}
edges:
  - tof.cloud -> virtual.cloud
  - lab.image -> capture.image
  - virtual.ir -> capture.image2
