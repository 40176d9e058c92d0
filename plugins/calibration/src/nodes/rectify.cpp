// rectify: a stereo pair remapped with the rectification of a stereo calibration file (R1, P1 for
// the left camera, R2, P2 for the right one), maps made once at start.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "nodes.hpp"

namespace graspflow::calibration {

Contract Rectify::describe() {
  Contract c(
      "Rectifies a stereo pair with a stereo calibration file (R1, R2, P1, P2): afterwards corresponding points "
      "lie on one image row; the outputs' CameraModels are P1 and P2, without distortion");
  c.input<Image>("left", "image of the left camera");
  c.input<Image>("right", "image of the right camera, same timestamp");
  c.primary_output<Image>("left", "the rectified left image, same encoding and frame");
  c.output<Image>("right", "the rectified right image");
  c.required_param<std::string>("stereo",
                                "stereo calibration file written by `graspflow calibrate stereo` (OpenCV FileStorage "
                                "YAML, relative to the graph)")
      .file();
  declare_interpolation(c);
  return c;
}

void Rectify::start(NodeContext& ctx) {
  file_ = ctx.params().get<std::string>("stereo");
  interpolation_ = interpolation_flag(ctx.params().get<std::string>("interpolation"));
  // As in undistort: the loader checked that the file exists, its contents are read here.
  try {
    stereo_ = read_stereo_calibration(file_);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("parameter 'stereo': ") + e.what());
  }
  if (!stereo_.rectified())
    throw std::runtime_error("parameter 'stereo': " + file_ + ": no rectification (cameras of different sizes): left " +
                             size_wxh(stereo_.left_size) + ", right " + size_wxh(stereo_.right_size) +
                             (stereo_.left_size == stereo_.right_size ? " (the file has no R1, R2, P1, P2, Q)" : ""));
  const cv::Mat* K[2] = {&stereo_.K_left, &stereo_.K_right};
  const cv::Mat* D[2] = {&stereo_.dist_left, &stereo_.dist_right};
  const cv::Mat* R[2] = {&stereo_.R1, &stereo_.R2};
  const cv::Mat* P[2] = {&stereo_.P1, &stereo_.P2};
  for (int i = 0; i < 2; ++i) {
    cv::initUndistortRectifyMap(*K[i], *D[i], *R[i], *P[i], stereo_.left_size, CV_32FC1, map_x_[i], map_y_[i]);
    out_model_[i] = rectified_camera_model(*P[i], stereo_.left_size);
  }
}

void Rectify::process(NodeContext& ctx) {
  const char* ports[2] = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    const Image& in = ctx.in<Image>(ports[i]);
    if (in.mat.empty()) throw std::invalid_argument(std::string("input '") + ports[i] + "' is empty");
    if (in.mat.size() != stereo_.left_size)
      throw std::runtime_error(std::string("input '") + ports[i] + "' is " + size_wxh(in.mat.size()) +
                               ", the stereo calibration '" + file_ + "' is for " + size_wxh(stereo_.left_size) +
                               " images");
  }
  for (int i = 0; i < 2; ++i) {
    const Image& in = ctx.in<Image>(ports[i]);
    Image out;
    cv::remap(in.mat, out.mat, map_x_[i], map_y_[i], interpolation_, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    out.encoding = in.encoding;
    out.frame_id = in.frame_id;
    out.camera = out_model_[i];
    ctx.emit(ports[i], std::move(out));
  }
}

}  // namespace graspflow::calibration
