// The verbs of graspflow-calibrate: each adds its subcommand to `app` and, when it is the one
// chosen, sets `run` to the work (which throws std::exception with a message on failure).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace graspflow::calibration {

void add_intrinsics_verb(CLI::App& app, std::function<int()>& run);

}  // namespace graspflow::calibration
