// Writing a file so that a reader never sees half of it and a failure leaves no file (or the old
// one): the content goes to PATH.tmp, which is then renamed over PATH.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace graspflow::calibration {

// fill(tmp_path) writes the content (throwing on failure); std::runtime_error naming `path`.
template <class Fill>
void write_atomically(const std::string& path, Fill fill) {
  namespace fs = std::filesystem;
  const fs::path target(path), tmp = target.string() + ".tmp";
  if (target.has_parent_path() && !fs::is_directory(target.parent_path()))
    throw std::runtime_error(path + ": the folder " + target.parent_path().string() + " does not exist");
  try {
    fill(tmp.string());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write it (" + ec.message() + ")");
  }
}

}  // namespace graspflow::calibration
