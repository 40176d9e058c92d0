#include "graph_split.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace graspflow::detail {

namespace {

const std::string kMain = "main";

bool takes_input(BridgeRole role) { return role == BridgeRole::Send || role == BridgeRole::Record; }

const PortSpec& bridge_port(const Contract& c) {
  return takes_input(c.bridge_role()) ? c.inputs().front() : c.outputs().front();
}

bool is_bridge(const Contract& c, BridgeRole role, const std::string& transport) {
  if (c.bridge_role() != role || c.bridge_transport() != transport) return false;
  return takes_input(role) ? c.inputs().size() == 1 : c.outputs().size() == 1;
}

const PortSpec& out_port(const GraphModel& g, const EdgeModel& e) {
  return g.nodes[static_cast<std::size_t>(e.from)].contract().outputs()[static_cast<std::size_t>(e.from_port)];
}

bool crosses(const GraphModel& g, const EdgeModel& e) {
  return process_of(g.nodes[static_cast<std::size_t>(e.from)]) != process_of(g.nodes[static_cast<std::size_t>(e.to)]);
}

// The bridge's parameters: its defaults, with topic, queue and policy set.
// `receivers`: the processes that subscribe (a sender that declares `subscribers` waits for them).
bool bridge_params(const PluginRegistry::Entry& b, const std::string& topic, const EdgeModel& e, std::size_t receivers,
                   Params& out, std::string& why) {
  const Contract& c = b.contract;
  const ParamSpec* t = c.find_param("topic");
  const ParamSpec* q = c.find_param("queue");
  const ParamSpec* p = c.find_param("policy");
  if (!t || t->type != ParamType::String || !q || q->type != ParamType::Int || !p || p->type != ParamType::String) {
    why = "bridge node type '" + b.type->name + "' (plugin '" + b.plugin +
          "') must declare string 'topic', int 'queue' and string 'policy' parameters";
    return false;
  }
  for (const auto& spec : c.params()) {
    if (spec.default_value) out.set(spec.name, *spec.default_value);
    else if (spec.name != "topic" && spec.name != "queue" && spec.name != "policy") {
      why = "bridge node type '" + b.type->name + "' has a required parameter '" + spec.name + "' the loader cannot set";
      return false;
    }
  }
  out.set("topic", topic);
  out.set("queue", static_cast<std::int64_t>(e.capacity));
  out.set("policy", std::string(e.policy == QueuePolicy::Latest ? "latest" : "block"));
  if (const ParamSpec* n = c.find_param("subscribers"); n && n->type == ParamType::Int)
    out.set("subscribers", static_cast<std::int64_t>(receivers));
  return true;
}

}  // namespace

const PluginRegistry::Entry* find_bridge(const PluginRegistry& reg, BridgeRole role, TypeId type,
                                         const std::string& transport) {
  for (const auto& name : reg.type_names()) {
    const auto* e = reg.find(name);
    if (e && is_bridge(e->contract, role, transport) && bridge_port(e->contract).type == type) return e;
  }
  return nullptr;
}

std::vector<std::string> bridged_types(const PluginRegistry& reg, BridgeRole role, const std::string& transport) {
  std::set<std::string> out;
  for (const auto& name : reg.type_names())
    if (const auto* e = reg.find(name); e && is_bridge(e->contract, role, transport))
      out.insert(bridge_port(e->contract).type.name());
  return {out.begin(), out.end()};
}

