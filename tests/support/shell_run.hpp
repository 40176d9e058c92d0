// For the tests that run the CLI and its verbs: a command line in a shell (its exit code, -1 when
// it did not exit normally, and everything it printed on stdout and stderr), and a scratch folder
// per test process that goes with the process.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace graspflow::test_support {

struct ShellRun {
  int status = -1;
  std::string output;
};

inline ShellRun shell(const std::string& command) {
  ShellRun r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) r.output += buf.data();
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// TMPDIR/<prefix>_<pid>, made empty on first use and removed when the test process ends.
inline const std::filesystem::path& process_work_dir(const std::string& prefix) {
  namespace fs = std::filesystem;
  static const fs::path dir = [&] {
    const fs::path d = fs::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    struct Remove : ::testing::Environment {
      explicit Remove(fs::path p) : path(std::move(p)) {}
      void TearDown() override { fs::remove_all(path); }
      fs::path path;
    };
    ::testing::AddGlobalTestEnvironment(new Remove(d));
    return d;
  }();
  return dir;
}

}  // namespace graspflow::test_support
