# A robot cell shared by several graphs: a source with its filter, the robot base and the table frames.
description: UR5 on a table
include: table_frames.yaml
nodes:
  camera: {type: counter, params: {count: 4}}
  filter: {type: affine, params: {offset: 10}}
edges:
  - camera.value -> filter.in
frames:
  - {parent: world, child: base_link, translation: [0, 0, 1]}
