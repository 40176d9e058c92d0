#!/bin/sh
# Redraws the ideal / realistic pictures of docs/simulator.md ("Realistic sensing"): one frame of
# each cell's simulated sensors under both models (plugins/sim/tools/realism_figure.cpp).
#
#   tools/realism_figures.sh [BUILD_DIR]     (default build dir: build)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
cd "$here"
ninja -C "$build" graspflow_sim_realism_figure >/dev/null
f="$build/bin/graspflow_sim_realism_figure"
"$f" --graphs graphs --include cells/ur5_table.yaml --show kinect.image --show kinect.depth --set kinect.seed=1 \
  --crop 130,160,380,160 --out docs/images/kinect_realism.png
"$f" --graphs graphs --include binpick_ur10e/cell.yaml --show wrist.image --out docs/images/wrist_realism.png
"$f" --graphs graphs --include stereo_rt100/cell.yaml --show triclops.left --show triclops.right --out docs/images/stereo_realism.png
"$f" --graphs graphs --include handover/cell.yaml --show tof.amplitude --show lab.image --frame 3 \
  --out docs/images/handover_realism.png
