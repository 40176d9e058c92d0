// Loads YAML graphs against the test plugins and runs them (scheduler and CLI tests).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "graspflow/runtime.hpp"

namespace graspflow::test {

inline const PluginRegistry& test_registry() {
  static const std::unique_ptr<PluginRegistry> reg = [] {
    auto r = std::make_unique<PluginRegistry>();
    std::vector<std::string> errors;
    r->load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
    for (const auto& e : errors) ADD_FAILURE() << e;
    return r;
  }();
  return *reg;
}

// Loads a graph from text; fails the test (with the diagnostics) when it does not load.
inline std::shared_ptr<const GraphModel> load(const std::string& yaml) {
  LoadedGraph g = load_graph_text(yaml, "<test>", test_registry());
  std::string diags;
  for (const auto& d : g.diagnostics) diags += d.str() + "\n";
  EXPECT_TRUE(g.ok()) << diags;
  return g.model;
}

inline RunResult run(const std::string& yaml, int threads = 1, std::int64_t frames = -1, int max_in_flight = 0) {
  auto g = load(yaml);
  if (!g) return {};
  RunOptions opt;
  opt.threads = threads;
  opt.frames = frames;
  opt.max_in_flight = max_in_flight;
  return run_graph(*g, opt);
}

inline const MetricStats& metric(const RunResult& r, const std::string& name) {
  static const MetricStats none;
  auto it = r.report.metrics.find(name);
  if (it == r.report.metrics.end()) {
    ADD_FAILURE() << "no metric '" << name << "' in the run report";
    return none;
  }
  return it->second;
}

}  // namespace graspflow::test
