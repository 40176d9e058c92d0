// The board options every verb takes, and the Board they describe.
#include "board.hpp"
#include "verbs.hpp"

namespace graspflow::calibration {

void add_board_options(CLI::App* verb, BoardArgs& b) {
  verb->add_option("--board", b.board, "inner corners (circles) across x down, e.g. 8x5; ChArUco: squares across x down")
      ->capture_default_str();
  verb->add_option("--square", b.square, "m between neighbouring corners")->capture_default_str();
  verb->add_option("--pattern", b.pattern, "chessboard, circles, acircles or charuco")->capture_default_str();
  verb->add_option("--marker", b.marker, "ChArUco marker side in m (default 0.75 x --square)");
  verb->add_option("--dictionary", b.dictionary, "ChArUco marker dictionary (OpenCV's name)")->capture_default_str();
}

Board make_board(const BoardArgs& b) {
  if (!(b.square > 0)) throw std::invalid_argument("--square must be > 0 (m)");
  Board board;
  board.grid = Board::parse_grid(b.board);
  board.pattern = Board::parse_pattern(b.pattern);
  board.square = b.square;
  board.marker = b.marker;
  board.dictionary = b.dictionary;
  board.validate();
  return board;
}

}  // namespace graspflow::calibration
