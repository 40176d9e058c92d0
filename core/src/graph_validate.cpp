// Stage 2 of loading: check the raw graph against the registry's contracts and build the model.
// Every problem is reported (not only the first) with the file, line and column it comes from;
// a problem that makes later checks meaningless (a misspelled port) silences those checks for
// what it touches, so that one mistake gives one error. This file: --set overrides, graph
// arguments, resources, nodes, parameters and the resources they name; graph_edges.cpp: edges.
//
// yaml-cpp pitfall: `node = other` on a YAML::Node that already refers to something rewrites the
// referred node in the document, and `const` lookups of missing keys return nodes that throw when
// used. This file therefore never assigns YAML::Node variables and checks each lookup before use.
#include <boost/filesystem.hpp>
#include <map>
#include <set>
#include <tuple>

#include "frames_parse.hpp"
#include "graph_record.hpp"
#include "graph_split.hpp"
#include "graph_validate.hpp"
#include "param_parse.hpp"

namespace graspflow {
using namespace detail;

namespace {
namespace fs = boost::filesystem;

const std::vector<std::string> kNodeKeys = {"type", "params", "on_error", "sync", "process"};
const std::vector<std::string> kResourceKeys = {"type", "params"};
const std::string kCommandLine = "<command line>";

// A node or a resource while its parameters are checked.
struct Owner {
  std::string name, type;
  std::string who;  // "node 'x': " or "resource 'x': "
  SourceLoc loc;
  const SourceFile* file = nullptr;
  const Contract* contract = nullptr;
  const std::vector<std::string>* keys = nullptr;  // allowed keys of the body
  Params params;
  std::map<std::string, SourceLoc> value_locs;  // where each parameter's value was written
};

// ${name} in a scalar or in the scalars of a list, replaced by graph arguments. `changed` tells
// whether the result differs from `value` (and so lost its positions).
YAML::Node with_args(const YAML::Node& value, std::map<std::string, RawArg>& args, bool& changed, std::string& error) {
  changed = false;
  auto one = [&](const YAML::Node& n, YAML::Node& out) {
    if (!n.IsScalar() || n.Scalar().find("${") == std::string::npos) return true;
    std::string text;
    if (!substitute_args(n.Scalar(), args, text, error)) return false;
    out = YAML::Node(text);
    changed = true;
    return true;
  };
  if (value.IsScalar()) {
    YAML::Node out;
    if (!one(value, out)) return {};
    return changed ? out : value;
  }
  if (!value.IsSequence()) return value;
  YAML::Node seq(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < value.size(); ++i) {
    YAML::Node element;
    const bool before = changed;
    changed = false;
    if (!one(value[i], element)) return {};
    seq.push_back(changed ? element : value[i]);
    changed = changed || before;
  }
  return changed ? seq : value;
}

class Validator {
 public:
  Validator(const PluginRegistry& reg, DiagnosticSink& sink, const LoadOptions& options, RawGraph& raw)
      : reg_(reg), sink_(sink), options_(options), raw_(raw) {}

