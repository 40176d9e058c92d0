graph: sim_handover_tof
description: The handover cell's rigidly mounted SR4000 ToF (176x144, ~30 fps) and mono lab camera, watching the moving hand; the ToF depth filtered over three frames and registered to the lab image by 10x10 cells of minimum depth
resources:
  world: {type: sim_world, params: {scene: ../plugins/sim/scenes/handover.xml}}
nodes:
  tof: {type: sim_tof_camera, params: {camera: tof}}
  lab: {type: sim_mono_camera, params: {camera: lab_camera}}
  tof_view: {type: sim_view_stats, params: {prefix: "tof."}}
  lab_view: {type: sim_view_stats, params: {prefix: "lab."}}
  # [ToF-handover] §II.A (plugins/tof): the cloud averaged over three frames, points whose z varies
  # by more than 2 cm (sigma) dropped; the filtered depth in the lab image, each 10x10 cell at the
  # minimum depth of its points (lab.valid_depth_fraction: the share of the lab image it covers).
  # The virtual camera at the cloud's origin (tof_virtual_camera) makes the ToF pictures of the
  # calibration below (graphs/calibration/handover_tof_lab_sim.yaml).
  filter: {type: tof_variance_filter, params: {frames: 3, max_sigma: 0.02}}
  to_lab: {type: tof_to_camera, params: {cell: 10}}
edges:
  - tof.ground_truth -> tof_view.ground_truth
  - tof.cloud -> tof_view.cloud
  - lab.ground_truth -> lab_view.ground_truth
  - tof.cloud -> filter.cloud
  - filter.cloud -> to_lab.cloud
  - lab.image -> to_lab.image
  - to_lab.depth -> lab_view.depth
frames:
  # The ToF cloud's origin (frame tof_optical_origin, 2 cm in front of the ToF's lens) in the lab
  # camera's optical frame: `graspflow calibrate stereo` of 30 simulated board pairs, the lab image
  # against tof_virtual_camera's infrared image, a camera at the cloud's origin ([ToF-handover]
  # §II.A; tools/calibrate_sim_cells.sh).
  - {parent: lab_optical, child: tof_optical_origin, file: calibration/handover_tof_lab.yaml, key: left_T_right}
  # The ToF's optical frame (its ground truth's) behind the origin: sim_tof_camera's origin_offset.
  - {parent: tof_optical_origin, child: tof_optical, translation: [0, 0, -0.02], quaternion: [0, 0, 0, 1]}
