// Converts a YAML value into a typed parameter value, checking type, range and choices.
#pragma once

#include <string>

#include "yaml_source.hpp"

namespace graspflow::detail {

// On failure `error` completes "parameter 'NAME' ..." (e.g. "expects int, got 'abc'").
bool parse_param(const ParamSpec& spec, const YAML::Node& value, ParamValue& out, std::string& error);

}  // namespace graspflow::detail
