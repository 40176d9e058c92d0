// sim_rgbd_camera, sim_mono_camera, sim_stereo_camera.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "graspflow/types/image.hpp"
#include "nodes.hpp"

namespace graspflow::sim {

namespace {

void declare_outputs(Contract& c) {
  c.output<GroundTruth>("ground_truth", "objects: poses (world and optical frame), sizes, boxes, masks");
  c.output<Eigen::Isometry3d>("sensor_pose", "world_T_optical of the sensor at this frame");
}

RenderRequest request_for(const SensorNode& node, const Eigen::Isometry3d& pose, int w, int h, double fovy) {
  RenderRequest r;
  r.world_T_optical = pose;
  r.width = w;
  r.height = h;
  r.fovy_deg = fovy;
  r.segmentation = node.masks();
  return r;
}

}  // namespace

// ---------------------------------------------------------------- sim_rgbd_camera
Contract RgbdCamera::describe() {
  Contract c("Simulated RGB-D camera (Kinect v2 defaults): colour, metric depth and ground truth of a MuJoCo scene");
  c.output<Image>("image", "bgr8 image with its CameraModel");
  c.output<DepthImage>("depth", "CV_32F depth along the optical axis, metres; NaN outside [min_range, max_range]");
  declare_outputs(c);
  declare_common(c, 640, 480, 30.0, "kinect");
  c.param<double>("noise", 0.0, "realism ideal: depth noise, 1 sigma in metres, constant").at_least(0);
  c.param<double>("rgb_noise", 0.0, "realism ideal: colour noise, 1 sigma in grey levels").at_least(0);
  c.param<double>("min_range", 0.5, "nearest valid depth, m (Kinect v2: 0.5)").at_least(0);
  c.param<double>("max_range", 4.5, "farthest valid depth, m (Kinect v2: 4.5)").at_least(0);
  // iai_kinect2's shipped calibration of a Kinect v2 colour camera (unit 001530565347; docs/references.md).
  ColourRealism::declare(c, {0.07736, -0.14462, 0.002164, -5.88e-5, 0.06593}, "a Kinect v2 colour camera [iai_kinect2]");
  c.param<double>("depth_noise_scale", 1.0, "realistic: x the Kinect v2 axial noise model").range(0, 10);
  c.param<double>("lateral_noise", 1.0, "realistic: lateral depth noise, 1 sigma in pixels").range(0, 5);
  c.param<std::vector<double>>("registration_shift", std::vector<double>{0.5, 0.0},
                               "realistic: offset of the registered depth against colour, x y pixels")
      .size(2);
  // The colour camera's auto exposure indoors; it runs up to 66 ms (15 fps) in dim light (chosen).
  declare_exposure(c, 0.02);
  return c;
}

namespace {
// (reflectance, roughness) per pixel from the segmentation's geom ids and the per-geom table;
// the default material for the background (which returns nothing anyway).
cv::Mat material_map(const std::vector<cv::Vec2f>& geom_surface, const cv::Mat& segment) {
  const SurfaceMaterial fallback;
  const cv::Vec2f background(float(fallback.reflectance), float(fallback.roughness));
  cv::Mat m(segment.size(), CV_32FC2);
  for (int y = 0; y < segment.rows; ++y)
    for (int x = 0; x < segment.cols; ++x) {
      const int g = segment.at<int>(y, x);
      m.at<cv::Vec2f>(y, x) = g >= 0 ? geom_surface[std::size_t(g)] : background;
    }
  return m;
}
}  // namespace

void RgbdCamera::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  const auto w = int(p.get<std::int64_t>("width")), h = int(p.get<std::int64_t>("height"));
  start_sensor(ctx, w, h);
  colour_.start(p, camera_model_from_fovy(w, h, fovy_deg()), [&](const std::string& k, const std::string& m) { fail(ctx, k, m); });
  if (!colour_.on()) return;
  depth_model_.min_range = p.get<double>("min_range");
  depth_model_.max_range = p.get<double>("max_range");
  depth_model_.noise_scale = p.get<double>("depth_noise_scale");
  depth_model_.lateral_sigma_px = p.get<double>("lateral_noise");
  const auto shift = p.get<std::vector<double>>("registration_shift");
  for (double v : shift)
    if (!(std::abs(v) <= 5)) fail(ctx, "registration_shift", "offsets must lie within +-5 pixels");
  depth_model_.registration_shift_px = cv::Point2d(shift[0], shift[1]);
  // Every object should say what it is made of; the default stands in for the ones that do not.
  const SurfaceMaterial fallback;
  warn_objects_without_material(ctx, "the realistic sensor models assume reflectance " +
                                         std::to_string(fallback.reflectance).substr(0, 4) + ", roughness " +
                                         std::to_string(fallback.roughness).substr(0, 4));
  // Each geom's surface once, the default standing in where the scene declares none.
  geom_surface_.clear();
  for (int g = 0; g < world_->model()->ngeom; ++g) {
    const SurfaceMaterial m = world_->geom_material(g).value_or(fallback);
    geom_surface_.emplace_back(float(m.reflectance), float(m.roughness));
  }
}

