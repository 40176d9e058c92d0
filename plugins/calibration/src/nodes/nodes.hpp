// The calibration plugin's node types (registered in plugin.cpp): undistort and rectify images
// with maps computed once from a calibration file (or the image's own CameraModel).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "calibration_file.hpp"
#include "graspflow/node.hpp"
#include "graspflow/types/image.hpp"

namespace graspflow::calibration {

// `interpolation` parameter shared by both nodes: its cv::remap flag.
void declare_interpolation(Contract& c);
int interpolation_flag(const std::string& name);
std::string size_wxh(cv::Size s);  // "640x480"

// Undistorts images (and an optional registered depth image) with cv::remap, maps from
// cv::initUndistortRectifyMap made once per camera model and image size.
//   undistort: {type: undistort, params: {calibration: calib/camera.yaml, alpha: 0}}
class Undistort : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;

 private:
  // Makes the maps for `model` (the image's size) unless they were made for it already.
  void prepare(const CameraModel& model);

  bool from_file_ = false;
  std::string file_;  // the resolved `calibration` path, for the messages
  CameraModel file_model_;
  CameraModel maps_for_;  // the model the maps were made for; width 0: none yet
  CameraModel out_model_;
  cv::Mat map_x_, map_y_;
  bool identity_ = false;  // the model has no distortion: images pass unchanged
  double alpha_ = 0;
  bool keep_camera_matrix_ = false;
  int interpolation_ = 1;
};

// Rectifies a stereo pair with the R1/R2/P1/P2 of a stereo calibration file: afterwards a scene
// point lies on the same image row in both views.
//   rectify: {type: rectify, params: {stereo: calib/stereo.yaml}}
class Rectify : public Node {
 public:
  static Contract describe();
  void start(NodeContext& ctx) override;
  void process(NodeContext& ctx) override;

 private:
  std::string file_;
  StereoCalibration stereo_;
  cv::Mat map_x_[2], map_y_[2];
  CameraModel out_model_[2];
  int interpolation_ = 1;
};

}  // namespace graspflow::calibration
