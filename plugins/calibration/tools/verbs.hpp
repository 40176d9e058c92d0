// The verbs of graspflow-calibrate: each adds its subcommand to `app` and, when it is the one
// chosen, sets `run` to the work (which throws std::exception with a message on failure).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace graspflow::calibration {

struct Board;

// --board, --square, --pattern, --marker, --dictionary (board_options.cpp).
struct BoardArgs {
  std::string board = "8x5", pattern = "chessboard", dictionary = "DICT_4X4_50";
  double square = 0.010, marker = 0;
};
void add_board_options(CLI::App* verb, BoardArgs& b);
// std::invalid_argument for a bad size, pattern, square or ChArUco setting.
Board make_board(const BoardArgs& b);

void add_intrinsics_verb(CLI::App& app, std::function<int()>& run);
void add_stereo_verb(CLI::App& app, std::function<int()>& run);
void add_hand_eye_verb(CLI::App& app, std::function<int()>& run);

}  // namespace graspflow::calibration
