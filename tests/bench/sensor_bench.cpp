// The cost of realistic sensing: the ur5_kinect cell's simulated Kinect v2 (graphs/cells/ur5_table.yaml,
// camera=sim) rendering frames through run_graph with `realism: ideal` (the pinhole render with
// constant noise) and with `realism: realistic` (the Kinect v2 model, docs/simulator.md), in the
// same run, alternating in random order. Per frame: render, ground truth (masks and visibility,
// as the cell computes them), the sensor model. The table gives ms per frame, the spread, and the
// realistic / ideal ratio of paired repetitions. Then a moving camera (plugins/sim/tests/scenes/
// moving_camera.xml: a 640x480 mono camera flying over a checkerboard at 1 m/s, 0.5 m up, 60 of
// its 80 frames in motion: ~12 px of image motion in a 10 ms exposure), where the realistic model
// blurs each frame: with the samples warped from the frame's render (`blur: warp`, the default)
// and rendered one by one (`blur: render`), each against the ideal camera without noise (the
// render alone). Nothing is asserted.
//   sensor_bench [--quick] [--frames N (default 30)] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_run.hpp"
#include "bench_stats.hpp"
#include "graspflow/runtime.hpp"

namespace gf = graspflow;

namespace {

bool g_quick = false;
std::int64_t g_frames = 30;
std::int64_t frames() { return g_quick ? 3 : g_frames; }
std::string g_current;
std::map<std::string, std::vector<double>> g_seconds;

gf::PluginRegistry& registry() {
  static const std::unique_ptr<gf::PluginRegistry> reg = graspflow::bench::plugin_registry({GRASPFLOW_PLUGIN_DIR});
  return *reg;
}

// One timed run of `graph` at 1 thread: its seconds recorded for the table; false (the state
// skipped with the error) when it fails.
template <class Graph>
bool time_run(benchmark::State& state, const Graph& graph) {
  gf::RunOptions ro;
  ro.threads = 1;
  ro.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = gf::run_graph(graph, ro);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok) {
    state.SkipWithError(r.error.c_str());
    return false;
  }
  state.SetIterationTime(s);
  g_seconds[g_current].push_back(s);
  return true;
}

void run_camera(benchmark::State& state, const std::string& realism) {
  for (auto _ : state) {
    gf::LoadOptions lo;
    lo.overrides = {"realism=" + realism, "kinect.count=" + std::to_string(frames()), "kinect.seed=3"};
    const auto graph = graspflow::bench::checked(
        gf::load_graph_text("graph: sensor_bench\ninclude: [cells/ur5_table.yaml]\n", "sensor_bench.yaml", registry(), lo,
                            std::string(GRASPFLOW_SOURCE_DIR) + "/graphs"),
        "the ur5_kinect camera graph");
    if (!time_run(state, *graph)) return;
  }
}

// The moving rig's camera: 80 frames at 100 fps from t = 0 (it flies from 0.2 s to 0.8 s).
std::int64_t moving_frames() { return g_quick ? 3 : 80; }

void run_moving(benchmark::State& state, const std::string& realism, const std::string& blur) {
  const std::string yaml = "graph: sensor_bench_moving\nresources:\n  world: {type: sim_world, params: {scene: '" +
                           std::string(GRASPFLOW_SOURCE_DIR) +
                           "/plugins/sim/tests/scenes/moving_camera.xml'}}\nnodes:\n  camera: {type: sim_mono_camera, params: "
                           "{body: rig, fovy: 45, offset: [0, 0, 0, 180, 0, 0], fps: 100, count: " +
                           std::to_string(moving_frames()) + ", seed: 3, realism: " + realism + ", blur: " + blur +
                           ", noise: 0, encoding: bgr8}}\n";
  for (auto _ : state) {
    const auto graph = graspflow::bench::checked(gf::load_graph_text(yaml, "sensor_bench_moving.yaml", registry()), "the moving camera graph");
    if (!time_run(state, *graph)) return;
  }
}

