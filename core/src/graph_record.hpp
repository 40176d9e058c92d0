// Recording a run and replaying it (`graspflow run G --record FILE.bag`, `graspflow replay
// FILE.bag G`): rewrites of the validated model with the transport's Record and Replay node
// types (Contract::bridge). A port's topic is the one it has across processes,
// /graspflow/GRAPH/NODE/PORT, so a recording and a split graph name their data alike.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"
#include "yaml_source.hpp"

namespace graspflow::detail {

// `g` with a recorder on every output port that feeds an edge (`ports` empty; a port whose type
// has no recorder is a warning) or on each "node.port" of `ports` (no recorder: an error), and
// the bag writer resource they share. Null with errors.
std::shared_ptr<GraphModel> add_recorders(const GraphModel& g, const std::string& bag, const std::vector<std::string>& ports,
                                          const PluginRegistry& reg, const std::string& transport, DiagnosticSink& sink);

// `g` with each source replaced by one player per connected output port, reading `bag`; the
// resources only the sources named are left out. Null with errors (a source port whose type
// cannot be replayed).
std::shared_ptr<GraphModel> replace_sources(const GraphModel& g, const std::string& bag, const PluginRegistry& reg,
                                            const std::string& transport, DiagnosticSink& sink);

}  // namespace graspflow::detail
