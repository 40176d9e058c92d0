// Helpers shared by the graph loader's stages: YAML files with their text (for precise
// columns), locations of YAML nodes, and diagnostics collection.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow::detail {

struct SourceFile {
  std::string path;     // as shown in diagnostics
  std::string dir;      // directory for relative includes and node paths
  std::string text;
};

// Location of a YAML node, 1-based. `offset` moves into a scalar (e.g. to a port name); quotes
// around the scalar are skipped.
inline SourceLoc loc_of(const SourceFile& file, const YAML::Node& node, int offset = 0) {
  SourceLoc loc{file.path, 0, 0};
  if (!node.IsDefined()) return loc;
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return loc;
  loc.line = m.line + 1;
  loc.col = m.column + 1 + offset;
  if (m.pos >= 0 && static_cast<std::size_t>(m.pos) < file.text.size()) {
    const char c = file.text[static_cast<std::size_t>(m.pos)];
    if ((c == '"' || c == '\'') && node.IsScalar()) loc.col += 1;
  }
  return loc;
}

class DiagnosticSink {
 public:
  void error(const SourceLoc& loc, std::string message) {
    list.push_back({Diagnostic::Severity::Error, loc, std::move(message)});
  }
  void warning(const SourceLoc& loc, std::string message) {
    list.push_back({Diagnostic::Severity::Warning, loc, std::move(message)});
  }
  bool failed() const { return has_errors(list); }
  std::vector<Diagnostic> list;
};

// " (did you mean 'x'?)" or "".
inline std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closest_match(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

inline std::string loc_short(const SourceLoc& loc) {
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col);
}

}  // namespace graspflow::detail
