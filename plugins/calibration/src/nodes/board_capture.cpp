#include "board_capture.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graspflow/types/image.hpp"

namespace graspflow::calibration {

namespace fs = std::filesystem;

Contract BoardCapture::describe() {
  Contract c("Keeps the camera frames (or pairs) that show the calibration board, for `graspflow calibrate`; ends the run "
             "after `count`");
  c.input<Image>("image", "the (first) camera");
  c.optional_input<Image>("image2", "a second camera (stereo, ToF amplitude): a pair is kept only with the board in both");
  c.param<std::string>("board", "8x5", "inner corners across x down").check<std::string>(
      [](const std::string& s) {
        try {
          Board::parse_grid(s);
          return true;
        } catch (const std::exception&) {
          return false;
        }
      },
      "must be COLSxROWS of inner corners, e.g. 8x5");
  c.param<std::string>("pattern", "chessboard", "chessboard, circles or acircles").one_of({"chessboard", "circles", "acircles"});
  c.param<std::int64_t>("count", 30, "views to keep, then the run ends").range(1, 10000);
  c.param<double>("min_interval", 0.5, "s between kept views").at_least(0);
  c.param<double>("min_motion", 20, "px: mean corner motion since the last kept view").at_least(0);
  c.required_param<std::string>("pictures", "folder to write NAME_NN.png into (created)");
  c.param<std::string>("name", "camera", "file name prefix of `image`");
  c.param<std::string>("name2", "camera2", "file name prefix of `image2`");
  return c;
}

void BoardCapture::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  board_.grid = Board::parse_grid(p.get<std::string>("board"));
  board_.pattern = Board::parse_pattern(p.get<std::string>("pattern"));
  if (p.get<std::string>("name") == p.get<std::string>("name2"))
    throw std::invalid_argument("'name' and 'name2' are both '" + p.get<std::string>("name") + "': the pictures would overwrite each other");
  fs::create_directories(p.get<std::string>("pictures"));
}

void BoardCapture::process(NodeContext& ctx) {
  if (done_) return;
  const Params& p = ctx.params();
  const std::int64_t ts = ctx.timestamp();
  if (kept_ > 0 && ts - last_ts_ < static_cast<std::int64_t>(p.get<double>("min_interval") * 1e9)) return;
  const Image& a = ctx.in<Image>("image");
  if (a.mat.empty()) throw std::runtime_error("input 'image': empty image");
  ++seen_;
  const cv::Mat grey = to_grey8(a.mat);
  // Most frames of a waved board are no use (board partly out of view, blurred): the fast check
  // rejects those in milliseconds, before the sub-pixel detector and its slow fallback run.
  std::vector<cv::Point2f> rough;
  if (board_.pattern == Board::Pattern::Chessboard &&
      !cv::findChessboardCorners(grey, board_.grid, rough, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK))
    return;
  const auto ca = find_board(grey, board_);
  if (!ca) return;
  const bool pair = ctx.has("image2");
  if (pair) {
    const Image& b = ctx.in<Image>("image2");
    if (b.mat.empty()) throw std::runtime_error("input 'image2': empty image");
    if (!find_board(to_grey8(b.mat), board_)) return;
  }
  if (!last_.empty()) {
    double moved = 0;
    for (std::size_t i = 0; i < ca->size(); ++i) moved += cv::norm((*ca)[i] - last_[i]);
    if (moved / static_cast<double>(ca->size()) < p.get<double>("min_motion")) return;
  }
  last_ = *ca;
  last_ts_ = ts;
  char index[16];
  std::snprintf(index, sizeof index, "_%02d.png", kept_);
  const fs::path dir(p.get<std::string>("pictures"));
  auto write = [&](const Image& img, const std::string& name) {
    const std::string path = (dir / (name + index)).string();
    if (!cv::imwrite(path, img.mat)) throw std::runtime_error(path + ": cannot be written");
  };
  write(a, p.get<std::string>("name"));
  if (pair) write(ctx.in<Image>("image2"), p.get<std::string>("name2"));
  ++kept_;
  ctx.record("board_views_kept", 1);
  ctx.log(LogLevel::Info, "view " + std::to_string(kept_) + "/" + std::to_string(p.get<std::int64_t>("count")) + " kept");
  if (kept_ >= p.get<std::int64_t>("count")) {
    done_ = true;
    ctx.end_run();
  }
}

void BoardCapture::stop(NodeContext& ctx) {
  const std::int64_t count = ctx.params().get<std::int64_t>("count");
  if (kept_ < count)
    ctx.log(LogLevel::Warn, std::to_string(kept_) + " of " + std::to_string(count) + " views kept (" + std::to_string(seen_) +
                                " frames looked at): the board was not in view often enough");
}

}  // namespace graspflow::calibration
