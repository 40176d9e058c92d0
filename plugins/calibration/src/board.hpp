// Calibration boards: what a board is (pattern, grid, square size, ChArUco markers), its corners in
// the board's own frame, and finding them in an image with sub-pixel accuracy, in one canonical
// order so that two cameras (or two poses of an arm) see corners[0] at the same board point.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace graspflow::calibration {

struct Board {
  enum class Pattern { Chessboard, Circles, AsymmetricCircles, Charuco };
  Pattern pattern = Pattern::Chessboard;
  // Chessboards and circle grids: inner corners (circles) per row and per column, "8x5" is 8
  // across, 5 down (OpenCV's patternSize); a chessboard of 9x6 squares has 8x5 inner corners.
  // ChArUco: squares across and down (OpenCV's squaresX, squaresY).
  cv::Size grid{8, 5};
  double square = 0.010;  // m between neighbouring corners (circle centres)
  // ChArUco only: the marker's side (m; 0: 0.75 x square) and the marker dictionary.
  double marker = 0;
  std::string dictionary = "DICT_4X4_50";

  // "8x5" -> {8, 5}; "chessboard" | "circles" | "acircles" | "charuco". std::invalid_argument on
  // bad text.
  static cv::Size parse_grid(const std::string& text);
  static Pattern parse_pattern(const std::string& text);
  std::string describe() const;  // "chessboard 8x5, 0.01 m"; "charuco 7x5, 0.04 m, marker 0.03 m, DICT_4X4_50"
  // std::invalid_argument naming what is wrong: a marker not smaller than its square, an unknown
  // dictionary or one with fewer markers than the board has, a ChArUco board under 3x3 squares.
  void validate() const;

  cv::Size corner_grid() const;  // the inner-corner grid: `grid`, for ChArUco (squares - 1)
  double marker_side() const;    // m, ChArUco
  // The corners in the board frame (z = 0), row by row; the index is a corner's id. Chessboards
  // start at the first inner corner; ChArUco corners at (square, square), OpenCV's layout.
  std::vector<cv::Point3f> object_points() const;
  // Whether corners[0] is always the same physical corner. A chessboard with one side even and
  // the other odd is not colour-symmetric under a half turn, so find_board can order its corners
  // canonically; with both even or both odd a half-turned board looks the same and its corners
  // may come in either order. ChArUco corners have ids: unique. Circle grids: not ordered here.
  bool orientation_is_unique() const;
};

// Board points found in one image: pixel positions with their ids (object_points() indices).
struct BoardPoints {
  std::vector<cv::Point2f> image;
  std::vector<int> ids;
  std::vector<cv::Point3f> object;  // object_points()[ids[i]]
};

// Fewest ChArUco corners a view needs (a homography and then some).
constexpr int kMinCharucoCorners = 6;

// The board's corners in `image` (8 or 16 bit, grey or colour), sub-pixel; nullopt when the
// board is not found. Chessboards: findChessboardCorners + cornerSubPix, falling back to
// findChessboardCornersSB (sector-based), then put in canonical order (orientation_is_unique:
// the square with corners 0, 1, W and W+1 is a dark one); circle grids: findCirclesGrid. ChArUco:
// markers, then interpolateCornersCharuco; at least kMinCharucoCorners, not all on one line.
// std::invalid_argument for a board validate() refuses.
std::optional<BoardPoints> detect_board(const cv::Mat& image, const Board& board);

// OpenCV returns a chessboard's corners starting at either end: the classic detector from a dark
// square, the sector-based one (findChessboardCornersSB) from a light one on the same picture.
// This reverses `corners` (a full board found in 8-bit `grey`) unless the square with corners
// 0, 1, W and W+1 is dark; boards without a unique orientation are left as they are.
void canonical_corner_order(const cv::Mat& grey, const Board& board, std::vector<cv::Point2f>& corners);

// detect_board() when every corner is found, as a vector in object_points() order; else nullopt.
std::optional<std::vector<cv::Point2f>> find_board(const cv::Mat& image, const Board& board);

// A ChArUco board's picture (CharucoBoard::draw, no margin): squares x pixels_per_square pixels,
// the board frame's (x, y) at pixel (x, y) / square x pixels_per_square. For printing, and for the
// tests' rendered views.
cv::Mat draw_charuco(const Board& board, int pixels_per_square);

// 8-bit grey: colour is converted, 16-bit and float images (ToF amplitude, IR) are stretched
// from their own min..max to 0..255, since their useful range is often a small part of 16 bits.
cv::Mat to_grey8(const cv::Mat& image);
// cv::imread (any depth) + to_grey8; empty when the file cannot be read as an image.
cv::Mat read_grey8(const std::string& path);

}  // namespace graspflow::calibration