void RgbdCamera::process(NodeContext& ctx) {
  if (!begin_frame(ctx)) return;
  const Params& p = ctx.params();
  const Eigen::Isometry3d pose = sensor_pose();
  const RenderRequest truth_req = request_for(*this, pose, width(), height(), fovy_deg());
  RenderRequest req = truth_req;
  req.segmentation = req.segmentation || colour_.on();  // the materials come from the geoms seen
  if (colour_.on()) blur_plan(ctx, req);
  RenderOutput out;
  renderer_->render(data_.get(), req, out);
  const CameraModel cam = camera_model_from_fovy(width(), height(), fovy_deg());
  // Ground truth in the ideal (pinhole, undistorted) image: what a calibrated pipeline sees after
  // rectification.
  RenderOutput truth_view{out.bgr, out.depth, masks() ? out.segment : cv::Mat()};
  GroundTruth gt = ground_truth(truth_req, truth_view, cam);

  auto rng = frame_rng(ctx);
  CameraModel shown = output_camera(cam);
  if (colour_.on()) {
    out.bgr = exposure_blurred(req, out);
    // Depth: the Kinect model on the ideal (pinhole) render, then both images through the lens.
    const cv::Mat depth = simulate_kinect_depth(out.depth, material_map(geom_surface_, out.segment), cam, depth_model_, rng);
    out.depth = colour_.distort_nearest(depth, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    colour_.apply(out.bgr, double(capture_ns()) * 1e-9, rng);
  } else {
    add_image_noise(out.bgr, p.get<double>("rgb_noise"), rng);
    const double sigma = p.get<double>("noise"), lo = p.get<double>("min_range"), hi = p.get<double>("max_range");
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int y = 0; y < out.depth.rows; ++y) {
      auto* d = out.depth.ptr<float>(y);
      for (int x = 0; x < out.depth.cols; ++x) {
        if (!(d[x] >= lo && d[x] <= hi)) d[x] = std::numeric_limits<float>::quiet_NaN();
        else if (sigma > 0) d[x] = float(d[x] + sigma * normal(rng));
      }
    }
  }
  shown = colour_.shown(shown, calibrated());
  ctx.emit("image", Image{out.bgr, "bgr8", frame_id(), shown});
  ctx.emit("depth", DepthImage{out.depth, frame_id(), shown});
  ctx.emit("ground_truth", std::move(gt));
  ctx.emit("sensor_pose", pose);
}

// ---------------------------------------------------------------- sim_mono_camera
Contract MonoCamera::describe() {
  Contract c("Simulated monocular camera at a model camera or mounted on a body (eye-in-hand), with ground truth");
  c.output<Image>("image", "mono8 or bgr8 image with its CameraModel");
  declare_outputs(c);
  declare_common(c, 640, 480, 30.0, "camera");
  c.param<std::string>("encoding", "mono8", "output encoding").one_of({"mono8", "bgr8"});
  c.param<double>("noise", 0.0, "realism ideal: image noise, 1 sigma in grey levels").at_least(0);
  // A real 640x480 camera: OpenCV's sample chessboard photographs (opencv-doc left01..14.jpg,
  // 9x6, 25 mm) as `graspflow calibrate intrinsics` calibrates them (RMS 0.195 px).
  ColourRealism::declare(c, {-0.28088, 0.02518, 0.00122, -0.00014, 0.16344},
                         "the camera of OpenCV's sample chessboard photographs, calibrated by graspflow calibrate");
  declare_exposure(c, 0.01);
  return c;
}

