#include "param_parse.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace graspflow::detail {

namespace {

bool quoted(const YAML::Node& n) { return n.Tag() == "!"; }

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

bool to_int(const YAML::Node& n, std::int64_t& out) {
  if (!n.IsScalar() || quoted(n)) return false;
  const std::string& s = n.Scalar();
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 0);
  if (errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

bool to_double(const YAML::Node& n, double& out, bool& finite) {
  finite = true;
  if (!n.IsScalar() || quoted(n)) return false;
  const std::string& s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == ".inf" || s == "-.inf" || s == ".Inf" || s == "-.Inf") {
    finite = false;
    return false;
  }
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || *end != '\0') return false;
  if (!std::isfinite(v)) {
    finite = false;
    return false;
  }
  out = v;
  return true;
}

bool to_bool(const YAML::Node& n, bool& out) {
  if (!n.IsScalar() || quoted(n)) return false;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") out = true;
  else if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") out = false;
  else return false;
  return true;
}

std::string bounds(const ParamSpec& spec) {
  auto f = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  if (spec.min && spec.max) return "[" + f(*spec.min) + ", " + f(*spec.max) + "]";
  if (spec.min) return ">= " + f(*spec.min);
  return "<= " + f(*spec.max);
}

bool in_range(const ParamSpec& spec, double v) {
  return !(spec.min && v < *spec.min) && !(spec.max && v > *spec.max);
}

}  // namespace

bool parse_param(const ParamSpec& spec, const YAML::Node& value, ParamValue& out, std::string& error) {
  // `why` completes "parameter 'NAME'...": "expects int, got 'abc'" or "= 500 is out of range [1, 99]".
  const std::string expects = std::string("expects ") + to_string(spec.type) + ", got ";
  auto scalar_of = [&](const YAML::Node& n, ParamValue& v, std::string& why) -> bool {
    switch (spec.type) {
      case ParamType::Bool: {
        bool b;
        if (!to_bool(n, b)) return why = expects + shown(n), false;
        v = b;
        return true;
      }
      case ParamType::Int:
      case ParamType::IntList: {
        std::int64_t i;
        if (!to_int(n, i)) return why = expects + shown(n), false;
        if (!in_range(spec, static_cast<double>(i)))
          return why = "= " + n.Scalar() + " is out of range " + bounds(spec), false;
        v = i;
        return true;
      }
      case ParamType::Double:
      case ParamType::DoubleList: {
        double d;
        bool finite;
        if (!to_double(n, d, finite))
          return why = expects + (finite ? shown(n) : "non-finite '" + n.Scalar() + "'"), false;
        if (!in_range(spec, d)) return why = "= " + n.Scalar() + " is out of range " + bounds(spec), false;
        v = d;
        return true;
      }
      case ParamType::String:
      case ParamType::StringList: {
        if (!n.IsScalar()) return why = expects + shown(n), false;
        v = n.Scalar();
        return true;
      }
    }
    return false;
  };

  const bool is_list = spec.type == ParamType::IntList || spec.type == ParamType::DoubleList ||
                       spec.type == ParamType::StringList;
  std::string why;
  if (!is_list) {
    ParamValue v;
    if (!scalar_of(value, v, why)) {
      error = why;
      return false;
    }
    if (spec.type == ParamType::String && !spec.choices.empty()) {
      const std::string& s = std::get<std::string>(v);
      if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        error = "= '" + s + "' is not one of: " + join(spec.choices) + did_you_mean(s, spec.choices);
        return false;
      }
    }
    out = std::move(v);
    return true;
  }
  if (!value.IsSequence()) {
    error = expects + shown(value);
    return false;
  }
  std::vector<std::int64_t> ints;
  std::vector<double> doubles;
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < value.size(); ++i) {
    ParamValue v;
    if (!scalar_of(value[i], v, why)) {
      error = "element " + std::to_string(i) + (why[0] == '=' ? " " : ": ") + why;
      return false;
    }
    if (auto* p = std::get_if<std::int64_t>(&v)) ints.push_back(*p);
    if (auto* p = std::get_if<double>(&v)) doubles.push_back(*p);
    if (auto* p = std::get_if<std::string>(&v)) strings.push_back(*p);
  }
  if (spec.type == ParamType::IntList) out = ints;
  else if (spec.type == ParamType::DoubleList) out = doubles;
  else out = strings;
  return true;
}

}  // namespace graspflow::detail
