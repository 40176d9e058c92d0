#include <algorithm>
#include <vector>

#include "graspflow/runtime.hpp"

namespace graspflow {

std::string Diagnostic::str() const {
  std::string out = loc.file.empty() ? std::string("graspflow") : loc.file;
  if (loc.line > 0) out += ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col);
  out += severity == Severity::Error ? ": error: " : ": warning: ";
  return out + message;
}

bool has_errors(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::Error; });
}

}  // namespace graspflow
