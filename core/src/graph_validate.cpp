// Stage 2 of loading: check the raw graph against the registry's contracts and build the model.
// Every problem is reported (not only the first) with the file, line and column it comes from;
// a problem that makes later checks meaningless (a misspelled port) silences those checks for
// what it touches, so that one mistake gives one error.
//
// yaml-cpp pitfall: `node = other` on a YAML::Node that already refers to something rewrites the
// referred node in the document, and `const` lookups of missing keys return nodes that throw when
// used. This file therefore never assigns YAML::Node variables and checks each lookup before use.
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "frames_parse.hpp"
#include "graph_parse.hpp"
#include "param_parse.hpp"

namespace graspflow {
using namespace detail;

namespace {

const std::vector<std::string> kNodeKeys = {"type", "params", "on_error", "sync"};
const std::string kCommandLine = "<command line>";

bool types_compatible(TypeId out, TypeId in) {
  return out == in || out == TypeId::of<AnyType>() || in == TypeId::of<AnyType>();
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Node and parameter names: letters, digits and '_', not starting with a digit.
bool valid_name(const std::string& s) {
  return !s.empty() && !std::isdigit(static_cast<unsigned char>(s[0])) && std::all_of(s.begin(), s.end(), is_word_char);
}

// One side of an edge, "node.port", with the column offsets of its parts inside the scalar.
struct Endpoint {
  std::string text, node, port;
  int node_offset = 0, port_offset = 0;
  bool ok = false;
};

Endpoint split_endpoint(const std::string& text, int base) {
  Endpoint e;
  std::size_t b = 0, end = text.size();
  while (b < end && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (end > b && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  e.text = text.substr(b, end - b);
  e.node_offset = base + static_cast<int>(b);
  const auto dot = e.text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == e.text.size() || e.text.find('.', dot + 1) != std::string::npos ||
      std::any_of(e.text.begin(), e.text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
    return e;
  e.node = e.text.substr(0, dot);
  e.port = e.text.substr(dot + 1);
  e.port_offset = e.node_offset + static_cast<int>(dot + 1);
  e.ok = true;
  return e;
}

class Validator {
 public:
  Validator(const PluginRegistry& reg, DiagnosticSink& sink) : reg_(reg), sink_(sink) {}

  std::shared_ptr<GraphModel> build(const RawGraph& raw, const LoadOptions& options) {
    auto model = std::make_shared<GraphModel>();
    model->name = raw.name;
    model->description = raw.description;
    model->file = raw.files.empty() ? std::string() : raw.files.front()->path;
    parse_overrides(options);
    nodes(raw, *model);
    edges(raw, *model);
    connectivity(*model);
    topology(*model);
    for (const auto& f : raw.frames) add_frame(*f.file, f.node, model->frames, sink_);
    if (raw.max_in_flight_file) {
      ParamSpec spec{"max_in_flight", ParamType::Int, {}, "", 1.0, {}, {}};
      ParamValue v;
      std::string err;
      if (parse_param(spec, raw.max_in_flight, v, err))
        model->max_in_flight = static_cast<int>(std::min<std::int64_t>(std::get<std::int64_t>(v), 1 << 20));
      else
        sink_.error(loc_of(*raw.max_in_flight_file, raw.max_in_flight),
                    "max_in_flight must be an integer >= 1, got " + shown_value(raw.max_in_flight));
    }
    if (model->nodes.empty() && !sink_.failed()) {
      const bool at_key = raw.nodes_key.IsDefined() && !raw.files.empty();
      sink_.error(at_key ? loc_of(*raw.files.front(), raw.nodes_key) : SourceLoc{model->file, 0, 0},
                  "graph '" + model->name + "' has no nodes");
    }
    return model;
  }

 private:
  struct Override {
    std::string node, param, value_text;
    bool used = false;
    std::string where() const { return "--set '" + node + "." + param + "=" + value_text + "': "; }
  };

  void parse_overrides(const LoadOptions& options) {
    for (const auto& o : options.overrides) {
      const auto eq = o.find('=');
      const auto dot = o.substr(0, eq).find('.');
      if (eq == std::string::npos || dot == std::string::npos || !valid_name(o.substr(0, dot)) ||
          !valid_name(o.substr(dot + 1, eq - dot - 1))) {
        sink_.error({kCommandLine, 0, 0}, "--set '" + o + "': expected NODE.PARAM=VALUE");
        continue;
      }
      overrides_.push_back({o.substr(0, dot), o.substr(dot + 1, eq - dot - 1), o.substr(eq + 1)});
    }
  }

  void nodes(const RawGraph& raw, GraphModel& model) {
    std::map<std::string, SourceLoc> seen;
    for (const RawNode& rn : raw.nodes) {
      const SourceLoc nloc = loc_of(*rn.file, rn.key);
      bool keep = true;
      if (!valid_name(rn.name)) {
        // Still checked, and kept so that edges naming it do not cascade into "unknown node".
        sink_.error(nloc, "invalid node name '" + rn.name + "': use letters, digits and '_' (not starting with a digit)");
      } else if (auto it = seen.find(rn.name); it != seen.end()) {
        sink_.error(nloc, "duplicate node name '" + rn.name + "' (first declared at " + loc_short(it->second) + ")");
        keep = false;  // edges resolve to the first; this one's body is still checked
      }
      if (keep) {
        seen[rn.name] = nloc;
        node_names_.push_back(rn.name);
      }
      NodeModel nm;
      nm.name = rn.name;
      nm.loc = nloc;
      nm.base_dir = rn.file->dir;
      node(*rn.file, rn, nm);
      if (keep) model.nodes.push_back(std::move(nm));
    }
    for (const auto& o : overrides_)
      if (!o.used && !seen.count(o.node))
        sink_.error({kCommandLine, 0, 0}, o.where() + "unknown node '" + o.node + "'" + did_you_mean(o.node, node_names_));
  }

  // The node's body; leaves nm.entry null when the type is unusable.
  void node(const SourceFile& f, const RawNode& rn, NodeModel& nm) {
    const std::string who = "node '" + rn.name + "': ";
    if (!rn.body.IsMap()) {
      const bool has_value = rn.body.IsDefined() && !rn.body.IsNull();
      std::string hint;
      if (rn.body.IsScalar() && reg_.find(rn.body.Scalar())) hint = " (write {type: " + rn.body.Scalar() + "})";
      sink_.error(has_value ? loc_of(f, rn.body) : nm.loc,
                  who + "expected a map like {type: TYPE, params: {...}}, got " + shown_value(rn.body) + hint);
      return;
    }
    check_keys(f, rn.body, kNodeKeys, who, sink_);
    const YAML::Node type = field(rn.body, "type", kNodeKeys);
    if (!type) {
      sink_.error(nm.loc, "node '" + rn.name + "' has no 'type'");
      return;
    }
    if (!type.IsScalar() || type.Scalar().empty()) {
      sink_.error(loc_of(f, type), who + "'type' must be a node type name, got " + shown_value(type));
      return;
    }
    nm.type = type.Scalar();
    nm.entry = reg_.find(nm.type);
    if (!nm.entry) {
      std::string hint = did_you_mean(nm.type, reg_.type_names());
      if (hint.empty()) hint = "; 'graspflow plugins' lists the node types found";
      sink_.error(loc_of(f, type), who + "unknown node type '" + nm.type + "'" + hint);
      return;
    }
    nm.on_error = nm.contract().on_error();
    params(f, rn, nm);
    parse_on_error(f, field(rn.body, "on_error", kNodeKeys), who, nm, sink_);
    parse_sync(f, field(rn.body, "sync", kNodeKeys), who, nm, sink_);
  }

  void params(const SourceFile& f, const RawNode& rn, NodeModel& nm) {
    const Contract& c = nm.contract();
    const std::string who = "node '" + rn.name + "': ";
    std::vector<std::string> names;
    for (const auto& p : c.params()) names.push_back(p.name);
    std::map<std::string, ParamValue> values;
    std::set<std::string> given;  // set (even if wrongly) or misspelled: never "required ... is not set"
    auto unknown = [&](const std::string& k) {
      const std::string best = closest_match(k, names);
      if (!best.empty()) given.insert(best);
      const std::string hint = best.empty() ? " (" + list_or_none(names, "parameters") + ")" : " (did you mean '" + best + "'?)";
      return who + "unknown parameter '" + k + "' for type '" + nm.type + "'" + hint;
    };
    const YAML::Node p = field(rn.body, "params", kNodeKeys);
    if (p && !p.IsNull() && !p.IsMap()) {
      sink_.error(loc_of(f, p), who + "'params' must be a map of parameter name to value, got " + shown_value(p));
      given.insert(names.begin(), names.end());
    } else if (p && p.IsMap()) {
      std::set<std::string> seen_keys;
      for (auto it = p.begin(); it != p.end(); ++it) {
        const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string();
        const ParamSpec* spec = c.find_param(k);
        if (!spec) {
          sink_.error(loc_of(f, it->first), unknown(k));
          continue;
        }
        if (!seen_keys.insert(k).second) {
          sink_.error(loc_of(f, it->first), who + "parameter '" + k + "' is set twice");
          continue;
        }
        given.insert(k);
        ParamValue v;
        std::string err;
        int bad = -1;
        if (parse_param(*spec, it->second, v, err, &bad)) values[k] = std::move(v);
        else sink_.error(param_loc(f, it->second, bad), who + "parameter '" + k + "' " + err);
      }
    }
    for (auto& o : overrides_) {
      if (o.node != rn.name) continue;
      o.used = true;
      const ParamSpec* spec = c.find_param(o.param);
      if (!spec) {
        sink_.error({kCommandLine, 0, 0}, o.where() + unknown(o.param));
        continue;
      }
      given.insert(o.param);
      YAML::Node loaded;
      try {
        loaded = YAML::Load(o.value_text);
      } catch (const YAML::Exception& e) {
        sink_.error({kCommandLine, 0, 0}, o.where() + "malformed value: " + e.msg);
        continue;
      }
      // A string parameter takes the text as written, even when it would parse as a list or map.
      const YAML::Node value = spec->type == ParamType::String && !loaded.IsScalar() ? YAML::Node(o.value_text) : loaded;
      ParamValue v;
      std::string err;
      if (parse_param(*spec, value, v, err)) values[o.param] = std::move(v);
      else sink_.error({kCommandLine, 0, 0}, o.where() + who + "parameter '" + o.param + "' " + err);
    }
    for (const auto& spec : c.params()) {
      if (values.count(spec.name)) continue;
      if (spec.default_value) values[spec.name] = *spec.default_value;
      else if (!given.count(spec.name))
        sink_.error(nm.loc, who + "required parameter '" + spec.name + "' (" + to_string(spec.type) + ") is not set");
    }
    nm.params = Params(std::move(values));
  }

  // Resolves one side of an edge; reports unknown nodes and ports at their columns.
  bool endpoint(const SourceFile& f, const YAML::Node& scalar, const Endpoint& e, bool output,
                const std::string& edge_text, GraphModel& model, int& node, int& port) {
    const std::string who = "edge '" + edge_text + "': ";
    auto& named = output ? named_outputs_ : named_inputs_;
    auto& loose = output ? loose_outputs_ : loose_inputs_;
    auto it = std::find_if(model.nodes.begin(), model.nodes.end(), [&](const NodeModel& n) { return n.name == e.node; });
    if (it == model.nodes.end()) {
      const std::string best = closest_match(e.node, node_names_);
      if (!best.empty()) named.insert({best, e.port});  // what the user most likely meant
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
      if (best.empty()) loose.insert(e.node);  // cannot tell which port was meant
      else named.insert({e.node, best});
      sink_.error(loc_of(f, scalar, e.port_offset),
                  who + "node '" + e.node + "' (type '" + it->type + "') has no " + (output ? "output" : "input") + " '" +
                      e.port + "' (" + (best.empty() ? "" : "did you mean '" + best + "'? ") +
                      list_or_none(names, output ? "outputs" : "inputs") + ")");
      return false;
    }
    port = static_cast<int>(p - names.begin());
    return true;
  }

  // Every "name.port" in a malformed edge counts as connected: the edge's own error says enough.
  void mention(const std::string& text) {
    for (std::size_t i = 0; i < text.size();) {
      if (!is_word_char(text[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && (is_word_char(text[j]) || text[j] == '.')) ++j;
      const Endpoint e = split_endpoint(text.substr(i, j - i), 0);
      if (e.ok) {
        named_inputs_.insert({e.node, e.port});
        named_outputs_.insert({e.node, e.port});
      }
      i = j;
    }
  }

  void edges(const RawGraph& raw, GraphModel& model) {
    std::map<std::pair<int, int>, std::size_t> inputs_taken;  // -> index in `out`
    std::vector<EdgeModel> out;
    for (const RawItem& item : raw.edges) {
      const SourceFile& f = *item.file;
      const YAML::Node& n = item.node;
      EdgeModel em;
      em.loc = loc_of(f, n);
      const bool is_map = n.IsMap();
      const YAML::Node from_n = is_map ? field(n, "from", kEdgeKeys) : n;
      const YAML::Node to_n = is_map ? field(n, "to", kEdgeKeys) : n;
      Endpoint from, to;
      bool keep = true;
      if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        em.text = s;
        const auto arrow = s.find("->");
        if (arrow == std::string::npos) {
          sink_.error(em.loc, "edge '" + s + "' is malformed: expected 'node.port -> node.port'");
          mention(s);
          continue;
        }
        from = split_endpoint(s.substr(0, arrow), 0);
        to = split_endpoint(s.substr(arrow + 2), static_cast<int>(arrow + 2));
        for (const Endpoint* e : {&from, &to})
          if (!e->ok)
            sink_.error(loc_of(f, n, e->node_offset), "edge '" + s + "': expected 'node.port' " +
                                                          (e == &from ? "before" : "after") + " '->', got '" + e->text + "'");
        if (!from.ok || !to.ok) {
          mention(s);
          continue;
        }
      } else if (is_map) {
        keep = check_keys(f, n, kEdgeKeys, "edge: ", sink_);
        if (!from_n || !to_n || !from_n.IsScalar() || !to_n.IsScalar()) {
          sink_.error(em.loc, "edge needs 'from: node.port' and 'to: node.port'");
          for (const YAML::Node* side : {&from_n, &to_n})
            if (side->IsDefined() && side->IsScalar()) mention(side->Scalar());
          continue;
        }
        em.text = from_n.Scalar() + " -> " + to_n.Scalar();
        from = split_endpoint(from_n.Scalar(), 0);
        to = split_endpoint(to_n.Scalar(), 0);
        for (const Endpoint* e : {&from, &to})
          if (!e->ok)
            sink_.error(loc_of(f, e == &from ? from_n : to_n), "edge '" + em.text + "': '" + (e == &from ? "from" : "to") +
                                                                   "' must be 'node.port', got '" + e->text + "'");
        if (!from.ok || !to.ok) {
          mention(em.text);
          continue;
        }
        keep = parse_edge_options(f, n, em, sink_) && keep;  // its endpoints are still checked below
      } else {
        sink_.error(em.loc, "edge must be 'node.port -> node.port' or a map {from, to, queue, policy, back_edge}");
        continue;
      }
      named_inputs_.insert({to.node, to.port});
      named_outputs_.insert({from.node, from.port});  // even if this edge is invalid: no cascade of "not connected"
      const bool ok_from = endpoint(f, from_n, from, true, em.text, model, em.from, em.from_port);
      const bool ok_to = endpoint(f, to_n, to, false, em.text, model, em.to, em.to_port);
      if (!ok_from || !ok_to || !keep) continue;
      const PortSpec& op = model.nodes[em.from].contract().outputs()[em.from_port];
      const PortSpec& ip = model.nodes[em.to].contract().inputs()[em.to_port];
      if (!types_compatible(op.type, ip.type)) {
        sink_.error(em.loc, "edge '" + em.text + "': type mismatch: output '" + from.node + "." + from.port + "' is " +
                                op.type.name() + " but input '" + to.node + "." + to.port + "' is " + ip.type.name());
        continue;
      }
      const auto key = std::make_pair(em.to, em.to_port);
      if (auto it = inputs_taken.find(key); it != inputs_taken.end()) {
        const EdgeModel& first = out[it->second];
        sink_.error(em.loc, "edge '" + em.text + "': input '" + to.node + "." + to.port + "' is already connected by '" +
                                first.text + "' (" + loc_short(first.loc) + ")");
        continue;
      }
      inputs_taken[key] = out.size();
      out.push_back(em);
    }
    model.edges = std::move(out);
  }

  void connectivity(GraphModel& model) {
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
      const NodeModel& nm = model.nodes[i];
      if (!nm.entry) continue;
      auto connected = [&](bool output, std::size_t p) {
        return std::any_of(model.edges.begin(), model.edges.end(), [&](const EdgeModel& e) {
          return output ? e.from == static_cast<int>(i) && e.from_port == static_cast<int>(p)
                        : e.to == static_cast<int>(i) && e.to_port == static_cast<int>(p);
        });
      };
      const auto& ins = nm.contract().inputs();
      for (std::size_t p = 0; p < ins.size() && !loose_inputs_.count(nm.name); ++p)
        if (!ins[p].optional && !connected(false, p) && !named_inputs_.count({nm.name, ins[p].name}))
          sink_.error(nm.loc, "node '" + nm.name + "': required input '" + ins[p].name + "' (" + ins[p].type.name() +
                                  ") is not connected");
      // A node with inputs of which none is connected would run as a source that never ends.
      bool any_input = false;
      for (std::size_t p = 0; p < ins.size(); ++p) any_input = any_input || connected(false, p);
      const bool all_optional = std::all_of(ins.begin(), ins.end(), [](const PortSpec& in) { return in.optional; });
      if (!ins.empty() && all_optional && !any_input && !loose_inputs_.count(nm.name) &&
          std::none_of(ins.begin(), ins.end(), [&](const PortSpec& in) { return named_inputs_.count({nm.name, in.name}); }))
        sink_.error(nm.loc, "node '" + nm.name + "': none of its inputs is connected (inputs: " +
                                join([&] {
                                  std::vector<std::string> names;
                                  for (const auto& in : ins) names.push_back(in.name);
                                  return names;
                                }()) +
                                ")");
      const auto& outs = nm.contract().outputs();
      for (std::size_t p = 0; p < outs.size() && !loose_outputs_.count(nm.name); ++p)
        if (!connected(true, p) && !named_outputs_.count({nm.name, outs[p].name}))
          sink_.warning(nm.loc, "node '" + nm.name + "': output '" + outs[p].name + "' is not connected");
    }
  }

  // Kahn's algorithm over forward edges gives the order; when nodes are left over, a DFS prints
  // every cycle it closes (each DFS back-edge is one cycle), so that all of them get fixed at once.
  void topology(GraphModel& model) {
    const int n = static_cast<int>(model.nodes.size());
    std::vector<std::vector<int>> succ(n);
    std::vector<int> indeg(n, 0);
    for (const auto& e : model.edges) {
      if (e.back_edge) continue;
      succ[e.from].push_back(e.to);
      ++indeg[e.to];
    }
    std::vector<int> order, ready, left = indeg;
    for (int i = 0; i < n; ++i)
      if (left[i] == 0) ready.push_back(i);
    while (!ready.empty()) {
      std::sort(ready.begin(), ready.end(), std::greater<int>());  // declaration order among ties
      const int u = ready.back();
      ready.pop_back();
      order.push_back(u);
      for (int v : succ[u])
        if (--left[v] == 0) ready.push_back(v);
    }
    if (static_cast<int>(order.size()) == n) {
      model.topo_order = order;
      return;
    }
    std::vector<int> state(n, 0), stack;  // 0 unseen, 1 on the DFS stack, 2 done
    std::function<void(int)> dfs = [&](int u) {
      state[u] = 1;
      stack.push_back(u);
      for (int v : succ[u]) {
        if (state[v] == 1) {
          std::vector<std::string> names;
          for (auto it = std::find(stack.begin(), stack.end(), v); it != stack.end(); ++it)
            names.push_back(model.nodes[*it].name);
          names.push_back(model.nodes[v].name);
          const EdgeModel* closing = nullptr;
          for (const auto& e : model.edges)
            if (!e.back_edge && e.from == u && e.to == v) closing = &e;
          sink_.error(closing ? closing->loc : model.nodes[v].loc,
                      "cycle without a back edge: " + join(names, " -> ") +
                          " (mark the edge that carries a value to the next frame with 'back_edge: true')");
        } else if (state[v] == 0) {
          dfs(v);
        }
      }
      stack.pop_back();
      state[u] = 2;
    };
    for (int i = 0; i < n; ++i)
      if (left[i] > 0 && state[i] == 0) dfs(i);
  }

  const PluginRegistry& reg_;
  DiagnosticSink& sink_;
  std::vector<Override> overrides_;
  std::vector<std::string> node_names_;
  // Ports that an edge names (even an invalid one), and nodes with an edge to a port that does
  // not exist: neither gets a "not connected" diagnostic on top of the edge's own error.
  std::set<std::pair<std::string, std::string>> named_inputs_, named_outputs_;
  std::set<std::string> loose_inputs_, loose_outputs_;
};

LoadedGraph finish(const RawGraph& raw, DiagnosticSink& sink, const PluginRegistry& registry,
                   const LoadOptions& options) {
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

// Loading never throws: a YAML or internal exception that escapes the checks above is a loader
// bug, reported as a diagnostic (the fuzzer treats "internal error" as a crash).
template <class Parse>
LoadedGraph load(const std::string& shown, Parse parse, const PluginRegistry& registry, const LoadOptions& options) {
  RawGraph raw;
  DiagnosticSink sink;
  try {
    parse(raw, sink);
    return finish(raw, sink, registry, options);
  } catch (const std::exception& e) {
    Diagnostic d;
    d.loc.file = shown;
    d.message = std::string("internal error: ") + e.what();
    LoadedGraph out;
    out.diagnostics = sink.list;
    out.diagnostics.push_back(d);
    return out;
  }
}

}  // namespace

LoadedGraph load_graph_file(const std::string& path, const PluginRegistry& registry, const LoadOptions& options) {
  return load(path, [&](RawGraph& raw, DiagnosticSink& sink) { parse_graph_file(path, raw, sink); }, registry, options);
}

LoadedGraph load_graph_text(const std::string& yaml, const std::string& display_name, const PluginRegistry& registry,
                            const LoadOptions& options, const std::string& base_dir) {
  return load(display_name, [&](RawGraph& raw, DiagnosticSink& sink) { parse_graph_text(yaml, display_name, base_dir, raw, sink); },
              registry, options);
}

}  // namespace graspflow
