# Perception of the SIFT graph ([UR5-Kinect]'s find-object method, done as [ToF-handover] §II.B-D):
# SIFT with ROI tracking (the last box + 50 px, [ToF-handover] §II.C), Lowe view clustering recognition against the wood
# cube's model, then pixel -> base_link with the Kinect's depth.
#
# The 5 cm cube is about 38 px wide at 0.78 m, so SIFT keeps weaker extrema than its defaults
# (contrast 0.01, 5 layers per octave) to find ~20 features on it, and lets more elongated ones
# through (edge threshold 20: wood grain is line-like; it doubled the frames with a find);
# training (tools/train_wood_cube.sh) used the same parameters, so both compute identical features.
description: ur5_kinect - SIFT recognition of the wood cube, located in base_link
# pose_error against the simulator's ground truth (truth=sim), or nothing (truth=none).
include: ["error_${truth}.yaml"]
nodes:
  sift:   {type: sift_features, params: {octave_layers: 5, contrast_threshold: 0.01, edge_threshold: 20, sigma: 1.6,
                                       roi_border: 50}}
  find:   {type: view_cluster_recognizer, params: {model: ../models/wood_cube.yml.gz, min_inliers: 8}}
  locate: {type: pixel_to_world, params: {target_frame: base_link, window: 5}}
edges:
  - kinect.image -> sift.image
  - sift.features -> find.features
  - {from: find.detections, to: sift.roi, back_edge: true}
  - find.objects -> locate.objects
  - kinect.depth -> locate.depth
