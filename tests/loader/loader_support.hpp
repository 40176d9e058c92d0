// Shared by the loader tests: a registry with the test node types, loaded once per process
// through the real plugin loader, and a shortcut to load a graph from text.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::test {

inline const PluginRegistry& test_registry() {
  static const PluginRegistry& registry = [] () -> const PluginRegistry& {
    static PluginRegistry r;
    std::vector<std::string> errors;
    r.load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
    for (const auto& e : errors) ADD_FAILURE() << "loading the test plugins: " << e;
    if (!r.find("counter")) ADD_FAILURE() << "no test node types in " << GRASPFLOW_TEST_PLUGIN_DIR;
    return r;
  }();
  return registry;
}

inline std::string graphs_dir() { return std::string(GRASPFLOW_SOURCE_DIR) + "/tests/graphs"; }

inline LoadedGraph load_text(const std::string& yaml, std::vector<std::string> overrides = {},
                             const std::string& base_dir = graphs_dir()) {
  LoadOptions options;
  options.overrides = std::move(overrides);
  return load_graph_text(yaml, "test.yaml", test_registry(), options, base_dir);
}

inline std::string all_diagnostics(const LoadedGraph& g) {
  std::string out;
  for (const auto& d : g.diagnostics) out += "  " + d.str() + "\n";
  return out.empty() ? "  (no diagnostics)\n" : out;
}

inline const NodeModel& node_named(const GraphModel& g, const std::string& name) {
  for (const auto& n : g.nodes)
    if (n.name == name) return n;
  throw std::runtime_error("graph has no node '" + name + "'");
}

}  // namespace graspflow::test
