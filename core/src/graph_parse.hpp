// Stage 1 of loading a graph: read the YAML file and its includes into raw, located pieces.
// Stage 2 (graph_validate.cpp) checks them against the plugin contracts.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "yaml_source.hpp"

namespace graspflow::detail {

struct RawNode {
  std::string name;
  YAML::Node key;   // the name, for its location
  YAML::Node body;
  const SourceFile* file = nullptr;
};

struct RawItem {  // an edge or a frame entry
  YAML::Node node;
  const SourceFile* file = nullptr;
};

struct RawGraph {
  std::vector<std::unique_ptr<SourceFile>> files;  // root first, then includes
  std::string name, description;
  std::vector<RawNode> nodes;
  std::vector<RawItem> edges, frames;
  YAML::Node nodes_key;  // the root file's `nodes:` value (where "no nodes" points)
  YAML::Node max_in_flight;
  const SourceFile* max_in_flight_file = nullptr;
};

// Parses a graph from `text` (shown as `display_path`), following includes relative to
// `base_dir`. Problems go to `sink`; whatever could be read is kept.
void parse_graph_text(const std::string& text, const std::string& display_path, const std::string& base_dir,
                      RawGraph& out, DiagnosticSink& sink);
// Same, reading the file first. A file that cannot be read is reported as "PATH: error: ...".
void parse_graph_file(const std::string& path, RawGraph& out, DiagnosticSink& sink);

}  // namespace graspflow::detail
