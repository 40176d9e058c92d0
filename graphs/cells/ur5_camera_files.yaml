# Recorded Kinect v2 frames as the cell's camera (cells/ur5_table.yaml, camera=files):
#   --set camera=files --set frames=DIR
# DIR holds rgb/ (colour images), depth/ (16-bit PNGs in millimetres, registered to the colour
# images, 0 = unknown) and the colour camera's intrinsics, DIR/camera_info.yaml (ROS camera_info
# or an OpenCV FileStorage file as `graspflow calibrate` writes it; another name in DIR:
# --set intrinsics=NAME). Images pair with depth files by the number in their names
# (rgb_000007.png with depth_000007.png). graphs/ur5_kinect_record.yaml makes such a folder from
# the simulator; docs/setups/ur5_kinect.md has the layout of a real recording.
#
# DIR is taken relative to this file's folder (graphs/cells/) unless absolute: give an absolute
# path, e.g. --set frames=$PWD/recording.
#
# A recording has no ground truth, so the evaluation nodes are off by default here (truth=none).
# Frames are stamped 1 / 10 s apart, the simulated Kinect's rate; a real recording at 30 fps:
# --set kinect.fps=30, or stamps from the file names: --set kinect.timestamps=name.
description: ur5_kinect cell - recorded Kinect v2 frames (colour, registered depth, intrinsics)
args: {frames: ~, intrinsics: camera_info.yaml, truth: none}
nodes:
  kinect: {type: image_files, params: {path: "${frames}/rgb", depth_path: "${frames}/depth",
                                       calibration: "${frames}/${intrinsics}", frame_id: kinect_optical,
                                       mode: bgr8, fps: 10}}
