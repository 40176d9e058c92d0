# A graph that takes its camera node and its frames from a fragment (which includes another).
graph: cell_with_include
description: the loader merges nodes, edges and frames of included fragments
include: [../fragments/ur5_table.yaml]
nodes:
  scale: {type: affine, params: {factor: 3}}
  sink: {type: record}
edges:
  - filter.out -> scale.in
  - scale.out -> sink.in
frames:
  - {parent: base_link, child: camera, translation: [0.4, 0, 0], rpy: [3.141592653589793, 0, 0]}
