// hand_eye_capture: automatic hand-eye calibration ([UR10e-binpick] §3.3: the arm visits 30 poses
// with the board in view, a picture at each, then AX = ZB is solved). The node drives the arm
// (an ArmBackend resource: sim_arm, ur_arm, ... — every motion through its guard) from the pose it
// starts at (or `start_pose`) to `views` generated poses: the tool turned by 8-25 deg about a
// random axis through the board's centre (so the board stays in view) and shifted a few cm. At
// each pose it waits until the arm is at rest, takes the next camera frame stamped after that,
// finds the board and records the flange pose (forward kinematics of the joints read back).
// Then every hand-eye method runs (src/hand_eye.hpp), the best is written for the graph's
// frames, the pictures and poses are kept for `graspflow calibrate hand-eye`, and the run ends.
//
//   nodes:
//     camera:  {type: sim_mono_camera, params: {camera: eye_in_hand, fps: 4, masks: false, visibility: false}}
//     capture: {type: hand_eye_capture, params: {arm: arm, setup: eye-in-hand, guess: [0.07, 0, 0, 0, 0, 0],
//                                                out: calib/hand_eye.yaml, pictures: /tmp/hand_eye}}
//   edges:
//     - camera.image -> capture.image
//
// The optional `ground_truth` input (a sim camera's) makes it record how far the result is from
// the simulator's truth: hand_eye_error_mm / hand_eye_error_deg.
#pragma once

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "arm_backend.hpp"
#include "board.hpp"
#include "graspflow/node.hpp"
#include "hand_eye.hpp"
#include "hand_eye_file.hpp"

namespace graspflow::calibration {

class HandEyeCapture : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;
  void stop(NodeContext& ctx) override;

 private:
  bool capture(NodeContext& ctx, const cv::Mat& grey, const cv::Mat& K, const cv::Mat& dist);
  void finish(NodeContext& ctx, const cv::Mat& K, const cv::Mat& dist);
  // Moves to the next generated pose; false when none of the tries was reachable.
  bool move_next(NodeContext& ctx, std::int64_t ts);
  void move_to_pose(NodeContext& ctx, const Eigen::Isometry3d& flange, std::int64_t ts);

  std::shared_ptr<arms::ArmBackend> arm_;
  Board board_;
  HandEyeSetup setup_ = HandEyeSetup::EyeInHand;
  std::vector<HandEyeView> views_;
  std::vector<RobotPose> poses_;
  std::vector<Eigen::Isometry3d> truth_;  // per view, when ground truth comes in
  std::string camera_frame_;
  std::mt19937 rng_;
  std::int64_t ready_at_ = -1;  // frames stamped before this are not taken (arm moving or settling)
  int attempts_ = 0, misses_ = 0;
  bool started_ = false, done_ = false;
  Eigen::Vector3d pivot_ = Eigen::Vector3d::Zero();  // board centre, robot base frame
  Eigen::Isometry3d home_ = Eigen::Isometry3d::Identity();  // flange pose of the first view
  cv::Mat K_, dist_;
};

}  // namespace graspflow::calibration
