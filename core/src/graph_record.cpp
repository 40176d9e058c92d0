#include "graph_record.hpp"

#include <map>
#include <set>

#include "graph_split.hpp"

namespace graspflow::detail {

namespace {

std::shared_ptr<GraphModel> header_of(const GraphModel& g) {
  auto out = std::make_shared<GraphModel>();
  out->name = g.name;
  out->description = g.description;
  out->file = g.file;
  out->frames = g.frames;
  out->max_in_flight = g.max_in_flight;
  return out;
}

// Defaults of `c`'s parameters; false naming the one without a default that is not in `set`.
bool defaults(const Contract& c, const std::set<std::string>& set, Params& out, std::string& missing) {
  for (const auto& spec : c.params()) {
    if (spec.default_value) out.set(spec.name, *spec.default_value);
    else if (!set.count(spec.name)) {
      missing = spec.name;
      return false;
    }
  }
  return true;
}

const std::string kBagResource = "record_bag";

}  // namespace

std::shared_ptr<GraphModel> add_recorders(const GraphModel& g, const std::string& bag, const std::vector<std::string>& ports,
                                          const PluginRegistry& reg, const std::string& transport, DiagnosticSink& sink) {
  const SourceLoc cli{"<command line>", 0, 0};
  auto out = std::make_shared<GraphModel>(g);
  // Which ports: every one feeding an edge, or those asked for.
  std::vector<std::pair<int, int>> chosen;
  std::set<std::pair<int, int>> seen;
  if (ports.empty()) {
    for (const auto& e : g.edges)
      if (seen.insert({e.from, e.from_port}).second) chosen.emplace_back(e.from, e.from_port);
  } else {
    for (const auto& name : ports) {
      const auto dot = name.find('.');
      int node = -1, port = -1;
      for (std::size_t i = 0; i < g.nodes.size() && dot != std::string::npos; ++i) {
        if (g.nodes[i].name != name.substr(0, dot)) continue;
        node = static_cast<int>(i);
        const auto& outs = g.nodes[i].contract().outputs();
        for (std::size_t p = 0; p < outs.size(); ++p)
          if (outs[p].name == name.substr(dot + 1)) port = static_cast<int>(p);
      }
      if (port < 0) {
        sink.error(cli, "--record-port '" + name + "': " + (node < 0 ? "no such node" : "node has no such output") +
                            " (write NODE.PORT)");
        continue;
      }
      if (seen.insert({node, port}).second) chosen.emplace_back(node, port);
    }
  }
  const PluginRegistry::ResourceEntry* writer = nullptr;
  for (const auto& [node, port] : chosen) {
    const NodeModel& n = g.nodes[static_cast<std::size_t>(node)];
    const PortSpec& spec = n.contract().outputs()[static_cast<std::size_t>(port)];
    const auto* rec = find_bridge(reg, BridgeRole::Record, spec.type, transport);
    if (!rec) {
      const std::string msg = "--record: output '" + n.name + "." + spec.name + "' (" + spec.type.name() +
                              ") is not recorded: no '" + transport + "' recorder for that type (recorded types: " +
                              join(bridged_types(reg, BridgeRole::Record, transport)) + ")";
      if (ports.empty()) sink.warning(cli, msg);
      else sink.error(cli, msg);
      continue;
    }
    const ParamSpec* bag_param = rec->contract.find_param("bag");
    if (!bag_param || !bag_param->resource.valid()) {
      sink.error(cli, "--record: recorder type '" + rec->type->name + "' has no resource parameter 'bag'");
      return nullptr;
    }
    if (!writer) {
      for (const auto& t : reg.resource_type_names())
        if (const auto* r = reg.find_resource(t); r && r->contract.provided() == bag_param->resource) writer = r;
      if (!writer) {
        sink.error(cli, "--record: no resource type provides the bag writer " + bag_param->resource.name());
        return nullptr;
      }
      ResourceModel res;
      res.name = kBagResource;
      res.type = writer->type->name;
      res.loc = cli;
      res.entry = writer;
      res.provides = writer->contract.provided();
      std::string missing;
      if (!defaults(writer->contract, {"path"}, res.params, missing)) {
        sink.error(cli, "--record: bag writer '" + res.type + "' needs parameter '" + missing + "'");
        return nullptr;
      }
      res.params.set("path", bag);
      out->resources.push_back(std::move(res));
    }
    NodeModel r;
    r.name = "record:" + n.name + "." + spec.name;
    r.type = rec->type->name;
    r.loc = cli;
    r.base_dir = n.base_dir;
    r.process = n.process;
    r.entry = rec;
    r.on_error = rec->contract.on_error();
    std::string missing;
    if (!defaults(rec->contract, {"topic", "bag"}, r.params, missing)) {
      sink.error(cli, "--record: recorder '" + r.type + "' needs parameter '" + missing + "'");
      return nullptr;
    }
    // A receiver's data is recorded under the topic it came on: the same name in every process.
    const bool received = n.contract().bridge_role() == BridgeRole::Receive && n.params.has("topic");
    r.params.set("topic", received ? n.params.get<std::string>("topic") : edge_topic(g.name, n.name, spec.name));
    r.params.set("bag", kBagResource);
    r.resource_refs["bag"] = static_cast<int>(out->resources.size()) - 1;
    out->nodes.push_back(std::move(r));
    EdgeModel e;
    e.from = node;
    e.from_port = port;
    e.to = static_cast<int>(out->nodes.size()) - 1;
    e.to_port = 0;
    e.text = n.name + "." + spec.name + " -> " + out->nodes.back().name;
    e.capacity = 64;  // a recorder must not slow the graph: it only copies a pointer per packet
    e.loc = cli;
    out->edges.push_back(e);
  }
  if (sink.failed()) return nullptr;
  order_topologically(*out);
  return out;
}

std::shared_ptr<GraphModel> replace_sources(const GraphModel& g, const std::string& bag, const PluginRegistry& reg,
                                            const std::string& transport, DiagnosticSink& sink) {
  std::vector<bool> has_input(g.nodes.size(), false);
  for (const auto& e : g.edges)
    if (!e.back_edge) has_input[static_cast<std::size_t>(e.to)] = true;
  std::vector<bool> keep(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) keep[i] = has_input[i];
  auto out = header_of(g);
  std::vector<int> node_index;
  copy_needed(g, keep, *out, node_index);

  std::map<std::pair<int, int>, int> players;  // (source, port) -> player node
  for (const auto& e : g.edges) {
    EdgeModel edge = e;
    if (!keep[static_cast<std::size_t>(e.from)]) {
      const NodeModel& src = g.nodes[static_cast<std::size_t>(e.from)];
      const PortSpec& spec = src.contract().outputs()[static_cast<std::size_t>(e.from_port)];
      auto it = players.find({e.from, e.from_port});
      if (it == players.end()) {
        const auto* play = find_bridge(reg, BridgeRole::Replay, spec.type, transport);
        if (!play) {
          sink.error(src.loc, "replay: source '" + src.name + "' output '" + spec.name + "' (" + spec.type.name() +
                                  ") cannot be replayed: no '" + transport + "' player for that type (types: " +
                                  join(bridged_types(reg, BridgeRole::Replay, transport)) + ")");
          continue;
        }
        NodeModel n;
        n.name = "replay:" + src.name + "." + spec.name;
        n.type = play->type->name;
        n.loc = src.loc;
        n.base_dir = src.base_dir;
        n.process = src.process;
        n.entry = play;
        n.on_error = play->contract.on_error();
        std::string missing;
        if (!defaults(play->contract, {"topic", "bag"}, n.params, missing)) {
          sink.error(src.loc, "replay: player '" + n.type + "' needs parameter '" + missing + "'");
          return nullptr;
        }
        const bool received = src.contract().bridge_role() == BridgeRole::Receive && src.params.has("topic");
        n.params.set("topic", received ? src.params.get<std::string>("topic") : edge_topic(g.name, src.name, spec.name));
        n.params.set("bag", bag);
        out->nodes.push_back(std::move(n));
        it = players.emplace(std::make_pair(e.from, e.from_port), static_cast<int>(out->nodes.size()) - 1).first;
      }
      edge.from = it->second;
      edge.from_port = 0;
    } else {
      edge.from = node_index[static_cast<std::size_t>(e.from)];
    }
    edge.to = node_index[static_cast<std::size_t>(e.to)];
    out->edges.push_back(edge);
  }
  if (sink.failed()) return nullptr;
  order_topologically(*out);
  return out;
}

}  // namespace graspflow::detail
