# The demo chain across three processes: the camera, the image processing, and the accuracy check.
# Run whole:          graspflow run split_blobs.yaml
# Or in three parts:  graspflow run split_blobs.yaml --process camera   (and --process main, --process eval)
# Images (sensor_msgs/Image), blobs and ground truth (graspflow_msgs/Packet) travel as ROS topics.
graph: split_blobs
description: synthetic frames -> blur -> Canny -> contours -> centroids vs truth, in three processes
args: {count: 40}
nodes:
  camera:    {type: synthetic_frames, process: camera, params: {count: "${count}", width: 640, height: 480, shapes: 5, fps: 30}}
  blur:      {type: gaussian_blur, params: {kernel: 5}}
  edges:     {type: canny_edges}
  contours:  {type: find_contours}
  centroids: {type: contour_moments}
  accuracy:  {type: blob_error, process: eval, params: {match_px: 10}}
edges:
  - camera.image -> blur.image
  - blur.image -> edges.image
  - edges.edges -> contours.image
  - contours.contours -> centroids.contours
  - centroids.blobs -> accuracy.blobs
  - camera.truth -> accuracy.truth
