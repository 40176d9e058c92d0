// Stage 2 of loading: check the raw graph against the registry's contracts and build the model.
// Every problem is reported (not only the first) with the file, line and column it comes from.
#include <boost/filesystem.hpp>
#include <map>
#include <regex>
#include <set>
#include <tuple>

#include "frames_parse.hpp"
#include "graph_parse.hpp"
#include "param_parse.hpp"

namespace graspflow {
using namespace detail;

namespace {

const std::vector<std::string> kNodeKeys = {"type", "params", "on_error", "sync"};
const std::vector<std::string> kEdgeKeys = {"from", "to", "queue", "policy", "back_edge"};
const std::vector<std::string> kSyncKeys = {"policy", "tolerance_ms", "primary"};

std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

std::string list_or_none(const std::vector<std::string>& names, const char* what) {
  return names.empty() ? std::string("it has no ") + what : std::string(what) + ": " + join(names);
}

bool types_compatible(TypeId out, TypeId in) {
  return out == in || out == TypeId::of<AnyType>() || in == TypeId::of<AnyType>();
}

// "node.port" with the column offset of each part inside the scalar.
struct Endpoint {
  std::string node, port;
  int node_offset = 0, port_offset = 0;
  bool ok = false;
};

Endpoint split_endpoint(const std::string& text, int base) {
  Endpoint e;
  std::size_t b = 0, end = text.size();
  while (b < end && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (end > b && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  const std::string t = text.substr(b, end - b);
  const auto dot = t.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == t.size() || t.find('.', dot + 1) != std::string::npos)
    return e;
  e.node = t.substr(0, dot);
  e.port = t.substr(dot + 1);
  e.node_offset = base + static_cast<int>(b);
  e.port_offset = base + static_cast<int>(b + dot + 1);
  e.ok = true;
  return e;
}

class Validator {
 public:
  Validator(const PluginRegistry& reg, DiagnosticSink& sink) : reg_(reg), sink_(sink) {}

  std::shared_ptr<GraphModel> build(RawGraph& raw, const LoadOptions& options) {
    auto model = std::make_shared<GraphModel>();
    model->name = raw.name;
    model->description = raw.description;
    model->file = raw.files.empty() ? std::string() : raw.files.front()->path;
    apply_overrides(raw, options);
    nodes(raw, *model);
    edges(raw, *model);
    connectivity(*model);
    topology(*model);
    FrameTree frames;
    for (const auto& f : raw.frames) add_frame(*f.file, f.node, frames, sink_);
    model->frames = frames;
    if (raw.max_in_flight_file) {
      ParamSpec spec{"max_in_flight", ParamType::Int, {}, "", 1.0, {}, {}};
      ParamValue v;
      std::string err;
      if (parse_param(spec, raw.max_in_flight, v, err))
        model->max_in_flight = static_cast<int>(std::get<std::int64_t>(v));
      else
        sink_.error(loc_of(*raw.max_in_flight_file, raw.max_in_flight), "max_in_flight " + err);
    }
    if (model->nodes.empty() && !sink_.failed())
      sink_.error({model->file, 1, 1}, "graph '" + model->name + "' has no nodes");
    return model;
  }

 private:
  struct Override {
    std::string node, param, value_text;
    bool used = false;
  };

  void apply_overrides(RawGraph&, const LoadOptions& options) {
    static const std::regex re(R"(^([A-Za-z_][A-Za-z0-9_]*)\.([A-Za-z_][A-Za-z0-9_]*)=(.*)$)");
    for (const auto& o : options.overrides) {
      std::smatch m;
      if (!std::regex_match(o, m, re)) {
        sink_.error({"<command line>", 0, 0}, "--set '" + o + "': expected NODE.PARAM=VALUE");
        continue;
      }
      overrides_.push_back({m[1], m[2], m[3]});
    }
  }

  void nodes(const RawGraph& raw, GraphModel& model) {
    static const std::regex name_re("^[A-Za-z_][A-Za-z0-9_]*$");
    std::map<std::string, SourceLoc> seen;
    for (const RawNode& rn : raw.nodes) {
      const SourceFile& f = *rn.file;
      const SourceLoc nloc = loc_of(f, rn.key);
      if (!std::regex_match(rn.name, name_re)) {
        sink_.error(nloc, "invalid node name '" + rn.name + "': use letters, digits and '_' (not starting with a digit)");
        continue;
      }
      if (auto it = seen.find(rn.name); it != seen.end()) {
        sink_.error(nloc, "duplicate node name '" + rn.name + "' (first declared at " + loc_short(it->second) + ")");
        continue;
      }
      seen[rn.name] = nloc;
      node_names_.push_back(rn.name);
      NodeModel nm;
      nm.name = rn.name;
      nm.loc = nloc;
      nm.base_dir = f.dir;
      if (!rn.body.IsMap()) {
        sink_.error(nloc, "node '" + rn.name + "': expected a map like {type: TYPE, params: {...}}");
        model.nodes.push_back(nm);  // keep the name so that edges to it do not cascade
        continue;
      }
      for (auto it = rn.body.begin(); it != rn.body.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (std::find(kNodeKeys.begin(), kNodeKeys.end(), k) == kNodeKeys.end())
          sink_.error(loc_of(f, it->first), "node '" + rn.name + "': unknown key '" + k + "'" + did_you_mean(k, kNodeKeys) +
                                                "; allowed: " + join(kNodeKeys));
      }
      const YAML::Node type = rn.body["type"];
      if (!type || !type.IsScalar() || type.Scalar().empty()) {
        sink_.error(nloc, "node '" + rn.name + "' has no 'type'");
        model.nodes.push_back(nm);
        continue;
      }
      nm.type = type.Scalar();
      nm.entry = reg_.find(nm.type);
      if (!nm.entry) {
        std::string hint = did_you_mean(nm.type, reg_.type_names());
        if (hint.empty()) hint = "; 'graspflow plugins' lists the node types found";
        sink_.error(loc_of(f, type), "node '" + rn.name + "': unknown node type '" + nm.type + "'" + hint);
        model.nodes.push_back(nm);
        continue;
      }
      const Contract& c = nm.entry->contract;
      nm.on_error = c.on_error();
      params(f, rn, nm);
      on_error(f, rn, nm);
      sync(f, rn, nm);
      model.nodes.push_back(std::move(nm));
    }
    for (const auto& o : overrides_)
      if (!o.used && !seen.count(o.node))
        sink_.error({"<command line>", 0, 0}, "--set '" + o.node + "." + o.param + "=" + o.value_text + "': unknown node '" +
                                                  o.node + "'" + did_you_mean(o.node, node_names_));
  }

  void params(const SourceFile& f, const RawNode& rn, NodeModel& nm) {
    const Contract& c = nm.entry->contract;
    std::vector<std::string> names;
    for (const auto& p : c.params()) names.push_back(p.name);
    std::map<std::string, ParamValue> values;
    auto unknown = [&](const std::string& k) {
      std::string hint = did_you_mean(k, names);
      if (hint.empty()) hint = " (" + list_or_none(names, "parameters") + ")";
      return "node '" + rn.name + "': unknown parameter '" + k + "' for type '" + nm.type + "'" + hint;
    };
    const YAML::Node p = rn.body["params"];
    if (p && !p.IsNull() && !p.IsMap()) {
      sink_.error(loc_of(f, p), "node '" + rn.name + "': 'params' must be a map of parameter name to value");
    } else if (p && p.IsMap()) {
      std::set<std::string> given;
      for (auto it = p.begin(); it != p.end(); ++it) {
        const std::string k = it->first.Scalar();
        const ParamSpec* spec = c.find_param(k);
        if (!spec) {
          sink_.error(loc_of(f, it->first), unknown(k));
          continue;
        }
        if (!given.insert(k).second) {
          sink_.error(loc_of(f, it->first), "node '" + rn.name + "': parameter '" + k + "' is set twice");
          continue;
        }
        ParamValue v;
        std::string err;
        if (parse_param(*spec, it->second, v, err)) values[k] = std::move(v);
        else sink_.error(loc_of(f, it->second), "node '" + rn.name + "': parameter '" + k + "' " + err);
      }
    }
    for (auto& o : overrides_) {
      if (o.node != rn.name) continue;
      o.used = true;
      const std::string where = "--set '" + o.node + "." + o.param + "=" + o.value_text + "'";
      const ParamSpec* spec = c.find_param(o.param);
      if (!spec) {
        sink_.error({"<command line>", 0, 0}, where + ": " + unknown(o.param));
        continue;
      }
      YAML::Node value;
      try {
        value = YAML::Load(o.value_text);
      } catch (const YAML::Exception& e) {
        sink_.error({"<command line>", 0, 0}, where + ": malformed value: " + e.msg);
        continue;
      }
      if (spec->type == ParamType::String && !value.IsScalar()) value = YAML::Node(o.value_text);
      ParamValue v;
      std::string err;
      if (parse_param(*spec, value, v, err)) values[o.param] = std::move(v);
      else sink_.error({"<command line>", 0, 0}, where + ": parameter '" + o.param + "' " + err);
    }
    for (const auto& spec : c.params()) {
      if (values.count(spec.name)) continue;
      if (spec.default_value) values[spec.name] = *spec.default_value;
      else sink_.error(nm.loc, "node '" + rn.name + "': required parameter '" + spec.name + "' (" + to_string(spec.type) +
                                   ") is not set");
    }
    nm.params = Params(std::move(values));
  }

  void on_error(const SourceFile& f, const RawNode& rn, NodeModel& nm) {
    const YAML::Node n = rn.body["on_error"];
    if (!n) return;
    const std::string v = n.IsScalar() ? n.Scalar() : std::string();
    if (v == "stop") nm.on_error = OnError::Stop;
    else if (v == "skip") nm.on_error = OnError::Skip;
    else
      sink_.error(loc_of(f, n), "node '" + rn.name + "': on_error must be 'stop' or 'skip', got '" + v + "'" +
                                    did_you_mean(v, {"stop", "skip"}));
  }

  void sync(const SourceFile& f, const RawNode& rn, NodeModel& nm) {
    const YAML::Node n = rn.body["sync"];
    if (!n) return;
    const std::string who = "node '" + rn.name + "': ";
    // Fresh handles, never reassigned: assigning to a yaml-cpp Node writes through to the node it refers to.
    const YAML::Node policy = n.IsMap() ? n["policy"] : n;
    const YAML::Node tol = n.IsMap() ? n["tolerance_ms"] : YAML::Node();
    const YAML::Node primary = n.IsMap() ? n["primary"] : YAML::Node();
    if (n.IsMap()) {
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (std::find(kSyncKeys.begin(), kSyncKeys.end(), k) == kSyncKeys.end())
          sink_.error(loc_of(f, it->first), who + "unknown sync key '" + k + "'" + did_you_mean(k, kSyncKeys) +
                                                "; allowed: " + join(kSyncKeys));
      }
      if (!policy) {
        sink_.error(loc_of(f, n), who + "sync needs a 'policy' (exact, nearest or latest)");
        return;
      }
    }
    const std::vector<std::string> policies = {"exact", "nearest", "latest"};
    const std::string p = policy.IsScalar() ? policy.Scalar() : std::string();
    if (p == "exact") nm.sync = SyncPolicy::Exact;
    else if (p == "nearest") nm.sync = SyncPolicy::Nearest;
    else if (p == "latest") nm.sync = SyncPolicy::Latest;
    else {
      sink_.error(loc_of(f, policy), who + "unknown sync policy '" + p + "'" + did_you_mean(p, policies) +
                                         "; use exact, nearest or latest");
      return;
    }
    if (nm.sync == SyncPolicy::Nearest) {
      ParamSpec spec{"tolerance_ms", ParamType::Double, {}, "", 0.0, {}, {}};
      ParamValue v;
      std::string err;
      if (!tol) sink_.error(loc_of(f, n), who + "sync 'nearest' needs tolerance_ms (the largest time difference to accept)");
      else if (!parse_param(spec, tol, v, err) || std::get<double>(v) <= 0)
        sink_.error(loc_of(f, tol), who + "sync tolerance_ms must be a number > 0");
      else nm.tolerance_ns = static_cast<Timestamp>(std::get<double>(v) * 1e6);
    } else if (tol) {
      sink_.error(loc_of(f, tol), who + "tolerance_ms only applies to sync 'nearest'");
    }
    if (primary) {
      const auto names = port_names(nm.entry->contract.inputs());
      auto it = std::find(names.begin(), names.end(), primary.Scalar());
      if (it == names.end())
        sink_.error(loc_of(f, primary), who + "sync primary '" + primary.Scalar() + "' is not an input (" +
                                            list_or_none(names, "inputs") + ")");
      else nm.primary_input = static_cast<int>(it - names.begin());
    }
  }

  // Resolves one side of an edge; reports unknown nodes and ports at their columns.
  bool endpoint(const SourceFile& f, const YAML::Node& scalar, const Endpoint& e, bool output,
                const std::string& edge_text, GraphModel& model, int& node, int& port) {
    const std::string who = "edge '" + edge_text + "': ";
    auto it = std::find_if(model.nodes.begin(), model.nodes.end(), [&](const NodeModel& n) { return n.name == e.node; });
    if (it == model.nodes.end()) {
      sink_.error(loc_of(f, scalar, e.node_offset), who + "unknown node '" + e.node + "'" + did_you_mean(e.node, node_names_));
      return false;
    }
    node = static_cast<int>(it - model.nodes.begin());
    if (!it->entry) return false;  // the node's own error was reported
    const auto& ports = output ? it->contract().outputs() : it->contract().inputs();
    const auto names = port_names(ports);
    auto p = std::find(names.begin(), names.end(), e.port);
    if (p == names.end()) {
      const std::string best = closest_match(e.port, names);
      sink_.error(loc_of(f, scalar, e.port_offset),
                  who + "node '" + e.node + "' (type '" + it->type + "') has no " + (output ? "output" : "input") + " '" +
                      e.port + "' (" + (best.empty() ? "" : "did you mean '" + best + "'? ") +
                      list_or_none(names, output ? "outputs" : "inputs") + ")");
      return false;
    }
    port = static_cast<int>(p - names.begin());
    return true;
  }

  void edges(const RawGraph& raw, GraphModel& model) {
    std::map<std::pair<int, int>, const EdgeModel*> inputs_taken;
    std::vector<EdgeModel> out;
    out.reserve(raw.edges.size());
    for (const RawItem& item : raw.edges) {
      const SourceFile& f = *item.file;
      const YAML::Node& n = item.node;
      EdgeModel em;
      em.loc = loc_of(f, n);
      YAML::Node from_n, to_n;
      Endpoint from, to;
      if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        em.text = s;
        const auto arrow = s.find("->");
        if (arrow != std::string::npos) {
          from = split_endpoint(s.substr(0, arrow), 0);
          to = split_endpoint(s.substr(arrow + 2), static_cast<int>(arrow + 2));
        }
        if (!from.ok || !to.ok) {
          sink_.error(em.loc, "edge '" + s + "' is malformed: expected 'node.port -> node.port'");
          continue;
        }
        from_n = to_n = n;
      } else if (n.IsMap()) {
        bool bad = false;
        for (auto it = n.begin(); it != n.end(); ++it) {
          const std::string k = it->first.Scalar();
          if (std::find(kEdgeKeys.begin(), kEdgeKeys.end(), k) == kEdgeKeys.end()) {
            sink_.error(loc_of(f, it->first), "edge: unknown key '" + k + "'" + did_you_mean(k, kEdgeKeys) + "; allowed: " +
                                                  join(kEdgeKeys));
            bad = true;
          }
        }
        from_n = n["from"];
        to_n = n["to"];
        if (!from_n || !to_n || !from_n.IsScalar() || !to_n.IsScalar()) {
          sink_.error(em.loc, "edge needs 'from: node.port' and 'to: node.port'");
          continue;
        }
        em.text = from_n.Scalar() + " -> " + to_n.Scalar();
        from = split_endpoint(from_n.Scalar(), 0);
        to = split_endpoint(to_n.Scalar(), 0);
        if (!from.ok || !to.ok) {
          sink_.error(loc_of(f, from.ok ? to_n : from_n), "edge '" + em.text + "': expected 'node.port'");
          continue;
        }
        if (!edge_options(f, n, em) || bad) continue;
      } else {
        sink_.error(em.loc, "edge must be 'node.port -> node.port' or a map {from, to, queue, policy, back_edge}");
        continue;
      }
      named_inputs_.insert({to.node, to.port});
      named_outputs_.insert({from.node, from.port});  // even if this edge is invalid: no cascade of "not connected"
      const bool ok_from = endpoint(f, from_n, from, true, em.text, model, em.from, em.from_port);
      const bool ok_to = endpoint(f, to_n, to, false, em.text, model, em.to, em.to_port);
      if (!ok_from || !ok_to) continue;
      const PortSpec& op = model.nodes[em.from].contract().outputs()[em.from_port];
      const PortSpec& ip = model.nodes[em.to].contract().inputs()[em.to_port];
      if (!types_compatible(op.type, ip.type)) {
        sink_.error(em.loc, "edge '" + em.text + "': type mismatch: output '" + from.node + "." + from.port + "' is " +
                                op.type.name() + " but input '" + to.node + "." + to.port + "' is " + ip.type.name());
        continue;
      }
      auto key = std::make_pair(em.to, em.to_port);
      if (auto it = inputs_taken.find(key); it != inputs_taken.end()) {
        sink_.error(em.loc, "edge '" + em.text + "': input '" + to.node + "." + to.port + "' is already connected by '" +
                                it->second->text + "' (" + loc_short(it->second->loc) + ")");
        continue;
      }
      out.push_back(em);
      inputs_taken[key] = &out.back();
    }
    model.edges = std::move(out);
  }

