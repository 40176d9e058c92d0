# expect: FILE:6:5: error: edge 'camera.image -> sink.in': type mismatch: output 'camera.image' is graspflow::Image but input 'sink.in' is long
nodes:
  camera: {type: image_source}
  sink: {type: record}
edges:
  - camera.image -> sink.in
