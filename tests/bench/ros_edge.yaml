# One 640x480 image edge between two processes (ros_edge_bench runs both parts and compares them
# with a plain roscpp publisher / subscriber pair sending the same images).
#   graspflow run tests/bench/ros_edge.yaml --process camera   (and --process sink)
graph: ros_edge
args: {count: 300, period_ms: 10, start_ns: 0, latency_file: ""}
nodes:
  camera: {type: wall_clock_images, process: camera, params: {count: "${count}", period_ms: "${period_ms}", start_ns: "${start_ns}"}}
  sink:   {type: wall_clock_latency, process: sink, params: {file: "${latency_file}"}}
edges:
  - camera.image -> sink.image
