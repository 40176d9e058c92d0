#!/usr/bin/env bash
# graspflow setup: installs the Debian packages it needs (when missing), builds, and runs.
#
#   ./setup.sh run        build (Release) and run the main job: the UR5 + Kinect cell in simulation
#                         (graphs/ur5_kinect_sift.yaml), printing what it found, the error against
#                         ground truth and whether the cube was lifted; writes BUILD_DIR/ur5_kinect_sift.png
#                         and the located cube per frame to BUILD_DIR/ur5_kinect_sift.jsonl
#   ./setup.sh test       build (Release) and run every test
#   ./setup.sh demo       build and run graphs/demo.yaml (synthetic frames, no simulator)
#   ./setup.sh sanitize   ASan+UBSan build running every test; TSan build running the scheduler tests
#   ./setup.sh deps       only install the packages
#
# Environment: BUILD_DIR (default build), JOBS (default: all cores).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

PACKAGES=(
  build-essential cmake ninja-build pkg-config git python3
  libopencv-dev libopencv-contrib-dev libeigen3-dev libyaml-cpp-dev libboost-dev libboost-filesystem-dev
  nlohmann-json3-dev libspdlog-dev libcli11-dev libgtest-dev libbenchmark-dev
  libpcl-dev libmujoco-dev libosmesa6-dev liborocos-kdl-dev
  graphviz clang libclang-rt-14-dev
  # OpenCV's real chessboard photographs (examples/data/left*.jpg): the calibration tests' real data
  opencv-doc
  # graph_bench's second baseline, the pipeline as ROS 1 nodelets (71 small packages, ~5 MB)
  libroscpp-dev libnodeletlib-dev python3-rosmaster
  # the ros plugin (ROS 1 topics, tf2, rosbag, graphs across processes) and its test peers
  # (rostopic, rosbag, roslaunch's roscore)
  librosbag-dev libcv-bridge-dev libimage-transport-dev libtf2-ros-dev libsensor-msgs-dev libgeometry-msgs-dev
  libstd-srvs-dev python3-gencpp python3-genmsg ros-message-generation ros-std-msgs
  python3-rostopic python3-rosbag python3-roslaunch python3-sensor-msgs python3-geometry-msgs python3-tf2-msgs
  # the fake wam_node of the WAM backend's tests (rospy, with message classes made by genpy)
  python3-rospy python3-genpy
  # the web pages (docs/web.md): HTTP server, and headless Chromium for their tests
  libcpp-httplib-dev chromium
  # the OnRobot RG6 over Modbus TCP (arms plugin)
  libmodbus-dev
  # the bin-picking detector's training recipe (tools/yolo; CI runs its smoke version)
  python3-torch
)
JOBS=${JOBS:-$(nproc)}
BUILD_DIR=${BUILD_DIR:-build}

install_deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# build DIR [cmake args...] [-- ninja targets...]
build() {
  local dir=$1
  shift
  local cmake_args=() targets=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do cmake_args+=("$1"); shift; done
  [ $# -gt 0 ] && shift && targets=("$@")
  cmake -S . -B "$dir" -G Ninja "${cmake_args[@]}" >/dev/null
  ninja -C "$dir" -j "$JOBS" "${targets[@]}"
}

case "${1:-run}" in
  deps)
    install_deps
    ;;
  run)
    install_deps
    build "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
    shift || true
    "$BUILD_DIR/bin/graspflow" run graphs/ur5_kinect_sift.yaml --stats \
      --set "draw.path=$BUILD_DIR/ur5_kinect_sift.png" --set "results=$BUILD_DIR/ur5_kinect_sift.jsonl" "$@"
    echo "annotated image: $BUILD_DIR/ur5_kinect_sift.png"
    ;;
  demo)
    install_deps
    build "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
    shift || true
    exec "$BUILD_DIR/bin/graspflow" run graphs/demo.yaml --stats "$@"
    ;;
  test)
    install_deps
    build "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
    # A case that fails is run once more and reported as failing only if it fails again: the
    # loopback protocol tests (plugins/arms) time out now and then on a loaded 2-core machine.
    ctest --test-dir "$BUILD_DIR" -j "$JOBS" --output-on-failure --repeat until-pass:2
    ;;
  sanitize)
    install_deps
    # -O0 with line tables only (-g1): ASan's reports keep file:line, the objects half the size.
    build build-asan -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O0 -g1" -DGRASPFLOW_SANITIZE=address,undefined \
      -DGRASPFLOW_BUILD_BENCHMARKS=OFF
    # intercept_tls_get_addr=0: up to GCC 13, the sanitizer runtime's __tls_get_addr interceptor
    # takes a dynamic TLS block (our plugins are dlopen'ed) that happens to start 16 bytes into a
    # page for a pre-2.25 glibc header and reads the two words before it as a block address and
    # size; LeakSanitizer's exit-time tracer then dies on it ("Tracer caught signal 11", after a
    # passing test). Which case meets such a block depends only on the memory layout, so the
    # crash moved from case to case as the code changed. With the interceptor off, dynamic TLS is
    # not scanned as a root; no leak report comes from that here.
    # OpenCV's worker threads stay off in graph runs (GRASPFLOW_OPENCV_THREADS=1; OpenCV 4.6's TBB
    # backend ignores OPENCV_FOR_THREADS_NUM): the results then do not depend on thread timing.
    #
    # Not under ASan (CI's time: the longest runs under ASan; they all run in the Release stage):
    # the end-to-end runs whose code the unit tests already run under ASan — whole simulated cells
    # and calibration captures (HandEyeCaptureSim, RigCaptureSim, ScriptedPickGraph,
    # StereoRt100Graph; HandoverGraph skips itself), graphs across ROS processes (Processes,
    # Ur5Split: the bridges' own tests, RosTest, ImageWire, PacketCodec, stay), the pages in Chromium (the
    # servers' tests stay), the PyTorch training smoke run, and the SDK's out-of-tree build.
    export GRASPFLOW_OPENCV_THREADS=1 LSAN_OPTIONS=suppressions=$PWD/tools/sanitizers/lsan.supp \
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    end_to_end='HandEyeCaptureSim|RigCaptureSim|ScriptedPickGraph|StereoRt100Graph|HandoverGraph|Processes|Ur5Split'
    # --repeat until-pass:2 as in the Release stage, for the loopback protocol tests' timeouts.
    ctest --test-dir build-asan -j "$JOBS" --output-on-failure -LE 'sdk|web_page' --repeat until-pass:2 \
      -E "^(yolo_training_smoke|($end_to_end)\..*)\$"
    unset GRASPFLOW_OPENCV_THREADS LSAN_OPTIONS ASAN_OPTIONS UBSAN_OPTIONS
    # TSan is for the scheduler's threads: build only what its tests need.
    build build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPFLOW_SANITIZE=thread -DGRASPFLOW_BUILD_BENCHMARKS=OFF \
      -- scheduler_test
    TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
      ctest --test-dir build-tsan -j "$JOBS" --output-on-failure -L scheduler
    ;;
  *)
    echo "usage: $0 run|test|sanitize|demo|deps" >&2
    exit 2
    ;;
esac
