# Perception of the HSV graph ([UR5-Kinect], the "OpenCV method"): HSV inRange with the thesis' wood
# range, image-moment centroid, then pixel -> base_link with the Kinect's depth.
description: ur5_kinect - HSV segmentation of the wood cube, located in base_link
# pose_error against the simulator's ground truth (truth=sim), or nothing (truth=none).
include: ["error_${truth}.yaml"]
nodes:
  hsv:    {type: hsv_segmentation, params: {lower: [10, 43, 46], upper: [18, 255, 255], min_area: 200, id: wood_cube}}
  # HSV blobs carry no size: the cube's 5 cm gives the half-depth offset and the grasp width.
  locate: {type: pixel_to_world, params: {target_frame: base_link, window: 5, object_size: [0.05, 0.05, 0.05]}}
edges:
  - kinect.image -> hsv.image
  - hsv.objects -> locate.objects
  - kinect.depth -> locate.depth
