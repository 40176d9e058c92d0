#!/bin/sh
# Calibrates the simulated cells the way docs/calibration.md calibrates a real one, and writes the
# results the cells' graphs read (graphs/calibration/*.yaml):
#   binpick_ur10e: the automatic hand-eye capture (30 poses over the board), then intrinsics from
#                  its pictures and the hand-eye solved with them -> binpick_camera.yaml,
#                  binpick_hand_eye.yaml
#   handover:      the board waved over the lab camera's image, 30 views -> handover_lab_camera.yaml;
#                  then in front of the rig, 30 pairs of the lab image and the ToF's virtual
#                  infrared image, both cameras' intrinsics kept -> lab_T_tof-origin, handover_tof_lab.yaml
#   ur5_kinect:    the board waved under the Kinect, 30 views -> ur5_kinect_camera.yaml
#   stereo_rt100:  the board waved in front of the Triclops, 30 pairs -> stereo_rt100_triclops.yaml
# About 3 minutes on 2 cores. Pictures go to a temporary folder (kept with -k).
#
#   tools/calibrate_sim_cells.sh [BUILD_DIR] [-k]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=build
if [ $# -gt 0 ] && [ -d "$1" ]; then build=$1; shift; fi
keep=0
[ "${1:-}" = "-k" ] && keep=1
cd "$here"
bin="$build/bin"
work=$(mktemp -d)
[ $keep = 1 ] || trap 'rm -rf "$work"' EXIT
out=graphs/calibration

"$bin/graspflow" run graphs/calibration/binpick_hand_eye_sim.yaml -q \
  --set capture.out="$work/binpick_hand_eye_truth_intrinsics.yaml" --set capture.pictures="$work/binpick"
"$bin/graspflow-calibrate" intrinsics "$work"/binpick/pose_*.png --board 8x5 --square 0.010 \
  --camera-name binpick_eye_in_hand --out "$out/binpick_camera.yaml" --ros "$out/binpick_camera_info.yaml"
"$bin/graspflow-calibrate" hand-eye "$work"/binpick/pose_*.png --poses "$work/binpick/poses.yaml" \
  --intrinsics "$out/binpick_camera.yaml" --setup eye-in-hand --board 8x5 --square 0.010 \
  --parent tool0 --child camera_optical --out "$out/binpick_hand_eye.yaml"

# handover ([ToF-handover] §II.A): the ToF pictures are the virtual camera's infrared images (the
# cloud reprojected to a camera at its origin, plugins/tof), whose intrinsics are exact by
# construction (f 260 px, the image centre, no distortion: tof_virtual_camera's parameters in the
# graph), so they are kept; the lab camera's are calibrated first from its own views over its whole
# image (its lens bends most at the corners, which the rig's pairs do not reach), as the paper does.
"$bin/graspflow" run graphs/calibration/handover_lab_intrinsics_sim.yaml -q --set capture.pictures="$work/handover_lab"
"$bin/graspflow-calibrate" intrinsics "$work"/handover_lab/lab_*.png --board 8x5 --square 0.040 \
  --camera-name handover_lab --out "$out/handover_lab_camera.yaml"
"$bin/graspflow" run graphs/calibration/handover_tof_lab_sim.yaml -q --set capture.pictures="$work/handover"
cat > "$work/handover_virtual_camera.yaml" <<'EOF_VIRTUAL'
%YAML:1.0
---
camera_name: tof_virtual
image_width: 176
image_height: 144
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 260., 0., 87.5, 0., 260., 71.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
EOF_VIRTUAL
"$bin/graspflow-calibrate" stereo --left "$work"/handover/lab_*.png --right "$work"/handover/tof_*.png \
  --left-intrinsics "$out/handover_lab_camera.yaml" --right-intrinsics "$work/handover_virtual_camera.yaml" --board 8x5 --square 0.040 --out "$out/handover_tof_lab.yaml"

"$bin/graspflow" run graphs/calibration/ur5_kinect_intrinsics_sim.yaml -q --set capture.pictures="$work/kinect"
"$bin/graspflow-calibrate" intrinsics "$work"/kinect/kinect_*.png --board 8x5 --square 0.025 \
  --camera-name kinect --out "$out/ur5_kinect_camera.yaml"

"$bin/graspflow" run graphs/calibration/stereo_rt100_stereo_sim.yaml -q --set capture.pictures="$work/triclops"
"$bin/graspflow-calibrate" stereo --left "$work"/triclops/left_*.png --right "$work"/triclops/right_*.png \
  --board 8x5 --square 0.025 --out "$out/stereo_rt100_triclops.yaml"
if [ $keep = 1 ]; then echo "pictures kept in $work"; fi
echo "wrote $out: binpick_camera.yaml, binpick_camera_info.yaml, binpick_hand_eye.yaml, handover_lab_camera.yaml," \
  "handover_tof_lab.yaml, ur5_kinect_camera.yaml, stereo_rt100_triclops.yaml"
