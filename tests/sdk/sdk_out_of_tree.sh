#!/usr/bin/env bash
# The SDK as its users get it: install this build tree to a fresh prefix, build the out-of-tree
# example plugin (examples/hello_plugin) against that prefix alone, run its unit test, then run
# its graph with the installed CLI and check the metrics in the run report.
#
# Usage (registered by tests/sdk/CMakeLists.txt):
#   sdk_out_of_tree.sh BUILD_DIR SOURCE_DIR WORK_DIR CMAKE CTEST GENERATOR MAKE_PROGRAM CXX LIBDIR [SANITIZE]
set -u

if [ $# -lt 9 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR WORK_DIR CMAKE CTEST GENERATOR MAKE_PROGRAM CXX LIBDIR [SANITIZE]" >&2
  exit 2
fi
build_dir=$1 source_dir=$2 work=$3 cmake=$4 ctest=$5 generator=$6 make_program=$7 cxx=$8 libdir=$9
sanitize=${10:-}

prefix=$work/prefix
example_src=$source_dir/examples/hello_plugin
example_build=$work/hello-build
report=$work/report.json

step() { echo "sdk_out_of_tree: $*"; }
fail() {
  echo "sdk_out_of_tree: FAILED: $*" >&2
  echo "sdk_out_of_tree: work directory kept for inspection: $work" >&2
  exit 1
}
# Runs a command with its output in a log; shows the log's end when it fails.
logged() {
  local log=$1
  shift
  if ! "$@" >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    return 1
  fi
}

# cmake --install copies what the build produced; it does not build. This test therefore needs
# the whole tree built first (ctest runs after `ninja`).
[ -x "$build_dir/bin/graspflow" ] && [ -f "$build_dir/$libdir/libgraspflow_core.so" ] ||
  fail "no graspflow build in $build_dir: build the whole tree (e.g. ninja -C $build_dir) before ctest"

rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"
# Only what the test sets may reach the installed CLI and the example's configure step.
unset GRASPFLOW_PLUGIN_PATH CMAKE_PREFIX_PATH graspflow_DIR

step "installing $build_dir to $prefix"
logged "$work/install.log" "$cmake" --install "$build_dir" --prefix "$prefix" ||
  fail "cmake --install failed (is the build complete? see $work/install.log)"

step "checking the installed layout"
for f in include/graspflow/node.hpp include/graspflow/plugin.hpp include/graspflow/testing.hpp \
  include/graspflow/types/image.hpp "$libdir/libgraspflow_core.so" bin/graspflow \
  "$libdir/cmake/graspflow/graspflowConfig.cmake" "$libdir/cmake/graspflow/graspflowConfigVersion.cmake" \
  "$libdir/cmake/graspflow/graspflowTargets.cmake" "$libdir/cmake/graspflow/GraspflowPlugin.cmake"; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
# Every in-tree plugin is installed where the installed core looks; test plugins are not.
for built in "$build_dir/$libdir/graspflow/plugins"/libgraspflow_*.so; do
  [ -e "$built" ] || continue
  [ -f "$prefix/$libdir/graspflow/plugins/${built##*/}" ] ||
    fail "plugin ${built##*/} was built but not installed into $libdir/graspflow/plugins"
done
if ls "$prefix/$libdir/graspflow/plugins"/libgraspflow_test_nodes.so >/dev/null 2>&1; then
  fail "test plugins must not be installed, but $libdir/graspflow/plugins holds libgraspflow_test_nodes.so"
fi
# The installed CLI must find the installed core through its RPATH, not through the build tree.
runpath=$(readelf -d "$prefix/bin/graspflow" | grep -E 'R(UN)?PATH' || true)
case $runpath in
  *'$ORIGIN/../'"$libdir"*) ;;
  *) fail "bin/graspflow has no RPATH \$ORIGIN/../$libdir (readelf: ${runpath:-none})" ;;
