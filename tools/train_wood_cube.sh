#!/bin/sh
# Trains the SIFT view model of the ur5_kinect cell's wood cube (graphs/models/wood_cube.yml.gz)
# from views rendered by the simulated Kinect, so the model is reproducible from the scene alone.
#
#   tools/train_wood_cube.sh [BUILD_DIR] [OUTPUT]     (defaults: build, graphs/models/wood_cube.yml.gz)
#
# The views: the sensor moved -0.2 m along its optical x axis (x = world -y), i.e. straight above
# the cube at (0.4, 0.2), so that the mask centroid the model's features point to is the centre of
# the top face; at the working distance the graphs see it from (0.78 m, the cube ~38 px wide);
# 12 views with the cube turned at random (seeds 1..12, +-180 deg) and the light varied by +-20%.
# The masks are shrunk by 3 px: keypoints on the silhouette describe a box corner against the
# table, which the blue and pink cubes share (they were the false finds); the grain inside is
# the wood cube's own. Same scene, same seeds: the same model.
# SIFT parameters must match graphs/ur5_kinect/sift_locate.yaml (contrast 0.01, 5 layers, edge 20).
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
out=${2:-$here/graphs/models/wood_cube.yml.gz}
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
views=$(mktemp -d "${TMPDIR:-/tmp}/wood_cube_views.XXXXXX")
trap 'rm -rf "$views"' EXIT

"$build/bin/graspflow_render_views" --scene "$here/plugins/sim/scenes/ur5_kinect.xml" --camera kinect \
  --object wood_cube --offset=-0.2,0,0,0,0,0 --count 12 --seed 1 --yaw-jitter 180 --light-jitter 0.2 \
  --rgb-noise 2 --erode 3 --plugin-path "$build/lib/graspflow/plugins" --out "$views"
cd "$views"
"$build/bin/graspflow" train-views -q ???.png --mask ???_mask.png --depth ???_depth.png \
  --name wood_cube --object-size "$(cat object_size.txt)" --contrast-threshold 0.01 --octave-layers 5 --edge-threshold 20 \
  -o "$out"
