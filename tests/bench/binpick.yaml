graph: binpick_bench
description: the binpick_ur10e perception (graphs/binpick_ur10e/perception.yaml) on wrist-camera images of bins rendered once
# Timed by binpick_bench against the same four steps as a plain loop. `camera` is the benchmark's
# own replay source (registered by binpick_bench, not a plugin): the images rendered once by
# graphs/binpick_ur10e/cell.yaml's wrist camera (sim_world seeds 0..N-1, pose_jitter 0.03,
# yaw_jitter 180; frame 2 of each, the arm at its start pose), each with its CameraModel and
# frame_id camera_optical, shown in turn, unpaced. No sim and no arm: base_link -> camera_optical
# is the pose the cell's robot frames and hand-eye calibration gave at that shot (binpick_bench
# compares it with the rendering's and prints the line to put here when they differ).
include: [../../graphs/binpick_ur10e/perception.yaml]
nodes:
  camera: {type: binpick_image_replay}
frames:
  - {parent: base_link, child: camera_optical, translation: [0.674966889, -0.249964762, 0.860593818],
     quaternion: [0.999999163, -0.000021937, 0.001291625, -0.000066543]}