void copy_needed(const GraphModel& g, const std::vector<bool>& keep, GraphModel& out, std::vector<int>& node_index) {
  // Resources the kept nodes name, with those they name in turn (each is after the ones it
  // names, so one pass from the back reaches them all), and the tf sources.
  std::vector<bool> needed(g.resources.size(), false);
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    if (keep[i])
      for (const auto& [param, r] : g.nodes[i].resource_refs) needed[static_cast<std::size_t>(r)] = true;
  for (int r : g.tf_sources) needed[static_cast<std::size_t>(r)] = true;
  for (std::size_t i = g.resources.size(); i-- > 0;)
    if (needed[i])
      for (const auto& [param, r] : g.resources[i].resource_refs) needed[static_cast<std::size_t>(r)] = true;
  std::vector<int> res_index(g.resources.size(), -1);
  for (std::size_t i = 0; i < g.resources.size(); ++i) {
    if (!needed[i]) continue;
    res_index[i] = static_cast<int>(out.resources.size());
    ResourceModel r = g.resources[i];
    for (auto& [param, idx] : r.resource_refs) idx = res_index[static_cast<std::size_t>(idx)];
    out.resources.push_back(std::move(r));
  }
  for (int r : g.tf_sources) out.tf_sources.push_back(res_index[static_cast<std::size_t>(r)]);
  node_index.assign(g.nodes.size(), -1);
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    if (!keep[i]) continue;
    node_index[i] = static_cast<int>(out.nodes.size());
    NodeModel n = g.nodes[i];
    for (auto& [param, idx] : n.resource_refs) idx = res_index[static_cast<std::size_t>(idx)];
    out.nodes.push_back(std::move(n));
  }
}

void order_topologically(GraphModel& g) {
  const std::size_t n = g.nodes.size();
  std::vector<std::vector<int>> succ(n);
  std::vector<int> indeg(n, 0);
  for (const auto& e : g.edges) {
    if (e.back_edge) continue;
    succ[static_cast<std::size_t>(e.from)].push_back(e.to);
    ++indeg[static_cast<std::size_t>(e.to)];
  }
  std::vector<int> ready;
  for (std::size_t i = 0; i < n; ++i)
    if (indeg[i] == 0) ready.push_back(static_cast<int>(i));
  g.topo_order.clear();
  while (!ready.empty()) {
    std::sort(ready.begin(), ready.end(), std::greater<int>());  // declaration order among ties
    const int u = ready.back();
    ready.pop_back();
    g.topo_order.push_back(u);
    for (int v : succ[static_cast<std::size_t>(u)])
      if (--indeg[static_cast<std::size_t>(v)] == 0) ready.push_back(v);
  }
}

const std::string& process_of(const NodeModel& n) { return n.process.empty() ? kMain : n.process; }

std::string edge_topic(const std::string& graph, const std::string& node, const std::string& port) {
  std::string t = "/graspflow/" + graph + "/" + node + "/" + port;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!std::isalnum(static_cast<unsigned char>(t[i])) && t[i] != '_' && t[i] != '/') t[i] = '_';
  return t;
}

bool check_crossings(const GraphModel& g, const PluginRegistry& reg, const std::string& transport, bool strict,
                     DiagnosticSink& sink) {
  bool ok = true;
  // Without any plugin of the transport, a whole-graph check only warns once: the graph runs in
  // one process all the same (a build without ROS).
  if (!strict && bridged_types(reg, BridgeRole::Send, transport).empty()) {
    for (const auto& e : g.edges)
      if (crosses(g, e)) {
        sink.warning(e.loc, "edge '" + e.text + "' crosses from process '" + process_of(g.nodes[e.from]) + "' to '" +
                                process_of(g.nodes[e.to]) + "', but no plugin provides '" + transport +
                                "' bridges (is the ros plugin built?): the graph runs only whole");
        return true;
      }
    return true;
  }
  for (const auto& e : g.edges) {
    if (!crosses(g, e)) continue;
    const std::string between = "edge '" + e.text + "' crosses from process '" + process_of(g.nodes[e.from]) +
                                "' to '" + process_of(g.nodes[e.to]) + "'";
    if (e.back_edge) {
      sink.error(e.loc, between + ": a back edge cannot cross processes (keep both ends in one)");
      ok = false;
      continue;
    }
    const TypeId type = out_port(g, e).type;
    if (find_bridge(reg, BridgeRole::Send, type, transport) && find_bridge(reg, BridgeRole::Receive, type, transport))
      continue;
    std::vector<std::string> carried;
    const auto received = bridged_types(reg, BridgeRole::Receive, transport);
    for (const auto& t : bridged_types(reg, BridgeRole::Send, transport))
      if (contains(received, t)) carried.push_back(t);
    sink.error(e.loc, between + ", but no '" + transport + "' bridge carries " + type.name() +
                          (carried.empty() ? " (no plugin found provides '" + transport +
                                                 "' bridges: is the ros plugin built? see plugins/ros/README.md)"
                                           : " (types that travel: " + join(carried) + ")") +
                          "; keep both ends in one process");
    ok = false;
  }
  return ok;
}

