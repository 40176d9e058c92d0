graph: ur5_kinect_record
description: Records the ur5_kinect cell's simulated Kinect v2 as a folder of frames (rgb/ colour PNGs, depth/ 16-bit millimetre PNGs) that camera=files replays
# graspflow run graphs/ur5_kinect_record.yaml --set out=rec --set kinect.count=10
# cp graphs/calibration/ur5_kinect_sim_camera_info.yaml rec/camera_info.yaml
# graspflow run graphs/ur5_kinect_sift.yaml --set camera=files --set frames=$PWD/rec --set robot=ideal
#
# `out` is relative to the working directory (image_writer's rule). The camera_info file holds the
# simulated Kinect's exact intrinsics (the scene camera's fovy, principal point at the image
# centre); the writer has no port for a CameraModel, so it is copied beside the frames.
# Nothing moves the cube here: every frame shows the cell as built (or as --set world.seed=N
# randomises it), the frames the perception graphs see before the arm comes in.
args: {out: ur5_kinect_frames}
include: [cells/ur5_table.yaml]
nodes:
  # Colour losslessly as PNG; depth in whole millimetres (0 = no return): 0.5 mm of rounding at
  # most, under the simulated Kinect's 1.5 mm noise.
  save: {type: image_writer, params: {path: "${out}/rgb/rgb_{frame:6}.png", depth_path: "${out}/depth/depth_{frame:6}.png"}}
edges:
  - kinect.image -> save.image
  - kinect.depth -> save.depth
