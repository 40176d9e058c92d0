#include "board.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace graspflow::calibration {

namespace {

struct DictionaryName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
};

// OpenCV 4.6's predefined dictionaries, by the names its enum uses.
constexpr DictionaryName kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

cv::Ptr<cv::aruco::Dictionary> dictionary_of(const std::string& name) {
  for (const DictionaryName& d : kDictionaries)
    if (name == d.name) return cv::aruco::getPredefinedDictionary(d.id);
  std::string known;
  for (const DictionaryName& d : kDictionaries) known += std::string(known.empty() ? "" : ", ") + d.name;
  throw std::invalid_argument("dictionary '" + name + "': expected one of " + known);
}

cv::Ptr<cv::aruco::CharucoBoard> charuco_of(const Board& b) {
  return cv::aruco::CharucoBoard::create(b.grid.width, b.grid.height, static_cast<float>(b.square),
                                         static_cast<float>(b.marker_side()), dictionary_of(b.dictionary));
}

// Mean grey level of a small patch round `centre`, a quarter of the local square's side wide so
// that it stays inside the square even on a tilted board.
double patch_mean(const cv::Mat& grey, cv::Point2f centre, float side) {
  const int n = std::clamp(static_cast<int>(side / 4), 1, 15);
  cv::Mat patch;
  cv::getRectSubPix(grey, {n, n}, centre, patch, CV_32F);
  return cv::mean(patch)[0];
}

}  // namespace

// The square with corners 0, 1, W and W+1 tells the ends apart: it is dark in canonical order,
// its neighbour light. Reversing the vector is the half turn, which swaps the colours of those
// two squares.
void canonical_corner_order(const cv::Mat& grey, const Board& b, std::vector<cv::Point2f>& c) {
  if (!b.orientation_is_unique() || b.pattern != Board::Pattern::Chessboard) return;
  if (c.size() != static_cast<std::size_t>(b.grid.area()) || grey.type() != CV_8UC1)
    throw std::invalid_argument("canonical_corner_order: a full " + b.describe() +
                                " and an 8-bit grey image are needed");
  const int w = b.grid.width;
  // The neighbour along the row; a board two corners wide has none there, so the one below.
  const int step = w >= 3 ? 1 : w;
  auto centre = [&](int i) { return (c[i] + c[i + 1] + c[i + w] + c[i + w + 1]) * 0.25f; };
  const float side = std::min(static_cast<float>(cv::norm(c[1] - c[0])), static_cast<float>(cv::norm(c[w] - c[0])));
  if (patch_mean(grey, centre(0), side) > patch_mean(grey, centre(step), side)) std::reverse(c.begin(), c.end());
}

