# binpick_ur10e cell ([UR10e-binpick]): the simulated world with its parts, the robot's changing
# frames, and the wrist camera with its calibration (intrinsics and hand-eye from
# tools/calibrate_sim_cells.sh, as a real cell runs on its calibration, not on the truth).
description: binpick_ur10e cell - world, frames and the eye-in-hand camera
args: {seed: 0, pose_jitter: 0.0, yaw_jitter: 0.0, fps: 5}
resources:
  # keep_apart: a seed's jitter must not put a part into another or into the bin's wall (most seeds
  # at +-3 cm did; one made MuJoCo reset the whole run).
  world: {type: sim_world, params: {scene: ../../plugins/sim/scenes/binpick_ur10e.xml, seed: "${seed}",
                                    pose_jitter: "${pose_jitter}", yaw_jitter: "${yaw_jitter}", keep_apart: true}}
  # The UR10e's flange as its controller reports it, at each image's timestamp (a real cell: ros_tf).
  robot: {type: sim_frames, params: {world: world, bodies: [tool0]}}
nodes:
  camera: {type: sim_mono_camera, params: {camera: eye_in_hand, encoding: bgr8, fps: "${fps}",
                                           calibration: ../calibration/binpick_camera.yaml}}
frames:
  - {parent: world, child: base_link, translation: [0, 0, 0.8]}
  - {parent: tool0, child: camera_optical, file: ../calibration/binpick_hand_eye.yaml, key: T}
  - {tf: robot}