  std::shared_ptr<GraphModel> build() {
    auto model = std::make_shared<GraphModel>();
    model->name = raw_.name;
    model->description = raw_.description;
    model->file = raw_.files.empty() ? std::string() : raw_.files.front()->path;
    parse_overrides();
    resources(*model);
    nodes(*model);
    for (const auto& o : overrides_)
      if (!o.used && !names_.count(o.target))
        sink_.error({kCommandLine, 0, 0}, o.where() + "unknown node or resource '" + o.target + "'" +
                                              did_you_mean(o.target, declared_names()));
    resolve_resource_references(*model, reg_, value_locs_, sink_);
    check_edges(raw_, *model, node_names_, options_.warn_all_outputs, sink_);
    for (const auto& f : raw_.frames) {
      if (f.node.IsMap() && f.node["tf"]) tf_source(*f.file, f.node, *model);
      else add_frame(*f.file, f.node, model->frames, sink_);
    }
    if (raw_.max_in_flight_file) {
      ParamSpec spec = option_spec("max_in_flight", ParamType::Int, 1.0);
      ParamValue v;
      std::string err;
      if (parse_param(spec, raw_.max_in_flight, v, err))
        model->max_in_flight = static_cast<int>(std::min<std::int64_t>(std::get<std::int64_t>(v), 1 << 20));
      else
        sink_.error(loc_of(*raw_.max_in_flight_file, raw_.max_in_flight),
                    "max_in_flight must be an integer >= 1, got " + shown_value(raw_.max_in_flight));
    }
    for (const auto& [name, arg] : raw_.args)
      if (arg.from_command_line && !arg.declared && !arg.used) {
        std::vector<std::string> args;
        for (const auto& [n, a] : raw_.args)
          if (a.declared) args.push_back(n);
        sink_.error({kCommandLine, 0, 0}, "--set '" + name + "=" + arg.value + "': the graph has no argument '" + name + "'" +
                                              did_you_mean(name, args) +
                                              (args.empty() ? "" : " (arguments: " + join(args) + ")") +
                                              "; a parameter is set with NODE.PARAM=VALUE");
      }
    if (model->nodes.empty() && !sink_.failed()) {
      const bool at_key = raw_.nodes_key.IsDefined() && !raw_.files.empty();
      sink_.error(at_key ? loc_of(*raw_.files.front(), raw_.nodes_key) : SourceLoc{model->file, 0, 0},
                  "graph '" + model->name + "' has no nodes");
    }
    if (!sink_.failed() && (!options_.process.empty() || options_.check_processes)) {
      if (check_crossings(*model, reg_, options_.transport, !options_.process.empty(), sink_) && !options_.process.empty())
        model = split_for_process(*model, options_.process, reg_, options_.transport, sink_);
    }
    if (model && !sink_.failed() && !options_.replay_bag.empty())
      model = replace_sources(*model, options_.replay_bag, reg_, options_.transport, sink_);
    if (model && !sink_.failed() && !options_.record_bag.empty())
      model = add_recorders(*model, options_.record_bag, options_.record_ports, reg_, options_.transport, sink_);
    return model;
  }

 private:
  // `- {tf: RESOURCE}`: a resource that provides changing transforms (TransformSource).
  void tf_source(const SourceFile& f, const YAML::Node& entry, GraphModel& model) {
    if (!check_keys(f, entry, {"tf"}, "frame: ", sink_)) return;
    const YAML::Node name = entry["tf"];
    if (!name.IsScalar() || name.Scalar().empty()) {
      sink_.error(loc_of(f, name), "frame 'tf' must name a resource that provides transforms (e.g. type ros_tf)");
      return;
    }
    std::vector<std::string> names;
    for (std::size_t i = 0; i < model.resources.size(); ++i) {
      const ResourceModel& r = model.resources[i];
      names.push_back(r.name);
      if (r.name != name.Scalar()) continue;
      if (r.provides != TypeId::of<TransformSource>()) {
        sink_.error(loc_of(f, name), "frame 'tf': resource '" + r.name + "' (type '" + r.type + "') provides " +
                                         r.provides.name() + ", not transforms (" + TypeId::of<TransformSource>().name() + ")");
        return;
      }
      model.tf_sources.push_back(static_cast<int>(i));
      return;
    }
    sink_.error(loc_of(f, name), "frame 'tf': unknown resource '" + name.Scalar() + "'" + did_you_mean(name.Scalar(), names));
  }

  struct Override {
    std::string target, param, value_text;
    bool used = false;
    std::string where() const { return "--set '" + target + "." + param + "=" + value_text + "': "; }
  };

  // NODE.PARAM=VALUE and RESOURCE.PARAM=VALUE; ARG=VALUE went to the parser (load()).
  void parse_overrides() {
    for (const auto& o : options_.overrides) {
      const auto eq = o.find('=');
      const auto dot = o.substr(0, eq).find('.');
      if (eq != std::string::npos && dot == std::string::npos) continue;  // an argument
      if (eq == std::string::npos || !valid_name(o.substr(0, dot)) || !valid_name(o.substr(dot + 1, eq - dot - 1))) {
        sink_.error({kCommandLine, 0, 0}, "--set '" + o + "': expected NODE.PARAM=VALUE or ARGUMENT=VALUE");
        continue;
      }
      overrides_.push_back({o.substr(0, dot), o.substr(dot + 1, eq - dot - 1), o.substr(eq + 1)});
    }
  }