namespace {

std::optional<BoardPoints> all_points(const Board& b, std::vector<cv::Point2f> corners) {
  BoardPoints p;
  p.object = b.object_points();
  p.ids.resize(p.object.size());
  std::iota(p.ids.begin(), p.ids.end(), 0);
  p.image = std::move(corners);
  return p;
}

std::optional<BoardPoints> detect_charuco(const cv::Mat& grey, const Board& b) {
  const cv::Ptr<cv::aruco::CharucoBoard> board = charuco_of(b);
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, board->dictionary, markers, marker_ids, cv::aruco::DetectorParameters::create(),
                           rejected);
  if (marker_ids.empty()) return std::nullopt;
  // Markers the detector rejected may be recovered where the board layout expects them.
  cv::aruco::refineDetectedMarkers(grey, board, markers, marker_ids, rejected);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, marker_ids, grey, board, corners, ids);
  // Corners on one line give no homography: calibrateCamera would fail on the view.
  if (static_cast<int>(ids.size()) < kMinCharucoCorners || cv::aruco::testCharucoCornersCollinear(board, ids))
    return std::nullopt;
  const std::vector<cv::Point3f> object = b.object_points();
  // OpenCV 4.6 returns these corners about half a pixel off on rendered views with a known
  // camera (0.7 px RMS from the truth; tests/charuco_test.cpp); cornerSubPix brings them to
  // ~0.1 px. Its window must stay clear of the markers, which start (square - marker) / 2 in
  // from a corner: each corner gets a window from its nearest neighbour on the board, in pixels
  // (the shortest side of a tilted board's squares).
  const double inset = (b.square - b.marker_side()) / 2 / b.square;
  double fallback = 1e9;  // the view's shortest side, for a corner without a neighbour found
  std::vector<double> side(ids.size(), 1e9);
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      const double d = cv::norm(object[static_cast<std::size_t>(ids[i])] - object[static_cast<std::size_t>(ids[j])]);
      if (std::abs(d - b.square) > 1e-3 * b.square) continue;
      const double px = cv::norm(corners[i] - corners[j]);
      side[i] = std::min(side[i], px), side[j] = std::min(side[j], px), fallback = std::min(fallback, px);
    }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const double s = side[i] < 1e9 ? side[i] : fallback;
    if (!(s < 1e9)) continue;
    const int half = std::clamp(static_cast<int>(0.8 * inset * s), 2, 6);
    std::vector<cv::Point2f> one{corners[i]};
    cv::cornerSubPix(grey, one, {half, half}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4});
    corners[i] = one[0];
  }
  BoardPoints p;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    p.image.push_back(corners[i]);
    p.ids.push_back(ids[i]);
    p.object.push_back(object[static_cast<std::size_t>(ids[i])]);
  }
  return p;
}

}  // namespace

cv::Size Board::parse_grid(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 2 || h < 2)
    throw std::invalid_argument("board '" + text +
                                "': expected COLSxROWS of inner corners, e.g. 8x5 (both at least 2)");
  return {w, h};
}

Board::Pattern Board::parse_pattern(const std::string& text) {
  if (text == "chessboard") return Pattern::Chessboard;
  if (text == "circles") return Pattern::Circles;
  if (text == "acircles") return Pattern::AsymmetricCircles;
  if (text == "charuco") return Pattern::Charuco;
  throw std::invalid_argument("pattern '" + text + "': expected chessboard, circles, acircles or charuco");
}

std::string Board::describe() const {
  const char* names[] = {"chessboard", "circles", "acircles", "charuco"};
  char buf[160];
  if (pattern == Pattern::Charuco)
    std::snprintf(buf, sizeof buf, "charuco %dx%d, %.4g m, marker %.4g m, %s", grid.width, grid.height, square,
                  marker_side(), dictionary.c_str());
  else
    std::snprintf(buf, sizeof buf, "%s %dx%d, %.4g m", names[static_cast<int>(pattern)], grid.width, grid.height,
                  square);
  return buf;
}

void Board::validate() const {
  if (!(square > 0)) throw std::invalid_argument("board square " + std::to_string(square) + " m: must be > 0");
  if (pattern != Pattern::Charuco) return;
  if (grid.width < 3 || grid.height < 3)
    throw std::invalid_argument("charuco board " + std::to_string(grid.width) + "x" + std::to_string(grid.height) +
                                ": --board is squares across x down for ChArUco, at least 3x3");
  if (!(marker_side() > 0 && marker_side() < square))
    throw std::invalid_argument("charuco marker " + std::to_string(marker_side()) +
                                " m: must be > 0 and smaller than the square (" + std::to_string(square) + " m)");
  const int markers = grid.width * grid.height / 2, have = dictionary_of(dictionary)->bytesList.rows;
  if (markers > have)
    throw std::invalid_argument("charuco board " + std::to_string(grid.width) + "x" + std::to_string(grid.height) +
                                " has " + std::to_string(markers) + " markers, dictionary " + dictionary + " only " +
                                std::to_string(have));
}

cv::Size Board::corner_grid() const {
  return pattern == Pattern::Charuco ? cv::Size(grid.width - 1, grid.height - 1) : grid;
}

double Board::marker_side() const { return marker > 0 ? marker : 0.75 * square; }

