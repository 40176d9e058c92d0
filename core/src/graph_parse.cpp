#include "graph_parse.hpp"

#include <boost/filesystem.hpp>
#include <fstream>
#include <set>
#include <sstream>

namespace graspflow::detail {
namespace fs = boost::filesystem;

namespace {

const std::vector<std::string> kRootKeys = {"graph", "description", "include", "nodes", "edges", "frames",
                                            "max_in_flight"};
const std::vector<std::string> kFragmentKeys = {"description", "include", "nodes", "edges", "frames"};

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

class Parser {
 public:
  Parser(RawGraph& out, DiagnosticSink& sink) : out_(out), sink_(sink) {}

  // `chain` holds the canonical paths of the files including this one (include cycles).
  void parse(std::unique_ptr<SourceFile> owned, bool is_root, std::vector<std::string> chain) {
    const SourceFile& file = *owned;
    out_.files.push_back(std::move(owned));
    YAML::Node doc;
    try {
      doc = YAML::Load(file.text);
    } catch (const YAML::ParserException& e) {
      sink_.error({file.path, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg);
      return;
    }
    if (!doc.IsMap()) {
      sink_.error({file.path, 1, 1}, is_root ? "a graph file must be a YAML map with 'nodes' and 'edges'"
                                             : "an included file must be a YAML map of nodes, edges and frames");
      return;
    }
    const auto& allowed = is_root ? kRootKeys : kFragmentKeys;
    for (auto it = doc.begin(); it != doc.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string msg = "unknown key '" + key + "'" + did_you_mean(key, allowed);
      if (!is_root && (key == "graph" || key == "max_in_flight"))
        msg = "'" + key + "' belongs in the top-level graph file, not in an included fragment";
      else
        msg += "; allowed: " + join(allowed);
      sink_.error(loc_of(file, it->first), msg);
    }
    if (is_root) {
      if (doc["graph"]) {
        if (doc["graph"].IsScalar()) out_.name = doc["graph"].Scalar();
        else sink_.error(loc_of(file, doc["graph"]), "'graph' must be the graph's name");
      }
      if (doc["description"] && doc["description"].IsScalar()) out_.description = doc["description"].Scalar();
      if (doc["max_in_flight"]) {
        out_.max_in_flight = doc["max_in_flight"];
        out_.max_in_flight_file = &file;
      }
    }
    // Includes first, so that a fragment's nodes come before the edges that use them.
    if (YAML::Node inc = doc["include"]) {
      if (inc.IsScalar()) include(file, inc, chain);
      else if (inc.IsSequence()) {
        for (const auto& item : inc) {
          if (item.IsScalar()) include(file, item, chain);
          else sink_.error(loc_of(file, item), "each 'include' entry must be a file path");
        }
      } else {
        sink_.error(loc_of(file, inc), "'include' must be a file path or a list of paths");
      }
    }
    if (YAML::Node nodes = doc["nodes"]) {
      if (!nodes.IsMap()) {
        if (!nodes.IsNull())
          sink_.error(loc_of(file, nodes), "'nodes' must be a map of node name to {type: ..., params: ...}");
      } else {
        for (auto it = nodes.begin(); it != nodes.end(); ++it)
          out_.nodes.push_back({it->first.Scalar(), it->first, it->second, &file});
      }
    }
    list_of(file, doc["edges"], "edges", "edges must be a list of 'node.port -> node.port' entries", out_.edges);
    list_of(file, doc["frames"], "frames", "frames must be a list of {parent, child, translation, rpy|quaternion}",
            out_.frames);
  }

 private:
  void list_of(const SourceFile& file, const YAML::Node& n, const char*, const char* what,
               std::vector<RawItem>& into) {
    if (!n || n.IsNull()) return;
    if (!n.IsSequence()) {
      sink_.error(loc_of(file, n), what);
      return;
    }
    for (const auto& item : n) into.push_back({item, &file});
  }

  void include(const SourceFile& from, const YAML::Node& item, std::vector<std::string> chain) {
    const std::string rel = item.Scalar();
    fs::path p(rel);
    if (p.is_relative()) p = fs::path(from.dir) / p;
    boost::system::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      sink_.error(loc_of(from, item), "include '" + rel + "' not found (looked for " + p.lexically_normal().string() + ")");
      return;
    }
    const std::string canon = fs::canonical(p, ec).string();
    if (std::find(chain.begin(), chain.end(), canon) != chain.end()) {
      sink_.error(loc_of(from, item), "include cycle: '" + rel + "' is already being included");
      return;
    }
    auto file = std::make_unique<SourceFile>();
    // Show included files by the path the user wrote, relative to where the root file was given.
    file->path = (fs::path(from.dir) / rel).lexically_normal().string();
    if (fs::path(rel).is_absolute()) file->path = rel;
    file->dir = p.parent_path().string();
    if (!read_file(p.string(), file->text)) {
      sink_.error(loc_of(from, item), "include '" + rel + "' cannot be read");
      return;
    }
    chain.push_back(canon);
    parse(std::move(file), false, chain);
  }

  RawGraph& out_;
  DiagnosticSink& sink_;
};

}  // namespace

void parse_graph_text(const std::string& text, const std::string& display_path, const std::string& base_dir,
                      RawGraph& out, DiagnosticSink& sink) {
  auto file = std::make_unique<SourceFile>();
  file->path = display_path;
  file->dir = base_dir.empty() ? "." : base_dir;
  file->text = text;
  std::vector<std::string> chain;
  boost::system::error_code ec;
  const fs::path canon = fs::weakly_canonical(fs::path(display_path), ec);
  if (!ec) chain.push_back(canon.string());
  if (out.name.empty()) out.name = fs::path(display_path).stem().string();
  Parser(out, sink).parse(std::move(file), true, chain);
}

void parse_graph_file(const std::string& path, RawGraph& out, DiagnosticSink& sink) {
  std::string text;
  if (!read_file(path, text)) {
    sink.error({path, 0, 0}, "cannot read graph file");
    return;
  }
  const std::string dir = fs::path(path).parent_path().string();
  parse_graph_text(text, path, dir.empty() ? "." : dir, out, sink);
}

}  // namespace graspflow::detail
