# The located wood cube against the simulator's ground truth (pose_error: position_error_mm,
# detected), for the perception fragments that end in `locate` (sift_locate.yaml, hsv_locate.yaml)
# when the camera is the simulated Kinect (truth=sim). Recorded frames have no ground truth:
# truth=none (the default of camera=files) takes error_none.yaml.
description: ur5_kinect - position error of the located cube against the sim's ground truth
nodes:
  error:  {type: pose_error, params: {object: wood_cube}}
edges:
  - locate.objects -> error.objects
  - kinect.ground_truth -> error.ground_truth
