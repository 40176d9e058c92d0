// tof: the SR4000 data path of the handover cell ([ToF-handover] §II.A) as nodes:
// tof_variance_filter, tof_virtual_camera, tof_to_camera.
//
//   nodes:
//     tof:     {type: sim_tof_camera, params: {camera: tof}}
//     lab:     {type: sim_mono_camera, params: {camera: lab_camera}}
//     filter:  {type: tof_variance_filter, params: {frames: 3, max_sigma: 0.02}}
//     virtual: {type: tof_virtual_camera, params: {f: 260}}
//     to_lab:  {type: tof_to_camera, params: {cell: 10}}
//   edges:
//     - tof.cloud -> filter.cloud
//     - tof.cloud -> virtual.cloud
//     - filter.cloud -> to_lab.cloud
//     - lab.image -> to_lab.image
//   frames:
//     - {parent: lab_optical, child: tof_optical_origin, file: calibration/handover_tof_lab.yaml, key: left_T_right}
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "graspflow/plugin.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "lab_projection.hpp"
#include "variance_filter.hpp"
#include "virtual_camera.hpp"

namespace gf = graspflow;
namespace tof = graspflow::tof;

namespace {

int valid_points(const gf::PointCloud& c) {
  int n = 0;
  for (const auto& p : c.cloud.points) n += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  return n;
}

int finite_pixels(const cv::Mat& m) {
  int n = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) n += std::isfinite(m.at<float>(y, x));
  return n;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// ------------------------------------------------------------------ tof_virtual_camera
class TofVirtualCamera : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("The ToF cloud reprojected into a virtual pinhole camera at the cloud's origin, pixels interpolated over "
                   "the k nearest projected points (PCL KdTreeFLANN) ([ToF-handover] §II.A: the infrared image's centre is "
                   "not the cloud's origin, so the virtual image is what is stereo-calibrated against the lab camera)");
    c.input<gf::PointCloud>("cloud", "ToF cloud in its origin frame (any layout), intensity = amplitude, NaN = invalid");
    c.primary_output<gf::Image>("ir", "mono8 amplitude, scaled so that the `percentile` of the pixels is 255; 0 where no "
                                      "point (for the chessboard detector); frame = the cloud's, camera = the virtual model");
    c.output<gf::DepthImage>("depth", "CV_32F z in the virtual camera (the cloud's frame), m; NaN where no point");
    c.param<double>("f", 260.0, "focal length, px ([ToF-handover] §II.A: an arbitrary 260)").range(1, 100000);
    c.param<std::int64_t>("width", 176, "virtual image width, px (the SR4000's 176)").range(1, 8192);
    c.param<std::int64_t>("height", 144, "virtual image height, px (the SR4000's 144)").range(1, 8192);
    c.param<double>("cx", -1.0, "principal point x, px; -1: the image centre (width - 1) / 2").range(-1, 100000);
    c.param<double>("cy", -1.0, "principal point y, px; -1: the image centre (height - 1) / 2").range(-1, 100000);
    c.param<std::int64_t>("k", 4, "nearest projected points interpolated per pixel (KNN)").range(1, 64);
    c.param<std::string>("weighting", "inverse_distance", "neighbour weights: 1 / distance in px, or equal")
        .one_of({"inverse_distance", "uniform"});
    c.param<double>("max_distance", 1.5,
                    "px: a projected point farther from the pixel centre is no neighbour; a pixel with none stays empty "
                    "(the SR4000's points are about 1.1 px apart in the 260 px camera)")
        .range(0.01, 1000);
    c.param<double>("edge_gap", 0.03,
                    "m: neighbours whose z differs from the nearest one's by more are another surface, left out (no "
                    "blending across depth edges)")
        .range(0, 100);
    c.param<double>("percentile", 99.0, "% of the valid pixels at or below full scale in `ir`").range(1, 100);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    params_.camera = tof::virtual_camera_model(p.get<int>("width"), p.get<int>("height"), p.get<double>("f"), p.get<double>("cx"),
                                               p.get<double>("cy"));
    params_.k = p.get<int>("k");
    params_.weighting = p.get<std::string>("weighting") == "uniform" ? tof::Weighting::Uniform : tof::Weighting::InverseDistance;
    params_.max_distance_px = p.get<double>("max_distance");
    params_.edge_gap_m = p.get<double>("edge_gap");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& cloud = ctx.in<gf::PointCloud>("cloud");
    const tof::VirtualImages v = tof::reproject_to_virtual_camera(cloud.cloud, params_);
    if (v.points_used == 0)
      ctx.log(gf::LogLevel::Warn, "input 'cloud' has no valid point in the virtual camera's view (" + std::to_string(cloud.cloud.size()) +
                                      " points): empty images");
    const int filled = finite_pixels(v.depth);
    ctx.record("virtual_filled_fraction", double(filled) / double(v.depth.total()));
    ctx.emit("ir", gf::Image{tof::amplitude_to_mono8(v.amplitude, ctx.params().get<double>("percentile")), "mono8", cloud.frame_id,
                             params_.camera});
    ctx.emit("depth", gf::DepthImage{v.depth, cloud.frame_id, params_.camera});
  }

 private:
  tof::VirtualCameraParams params_;
};

