# The handover cell's perception ([ToF-handover] §II.A-D): the lab image undistorted, the ToF cloud averaged over three
# frames with unsteady points dropped, carried into the lab image by 10x10 cells of minimum depth
# (occlusion), SIFT on the lab image around the last detection (+50 px), the box's view-clustered
# model with an affine refinement, and the centre's depth from the matched features' votes.
description: handover perception - ToF filtering and registration, SIFT recognition, votes -> 3D centre
args: {filter_frames: 3, cell: 10, near_band: 0.03, max_gap_ms: 50}
nodes:
  # The lab image undistorted with the calibration it carries ([ToF-handover] §II.A: the lab
  # camera's intrinsics first), the calibrated K kept: the box's view model and the ToF cells then
  # meet a pinhole image. A no-op on an image without distortion (realism=ideal).
  lab_rect: {type: undistort, params: {keep_camera_matrix: true}}
  # max_gap_ms: while the arm moves, the live cameras skip frames; three frames seconds apart are
  # no average of one moment (the moving box's error was 3.5-9 mm with them, 1-3 mm without the filter).
  filter:  {type: tof_variance_filter, params: {frames: "${filter_frames}", max_sigma: 0.02, max_gap_ms: "${max_gap_ms}"}}
  # The ToF and the lab camera are two free-running cameras: each lab frame takes the ToF frame
  # nearest to it in time, waiting while a nearer one may still come, and none within a period plus
  # the SR4000's stamping latency (33 + 10 ms; docs/simulator.md) gives no depth (no target that
  # frame) rather than the box of another moment. Taking the newest ToF frame without waiting
  # (`latest`) left 43% of the lab frames without depth once the realistic lab camera rendered
  # faster than the ToF: between two arm motions the simulated cameras run ahead of the clock each
  # at its own rendering speed (docs/setups/handover.md).
  # near_band: each cell's depth the median of its points within 3 cm of its minimum, not the
  # minimum itself (the minimum of a dozen noisy returns is ~1 cm too near; docs/setups/handover.md).
  to_lab:  {type: tof_to_camera, params: {cell: "${cell}", near_band: "${near_band}", max_skew_ms: 45},
            sync: {policy: nearest, tolerance_ms: 45, primary: image}}
  sift:    {type: sift_features, params: {roi_border: 50}}
  find:    {type: view_cluster_recognizer, params: {model: ../models/handover_box.yml.gz, min_inliers: 8}}
  # The votes' depths are relative to the box's 3D centre (tools/train_handover_box.sh), so no
  # offset is added to what they give.
  locate:  {type: pixel_to_world, params: {target_frame: wam_base, depth_from: votes, window: 3,
                                           centre_offset: none, max_width: 0.2}}
edges:
  - tof.cloud -> filter.cloud
  - filter.cloud -> to_lab.cloud
  - lab.image -> lab_rect.image
  - lab_rect.image -> to_lab.image
  - lab_rect.image -> sift.image
  - sift.features -> find.features
  - {from: find.detections, to: sift.roi, back_edge: true}
  - find.objects -> locate.objects
  - to_lab.depth -> locate.depth
