graph: sim_binpick_eye_in_hand
description: The binpick_ur10e cell's eye-in-hand camera (the arm model's wrist camera, 75 mm beside the tool0 axis) at the shot pose over the bin
resources:
  world: {type: sim_world, params: {scene: ../plugins/sim/scenes/binpick_ur10e.xml}}
nodes:
  # camera: eye_in_hand, not body: tool0 -- a sensor on the flange axis looks through the RG6.
  # Its calibrated intrinsics (tools/calibrate_sim_cells.sh: Zhang's method on the automatic
  # hand-eye capture's 30 pictures), as a real cell runs on its calibration, not the truth.
  camera: {type: sim_mono_camera, params: {camera: eye_in_hand, encoding: bgr8, calibration: calibration/binpick_camera.yaml}}
  view: {type: sim_view_stats, params: {prefix: "eye_in_hand.", min_visible: 0.3}}
edges:
  - camera.ground_truth -> view.ground_truth
frames:
  - {parent: world, child: base_link, translation: [0, 0, 0.8]}
  # The wrist camera on the flange: the automatic hand-eye calibration's result (AX = ZB over 30
  # poses, [UR10e-binpick] §3.3), not a hand-written mount. base_link -> tool0 is the arm's state.
  - {parent: tool0, child: camera_optical, file: calibration/binpick_hand_eye.yaml, key: T}