  std::vector<std::string> declared_names() const {
    std::vector<std::string> out;
    for (const auto& kv : names_) out.push_back(kv.first);
    return out;
  }

  // Nodes and resources share one namespace (--set and error messages name them alike). False
  // for a duplicate, which is then checked but not kept.
  bool claim(const RawNode& rn, const SourceLoc& loc, const std::string& what) {
    if (!valid_name(rn.name)) {
      sink_.error(loc, "invalid " + what + " name '" + rn.name + "': use letters, digits and '_' (not starting with a digit)");
    } else if (auto it = names_.find(rn.name); it != names_.end()) {
      const std::string& other = kinds_[rn.name];
      if (other == what) {
        sink_.error(loc, "duplicate " + what + " name '" + rn.name + "' (first declared at " + loc_short(it->second) + ")");
        return false;
      }
      // Kept, so that the edges naming the node do not cascade into "unknown node".
      sink_.error(loc, what + " name '" + rn.name + "' is already the name of a " + other + " (" + loc_short(it->second) +
                           "); nodes and resources share one namespace");
      return true;
    }
    names_[rn.name] = loc;
    kinds_[rn.name] = what;
    return true;
  }

  // ------------------------------------------------------------ resources
  void resources(GraphModel& model) {
    for (const RawNode& rn : raw_.resources) {
      const SourceLoc loc = loc_of(*rn.file, rn.key);
      if (options_.resources.count(rn.name)) continue;  // the program's object replaces it
      const bool keep = claim(rn, loc, "resource");
      ResourceModel rm;
      rm.name = rn.name;
      rm.loc = loc;
      rm.base_dir = rn.file->dir;
      resource(rn, rm);
      if (keep) model.resources.push_back(std::move(rm));
    }
    for (const auto& [name, object] : options_.resources) {
      ResourceModel rm;
      rm.name = name;
      rm.type = "<given by the program>";
      rm.loc = {"<program>", 0, 0};
      rm.provides = object.type;
      rm.given = object;
      names_[name] = rm.loc;
      model.resources.push_back(std::move(rm));
    }
  }

  void resource(const RawNode& rn, ResourceModel& rm) {
    const SourceFile& f = *rn.file;
    const std::string who = "resource '" + rn.name + "': ";
    if (!rn.body.IsMap()) {
      sink_.error(rn.body.IsDefined() && !rn.body.IsNull() ? loc_of(f, rn.body) : rm.loc,
                  who + "expected a map like {type: TYPE, params: {...}}, got " + shown_value(rn.body));
      return;
    }
    check_keys(f, rn.body, kResourceKeys, who, sink_);
    const YAML::Node type = field(rn.body, "type", kResourceKeys);
    if (!type || !type.IsScalar() || type.Scalar().empty()) {
      sink_.error(type ? loc_of(f, type) : rm.loc, who + "needs 'type', a resource type name");
      return;
    }
    rm.type = type.Scalar();
    rm.entry = reg_.find_resource(rm.type);
    if (!rm.entry) {
      std::string hint = did_you_mean(rm.type, reg_.resource_type_names());
      if (reg_.find(rm.type)) hint = " ('" + rm.type + "' is a node type: declare it under 'nodes:')";
      else if (hint.empty()) hint = "; 'graspflow plugins' lists the resource types found";
      sink_.error(loc_of(f, type), who + "unknown resource type '" + rm.type + "'" + hint);
      return;
    }
    rm.provides = rm.entry->contract.provided();
    Owner o{rn.name, rm.type, who, rm.loc, &f, &rm.entry->contract, &kResourceKeys, {}, {}};
    params(rn, o);
    rm.params = std::move(o.params);
    value_locs_[rn.name] = std::move(o.value_locs);
  }

