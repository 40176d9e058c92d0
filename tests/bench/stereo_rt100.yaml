graph: stereo_rt100_bench
description: the stereo_rt100 perception (graphs/stereo_rt100/perception.yaml) and the box model on recorded Triclops pairs
# Timed by stereo_bench against the same chain as a plain loop. `triclops` is the benchmark's own
# replay source (registered by stereo_bench, not a plugin): the pairs rendered once from
# graphs/stereo_rt100/cell.yaml, shown in turn, unpaced. The frames are the cell's (cell.yaml);
# no bias correction and no arm.
include: [../../graphs/stereo_rt100/perception.yaml]
nodes:
  triclops: {type: stereo_pair_replay}
  box:      {type: box_model, params: {target_frame: rt100_base, surface_z: 0.0, gripper_length: 0.06, max_width: 0.09}}
edges:
  - find.regions -> box.regions
  - open.disparity -> box.disparity
frames:
  - {parent: world, child: rt100_base, translation: [0, 0, 0.75]}
  - {parent: rt100_base, child: triclops_optical, translation: [0.35, -0.45, 0.40],
     quaternion: [-0.9122393754006034, 0, 0, 0.40965756671727305]}
