#!/usr/bin/env bash
# The shipped binpick detector end to end: render the sets, train, export, check the ONNX file with
# OpenCV, evaluate on the held-out set. About 50 min on 2 CPU cores (tools/yolo/README.md).
#
#   tools/yolo/reproduce.sh [DATA_DIR]          (MINUTES=35 ITERS= TRAIN_N=1200 TEST_N=150 JOBS=2)
#
# ITERS=N trains exactly N iterations (the shipped run's count is in README.md) instead of filling
# MINUTES of wall clock; with it the run is the same step for step whatever the machine's speed.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
DATA=${1:-/tmp/binpick_yolo_data}
WORK=${WORK:-/tmp/binpick_yolo_work}
MODELS=$ROOT/plugins/yolo/models
mkdir -p "$MODELS" "$WORK"
SECONDS=0
"$HERE/make_dataset.sh" "$DATA"
echo "dataset: ${SECONDS} s"; SECONDS=0
nice -n 5 /usr/bin/python3 "$HERE/train.py" --data "$DATA" --work "$WORK" --minutes "${MINUTES:-45}" ${ITERS:+--iters "$ITERS"} \
  --export "$MODELS/binpick_yolo.onnx" --names "$MODELS/binpick.names" --detections "$WORK/detections"
echo "training + export + PyTorch evaluation: ${SECONDS} s"; SECONDS=0
g++ -O2 -std=c++17 "$HERE/check_onnx.cpp" -o "$WORK/check_onnx" $(pkg-config --cflags --libs opencv4)
# train.py writes its reference output for the first held-out frame
"$WORK/check_onnx" "$MODELS/binpick_yolo.onnx" "$(head -1 "$DATA/test/letterbox320.txt" | cut -d' ' -f1)" "$WORK/reference_output.f32"
WORK=$WORK "$HERE/evaluate.sh" "$DATA" "$MODELS/binpick_yolo.onnx" "$MODELS/binpick.names" "$WORK/eval"
echo "check + evaluation: ${SECONDS} s"
