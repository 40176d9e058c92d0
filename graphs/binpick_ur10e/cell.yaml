# binpick_ur10e cell ([UR10e-binpick]): the simulated world with its parts, the robot's changing
# frames, and the wrist camera with its calibration (intrinsics and hand-eye from
# tools/calibrate_sim_cells.sh, as a real cell runs on its calibration, not on the truth).
description: binpick_ur10e cell - world, frames and the eye-in-hand camera
args: {seed: 0, pose_jitter: 0.0, yaw_jitter: 0.0, fps: 5, realism: realistic}
resources:
  # keep_apart: a seed's jitter must not put a part into another or into the bin's wall (most seeds
  # at +-3 cm did; one made MuJoCo reset the whole run).
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/binpick_ur10e.xml, seed: "${seed}",
                                    pose_jitter: "${pose_jitter}", yaw_jitter: "${yaw_jitter}", keep_apart: true}}
  # The UR10e's flange as its controller reports it, at each image's timestamp (a real cell: ros_tf).
  robot: {type: sim_frames, params: {world: world, bodies: [tool0]}}
nodes:
  # The IDS UI-5480CP with its Kowa 12 mm lens. realism=realistic (the default): the images come
  # through the lens the paper calibrated ([UR10e-binpick] §3.2: k1 -0.0158, k2 -2.81, p1 2.1e-4,
  # p2 3.9e-3, k3 45.1; under 2 px at the corners, mostly tangential), with sensor noise by
  # brightness, exposure and white-balance drift and motion blur over a 10 ms exposure
  # (docs/simulator.md); realism=ideal: the pinhole render.
  wrist: {type: sim_mono_camera, params: {camera: eye_in_hand, frame_id: camera_optical, encoding: bgr8, fps: "${fps}", realism: "${realism}",
                                          distortion: [-0.015848, -2.8086, 0.00021425, 0.0038741, 45.146],
                                          calibration: ../calibration/binpick_camera.yaml}}
  # The images as the graph uses them: undistorted with the calibration the frames carry, the
  # calibrated K kept (a pixel means what it meant on the renders the detector was trained on).
  # Lanczos: a bilinear remap softens the screws' thread, whose edges tell their head (on 40
  # bin frames 79 % of the screws' heads right against 90 %; 97 % with no remap at all).
  camera: {type: undistort, params: {keep_camera_matrix: true, interpolation: lanczos4}}
frames:
  - {parent: world, child: base_link, translation: [0, 0, 0.8]}
  - {parent: tool0, child: camera_optical, file: ../calibration/binpick_hand_eye.yaml, key: T}
  - {tf: robot}
edges:
  - wrist.image -> camera.image
