# The structure-from-stereo chain of [Stereo-RT100] §4 on the Triclops pair (plugins/stereo):
# disparity (SGBM here; the Triclops computes its own), the mean over M = 3 frames, the ground line
# on the v-disparity map, an opening with the 5x3 ellipse, 8-neighbour region growing (threshold 2)
# and each region named by SIFT against the six-image databases (tools/train_stereo_rt100.sh).
description: stereo_rt100 cell - segmentation and recognition from the stereo pair
nodes:
  match:   {type: stereo_disparity, params: {baseline: 0.10, num_disparities: 80, block_size: 5,
                                             uniqueness_ratio: 25, speckle_window_size: 100, speckle_range: 2}}
  average: {type: disparity_average, params: {frames: 3}}
  ground:  {type: ground_removal, params: {method: v_disparity, threshold: 1.5}}
  open:    {type: morph_open, params: {width: 5, height: 3}}
  regions: {type: region_growing, params: {threshold: 2.0, min_area: 150}}
  find:    {type: sift_database_match, params: {models: [../models/rt100_cube.yml.gz, ../models/rt100_cylinder.yml.gz],
                                                min_inliers: 4}}
edges:
  - triclops.left -> match.left
  - triclops.right -> match.right
  - match.disparity -> average.disparity
  - average.disparity -> ground.disparity
  - ground.disparity -> open.disparity
  - open.disparity -> regions.disparity
  - triclops.left -> find.image
  - regions.regions -> find.regions
