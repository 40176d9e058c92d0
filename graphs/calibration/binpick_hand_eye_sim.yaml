graph: binpick_hand_eye_sim
description: Automatic hand-eye calibration of the binpick_ur10e cell's wrist camera in simulation (30 poses over the board beside the bin, [UR10e-binpick] §3.3)
# graspflow run graphs/calibration/binpick_hand_eye_sim.yaml --stats
# writes the result where `out` says and the pictures + poses.yaml where `pictures` says; with the
# camera's ground truth connected it records hand_eye_error_mm / _deg against the simulator.
resources:
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/binpick_ur10e.xml}}
  # The arm with the RG6's 0.225 m TCP; the box keeps the TCP above the table and the bin.
  ur10e: {type: sim_arm, params: {world: world, model: ur10e, tcp_offset: 0.225,
                                  workspace_min: [-0.4, -1.0, 0.12], workspace_max: [1.2, 1.0, 1.4]}}
nodes:
  # The wrist camera (IDS UI-5480CP at 640x480, fovy 19.96 deg) as graphs/binpick_ur10e/cell.yaml
  # has it by default: realistic, through the lens of [UR10e-binpick] §3.2 (the coefficients the
  # calibration is to find; the cell's graph lists the same).
  camera: {type: sim_mono_camera, params: {world: world, camera: eye_in_hand, fps: 4, masks: false, visibility: false,
                                           realism: realistic, distortion: [-0.015848, -2.8086, 0.00021425, 0.0038741, 45.146]}}
  capture:
    type: hand_eye_capture
    params:
      arm: ur10e
      setup: eye-in-hand
      board: 8x5
      square: 0.010
      views: 30
      # Flange 0.45 m above the board (so the camera, 75 mm beside it, looks at its centre), tool z down.
      start_pose: [0.275, -0.55, 0.4505, 180, 0, 0]
      # What a ruler says of the mount: 75 mm beside the flange axis, looking along it (off by a few mm).
      guess: [0.07, 0.005, 0.01, 1, -1, 0.5]
      # Turns up to 35 deg: the same pictures then also calibrate the narrow (20 deg) lens's
      # intrinsics well (at 25 deg its principal point came out 3 px off).
      max_tilt: 35
      out: /tmp/graspflow_calibration/binpick_hand_eye.yaml
      pictures: /tmp/graspflow_calibration/binpick_pictures
edges:
  - camera.image -> capture.image
  - camera.ground_truth -> capture.ground_truth
frames:
  # The arm's base (its attach body in the scene) in the world.
  - {parent: world, child: base_link, translation: [0, 0, 0.8]}
