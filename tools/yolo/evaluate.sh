#!/usr/bin/env bash
# Held-out evaluation of the shipped detector with the project's own metric.
#
#   tools/yolo/evaluate.sh DATA_DIR [MODEL.onnx] [NAMES] [OUT_DIR]
#
# With the C++ verb (`graspflow yolo-detect`, plugins/yolo) built: runs it on DATA_DIR/test and
# DATA_DIR/test_station with the ONNX model through OpenCV's DNN, the deployed path. Without it:
# the same network through PyTorch on DATA_DIR/test (train.py --eval on the checkpoint WORK/last.pt,
# WORK=${WORK:-/tmp/binpick_yolo_work}), which writes the same NAME.txt files. Either way `graspflow eval-detections` scores them (AP at IoU
# 0.5 and 0.7, precision / recall at score >= 0.25, per class).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
DATA=${1:?usage: evaluate.sh DATA_DIR [MODEL.onnx] [NAMES] [OUT_DIR]}
MODEL=${2:-$ROOT/plugins/yolo/models/binpick_yolo.onnx}
NAMES=${3:-$ROOT/plugins/yolo/models/binpick.names}
OUT=${4:-/tmp/binpick_yolo_eval}
WORK=${WORK:-/tmp/binpick_yolo_work}
GF=$ROOT/build/bin/graspflow
mkdir -p "$OUT"
# The held-out bin frames, then (C++ path only) the station frames where make_dataset.sh wrote them.
for SET in test test_station; do
  [[ -d "$DATA/$SET" ]] || continue
  t0=$(date +%s)
  if "$GF" yolo-detect --help > /dev/null 2>&1; then
    echo "== C++ path: graspflow yolo-detect (OpenCV DNN) on $DATA/$SET"
    DET=$OUT/cpp_$SET
    "$GF" yolo-detect --model "$MODEL" --names "$NAMES" --images "$DATA/$SET" --out "$DET" \
      --confidence "${CONFIDENCE:-0.001}" --nms "${NMS:-0.6}" --head yolov5
  elif [[ $SET == test ]]; then
    echo "== graspflow yolo-detect is not built: PyTorch path (train.py --eval, same network and post-processing)"
    DET=$OUT/python
    /usr/bin/python3 "$HERE/train.py" --eval --data "$DATA" --work "$WORK" --checkpoint "$WORK/last.pt" --detections "$DET"
  else
    continue
  fi
  t1=$(date +%s)
  "$GF" eval-detections --truth "$DATA/$SET" --detections "$DET" --names "$NAMES" --out "$OUT/table_$SET.md"
  echo "detection $((t1 - t0)) s; table: $OUT/table_$SET.md"
done
