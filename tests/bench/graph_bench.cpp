// Framework benchmarks, each against a baseline measured in the same run (DESIGN §9):
//   (a) dispatch overhead: chain_10.yaml vs chain_0.yaml  -> microseconds per node per frame
//   (b) 640x480 pipeline:  pipeline_640.yaml vs the same kernels in a plain loop -> time ratio
//   (c) two branches:      two_branches.yaml at 2 threads vs 1 thread -> speedup
// Times are medians over repetitions. The ratios are printed at the end; nothing is asserted.
//   graph_bench [--quick] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>

#include "graspflow/runtime.hpp"
#include "kernels.hpp"

namespace gf = graspflow;

namespace {

bool g_quick = false;
std::int64_t frames(std::int64_t full) { return g_quick ? std::max<std::int64_t>(full / 20, 5) : full; }

const gf::PluginRegistry& registry() {
  static const std::unique_ptr<gf::PluginRegistry> reg = [] {
    auto r = std::make_unique<gf::PluginRegistry>();
    std::vector<std::string> errors;
    r->load_directories({GRASPFLOW_PLUGIN_DIR, GRASPFLOW_TEST_PLUGIN_DIR}, errors);
    for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.c_str());
    return r;
  }();
  return *reg;
}

std::shared_ptr<const gf::GraphModel> graph(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const gf::GraphModel>> cache;
  auto& g = cache[name];
  if (!g) {
    auto loaded = gf::load_graph_file(std::string(GRASPFLOW_SOURCE_DIR) + "/tests/bench/" + name, registry());
    for (const auto& d : loaded.diagnostics)
      if (d.severity == gf::Diagnostic::Severity::Error) std::fprintf(stderr, "%s\n", d.str().c_str());
    g = loaded.model;
  }
  return g;
}

void run_graph(benchmark::State& state, const std::string& file, int threads, std::int64_t n) {
  auto g = graph(file);
  if (!g) return state.SkipWithError(("cannot load " + file).c_str());
  for (auto _ : state) {
    gf::RunOptions opt;
    opt.threads = threads;
    opt.frames = n;
    const auto r = gf::run_graph(*g, opt);
    if (!r.ok) return state.SkipWithError(r.error.c_str());
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_Chain0(benchmark::State& s) { run_graph(s, "chain_0.yaml", 1, frames(20000)); }
void BM_Chain10(benchmark::State& s) { run_graph(s, "chain_10.yaml", 1, frames(20000)); }
void BM_Chain10_2threads(benchmark::State& s) { run_graph(s, "chain_10.yaml", 2, frames(20000)); }
void BM_Pipeline640_PlainLoop(benchmark::State& state) {
  namespace ip = gf::imgproc;
  const std::int64_t n = frames(200);
  for (auto _ : state) {
    double blobs = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const cv::Mat img = ip::synthetic_frame(static_cast<int>(i), 640, 480, 5);
      const cv::Mat edges = ip::canny_edges(ip::to_grey(ip::gaussian_blur(img, 5, 0.0)), 50, 150);
      blobs += static_cast<double>(ip::blobs_from_contours(ip::external_contours(edges, 20)).size());
    }
    benchmark::DoNotOptimize(blobs);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
void BM_Pipeline640_Graph1(benchmark::State& s) { run_graph(s, "pipeline_640.yaml", 1, frames(200)); }
void BM_Pipeline640_Graph2(benchmark::State& s) { run_graph(s, "pipeline_640.yaml", 2, frames(200)); }
void BM_TwoBranches_1thread(benchmark::State& s) { run_graph(s, "two_branches.yaml", 1, frames(100)); }
void BM_TwoBranches_2threads(benchmark::State& s) { run_graph(s, "two_branches.yaml", 2, frames(100)); }

// Keeps the median real time of every benchmark for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Aggregate ? r.aggregate_name == "median" : reps_ == 1)
        median_s_[r.run_name.function_name] = r.GetAdjustedRealTime() / 1e3;  // unit: ms
  }
  void print_ratios() const {
    auto t = [&](const char* name) {
      auto it = median_s_.find(name);
      return it == median_s_.end() ? 0.0 : it->second;
    };
    std::printf("\n%-58s %12s %10s\n", "measure (same run, medians)", "value", "target");
    const double n_chain = static_cast<double>(frames(20000));
    if (t("BM_Chain10") > 0 && t("BM_Chain0") > 0) {
      std::printf("%-58s %9.2f us %10s\n", "(a) dispatch overhead per node per frame, 1 thread",
                  (t("BM_Chain10") - t("BM_Chain0")) / (10 * n_chain) * 1e6, "<= 5 us");
      std::printf("%-58s %9.2f us %10s\n", "    same, 2 threads (cross-thread hand-offs)",
                  (t("BM_Chain10_2threads") - t("BM_Chain0")) / (10 * n_chain) * 1e6, "");
    }
    if (t("BM_Pipeline640_PlainLoop") > 0) {
      std::printf("%-58s %11.3f %10s\n", "(b) 640x480 pipeline: graph (1 thread) / plain loop",
                  t("BM_Pipeline640_Graph1") / t("BM_Pipeline640_PlainLoop"), "<= 1.03");
      std::printf("%-58s %11.3f %10s\n", "    graph (2 threads, pipelined) / plain loop",
                  t("BM_Pipeline640_Graph2") / t("BM_Pipeline640_PlainLoop"), "");
    }
    if (t("BM_TwoBranches_2threads") > 0)
      std::printf("%-58s %10.2fx %10s\n", "(c) two branches: speedup of 2 threads over 1",
                  t("BM_TwoBranches_1thread") / t("BM_TwoBranches_2threads"), ">= 1.7x");
  }
  int reps_ = 5;

 private:
  std::map<std::string, double> median_s_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) g_quick = true;
    else args.push_back(argv[i]);
  }
  const int reps = g_quick ? 1 : 5;
  for (auto* b : {benchmark::RegisterBenchmark("BM_Chain0", BM_Chain0), benchmark::RegisterBenchmark("BM_Chain10", BM_Chain10),
                  benchmark::RegisterBenchmark("BM_Chain10_2threads", BM_Chain10_2threads),
                  benchmark::RegisterBenchmark("BM_Pipeline640_PlainLoop", BM_Pipeline640_PlainLoop),
                  benchmark::RegisterBenchmark("BM_Pipeline640_Graph1", BM_Pipeline640_Graph1),
                  benchmark::RegisterBenchmark("BM_Pipeline640_Graph2", BM_Pipeline640_Graph2),
                  benchmark::RegisterBenchmark("BM_TwoBranches_1thread", BM_TwoBranches_1thread),
                  benchmark::RegisterBenchmark("BM_TwoBranches_2threads", BM_TwoBranches_2threads)}) {
    b->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
    if (reps > 1) b->Repetitions(reps)->ReportAggregatesOnly(true);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  RatioReporter reporter;
  reporter.reps_ = reps;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
