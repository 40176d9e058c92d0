// board_capture: keeps the frames of one or two cameras that show the calibration board, for
// `graspflow calibrate intrinsics` / `stereo` — a board waved in front of a fixed rig (or moved by
// the simulator's sim_board_motion). A frame (pair) is kept when the board is found in every image,
// at least `min_interval` s after the last kept one and with its corners moved by `min_motion` px
// on average (no near-duplicate views); after `count` of them the run ends. Images are written as
// they came (a ToF's 16-bit amplitude stays 16-bit) to PICTURES/NAME_NN.png.
//
//   nodes:
//     capture: {type: board_capture, params: {board: 8x5, count: 30, pictures: /tmp/rig, name: lab, name2: tof}}
//   edges:
//     - lab.image -> capture.image
//     - tof.amplitude -> capture.image2
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "board.hpp"
#include "graspflow/node.hpp"

namespace graspflow::calibration {

class BoardCapture : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;
  void stop(NodeContext& ctx) override;

 private:
  Board board_;
  std::vector<cv::Point2f> last_;  // corners of the last kept view (first image)
  std::int64_t last_ts_ = 0;
  int kept_ = 0, seen_ = 0;
  bool done_ = false;
};

}  // namespace graspflow::calibration