  bool edge_options(const SourceFile& f, const YAML::Node& n, EdgeModel& em) {
    bool ok = true;
    const std::string who = "edge '" + em.text + "': ";
    if (YAML::Node q = n["queue"]) {
      ParamSpec spec{"queue", ParamType::Int, {}, "", 1.0, 1e6, {}};
      ParamValue v;
      std::string err;
      if (parse_param(spec, q, v, err)) em.capacity = static_cast<std::size_t>(std::get<std::int64_t>(v));
      else {
        sink_.error(loc_of(f, q), who + "queue must be an integer >= 1, got '" + (q.IsScalar() ? q.Scalar() : "?") + "'");
        ok = false;
      }
    }
    if (YAML::Node p = n["policy"]) {
      const std::string v = p.IsScalar() ? p.Scalar() : std::string();
      if (v == "block") em.policy = QueuePolicy::Block;
      else if (v == "latest") em.policy = QueuePolicy::Latest;
      else {
        sink_.error(loc_of(f, p), who + "unknown queue policy '" + v + "'" + did_you_mean(v, {"block", "latest"}) +
                                      "; use 'block' or 'latest'");
        ok = false;
      }
    }
    if (YAML::Node b = n["back_edge"]) {
      ParamSpec spec{"back_edge", ParamType::Bool, {}, "", {}, {}, {}};
      ParamValue v;
      std::string err;
      if (parse_param(spec, b, v, err)) em.back_edge = std::get<bool>(v);
      else {
        sink_.error(loc_of(f, b), who + "back_edge must be true or false");
        ok = false;
      }
    }
    return ok;
  }

