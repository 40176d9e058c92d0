#!/usr/bin/env bash
# Renders the binpick detector's training and held-out test sets with the project's simulator and
# letterboxes them for tools/yolo/train.py.
#
#   tools/yolo/make_dataset.sh OUT_DIR            (run from anywhere; paths are the repo's)
#   TRAIN_N=1200 STATION_N=100 TEST_N=150 TEST_STATION_N=20 JOBS=2 REALISM=ideal tools/yolo/make_dataset.sh OUT_DIR
#   REALISM=realistic tools/yolo/make_dataset.sh OUT_DIR   (the wrist camera as the cell has it by default)
#   TRAIN_N=0 STATION_N=0 REALISM=realistic tools/yolo/make_dataset.sh OUT_DIR   (only the held-out sets)
#   SKIP_RENDER=1 INPUT=320 tools/yolo/make_dataset.sh OUT_DIR   (only letterbox the rendered set again, at 320 x 320)
#
# OUT_DIR/train/sK      shard K of the bin frames, seeds 1 .. TRAIN_N (frame i of the set: seed 1 + i)
# OUT_DIR/train/st_P    STATION_N station frames with part P alone on the station, seeds 2000001 .. (screw),
#                       3000001 .. (lighter), 4000001 .. (marker)
# OUT_DIR/test          TEST_N held-out bin frames, seeds 1000001 .. (never overlapping the training seeds;
#                       TEST_SEED=1100001: a second held-out set, for checking settings chosen on the first)
# OUT_DIR/test_station  TEST_STATION_N held-out station frames per part, seeds 5000001 .., 6000001 .., 7000001 ..
#                       (frame stems numbered on across the parts)
# each with the tool's NNNNNN.png/.txt/.obb.txt/.json + classes.txt, and letterbox384x288.u8/.txt, the
# pixels at the network's input (INPUT, default 384x288: the shipped model's; INPUT=320 writes
# letterbox320.*, the first models' 320 x 320) made by letterbox.cpp (the same calls the detector runs). Shards exist
# only so that JOBS renderers run side by side; the set is the same for any JOBS as long as
# TRAIN_N / JOBS splits the same seeds (seed ranges are printed).
set -euo pipefail
OUT=${1:?usage: make_dataset.sh OUT_DIR}
TRAIN_N=${TRAIN_N:-1200}
STATION_N=${STATION_N:-100}
TEST_N=${TEST_N:-150}
TEST_STATION_N=${TEST_STATION_N:-20}
JOBS=${JOBS:-2}
INPUT=${INPUT:-384x288}
[[ $INPUT =~ ^[0-9]+(x[0-9]+)?$ ]] || { echo "INPUT must be WxH or S, not '$INPUT'" >&2; exit 2; }
CACHE=letterbox$INPUT   # train.py's name for it: letterbox320 (S x S), letterbox384x288
if [[ $INPUT =~ ^([0-9]+)x([0-9]+)$ && ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" ]]; then CACHE=letterbox${BASH_REMATCH[1]}; fi
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
SIM=${SIM:-$ROOT/build/bin/graspflow_sim_dataset}
mkdir -p "$OUT/bin"
OUT=$(cd "$OUT" && pwd)

# The cell's wrist camera at graphs/binpick_ur10e.yaml's shot poses (station_pick's bin_shot_tcp and
# station_shot_tcp, the TCP 0.225 m from the flange as in graphs/binpick_ur10e/arm_sim.yaml): the
# camera over the bin's and over the station's centre. Randomisation, why each:
#   --pose-jitter 0.06  parts anywhere over the bin floor (+-6 cm around the scene's draw; more
#                       pushes them into the walls, where the physics is unstable); on the station
#                       0.04 around its centre (the part stays on the 16 cm plate)
#   --yaw-jitter 180    every orientation: the parts lie at random in a real bin
#   --light-jitter 0.3, --texture-jitter 0.2   [UR10e-binpick] §3.5's rule 2 (variable lighting) and
#                       robustness to the real parts' colours
#   --noise 2           a little sensor noise (grey levels), so the net does not key on clean edges
#   --settle 0.5        0.5 s of physics before the picture: parts come to rest, touching or stacked
# The bin frames leave the parts free to overlap (no world.keep_apart): a bin being emptied has
# parts lying on each other. A frame whose physics blew up is drawn again by the tool.
COMMON=(--scene "$ROOT/plugins/sim/scenes/binpick_ur10e.xml" --node sim_mono_camera --camera eye_in_hand
        --encoding bgr8 --yaw-jitter 180 --light-jitter 0.3 --texture-jitter 0.2 --noise 2 --settle 0.5
        --arm ur10e --tcp-offset 0.225)
# REALISM=realistic: the camera as graphs/binpick_ur10e/cell.yaml has it by default (the lens of
# [UR10e-binpick] §3.2, noise by brightness, exposure drift; docs/simulator.md) and its frames
# undistorted with the cell's calibration, the calibrated K kept, as the cell's `camera` node does
# (bilinear here, Lanczos in the cell: at the detector's 320 px input the two give the same
# scores, tools/yolo/README.md); the realistic model replaces --noise.
# ideal (the default: the shipped model's training set): the pinhole render with --noise.
REALISM=${REALISM:-ideal}
case $REALISM in
  ideal) ;;
  realistic) COMMON+=(--set camera.realism=realistic --set "camera.distortion=[-0.015848, -2.8086, 0.00021425, 0.0038741, 45.146]"
                      --undistort "$ROOT/graphs/calibration/binpick_camera.yaml") ;;
  *) echo "REALISM must be ideal or realistic, not '$REALISM'" >&2; exit 2 ;;
