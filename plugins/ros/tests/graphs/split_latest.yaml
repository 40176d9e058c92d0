# A fast camera and a slow consumer in another process, joined by a queue of 1 with policy
# latest: the consumer takes the newest frame and the others are dropped across the topic.
graph: split_latest
description: synthetic frames (camera process) -> a slow blur and its contours (main), latest only
nodes:
  camera:   {type: synthetic_frames, process: camera, params: {count: 60, width: 640, height: 480, shapes: 5}}
  blur:     {type: gaussian_blur, params: {kernel: 61, sigma: 20}}
  edges:    {type: canny_edges}
  contours: {type: find_contours}
edges:
  - {from: camera.image, to: blur.image, queue: 1, policy: latest}
  - blur.image -> edges.image
  - edges.edges -> contours.image
