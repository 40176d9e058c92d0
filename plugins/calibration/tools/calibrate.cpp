// graspflow-calibrate (run as `graspflow calibrate VERB ...`): camera calibration from pictures of
// a board. Each verb lives in its own file (tools/*_verb.cpp) and registers itself here; a verb
// that fails prints one error line and writes no calibration file.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "verbs.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graspflow calibrate: camera calibration from pictures of a board"};
  app.require_subcommand(1);
  std::function<int()> run;
  graspflow::calibration::add_intrinsics_verb(app, run);
  graspflow::calibration::add_stereo_verb(app, run);
  graspflow::calibration::add_hand_eye_verb(app, run);
  CLI11_PARSE(app, argc, argv);
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspflow calibrate: error: %s (no calibration file written)\n", e.what());
    return 1;
  }
}