void BM_Kinect_Ideal(benchmark::State& s) { run_camera(s, "ideal"); }
void BM_Kinect_Realistic(benchmark::State& s) { run_camera(s, "realistic"); }
void BM_Moving_Ideal(benchmark::State& s) { run_moving(s, "ideal", "warp"); }
void BM_Moving_RealisticWarp(benchmark::State& s) { run_moving(s, "realistic", "warp"); }
void BM_Moving_RealisticRender(benchmark::State& s) { run_moving(s, "realistic", "render"); }

void print_table() {
  using graspflow::bench::cv_percent;
  using graspflow::bench::median;
  const double n = double(frames());
  std::printf("\nur5_kinect simulated Kinect v2, 640x480, %lld frames per run, 1 thread (render + ground truth + sensor model)\n",
              static_cast<long long>(frames()));
  std::printf("%-24s %10s %7s\n", "run (same process)", "ms/frame", "cv");
  for (const char* name : {"BM_Kinect_Ideal", "BM_Kinect_Realistic"})
    if (!g_seconds[name].empty())
      std::printf("%-24s %10.1f %6.1f%%\n", name + 3, 1e3 * median(g_seconds[name]) / n, cv_percent(g_seconds[name]));
  if (!g_seconds["BM_Kinect_Ideal"].empty() && !g_seconds["BM_Kinect_Realistic"].empty()) {
    double cv = 0;
    const double r = graspflow::bench::paired_ratio(g_seconds["BM_Kinect_Realistic"], g_seconds["BM_Kinect_Ideal"], cv);
    std::printf("%-24s %9.2fx %6.1f%%  (paired repetitions; the budget is 1.5x)\n", "realistic / ideal", r, cv);
  }
  if (g_seconds["BM_Moving_Ideal"].empty()) return;
  const double m = double(moving_frames());
  std::printf("\nmoving 640x480 mono camera, %.0f frames per run (%s), 1 thread\n", m,
              g_quick ? "--quick: the rig still at rest, nothing blurred" : "60 of 80 blurred");
  std::printf("%-28s %10s %7s\n", "run (same process)", "ms/frame", "cv");
  for (const char* name : {"BM_Moving_Ideal", "BM_Moving_RealisticWarp", "BM_Moving_RealisticRender"})
    if (!g_seconds[name].empty())
      std::printf("%-28s %10.1f %6.1f%%\n", name + 3, 1e3 * median(g_seconds[name]) / m, cv_percent(g_seconds[name]));
  for (const char* name : {"BM_Moving_RealisticWarp", "BM_Moving_RealisticRender"})
    if (!g_seconds[name].empty()) {
      double cv = 0;
      const double r = graspflow::bench::paired_ratio(g_seconds[name], g_seconds["BM_Moving_Ideal"], cv);
      std::printf("%-28s %9.2fx %6.1f%%  (paired repetitions; the budget is 1.5x)\n",
                  (std::string(name + 3) + " / ideal").c_str(), r, cv);
    }
}

}  // namespace

int main(int argc, char** argv) {
  auto args = graspflow::bench::program_args(
      argc, argv,
      {{"--quick", graspflow::bench::switch_flag(g_quick)},
       {"--frames", {[](const char* v) { g_frames = std::max<std::int64_t>(1, std::atoll(v)); }}}});
  const int reps = g_quick ? 1 : 7;
  const graspflow::bench::BenchmarkList all = {{"BM_Kinect_Ideal", BM_Kinect_Ideal},
                                               {"BM_Kinect_Realistic", BM_Kinect_Realistic},
                                               {"BM_Moving_Ideal", BM_Moving_Ideal},
                                               {"BM_Moving_RealisticWarp", BM_Moving_RealisticWarp},
                                               {"BM_Moving_RealisticRender", BM_Moving_RealisticRender}};
  return graspflow::bench::run_manual_time(all, reps, g_current, args, print_table);
}