void MonoCamera::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  const int w = int(p.get<std::int64_t>("width")), h = int(p.get<std::int64_t>("height"));
  start_sensor(ctx, w, h);
  colour_.start(p, camera_model_from_fovy(w, h, fovy_deg()), [&](const std::string& k, const std::string& m) { fail(ctx, k, m); });
}

void MonoCamera::process(NodeContext& ctx) {
  if (!begin_frame(ctx)) return;
  const Params& p = ctx.params();
  const Eigen::Isometry3d pose = sensor_pose();
  const RenderRequest truth_req = request_for(*this, pose, width(), height(), fovy_deg());
  RenderRequest req = truth_req;
  req.depth = false;
  // A blur warped from this render needs its depth and what each pixel shows.
  if (colour_.on() && blur_plan(ctx, req) > 1 && blur_warps()) req.depth = req.segmentation = true;
  RenderOutput out;
  renderer_->render(data_.get(), req, out);
  const CameraModel cam = camera_model_from_fovy(width(), height(), fovy_deg());
  // Ground truth first: its visibility renders reuse the scene of the last render (the frame's).
  const RenderOutput truth_view{out.bgr, out.depth, masks() ? out.segment : cv::Mat()};
  GroundTruth gt = ground_truth(truth_req, truth_view, cam);
  cv::Mat image = colour_.on() ? exposure_blurred(req, out) : out.bgr;
  const std::string encoding = p.get<std::string>("encoding");
  if (encoding == "mono8") cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  auto rng = frame_rng(ctx);
  CameraModel shown = output_camera(cam);
  if (colour_.on()) {
    colour_.apply(image, double(capture_ns()) * 1e-9, rng);
  } else {
    add_image_noise(image, p.get<double>("noise"), rng);
  }
  shown = colour_.shown(shown, calibrated());
  ctx.emit("image", Image{image, encoding, frame_id(), shown});
  ctx.emit("ground_truth", std::move(gt));
  ctx.emit("sensor_pose", pose);
}

// ---------------------------------------------------------------- sim_stereo_camera
Contract StereoCamera::describe() {
  Contract c("Simulated rectified stereo pair (Triclops-like 320x240 mono8) with true disparity and ground truth");
  c.output<Image>("left", "left rectified mono8 image (reference view)");
  c.output<Image>("right", "right rectified mono8 image, `baseline` along the left optical x axis");
  c.output<Disparity>("disparity", "true disparity of the left view, f B / Z pixels; NaN where nothing was hit");
  declare_outputs(c);
  declare_common(c, 320, 240, 4.0, "stereo");
  c.param<double>("baseline", 0.10, "distance between the two optical centres, m").range(1e-4, 10);
  c.param<std::int64_t>("supersample", 3, "sub-pixels per pixel side, area-averaged: sensor-like sub-pixel edges").range(1, 8);
  c.param<double>("noise", 0.0, "image noise, 1 sigma in grey levels, independent per view").at_least(0);
  // [Stereo-RT100] §4.2: "each camera generates slightly different image from the others".
  c.param<double>("gain_difference", 0.0, "the right view's brightness x (1 + this) against the left").range(-0.5, 0.5);
  c.param<double>("vignetting", 0.0,
                  "brightness falls to 1 - this at the image corners (x (1 - v r^2), r = 1 at a corner), both views")
      .range(0, 0.9);
  // The head delivers rectified views: no lens distortion on the outputs, a residual instead.
  ColourRealism::declare(c, {0, 0, 0, 0, 0}, "none: the head rectifies its views");
  // Point Grey gives the left and right images "aligned to within 0.1 pixel RMS" (docs/references.md).
  c.param<std::vector<double>>("rectification_residual", std::vector<double>{0.1, 0.005},
                               "realistic: what the head's rectification leaves: the right view's vertical offset (px) "
                               "and in-plane rotation about its centre (deg)")
      .size(2);
  return c;
}

namespace {
// Gain and radial fall-off of one view, before the sensor noise.
void shade(cv::Mat& grey, double gain, double vignetting) {
  if (gain == 1.0 && vignetting <= 0) return;
  const double cx = (grey.cols - 1) / 2.0, cy = (grey.rows - 1) / 2.0, r2max = cx * cx + cy * cy;
  for (int y = 0; y < grey.rows; ++y) {
    auto* row = grey.ptr<unsigned char>(y);
    for (int x = 0; x < grey.cols; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
      row[x] = cv::saturate_cast<unsigned char>(row[x] * gain * (1 - vignetting * r2));
    }
  }
}
}  // namespace

