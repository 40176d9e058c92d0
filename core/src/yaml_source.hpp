// Helpers shared by the graph loader's stages: YAML files with their text (for precise
// columns), locations of YAML nodes, and diagnostics collection.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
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


inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

inline std::string loc_short(const SourceLoc& loc) {
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col);
}

inline bool contains(const std::vector<std::string>& items, const std::string& item) {
  return std::find(items.begin(), items.end(), item) != items.end();
}

// Reports keys of `map` that are not in `allowed` (with a did-you-mean) and keys given twice:
// yaml-cpp accepts duplicate keys and `map[key]` silently returns the first one, so a second
// `edges:` section would otherwise vanish without a word. `who` prefixes each message
// ("node 'cam': ", "edge: "); keys in `reported` had their own message already.
// Returns false when something was reported.
inline bool check_keys(const SourceFile& file, const YAML::Node& map, const std::vector<std::string>& allowed,
                       const std::string& who, DiagnosticSink& sink, const std::vector<std::string>& reported = {}) {
  bool ok = true;
  std::vector<std::pair<std::string, SourceLoc>> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
    const SourceLoc loc = loc_of(file, it->first);
    if (contains(reported, key)) {
      ok = false;
      continue;
    }
    if (!contains(allowed, key)) {
      sink.error(loc, who + "unknown key '" + key + "'" + did_you_mean(key, allowed) + "; allowed: " + join(allowed));
      ok = false;
      continue;
    }
    auto first = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == key; });
    if (first != seen.end()) {
      sink.error(loc, who + "key '" + key + "' is given twice (first at " + loc_short(first->second) + ")");
      ok = false;
      continue;
    }
    seen.push_back({key, loc});
  }
  return ok;
}

// The value under `key`; when `key` is absent, the value under a misspelling of it that
// check_keys() reported with a did-you-mean. Validation then goes on as if the user had typed the
// key right, so one typo ('edgse:') gives one error rather than a cascade of "not connected".
// Returns an undefined node when neither exists. `map` must be a map.
inline YAML::Node field(const YAML::Node& map, const std::string& key, const std::vector<std::string>& allowed) {
  const YAML::Node value = map[key];
  if (value) return value;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string& k = it->first.Scalar();
    if (!contains(allowed, k) && closest_match(k, allowed) == key) return it->second;
  }
  return value;
}

}  // namespace graspflow::detail