// ------------------------------------------------------------------ tof_variance_filter
class TofVarianceFilter : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Per pixel of the organized ToF cloud: the mean over the last N frames; a pixel whose z has a standard "
                   "deviation above max_sigma over them, or that is invalid in any of them, is dropped (NaN) "
                   "([ToF-handover] §II.A: averaging against white noise, points with a variance above a threshold over "
                   "three frames removed; a moving object leaves no trail at an intermediate depth)");
    c.input<gf::PointCloud>("cloud", "organized ToF cloud (width x height), NaN = invalid");
    c.primary_output<gf::PointCloud>("cloud", "same layout and frame: the window's mean x, y, z, intensity; NaN = dropped");
    c.param<std::int64_t>("frames", 3, "N, frames in the window ([ToF-handover] §II.A: three)").range(1, 100);
    c.param<double>("max_sigma", 0.02,
                    "m: largest (population) standard deviation of z over the window; the variance threshold is its "
                    "square. The simulated SR4000's noise is ~10 mm on the handed object at 1 m, 13-17 mm on the wall "
                    "at 2 m; with N = 3 a window mixing two depths more than 2.1 x max_sigma apart is always dropped")
        .range(0, 10);
    c.param<std::string>("warmup", "average",
                         "before N frames: average the frames so far (the first passes as it is), or drop every point")
        .one_of({"average", "drop"});
    c.param<double>("max_gap_ms", 0.0,
                    "frames further apart than this start the window again (frames lost or skipped: an average over "
                    "them would mix where a moving object was then with where it is now); 0: never")
        .at_least(0);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    vp_.frames = p.get<int>("frames");
    vp_.max_sigma_m = p.get<double>("max_sigma");
    vp_.warmup_average = p.get<std::string>("warmup") == "average";
    max_gap_ns_ = static_cast<gf::Timestamp>(p.get<double>("max_gap_ms") * 1e6);
    filter_ = std::make_unique<tof::VarianceFilter>(vp_);
  }

  void process(gf::NodeContext& ctx) override {
    const auto& in = ctx.in<gf::PointCloud>("cloud");
    if (max_gap_ns_ > 0 && last_ts_ && ctx.timestamp() - *last_ts_ > max_gap_ns_) {
      filter_ = std::make_unique<tof::VarianceFilter>(vp_);
      ctx.record("variance_window_restarts", 1);
    }
    last_ts_ = ctx.timestamp();
    gf::PointCloud out;
    try {
      out = filter_->add(in);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("input 'cloud': ") + e.what());
    }
    if (filter_->restarted())
      ctx.log(gf::LogLevel::Warn, "input 'cloud' changed size to " + size_text(int(in.cloud.width), int(in.cloud.height)) +
                                      ": the window starts again");
    const int before = valid_points(in), after = valid_points(out);
    if (before == 0) ctx.log(gf::LogLevel::Warn, "input 'cloud' has no valid point");
    if (before > 0) ctx.record("variance_dropped_fraction", double(before - std::min(before, after)) / double(before));
    ctx.emit("cloud", std::move(out));
  }

 private:
  tof::VarianceFilterParams vp_;
  gf::Timestamp max_gap_ns_ = 0;
  std::optional<gf::Timestamp> last_ts_;
  std::unique_ptr<tof::VarianceFilter> filter_;
};