void StereoCamera::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  const int s = int(p.get<std::int64_t>("supersample"));
  const int w = int(p.get<std::int64_t>("width")), h = int(p.get<std::int64_t>("height"));
  start_sensor(ctx, s * w, s * h);
  colour_.start(p, camera_model_from_fovy(w, h, fovy_deg()), [&](const std::string& k, const std::string& m) { fail(ctx, k, m); });
  const auto r = p.get<std::vector<double>>("rectification_residual");
  if (!(std::abs(r[0]) <= 5) || !(std::abs(r[1]) <= 1))
    fail(ctx, "rectification_residual", "the vertical offset must lie within +-5 px and the rotation within +-1 deg");
  // Rotation about the view's centre, then the vertical offset.
  residual_ = cv::getRotationMatrix2D(cv::Point2f(0.5f * float(w - 1), 0.5f * float(h - 1)), r[1], 1.0);
  residual_.at<double>(1, 2) += r[0];
}

void StereoCamera::process(NodeContext& ctx) {
  if (!begin_frame(ctx)) return;
  const Params& p = ctx.params();
  const double baseline = p.get<double>("baseline");
  const Eigen::Isometry3d left_pose = sensor_pose();
  const Eigen::Isometry3d right_pose = left_pose * Eigen::Translation3d(baseline, 0, 0);
  const CameraModel cam = camera_model_from_fovy(width(), height(), fovy_deg());

  // Each view is rendered at s x the resolution and area-averaged, as a sensor integrates light
  // over its pixel: edges land at sub-pixel positions, which a disparity matcher relies on.
  const int s = int(p.get<std::int64_t>("supersample"));
  auto grey_view = [&](const Eigen::Isometry3d& pose) {
    RenderRequest req = request_for(*this, pose, s * width(), s * height(), fovy_deg());
    req.depth = req.segmentation = false;
    RenderOutput out;
    renderer_->render(data_.get(), req, out);
    cv::Mat grey, small;
    cv::cvtColor(out.bgr, grey, cv::COLOR_BGR2GRAY);
    if (s == 1) return grey;
    cv::resize(grey, small, cv::Size(width(), height()), 0, 0, cv::INTER_AREA);
    return small;
  };
  cv::Mat right_grey = grey_view(right_pose), left_grey = grey_view(left_pose);
  // Depth and segmentation of the left view at pixel centres, rendered last: the ground truth's
  // unoccluded renders reuse the scene of the last render.
  RenderRequest left_req = request_for(*this, left_pose, width(), height(), fovy_deg());
  left_req.color = false;
  RenderOutput left;
  renderer_->render(data_.get(), left_req, left);
  GroundTruth gt = ground_truth(left_req, left, cam);

  auto rng = frame_rng(ctx);
  const double vignetting = p.get<double>("vignetting");
  shade(left_grey, 1.0, vignetting);
  shade(right_grey, 1.0 + p.get<double>("gain_difference"), vignetting);
  if (colour_.on()) {
    cv::warpAffine(right_grey, right_grey, residual_, right_grey.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const double t = double(capture_ns()) * 1e-9;
    colour_.apply(left_grey, t, rng);
    colour_.apply(right_grey, t, rng);
  } else {
    add_image_noise(left_grey, p.get<double>("noise"), rng);
    add_image_noise(right_grey, p.get<double>("noise"), rng);
  }
  // `calibration` is the left camera's: the left image and the disparity (of the left view) carry
  // it, and depth from disparity then uses its focal length, as on a calibrated real head. The
  // disparity itself is the true one.
  const CameraModel shown = output_camera(cam);
  Disparity disparity;
  disparity.focal_px = shown.fx;
  disparity.baseline_m = baseline;
  disparity.frame_id = frame_id();
  disparity.camera = shown;
  disparity.disparity = cam.fx * baseline / left.depth;  // NaN depth stays NaN
  ctx.emit("left", Image{left_grey, "mono8", frame_id(), shown});
  ctx.emit("right", Image{right_grey, "mono8", frame_id() + "_right", cam});
  ctx.emit("disparity", std::move(disparity));
  ctx.emit("ground_truth", std::move(gt));
  ctx.emit("sensor_pose", left_pose);
}

}  // namespace graspflow::sim
