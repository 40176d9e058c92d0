// undistort: cv::remap with maps from cv::initUndistortRectifyMap, made once per camera model and
// image size (making them costs far more than applying them), and the interpolation parameter
// shared with rectify.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "nodes.hpp"

namespace graspflow::calibration {

namespace {

const std::vector<std::string> kInterpolations = {"nearest", "linear", "cubic", "lanczos4"};

bool same_model(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.distortion == b.distortion;
}

cv::Mat camera_matrix(const CameraModel& m) {
  return (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
}

}  // namespace

void declare_interpolation(Contract& c) {
  c.param<std::string>(
       "interpolation", "linear",
       "cv::remap interpolation of the images (depth is always nearest): nearest, linear, cubic, lanczos4")
      .one_of(kInterpolations);
}

int interpolation_flag(const std::string& name) {
  if (name == "nearest") return cv::INTER_NEAREST;
  if (name == "cubic") return cv::INTER_CUBIC;
  if (name == "lanczos4") return cv::INTER_LANCZOS4;
  return cv::INTER_LINEAR;
}

std::string size_wxh(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

Contract Undistort::describe() {
  Contract c(
      "Undistorts images (and a registered depth image) with a calibration file or the image's own CameraModel; "
      "the output's CameraModel is the new pinhole camera, without distortion");
  c.input<Image>("image", "image of the calibrated camera (any encoding cv::remap takes: mono8, mono16, bgr8, rgb8)");
  c.optional_input<DepthImage>("depth", "CV_32F depth registered to `image` (same camera, same size)");
  c.primary_output<Image>("image", "the undistorted image, same encoding and frame");
  c.output<DepthImage>("depth",
                       "the undistorted depth, nearest neighbour (no mixed depths at edges); NaN outside the input");
  c.param<std::string>("calibration", "",
                       "camera calibration file, OpenCV FileStorage or ROS camera_info YAML (relative to the graph); "
                       "empty: the input image's CameraModel")
      .file();
  c.param<double>("alpha", 0.0,
                  "cv::getOptimalNewCameraMatrix's free scaling: 0 keeps only valid pixels (crops), 1 keeps every "
                  "input pixel (black borders)")
      .range(0, 1);
  c.param<bool>("keep_camera_matrix", false,
                "true: the new camera is the calibrated one without its distortion (same K, as cv::undistort; "
                "pixels whose source lies outside the input are black), so pixel coordinates keep their meaning "
                "(labels drawn on ideal images); `alpha` is then unused");
  declare_interpolation(c);
  return c;
}

void Undistort::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  alpha_ = p.get<double>("alpha");
  keep_camera_matrix_ = p.get<bool>("keep_camera_matrix");
  interpolation_ = interpolation_flag(p.get<std::string>("interpolation"));
  file_ = p.get<std::string>("calibration");
  from_file_ = !file_.empty();
  // The loader checked that the file exists; whether it is a calibration can only be known by
  // reading it, which params.hpp's checks cannot do (they see the value before it is resolved
  // against the graph's directory). So a malformed file stops the run here, before any frame.
  if (from_file_) {
    try {
      file_model_ = to_camera_model(read_calibration(file_));
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("parameter 'calibration': ") + e.what());
    }
  }
}

void Undistort::prepare(const CameraModel& model) {
  if (maps_for_.width > 0 && same_model(model, maps_for_)) return;
  const std::size_t n = model.distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw std::runtime_error("the CameraModel has " + std::to_string(n) +
                             " distortion coefficients (0, 4, 5, 8, 12 or 14)");
  out_model_ = model;
  out_model_.distortion.clear();
  // Nothing to undo (a rectified camera, a simulator's): the images pass unchanged, where
  // cv::getOptimalNewCameraMatrix would still rescale them by its border rounding.
  identity_ = std::all_of(model.distortion.begin(), model.distortion.end(), [](double k) { return k == 0.0; });
  if (identity_) {
    maps_for_ = model;
    return;
  }
  const cv::Mat K = camera_matrix(model);
  const cv::Mat dist = cv::Mat(model.distortion, true).reshape(1, 1);
  const cv::Size size(model.width, model.height);
  const cv::Mat new_K = keep_camera_matrix_ ? K : cv::getOptimalNewCameraMatrix(K, dist, size, alpha_, size);
  // Float maps rather than the fixed-point CV_16SC2 ones: the depth's nearest-neighbour lookup
  // rounds them exactly, and the images keep OpenCV's full sub-pixel table.
  cv::initUndistortRectifyMap(K, dist, cv::noArray(), new_K, size, CV_32FC1, map_x_, map_y_);
  out_model_.fx = new_K.at<double>(0, 0);
  out_model_.fy = new_K.at<double>(1, 1);
  out_model_.cx = new_K.at<double>(0, 2);
  out_model_.cy = new_K.at<double>(1, 2);
  maps_for_ = model;  // last: a model OpenCV refused is tried again, not taken as done
}

void Undistort::process(NodeContext& ctx) {
  const Image& in = ctx.in<Image>("image");
  if (in.mat.empty()) throw std::invalid_argument("input 'image' is empty");
  CameraModel model;
  std::string source;
  if (from_file_) {
    model = file_model_;
    source = "the calibration file '" + file_ + "'";
  } else {
    if (!in.camera || !in.camera->valid())
      throw std::runtime_error(
          "input 'image' has no CameraModel and parameter 'calibration' is not set: give the node a "
          "calibration file, or a camera node that attaches its model");
    model = *in.camera;
    source = "the input image's CameraModel";
  }
  const cv::Size size = in.mat.size(), calibrated(model.width, model.height);
  if (size != calibrated)
    throw std::runtime_error("input 'image' is " + size_wxh(size) + ", " + source + " is for " + size_wxh(calibrated) +
                             " images");
  prepare(model);

  Image out;
  if (identity_)
    out.mat = in.mat;  // shared, never written
  else
    cv::remap(in.mat, out.mat, map_x_, map_y_, interpolation_, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  out.encoding = in.encoding;
  out.frame_id = in.frame_id;
  out.camera = out_model_;
  ctx.emit("image", std::move(out));

  if (!ctx.has("depth")) return;
  const DepthImage& depth = ctx.in<DepthImage>("depth");
  if (depth.depth.empty()) throw std::invalid_argument("input 'depth' is empty");
  if (depth.depth.type() != CV_32FC1)
    throw std::invalid_argument("input 'depth' is " + cv::typeToString(depth.depth.type()) + ", not CV_32FC1 (metres)");
  if (depth.depth.size() != size)
    throw std::invalid_argument("input 'depth' is " + size_wxh(depth.depth.size()) + ", input 'image' is " +
                                size_wxh(size) + ": the depth must be registered to the image");
  DepthImage d;
  // Nearest neighbour: interpolating across a depth edge would invent points between the
  // foreground and the background.
  if (identity_)
    d.depth = depth.depth;
  else
    cv::remap(depth.depth, d.depth, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
              cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()));
  d.frame_id = depth.frame_id;
  d.camera = out_model_;
  ctx.emit("depth", std::move(d));
}

}  // namespace graspflow::calibration
