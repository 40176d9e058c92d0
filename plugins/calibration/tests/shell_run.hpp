// Runs a command line in a shell for the tests of the verbs and graphs: its exit code (-1 when it
// did not exit normally) and everything it printed on stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace graspflow::calibration::testing {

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

}  // namespace graspflow::calibration::testing