esac
core_seen=$(env -u LD_LIBRARY_PATH ldd "$prefix/bin/graspflow" | grep libgraspflow_core || true)
case $core_seen in
  *"$prefix/"*) ;;
  *) fail "bin/graspflow does not load the installed core: ${core_seen:-libgraspflow_core.so not found}" ;;
esac

flags=()
if [ -n "$sanitize" ]; then
  # An instrumented core needs instrumented code around it (the sanitizer runtime comes first).
  san="-fsanitize=$sanitize -fno-omit-frame-pointer"
  flags+=("-DCMAKE_CXX_FLAGS=$san" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=$sanitize"
    "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=$sanitize")
fi

step "configuring $example_src against $prefix"
logged "$work/configure.log" "$cmake" -S "$example_src" -B "$example_build" -G "$generator" \
  -DCMAKE_MAKE_PROGRAM="$make_program" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DHELLO_BUILD_TESTS=ON "${flags[@]}" ||
  fail "configuring the example against the installed SDK failed (see $work/configure.log)"
found=$(grep '^graspflow_DIR:' "$example_build/CMakeCache.txt" | cut -d= -f2-)
[ "$found" = "$prefix/$libdir/cmake/graspflow" ] ||
  fail "find_package(graspflow) found '$found', not the package installed in $prefix"

step "building the example plugin and its unit test"
logged "$work/build.log" "$cmake" --build "$example_build" ||
  fail "building the example against the installed SDK failed (see $work/build.log)"
[ -f "$example_build/libgraspflow_hello.so" ] || fail "the example build produced no libgraspflow_hello.so"

step "running the example's unit test"
logged "$work/ctest.log" "$ctest" --test-dir "$example_build" --output-on-failure --timeout 120 ||
  fail "the example's unit test failed (see $work/ctest.log)"
grep -q "tests passed" "$work/ctest.log" || fail "the example's ctest ran no tests (see $work/ctest.log)"

cli=(env -u LD_LIBRARY_PATH "$prefix/bin/graspflow" --plugin-path "$example_build")
step "listing the example's node types with the installed CLI"
logged "$work/plugins.log" "${cli[@]}" plugins || fail "graspflow plugins failed (see $work/plugins.log)"
for t in hello_ramp hello_scale_offset hello_record; do
  grep -q "^$t " "$work/plugins.log" || fail "graspflow plugins does not list node type $t"
done

step "running examples/hello_plugin/hello.yaml with the installed CLI"
logged "$work/run.log" "${cli[@]}" run "$example_src/hello.yaml" --quiet --report "$report" ||
  fail "graspflow run hello.yaml failed (see $work/run.log)"
[ -s "$report" ] || fail "graspflow run wrote no report to $report"

step "checking the run report"
# ramp 1.0, 1.5, 2.0, 2.5, 3.0 -> *2 + 1 -> 3, 4, 5, 6, 7 (hello.yaml).
command -v python3 >/dev/null || fail "python3 is needed to read the JSON run report"
python3 - "$report" <<'PY' || fail "the run report's values are not what hello.yaml computes ($report)"
import json, sys
report = json.load(open(sys.argv[1]))
expected = {"count": 5, "sum": 25.0, "mean": 5.0, "min": 3.0, "max": 7.0}
metric = report.get("metrics", {}).get("hello_value")
if metric is None:
    sys.exit("no metric 'hello_value' in the report; metrics: %s" % sorted(report.get("metrics", {})))
wrong = {k: (metric.get(k), v) for k, v in expected.items() if metric.get(k) is None or abs(metric[k] - v) > 1e-9}
if wrong:
    sys.exit("hello_value (got, expected): %s" % wrong)
if report.get("frames") != 5:
    sys.exit("frames: got %s, expected 5" % report.get("frames"))
print("sdk_out_of_tree: hello_value = %s" % metric)
PY

rm -rf "$prefix" "$example_build"  # the logs stay
step "OK: the installed SDK builds, tests and runs an out-of-tree plugin"
