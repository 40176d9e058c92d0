// Graph tests that run one of the project's graphs end to end: load it from the plugin build
// directory with --set-style overrides, run it for a number of frames with the log silenced, and
// read the run report's metrics.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::testing {

// Runs `graph_file` (plugins from `plugin_dir`); a load error is a test failure and an empty result.
inline RunResult run_graph_file(const std::string& graph_file, const std::string& plugin_dir,
                                const std::vector<std::string>& overrides, std::int64_t frames,
                                std::map<std::string, std::function<void(const Packet&)>> observe = {}) {
  PluginRegistry reg;
  std::vector<std::string> errors;
  reg.load_directories({plugin_dir}, errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
  LoadOptions lo;
  lo.overrides = overrides;
  const auto g = load_graph_file(graph_file, reg, lo);
  if (!g.ok()) {
    ADD_FAILURE() << g.diagnostics.front().str();
    return {};
  }
  RunOptions ro;
  ro.frames = frames;
  ro.observe = std::move(observe);
  ro.on_log = [](const std::string&, LogLevel, const std::string&) {};
  return run_graph(*g.model, ro);
}

// The mean of a named metric of the run report; `fallback` when it was never recorded.
inline double metric_mean(const RunResult& r, const std::string& name, double fallback = -1) {
  const auto it = r.report.metrics.find(name);
  return it == r.report.metrics.end() || it->second.count == 0 ? fallback : it->second.mean;
}

}  // namespace graspflow::testing