std::vector<cv::Point3f> Board::object_points() const {
  std::vector<cv::Point3f> p;
  const cv::Size g = corner_grid();
  // ChArUco corner ids count the inner corners row by row from (square, square).
  const double offset = pattern == Pattern::Charuco ? square : 0.0;
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      // An asymmetric grid shifts every other row by half a spacing (OpenCV's layout).
      const double x = pattern == Pattern::AsymmetricCircles ? (2 * c + r % 2) * square : c * square;
      p.emplace_back(static_cast<float>(x + offset), static_cast<float>(r * square + offset), 0.f);
    }
  return p;
}

bool Board::orientation_is_unique() const {
  switch (pattern) {
    case Pattern::Chessboard: return (grid.width + grid.height) % 2 == 1;
    case Pattern::Charuco: return true;
    case Pattern::Circles:
    case Pattern::AsymmetricCircles: return false;
  }
  return false;
}

cv::Mat draw_charuco(const Board& board, int pixels_per_square) {
  board.validate();
  if (board.pattern != Board::Pattern::Charuco) throw std::invalid_argument(board.describe() + ": not a ChArUco board");
  cv::Mat img;
  charuco_of(board)->draw({board.grid.width * pixels_per_square, board.grid.height * pixels_per_square}, img, 0, 1);
  return img;
}

cv::Mat to_grey8(const cv::Mat& image) {
  if (image.empty()) return image;
  cv::Mat grey = image;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  if (grey.depth() == CV_8U) return grey;
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  cv::Mat out;
  grey.convertTo(out, CV_8U, scale, -lo * scale);
  return out;
}

cv::Mat read_grey8(const std::string& path) {
  // ANYDEPTH keeps 16-bit images 16-bit (IMREAD_GRAYSCALE would drop their low byte).
  return to_grey8(cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR));
}

std::optional<BoardPoints> detect_board(const cv::Mat& image, const Board& board) {
  board.validate();
  if (image.empty()) return std::nullopt;
  const cv::Mat grey = to_grey8(image);
  std::vector<cv::Point2f> corners;
  switch (board.pattern) {
    case Board::Pattern::Chessboard:
      // findChessboardCorners + cornerSubPix first: on rendered boards with a known camera its
      // corners gave fx within 0.1 % where the sector-based detector's were biased (fx -0.4 %,
      // cx 3.5 px off; tests/intrinsics_test.cpp). The sector-based one finds boards the other
      // misses (blur, partly lit), so it is the fallback.
      if (cv::findChessboardCorners(grey, board.grid, corners,
                                    cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
        cv::cornerSubPix(grey, corners, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4});
      } else if (!cv::findChessboardCornersSB(grey, board.grid, corners,
                                              cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
        return std::nullopt;
      }
      canonical_corner_order(grey, board, corners);
      return all_points(board, std::move(corners));
    case Board::Pattern::Circles:
      if (!cv::findCirclesGrid(grey, board.grid, corners, cv::CALIB_CB_SYMMETRIC_GRID)) return std::nullopt;
      return all_points(board, std::move(corners));
    case Board::Pattern::AsymmetricCircles:
      if (!cv::findCirclesGrid(grey, board.grid, corners, cv::CALIB_CB_ASYMMETRIC_GRID)) return std::nullopt;
      return all_points(board, std::move(corners));
    case Board::Pattern::Charuco: return detect_charuco(grey, board);
  }
  return std::nullopt;
}

std::optional<std::vector<cv::Point2f>> find_board(const cv::Mat& image, const Board& board) {
  std::optional<BoardPoints> p = detect_board(image, board);
  const std::size_t n = static_cast<std::size_t>(board.corner_grid().area());
  if (!p || p->image.size() != n) return std::nullopt;
  // ChArUco corners come in detection order; put them in id order.
  std::vector<cv::Point2f> corners(n);
  for (std::size_t i = 0; i < n; ++i) corners[static_cast<std::size_t>(p->ids[i])] = p->image[i];
  return corners;
}

}  // namespace graspflow::calibration