  void connectivity(GraphModel& model) {
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
      const NodeModel& nm = model.nodes[i];
      if (!nm.entry) continue;
      const auto& ins = nm.contract().inputs();
      for (std::size_t p = 0; p < ins.size(); ++p) {
        const bool connected = std::any_of(model.edges.begin(), model.edges.end(), [&](const EdgeModel& e) {
          return e.to == static_cast<int>(i) && e.to_port == static_cast<int>(p);
        });
        if (!connected && !ins[p].optional && !named_inputs_.count({nm.name, ins[p].name}))
          sink_.error(nm.loc, "node '" + nm.name + "': required input '" + ins[p].name + "' (" + ins[p].type.name() +
                                  ") is not connected");
      }
      const auto& outs = nm.contract().outputs();
      for (std::size_t p = 0; p < outs.size(); ++p) {
        const bool connected = std::any_of(model.edges.begin(), model.edges.end(), [&](const EdgeModel& e) {
          return e.from == static_cast<int>(i) && e.from_port == static_cast<int>(p);
        });
        if (!connected && !named_outputs_.count({nm.name, outs[p].name})) sink_.warning(nm.loc, "node '" + nm.name + "': output '" + outs[p].name + "' is not connected");
      }
    }
  }

  // Kahn's algorithm over forward edges; what is left lies on or behind a cycle, which is
  // then traced by DFS and printed.
  void topology(GraphModel& model) {
    const int n = static_cast<int>(model.nodes.size());
    std::vector<std::vector<int>> succ(n);
    std::vector<int> indeg(n, 0);
    for (const auto& e : model.edges) {
      if (e.back_edge) continue;
      succ[e.from].push_back(e.to);
      ++indeg[e.to];
    }
    std::vector<int> order, ready;
    for (int i = 0; i < n; ++i)
      if (indeg[i] == 0) ready.push_back(i);
    while (!ready.empty()) {
      std::sort(ready.begin(), ready.end(), std::greater<int>());  // declaration order among ties
      const int u = ready.back();
      ready.pop_back();
      order.push_back(u);
      for (int v : succ[u])
        if (--indeg[v] == 0) ready.push_back(v);
    }
    if (static_cast<int>(order.size()) == n) {
      model.topo_order = order;
      return;
    }
    std::vector<int> state(n, 0), stack;
    std::function<bool(int)> dfs = [&](int u) -> bool {
      state[u] = 1;
      stack.push_back(u);
      for (int v : succ[u]) {
        if (state[v] == 1) {
          auto start = std::find(stack.begin(), stack.end(), v);
          std::vector<std::string> names;
          for (auto it = start; it != stack.end(); ++it) names.push_back(model.nodes[*it].name);
          names.push_back(model.nodes[v].name);
          const EdgeModel* closing = nullptr;
          for (const auto& e : model.edges)
            if (!e.back_edge && e.from == u && e.to == v) closing = &e;
          sink_.error(closing ? closing->loc : model.nodes[v].loc,
                      "cycle without a back edge: " + join(names, " -> ") +
                          " (mark the edge that carries a value to the next frame with 'back_edge: true')");
          return true;
        }
        if (state[v] == 0 && dfs(v)) return true;
      }
      stack.pop_back();
      state[u] = 2;
      return false;
    };
    for (int i = 0; i < n; ++i)
      if (indeg[i] > 0 && state[i] == 0 && dfs(i)) break;
  }

