#!/bin/sh
# Trains the SIFT databases of the stereo_rt100 cell ([Stereo-RT100] §4.3: "six of training images
# are stored in the database for each object"): graphs/models/rt100_cube.yml.gz and
# rt100_cylinder.yml.gz, from views rendered in the cell's scene, so that the models are
# reproducible from the scene alone.
#
#   tools/train_stereo_rt100.sh [BUILD_DIR] [OUTPUT_DIR]   (defaults: build, graphs/models)
#
# Each object is seen from the Triclops' own mount (no offset) at 640x480, turned at random
# (+-180 deg, seeds 1..6) under +-20% light; masks from the simulator's segmentation, shrunk by
# 2 px so that no keypoint describes the table behind the silhouette. SIFT parameters must match
# the sift_database_match node in graphs/stereo_rt100.yaml (contrast 0.01, 5 layers, edge 20).
# Same scene, same seeds: the same models.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
out=${2:-$here/graphs/models}
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
views=$(mktemp -d "${TMPDIR:-/tmp}/rt100_views.XXXXXX")
trap 'rm -rf "$views"' EXIT

for object in cube cylinder; do
  mkdir -p "$views/$object"
  "$build/bin/graspflow_render_views" --scene "$here/plugins/sim/scenes/stereo_rt100.xml" --camera triclops \
    --object "$object" --count 6 --seed 1 --yaw-jitter 180 --light-jitter 0.2 --rgb-noise 2 --erode 2 \
    --plugin-path "$build/lib/graspflow/plugins" --out "$views/$object"
  (cd "$views/$object" && "$build/bin/graspflow" train-views -q ???.png --mask ???_mask.png --depth ???_depth.png \
    --name "$object" --object-size "$(cat object_size.txt)" --contrast-threshold 0.01 --octave-layers 5 \
    --edge-threshold 20 -o "$out/rt100_$object.yml.gz")
done
