# Two shots ([UR10e-binpick] §4.1.1, §6): with --set depth=two_shot --set pick.two_shot=true the
# arm takes a second bin shot 6 cm along its y axis before each pick, and two_shot_depth pairs the
# frames of the two shots (the camera's poses from the arm's frames) into each part's distance;
# detections_to_grasps then places the grasp at the measured depth and takes the nearest part
# first (the top of a pile). Frames without a partner shot give NaN: the floor's height.
description: binpick_ur10e - two shots, the parts' depth from the pair
nodes:
  depth: {type: two_shot_depth, params: {baseline_m: 0.06, base_frame: base_link}}
edges:
  - camera.image -> depth.image
  - headtail.detections -> depth.detections
  - depth.depth -> to_grasps.depth