esac
BIN=(--pose-jitter 0.06 --shot-tcp 0.525 -0.25 0.635 0)
STATION=(--pose-jitter 0.04 --shot-tcp 0.525 0.12 0.635 0)
PARTS=(screw_0 lighter marker)

render() {  # render DIR SEED COUNT ARGS...
  local dir=$1 seed=$2 n=$3; shift 3
  (( n > 0 )) || return 0   # a set of 0 frames (TRAIN_N=0 ...: only the held-out sets) is not made
  mkdir -p "$dir"
  "$SIM" "${COMMON[@]}" "$@" --seed "$seed" --count "$n" --out "$dir" > "$dir/render.log" 2>&1 || { tail -5 "$dir/render.log"; return 1; }
}
station() {  # station DIR SEED COUNT PART
  render "$1" "$2" "$3" "${STATION[@]}" --set "world.place=['$4 0.6 0.12']"
}
# Runs the queued commands JOBS at a time; fails when one of them failed.
queue=()
run_queue() {
  local running=0 failed=0
  for cmd in "${queue[@]}"; do
    if (( running >= JOBS )); then wait -n || failed=1; running=$((running - 1)); fi
    eval "$cmd" & running=$((running + 1))
  done
  while (( running > 0 )); do wait -n || failed=1; running=$((running - 1)); done
  queue=()
  return $failed
}

t0=$(date +%s.%N)
if [[ -z ${SKIP_RENDER:-} ]]; then   # SKIP_RENDER=1: only redo the letterboxing
echo "rendering $TRAIN_N bin + 3 x $STATION_N station training frames, $TEST_N bin + 3 x $TEST_STATION_N station test frames"
per=$(( (TRAIN_N + JOBS - 1) / JOBS ))
for ((k = 0; k < JOBS; ++k)); do
  first=$(( k * per ))
  n=$(( TRAIN_N - first < per ? TRAIN_N - first : per ))
  (( n > 0 )) || continue
  echo "  train/s$k: seeds $(( 1 + first ))..$(( first + n ))"
  queue+=("render '$OUT/train/s$k' $(( 1 + first )) $n \"\${BIN[@]}\"")
done
for k in 0 1 2; do
  queue+=("station '$OUT/train/st_${PARTS[k]}' $(( (k + 2) * 1000000 + 1 )) $STATION_N ${PARTS[k]}")
  queue+=("station '$OUT/test_station/p$k' $(( (k + 5) * 1000000 + 1 )) $TEST_STATION_N ${PARTS[k]}")
done
queue+=("render '$OUT/test' ${TEST_SEED:-1000001} $TEST_N \"\${BIN[@]}\"")
run_queue
# One flat held-out station folder (graspflow yolo-detect and eval-detections read one folder).
i=0
for k in 0 1 2; do
  [[ -d "$OUT/test_station/p$k" ]] || continue
  for f in "$OUT/test_station/p$k"/[0-9]*.png; do
    stem=$(printf %06d $i); i=$((i + 1))
    for ext in png txt obb.txt json; do mv "${f%.png}.$ext" "$OUT/test_station/$stem.$ext"; done
  done
  mv "$OUT/test_station/p$k/classes.txt" "$OUT/test_station/classes.txt"; mv "$OUT/test_station/p$k/render.log" "$OUT/test_station/render_p$k.log"
  rmdir "$OUT/test_station/p$k"
done
fi
t1=$(date +%s.%N)

# One-line build of the letterbox helper against the system OpenCV (as check_onnx.cpp).
g++ -O2 -std=c++17 "$HERE/letterbox.cpp" -o "$OUT/bin/letterbox" $(pkg-config --cflags --libs opencv4)
for d in "$OUT"/train/* "$OUT/test" "$OUT/test_station"; do
  [[ -d $d ]] || continue
  "$OUT/bin/letterbox" "$INPUT" "$d/$CACHE.u8" "$d"/[0-9]*.png > "$d/$CACHE.txt"
done
t2=$(date +%s.%N)
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "timing: rendering %.1f s, letterbox %.1f s\n", b - a, c - b }'
grep -h "drawn again" "$OUT"/train/*/render.log "$OUT"/test/render.log "$OUT"/test_station/render_p*.log 2>/dev/null | sed "s/^/  /" || true
for d in "$OUT"/train/* "$OUT/test_station"; do
  [[ -d $d ]] || continue
  cmp -s "$OUT/test/classes.txt" "$d/classes.txt" || { echo "classes differ between $OUT/test and $d"; exit 1; }
done
echo "classes: $(paste -sd' ' "$OUT/test/classes.txt")"
