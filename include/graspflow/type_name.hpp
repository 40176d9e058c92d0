// Human-readable C++ type names for error messages.
#pragma once

#include <cxxabi.h>

#include <cstdlib>
#include <memory>
#include <string>

namespace graspflow {

inline std::string demangle(const char* mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> out(abi::__cxa_demangle(mangled, nullptr, nullptr, &status),
                                             std::free);
  std::string name = (status == 0 && out) ? std::string(out.get()) : std::string(mangled);
  // std::string is spelled out in full by the demangler; shorten the common case.
  const std::string long_string =
      "std::__cxx11::basic_string<char, std::char_traits<char>, std::allocator<char> >";
  for (auto pos = name.find(long_string); pos != std::string::npos; pos = name.find(long_string))
    name.replace(pos, long_string.size(), "std::string");
  return name;
}

}  // namespace graspflow
