graph: sim_handover_tof
description: The handover cell's rigidly mounted SR4000 ToF (176x144, ~30 fps) and mono lab camera, watching the moving hand
resources:
  world: {type: sim_world, params: {scene: ../plugins/sim/scenes/handover.xml}}
nodes:
  tof: {type: sim_tof_camera, params: {camera: tof}}
  lab: {type: sim_mono_camera, params: {camera: lab_camera}}
  tof_view: {type: sim_view_stats, params: {prefix: "tof."}}
  lab_view: {type: sim_view_stats, params: {prefix: "lab."}}
edges:
  - tof.ground_truth -> tof_view.ground_truth
  - tof.cloud -> tof_view.cloud
  - lab.ground_truth -> lab_view.ground_truth
frames:
  # The ToF in the lab camera's optical frame: `graspflow calibrate stereo` on 30 simulated board
  # pairs (tools/calibrate_sim_cells.sh), the OpenCV stereo calibration [ToF-handover] uses.
  - {parent: lab_optical, child: tof_optical, file: calibration/handover_tof_lab.yaml, key: left_T_right}