  // ------------------------------------------------------------ nodes
  void nodes(GraphModel& model) {
    for (const RawNode& rn : raw_.nodes) {
      const SourceLoc nloc = loc_of(*rn.file, rn.key);
      const bool keep = claim(rn, nloc, "node");
      if (keep) node_names_.push_back(rn.name);
      NodeModel nm;
      nm.name = rn.name;
      nm.loc = nloc;
      nm.base_dir = rn.file->dir;
      node(rn, nm);
      if (keep) model.nodes.push_back(std::move(nm));
    }
  }

  // The node's body; leaves nm.entry null when the type is unusable.
  void node(const RawNode& rn, NodeModel& nm) {
    const SourceFile& f = *rn.file;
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
      if (reg_.find_resource(nm.type)) hint = " ('" + nm.type + "' is a resource type: declare it under 'resources:')";
      else if (hint.empty()) hint = "; 'graspflow plugins' lists the node types found";
      sink_.error(loc_of(f, type), who + "unknown node type '" + nm.type + "'" + hint);
      return;
    }
    nm.on_error = nm.contract().on_error();
    Owner o{rn.name, nm.type, who, nm.loc, &f, &nm.contract(), &kNodeKeys, {}, {}};
    params(rn, o);
    nm.params = std::move(o.params);
    value_locs_[rn.name] = std::move(o.value_locs);
    parse_on_error(f, field(rn.body, "on_error", kNodeKeys), who, nm, sink_);
    parse_sync(f, field(rn.body, "sync", kNodeKeys), who, nm, sink_);
    if (const YAML::Node proc = field(rn.body, "process", kNodeKeys)) {
      if (proc.IsScalar() && !proc.Scalar().empty() && proc.Scalar().find_first_of(" /:.") == std::string::npos)
        nm.process = proc.Scalar();
      else
        sink_.error(loc_of(f, proc), who + "'process' must be a process name (no spaces, '/', ':' or '.'), got " +
                                         shown_value(proc));
    }
  }

  // ------------------------------------------------------------ parameters
  // Input files and directories (for a list of strings, each element): resolved against the
  // declaring file's directory (a --set value against the current directory) and checked to exist.
  bool resolve_path(const ParamSpec& spec, const std::string& base_dir, ParamValue& v, std::string& err) {
    if (spec.path == PathKind::None) return true;
    if (auto* list = std::get_if<std::vector<std::string>>(&v)) {  // a list of files: each one
      for (std::string& s : *list)
        if (!resolve_one(spec, base_dir, s, err)) return false;
      return true;
    }
    if (!std::holds_alternative<std::string>(v)) return true;
    return resolve_one(spec, base_dir, std::get<std::string>(v), err);
  }
  bool resolve_one(const ParamSpec& spec, const std::string& base_dir, std::string& s, std::string& err) {
    if (s.empty()) return true;
    fs::path p(s);
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
    p = p.lexically_normal();
    boost::system::error_code ec;
    const bool is_file = spec.path == PathKind::File;
    const bool ok = is_file ? fs::is_regular_file(p, ec) : fs::is_directory(p, ec);
    if (!ok) {
      const bool other = fs::exists(p, ec);
      err = std::string(is_file ? "file" : "directory") + " '" + s + "' " +
            (other ? (is_file ? "is not a regular file" : "is not a directory") : "not found") + " (looked for " +
            p.string() + ")";
      return false;
    }
    s = p.string();
    return true;
  }

