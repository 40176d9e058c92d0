graph: ur5_kinect_hsv
description: UR5 + Robotiq 2F-85 picks the wood cube that the Kinect v2 sees (HSV inRange + image-moment centroid, [UR5-Kinect]'s OpenCV method)
# Simulated by default. Real robot: --set robot=ur --set ur_host=<controller IP>
# (docs/setups/ur5_kinect.md; the camera then comes from a real driver instead of 'kinect').
include: [cells/ur5_table.yaml, cells/ur5_arm.yaml, ur5_kinect/hsv_locate.yaml]
nodes:
  draw:   {type: draw_detections, params: {path: ur5_kinect_hsv.png}}
edges:
  # queue 1, latest: the arm takes the newest target when it is ready, never a backlog
  - {from: locate.targets, to: arm.target, queue: 1, policy: latest}
  - kinect.image -> draw.image
  - hsv.objects -> draw.objects
  - locate.objects -> draw.located
  - kinect.ground_truth -> draw.ground_truth
