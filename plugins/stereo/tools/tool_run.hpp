// What the stereo tools share: load a graph with --set overrides and run it, keeping the packets
// of the outputs they look at (the embedding API's `observe`).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::stereo::tools {

struct Observed {
  std::map<std::string, std::vector<Packet>> packets;  // by "node.port", in timestamp order
  RunReport report;
  FrameTree frames;
};

inline Observed run_observed(const PluginRegistry& registry, const std::string& graph, const std::vector<std::string>& overrides,
                             std::int64_t frames, const std::vector<std::string>& ports) {
  LoadOptions lo;
  lo.overrides = overrides;
  const auto g = load_graph_file(graph, registry, lo);
  if (!g.ok()) {
    std::string e;
    for (const auto& d : g.diagnostics)
      if (d.severity == Diagnostic::Severity::Error) e += d.str() + "\n";
    throw std::runtime_error("cannot load " + graph + ":\n" + e);
  }
  Observed out;
  out.frames = g.model->frames;
  RunOptions ro;
  ro.frames = frames;
  ro.on_log = [](const std::string&, LogLevel, const std::string&) {};  // the tool's output says it all
  for (const std::string& port : ports) ro.observe[port] = [&out, port](const Packet& p) { out.packets[port].push_back(p); };
  const RunResult r = run_graph(*g.model, ro);
  if (!r.ok) throw std::runtime_error(graph + ": " + r.error);
  out.report = r.report;
  return out;
}

inline void load_plugins(PluginRegistry& registry, const std::vector<std::string>& plugin_paths) {
  std::vector<std::string> errors;
  registry.load_directories(plugin_search_path(plugin_paths), errors);
  if (!errors.empty()) throw std::runtime_error(errors.front());
}

}  // namespace graspflow::stereo::tools
