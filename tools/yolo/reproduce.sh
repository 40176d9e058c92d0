#!/usr/bin/env bash
# The shipped binpick detector end to end: render the sets, train, export, check the ONNX file with
# OpenCV, evaluate on the held-out set. About 70 min on 2 idle CPU cores (tools/yolo/README.md).
#
#   tools/yolo/reproduce.sh [DATA_DIR]   (ITERS=11500 STRIDE=4 INPUT=384x288 MINUTES=45 TRAIN_N=1200 TEST_N=150 JOBS=2)
#
# By default it trains the shipped model's schedule: 11,500 iterations at a 384 x 288 input (58 min
# of training on 2 idle cores), the same step for step whatever the machine's speed. ITERS= (empty)
# fills MINUTES of wall clock instead.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
DATA=${1:-/tmp/binpick_yolo_data}
WORK=${WORK:-/tmp/binpick_yolo_work}
MODELS=$ROOT/plugins/yolo/models
mkdir -p "$MODELS" "$WORK"
SECONDS=0
INPUT=${INPUT:-384x288}
export INPUT
"$HERE/make_dataset.sh" "$DATA"
echo "dataset: ${SECONDS} s"; SECONDS=0
ITERS=${ITERS-11500}
nice -n 5 /usr/bin/python3 "$HERE/train.py" --data "$DATA" --work "$WORK" --stride "${STRIDE:-4}" --input "$INPUT" --minutes "${MINUTES:-45}" ${ITERS:+--iters "$ITERS"} \
  --export "$MODELS/binpick_yolo.onnx" --names "$MODELS/binpick.names" --detections "$WORK/detections"
echo "training + export + PyTorch evaluation: ${SECONDS} s"; SECONDS=0
g++ -O2 -std=c++17 "$HERE/check_onnx.cpp" -o "$WORK/check_onnx" $(pkg-config --cflags --libs opencv4)
# train.py writes its reference output for the first held-out frame (letterbox.cpp's cache: letterbox320 for 320 x 320)
cache=letterbox$INPUT
[[ $INPUT =~ ^([0-9]+)x([0-9]+)$ && ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" ]] && cache=letterbox${BASH_REMATCH[1]}
"$WORK/check_onnx" --input "$INPUT" "$MODELS/binpick_yolo.onnx" "$(head -1 "$DATA/test/$cache.txt" | cut -d' ' -f1)" "$WORK/reference_output.f32"
WORK=$WORK "$HERE/evaluate.sh" "$DATA" "$MODELS/binpick_yolo.onnx" "$MODELS/binpick.names" "$WORK/eval"
echo "check + evaluation: ${SECONDS} s"