  const PluginRegistry& reg_;
  DiagnosticSink& sink_;
  std::vector<Override> overrides_;
  std::vector<std::string> node_names_;
  std::set<std::pair<std::string, std::string>> named_inputs_, named_outputs_;
};

LoadedGraph finish(RawGraph& raw, DiagnosticSink& sink, const PluginRegistry& registry, const LoadOptions& options) {
  LoadedGraph out;
  std::shared_ptr<GraphModel> model;
  if (!raw.files.empty()) model = Validator(registry, sink).build(raw, options);
  out.diagnostics = sink.list;
  std::vector<std::string> files;
  for (const auto& f : raw.files) files.push_back(f->path);
  auto rank = [&](const Diagnostic& d) {
    const auto it = std::find(files.begin(), files.end(), d.loc.file);
    return std::make_tuple(it == files.end() ? files.size() : static_cast<std::size_t>(it - files.begin()), d.loc.line,
                           d.loc.col);
  };
  std::stable_sort(out.diagnostics.begin(), out.diagnostics.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return rank(a) < rank(b); });
  if (!sink.failed() && model) out.model = model;
  return out;
}

}  // namespace

LoadedGraph load_graph_file(const std::string& path, const PluginRegistry& registry, const LoadOptions& options) {
  RawGraph raw;
  DiagnosticSink sink;
  parse_graph_file(path, raw, sink);
  return finish(raw, sink, registry, options);
}

LoadedGraph load_graph_text(const std::string& yaml, const std::string& display_name, const PluginRegistry& registry,
                            const LoadOptions& options, const std::string& base_dir) {
  RawGraph raw;
  DiagnosticSink sink;
  parse_graph_text(yaml, display_name, base_dir, raw, sink);
  return finish(raw, sink, registry, options);
}

}  // namespace graspflow
