# The true centres on the annotated image (the circles of draw_detections) and the error of the
# located cube beside it, from the simulated Kinect's ground truth (truth=sim); for the graphs
# with a `draw` node (ur5_kinect_sift.yaml, ur5_kinect_hsv.yaml).
description: ur5_kinect - ground truth on the annotated image
edges:
  - kinect.ground_truth -> draw.ground_truth
