// The lens a calibration capture graph's simulated camera renders its pictures through: the
// `distortion` parameter of node `node` as the graph resolves it (its contract's default filled
// in), for tests that judge a calibration against the truth. Empty when the graph does not load
// or has no such node.
#pragma once

#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::test_support {

inline std::vector<double> capture_lens(const std::string& graph_file, const std::string& node) {
  PluginRegistry registry;
  std::vector<std::string> errors;
  registry.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
  const LoadedGraph g = load_graph_file(graph_file, registry);
  if (!g.ok()) return {};
  for (const auto& n : g.model->nodes)
    if (n.name == node) return n.params.get<std::vector<double>>("distortion");
  return {};
}

}  // namespace graspflow::test_support