// ------------------------------------------------------------------ tof_to_camera
class TofToCamera : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("ToF depth registered to the lab camera: the cloud carried into the lab optical frame with the graph's "
                   "calibrated frames, projected with the lab camera's model (its distortion too), every cell x cell block "
                   "of the image filled with the minimum depth of the points in it ([ToF-handover] §II.A: occlusion "
                   "handling, 10x10 cells); cell 1 is a plain z-buffer");
    c.input<gf::PointCloud>("cloud", "ToF cloud (filtered), any layout; a transform from its frame to the lab camera's must exist");
    c.optional_input<gf::Image>("image", "the lab camera's image: its CameraModel and frame_id are the output's (else the "
                                         "`camera` and `camera_frame` parameters)");
    c.primary_output<gf::DepthImage>("depth", "CV_32F z in the lab optical frame, m, the lab image's size; NaN where no point");
    c.param<std::int64_t>("cell", 10, "px: side of the square cells ([ToF-handover] §II.A: 10); 1: per-pixel z-buffer").range(1, 1000);
    c.param<std::string>("camera_frame", "", "the lab camera's optical frame; empty: the image's frame_id");
    c.param<std::vector<double>>("camera", std::vector<double>{},
                                 "[width, height, fx, fy, cx, cy] of the lab camera when no image (or one without a "
                                 "CameraModel) arrives; empty: the image's model is required")
        .check<std::vector<double>>([](const std::vector<double>& v) { return v.empty() || v.size() == 6; },
                                    "must be empty or [width, height, fx, fy, cx, cy]");
    c.param<std::vector<double>>("distortion", std::vector<double>{}, "k1 k2 p1 p2 [k3 ...] of `camera` (OpenCV order); empty: none");
    c.param<double>("near_band", 0.0,
                    "m: 0 fills a cell with its minimum depth ([ToF-handover] §II.A); > 0 with the median of its points "
                    "within this of the minimum (the nearest surface without the minimum's noise bias)")
        .range(0, 1);
    c.param<double>("max_skew_ms", 0.0,
                    "with `sync: latest` (two free-running cameras): a cloud further than this from the image in time "
                    "gives an all-NaN depth (it shows the scene of another moment); 0: no check")
        .at_least(0);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    max_skew_ns_ = static_cast<gf::Timestamp>(p.get<double>("max_skew_ms") * 1e6);
    near_band_ = p.get<double>("near_band");
    if (const auto v = p.get<std::vector<double>>("camera"); v.size() == 6) {
      gf::CameraModel m;
      m.width = int(v[0]), m.height = int(v[1]), m.fx = v[2], m.fy = v[3], m.cx = v[4], m.cy = v[5];
      m.distortion = p.get<std::vector<double>>("distortion");
      if (!m.valid() || m.width != v[0] || m.height != v[1])
        throw std::invalid_argument("parameter 'camera': width and height must be whole numbers > 0 and fx, fy > 0");
      fallback_ = m;
    }
    cell_ = p.get<int>("cell");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& cloud = ctx.in<gf::PointCloud>("cloud");
    const gf::Image* image = ctx.has("image") ? &ctx.in<gf::Image>("image") : nullptr;
    const gf::CameraModel cam = lab_camera(image);
    std::string frame = ctx.params().get<std::string>("camera_frame");
    if (frame.empty() && image) frame = image->frame_id;
    if (frame.empty()) throw std::invalid_argument("no lab camera frame: connect input 'image' or set parameter 'camera_frame'");
    const auto T = ctx.frames().find(frame, cloud.frame_id, ctx.timestamp());
    if (!T) {
      std::string known;
      for (const auto& f : ctx.frames().frames()) known += (known.empty() ? "" : ", ") + f;
      throw std::runtime_error("no transform from the cloud's frame '" + cloud.frame_id + "' to the lab camera's '" + frame +
                               "' in the graph's frames (known: " + (known.empty() ? "none" : known) + ")");
    }
    const gf::Timestamp skew = ctx.input("cloud").timestamp() - ctx.timestamp();
    if (max_skew_ns_ > 0 && std::llabs(skew) > max_skew_ns_) {
      ctx.record("lab_stale_cloud", 1);
      ctx.emit("depth", gf::DepthImage{cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN())),
                                       frame, cam});
      return;
    }
    const tof::LabProjection lp = tof::project_min_depth_cells(cloud.cloud, *T, cam, cell_, near_band_);
    if (lp.points_in_view == 0)
      ctx.log(gf::LogLevel::Warn, "no valid point of input 'cloud' (" + std::to_string(cloud.cloud.size()) +
                                      " points) lands in the lab image: all NaN");
    ctx.record("lab_points_in_view", lp.points_in_view);
    ctx.record("lab_cells_filled", lp.cells_filled);
    ctx.emit("depth", gf::DepthImage{lp.depth, frame, cam});
  }

 private:
  gf::Timestamp max_skew_ns_ = 0;
  double near_band_ = 0;
  // The image's CameraModel (checked against the image's size), else the parameter's.
  gf::CameraModel lab_camera(const gf::Image* image) const {
    if (image && image->camera && image->camera->valid()) {
      const gf::CameraModel& m = *image->camera;
      if (!image->mat.empty() && (m.width != image->mat.cols || m.height != image->mat.rows))
        throw std::invalid_argument("input 'image': its CameraModel is for " + size_text(m.width, m.height) + " images, the image is " +
                                    size_text(image->mat.cols, image->mat.rows) + " (a calibration of another resolution?)");
      return m;
    }
    if (!fallback_)
      throw std::invalid_argument(image ? "input 'image' has no CameraModel: set parameter 'camera'"
                                        : "no lab camera model: connect input 'image' (with a CameraModel) or set parameter 'camera'");
    if (image && !image->mat.empty() && (fallback_->width != image->mat.cols || fallback_->height != image->mat.rows))
      throw std::invalid_argument("parameter 'camera' is for " + size_text(fallback_->width, fallback_->height) +
                                  " images, input 'image' is " + size_text(image->mat.cols, image->mat.rows));
    return *fallback_;
  }

  std::optional<gf::CameraModel> fallback_;
  int cell_ = 10;
};

}  // namespace

GRASPFLOW_PLUGIN("tof", "0.1.0", GRASPFLOW_NODE(TofVirtualCamera, "tof_virtual_camera"),
                 GRASPFLOW_NODE(TofVarianceFilter, "tof_variance_filter"), GRASPFLOW_NODE(TofToCamera, "tof_to_camera"));