  void params(const RawNode& rn, Owner& o) {
    const Contract& c = *o.contract;
    const SourceFile& f = *o.file;
    std::vector<std::string> names;
    for (const auto& p : c.params()) names.push_back(p.name);
    std::map<std::string, ParamValue> values;
    std::set<std::string> given;  // set (even if wrongly) or misspelled: never "required ... is not set"
    auto unknown = [&](const std::string& k) {
      const std::string best = closest_match(k, names);
      if (!best.empty()) given.insert(best);
      const std::string hint = best.empty() ? " (" + list_or_none(names, "parameters") + ")" : " (did you mean '" + best + "'?)";
      return o.who + "unknown parameter '" + k + "' for type '" + o.type + "'" + hint;
    };
    const YAML::Node p = field(rn.body, "params", *o.keys);
    if (p && !p.IsNull() && !p.IsMap()) {
      sink_.error(loc_of(f, p), o.who + "'params' must be a map of parameter name to value, got " + shown_value(p));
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
          sink_.error(loc_of(f, it->first), o.who + "parameter '" + k + "' is set twice");
          continue;
        }
        given.insert(k);
        o.value_locs[k] = loc_of(f, it->second);
        bool changed = false;
        std::string err;
        const YAML::Node value = with_args(it->second, raw_.args, changed, err);
        if (!err.empty()) {
          sink_.error(loc_of(f, it->second), o.who + "parameter '" + k + "': " + err);
          continue;
        }
        ParamValue v;
        int bad = -1;
        if (!parse_param(*spec, value, v, err, &bad))
          sink_.error(changed ? loc_of(f, it->second) : param_loc(f, it->second, bad), o.who + "parameter '" + k + "' " + err);
        else if (!resolve_path(*spec, f.dir, v, err))
          sink_.error(loc_of(f, it->second), o.who + "parameter '" + k + "': " + err);
        else values[k] = std::move(v);
      }
    }
    for (auto& ov : overrides_) {
      if (ov.target != o.name) continue;
      ov.used = true;
      const ParamSpec* spec = c.find_param(ov.param);
      if (!spec) {
        sink_.error({kCommandLine, 0, 0}, ov.where() + unknown(ov.param));
        continue;
      }
      given.insert(ov.param);
      o.value_locs[ov.param] = {kCommandLine, 0, 0};
      YAML::Node loaded;
      try {
        loaded = YAML::Load(ov.value_text);
      } catch (const YAML::Exception& e) {
        sink_.error({kCommandLine, 0, 0}, ov.where() + "malformed value: " + e.msg);
        continue;
      }
      // A string parameter takes the text as written, even when it would parse as a list or map.
      const YAML::Node value = spec->type == ParamType::String && !loaded.IsScalar() ? YAML::Node(ov.value_text) : loaded;
      ParamValue v;
      std::string err;
      if (!parse_param(*spec, value, v, err))
        sink_.error({kCommandLine, 0, 0}, ov.where() + o.who + "parameter '" + ov.param + "' " + err);
      else if (!resolve_path(*spec, "", v, err))
        sink_.error({kCommandLine, 0, 0}, ov.where() + o.who + "parameter '" + ov.param + "': " + err);
      else values[ov.param] = std::move(v);
    }
    for (const auto& spec : c.params()) {
      if (values.count(spec.name)) continue;
      if (spec.default_value) {
        ParamValue v = *spec.default_value;
        std::string err;
        if (spec.path != PathKind::None && !resolve_path(spec, f.dir, v, err))
          sink_.error(o.loc, o.who + "parameter '" + spec.name + "' (default): " + err);
        values[spec.name] = std::move(v);
      } else if (!given.count(spec.name)) {
        sink_.error(o.loc, o.who + "required parameter '" + spec.name + "' (" + to_string(spec.type) + ") is not set");
      }
    }
    o.params = Params(std::move(values));
  }

  const PluginRegistry& reg_;
  DiagnosticSink& sink_;
  const LoadOptions& options_;
  RawGraph& raw_;
  std::vector<Override> overrides_;
  std::map<std::string, SourceLoc> names_;  // nodes and resources
  std::map<std::string, std::string> kinds_;  // "node" or "resource"
  std::vector<std::string> node_names_;
  ValueLocations value_locs_;
};

LoadedGraph finish(RawGraph& raw, DiagnosticSink& sink, const PluginRegistry& registry, const LoadOptions& options) {
  LoadedGraph out;
  std::shared_ptr<GraphModel> model;
  if (!raw.files.empty()) model = Validator(registry, sink, options, raw).build();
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
  // ARG=VALUE overrides are graph arguments, known before the files are read (includes use them).
  for (const auto& o : options.overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || o.substr(0, eq).find('.') != std::string::npos) continue;
    const std::string name = o.substr(0, eq);
    if (!valid_name(name)) continue;  // reported with the other overrides
    RawArg& arg = raw.args[name];
    arg.value = o.substr(eq + 1);
    arg.has_value = arg.from_command_line = true;
  }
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
