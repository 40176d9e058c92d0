#!/bin/sh
# Trains the SIFT view model of the handover cell's printed box ([ToF-handover] §II.B: "objects are
# spun in front of the system's cameras ... approximately 40 images were captured for each
# object"): graphs/models/handover_box.yml.gz, from views rendered in the cell's scene, so that the
# model is reproducible from the scene alone.
#
#   tools/train_handover_box.sh [BUILD_DIR] [OUTPUT_DIR]   (defaults: build, graphs/models)
#
# 40 views from the lab camera's own mount at its working distance, the box turned at random about
# its vertical axis (+-180 deg, seeds 1..40) under +-20% light; masks from the simulator's
# segmentation shrunk by 2 px (no keypoint describes the hand or the wall behind the silhouette);
# depth and the box centre's pixel and depth from the ground truth, so each feature carries its
# depth relative to the centre ([ToF-handover] §II.D). Same scene, same seeds: the same model.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
out=${2:-$here/graphs/models}
case $out in /*) ;; *) out=$(pwd)/$out ;; esac
views=$(mktemp -d "${TMPDIR:-/tmp}/handover_views.XXXXXX")
trap 'rm -rf "$views"' EXIT

"$build/bin/graspflow_render_views" --scene "$here/plugins/sim/scenes/handover.xml" --camera lab_camera \
  --object box --count 40 --seed 1 --yaw-jitter 180 --light-jitter 0.2 --rgb-noise 2 --erode 2 \
  --plugin-path "$build/lib/graspflow/plugins" --out "$views"
(cd "$views" && "$build/bin/graspflow" train-views -q ???.png --mask ???_mask.png --depth ???_depth.png \
  --centre ???_centre.txt --name box --object-size "$(cat object_size.txt)" -o "$out/handover_box.yml.gz")
