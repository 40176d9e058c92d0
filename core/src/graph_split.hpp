// Graphs across processes: nodes labelled `process: NAME` run in the process started with
// `graspflow run G --process NAME` (unlabelled nodes in "main"); each edge between two processes
// becomes a topic, carried by a sender node in the producing process and a receiver node in the
// consuming one — node types that a transport plugin marks with Contract::bridge (the ros plugin
// for "ros"). The split happens on the validated model, so both parts see the same checks.
#pragma once

#include <memory>
#include <string>

#include "graspflow/runtime.hpp"
#include "yaml_source.hpp"

namespace graspflow::detail {

const std::string& process_of(const NodeModel& n);

// Errors at each crossing edge that cannot travel (a back edge, or a type no bridge of
// `transport` carries). True when every crossing edge can.
// `strict` (a part is to run): also when no plugin provides the transport; else that is one warning.
bool check_crossings(const GraphModel& g, const PluginRegistry& reg, const std::string& transport, bool strict,
                     DiagnosticSink& sink);

// The part of `g` that runs in `process`, with bridges in place of its crossing edges and only
// the resources its nodes (and the tf sources) need. Null, with an error, when the graph has no
// node in `process`.
std::shared_ptr<GraphModel> split_for_process(const GraphModel& g, const std::string& process, const PluginRegistry& reg,
                                              const std::string& transport, DiagnosticSink& sink);

// "/graspflow/GRAPH/NODE/PORT" with every character ROS names do not allow as '_'.
std::string edge_topic(const std::string& graph, const std::string& node, const std::string& port);

// Shared by the rewrites of a model (split, record, replay).
// The node type of `role` for `type` over `transport` (its one port has that type), or null.
const PluginRegistry::Entry* find_bridge(const PluginRegistry& reg, BridgeRole role, TypeId type,
                                         const std::string& transport);
// The types `transport` carries in `role`, for error messages.
std::vector<std::string> bridged_types(const PluginRegistry& reg, BridgeRole role, const std::string& transport);
// Copies into `out` the resources that the nodes with keep[i] name, the ones those name, and the
// tf sources; `index` maps old resource indices to new ones (-1: left out). Also copies the kept
// nodes with their references re-indexed; `node_index` maps old node indices likewise.
void copy_needed(const GraphModel& g, const std::vector<bool>& keep, GraphModel& out, std::vector<int>& node_index);
// topo_order of a model whose forward edges form no cycle.
void order_topologically(GraphModel& g);

}  // namespace graspflow::detail
