# The main job until a full cell lands: synthetic camera frames through a classic OpenCV chain,
# with the found centroids checked against the drawn shapes.
#   graspflow run graphs/demo.yaml --stats
graph: demo
description: synthetic 640x480 frames -> blur -> Canny -> contours -> image-moment centroids, vs ground truth
nodes:
  camera: {type: synthetic_frames, params: {count: 300, width: 640, height: 480, shapes: 5, fps: 30}}
  blur: {type: gaussian_blur, params: {kernel: 5}}
  edges: {type: canny_edges, params: {low: 50, high: 150}}
  contours: {type: find_contours, params: {min_area: 20}}
  centroids: {type: contour_moments}
  accuracy: {type: blob_error, params: {match_px: 10}}
edges:
  - camera.image -> blur.image
  - blur.image -> edges.image
  - edges.edges -> contours.image
  - contours.contours -> centroids.contours
  - centroids.blobs -> accuracy.blobs
  - camera.truth -> accuracy.truth