std::shared_ptr<GraphModel> split_for_process(const GraphModel& g, const std::string& process, const PluginRegistry& reg,
                                              const std::string& transport, DiagnosticSink& sink) {
  std::vector<bool> keep(g.nodes.size());
  std::set<std::string> processes;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    keep[i] = process_of(g.nodes[i]) == process;
    processes.insert(process_of(g.nodes[i]));
  }
  if (!processes.count(process)) {
    sink.error({g.file, 0, 0}, "--process '" + process + "': graph '" + g.name + "' has no node in that process (processes: " +
                                   join({processes.begin(), processes.end()}) + ")");
    return nullptr;
  }
  auto out = std::make_shared<GraphModel>();
  out->name = g.name;
  out->description = g.description;
  out->file = g.file;
  out->frames = g.frames;
  out->max_in_flight = g.max_in_flight;

  std::vector<int> node_index;
  copy_needed(g, keep, *out, node_index);

  // The processes each output port's topic goes to.
  std::map<std::pair<int, int>, std::set<std::string>> receivers;
  for (const auto& e : g.edges)
    if (crosses(g, e)) receivers[{e.from, e.from_port}].insert(process_of(g.nodes[static_cast<std::size_t>(e.to)]));

  auto add_bridge = [&](BridgeRole role, const EdgeModel& e, const std::string& name, const std::string& topic) -> int {
    const auto* b = find_bridge(reg, role, out_port(g, e).type, transport);
    NodeModel n;
    n.name = name;
    n.type = b->type->name;
    n.loc = e.loc;
    n.base_dir = g.nodes[static_cast<std::size_t>(e.from)].base_dir;
    n.process = process;
    n.entry = b;
    n.on_error = b->contract.on_error();
    std::string why;
    if (!bridge_params(*b, topic, e, receivers[{e.from, e.from_port}].size(), n.params, why)) {
      sink.error(e.loc, "edge '" + e.text + "': " + why);
      return -1;
    }
    out->nodes.push_back(std::move(n));
    return static_cast<int>(out->nodes.size()) - 1;
  };

  std::map<std::pair<int, int>, int> senders;  // (from node, from port) -> sender node
  for (const auto& e : g.edges) {
    const bool from_here = keep[static_cast<std::size_t>(e.from)], to_here = keep[static_cast<std::size_t>(e.to)];
    if (!from_here && !to_here) continue;
    EdgeModel edge = e;
    const auto& from = g.nodes[static_cast<std::size_t>(e.from)];
    const std::string& port = from.contract().outputs()[static_cast<std::size_t>(e.from_port)].name;
    const std::string topic = edge_topic(g.name, from.name, port);
    if (from_here && to_here) {
      edge.from = node_index[static_cast<std::size_t>(e.from)];
      edge.to = node_index[static_cast<std::size_t>(e.to)];
    } else if (from_here) {
      // One sender per output port, whatever number of processes subscribe to its topic.
      auto it = senders.find({e.from, e.from_port});
      if (it != senders.end()) continue;
      const int s = add_bridge(BridgeRole::Send, e, "send:" + from.name + "." + port, topic);
      if (s < 0) return nullptr;
      senders[{e.from, e.from_port}] = s;
      edge.from = node_index[static_cast<std::size_t>(e.from)];
      edge.to = s;
      edge.to_port = 0;
      edge.text = e.text.substr(0, e.text.find(" -> ")) + " -> " + topic;
    } else {
      const auto& to = g.nodes[static_cast<std::size_t>(e.to)];
      const std::string& in = to.contract().inputs()[static_cast<std::size_t>(e.to_port)].name;
      const int r = add_bridge(BridgeRole::Receive, e, "receive:" + to.name + "." + in, topic);
      if (r < 0) return nullptr;
      edge.from = r;
      edge.from_port = 0;
      edge.to = node_index[static_cast<std::size_t>(e.to)];
      edge.text = topic + " -> " + e.text.substr(e.text.find(" -> ") + 4);
    }
    out->edges.push_back(std::move(edge));
  }
  order_topologically(*out);
  return out;
}

}  // namespace graspflow::detail
