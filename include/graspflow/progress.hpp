// A one-line progress bar on stderr for the command-line tools ("[#####     ] 3/10"), drawn only
// when stderr is a terminal: in a log or a pipe a redrawn line is noise.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

namespace graspflow {

inline void print_progress(int done, int total) {
  static const bool terminal = isatty(fileno(stderr)) != 0;
  if (!terminal) return;
  const int width = 40, filled = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d", std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace graspflow
