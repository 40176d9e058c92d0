#include "sensor_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration_file.hpp"
#include "graspflow/did_you_mean.hpp"
#include "graspflow/frames.hpp"
#include "graspflow/math.hpp"

namespace graspflow::sim {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

void SensorNode::declare_common(Contract& c, int width, int height, double fps, const std::string& camera) {
  c.resource<World>("world", "world", "the simulated cell: a sim_world resource");
  c.param<std::string>("camera", camera, "model camera the sensor is mounted at (its optical frame)");
  c.param<std::string>("body", "", "mount on this body instead of a camera (eye-in-hand); needs fovy");
  c.param<std::vector<double>>("offset", std::vector<double>{0, 0, 0, 0, 0, 0},
                               "sensor pose in the mount's frame: x y z (m) roll pitch yaw (deg, XYZ fixed axes)")
      .size(6);
  c.param<std::int64_t>("width", width, "image width, pixels").range(1, 8192);
  c.param<std::int64_t>("height", height, "image height, pixels").range(1, 8192);
  c.param<double>("fovy", 0.0, "vertical field of view, degrees; 0: the model camera's fovy").range(0, 179);
  c.param<double>("fps", fps, "frame rate; frame i is stamped i / fps seconds of simulation time").range(1e-3, 1e4);
  c.param<std::int64_t>("count", -1, "frames to produce; -1: until the graph stops").at_least(-1);
  c.param<bool>("live", false,
                "a live camera: a frame is never stamped before the simulation clock (frame times stay on the 1 / fps "
                "grid), so while an arm's motion advances the clock the frames it would have taken meanwhile are "
                "skipped, as a running camera's are by a consumer that was busy; for closed loops (the handover "
                "cell). Which frames are skipped depends on thread timing: runs are not frame-for-frame repeatable");
  c.param<std::int64_t>("seed", 0, "seed of the sensor noise (the world's randomisation has its own, in sim_world)")
      .at_least(0);
  c.param<bool>("masks", true, "render a segmentation for the ground truth's masks, boxes and visibility; false: poses only (faster)");
  c.param<bool>("visibility", true, "compute each object's visible fraction (one more render per object in view)");
  c.param<std::string>("frame_id", "", "optical frame name of the outputs; empty: <node>_optical");
  c.param<std::string>("calibration", "",
                       "camera calibration file (OpenCV FileStorage or ROS camera_info YAML, relative to the graph) "
                       "whose K and distortion the outputs' CameraModel carries instead of the simulator's exact "
                       "camera (colour and mono cameras under realism ideal: its K, no distortion, since the pinhole "
                       "render has no lens); empty: exact")
      .file();
}

void SensorNode::fail(const NodeContext& ctx, const std::string& param, const std::string& message) const {
  throw SimError("node '" + ctx.node_name() + "' (" + type_ + "): parameter '" + param + "': " + message);
}

void SensorNode::start_sensor(NodeContext& ctx, int render_w, int render_h) {
  const Params& p = ctx.params();
  world_ = ctx.shared_resource<World>("world");
  const std::string& scene = world_->scene_file();

  const std::string camera = p.get<std::string>("camera"), body = p.get<std::string>("body");
  fovy_deg_ = p.get<double>("fovy");
  if (!body.empty()) {
    body_ = world_->body_id(body);
    if (body_ < 0) {
      const auto bodies = world_->names(mjOBJ_BODY);
      fail(ctx, "body", "no body '" + body + "' in '" + scene + "'" + did_you_mean(body, bodies) + "; bodies: " + join(bodies));
    }
    if (fovy_deg_ <= 0) fail(ctx, "fovy", "a sensor mounted on a body needs its field of view (fovy > 0)");
  } else {
    camera_ = world_->camera_id(camera);
    if (camera_ < 0) {
      const auto cameras = world_->names(mjOBJ_CAMERA);
      fail(ctx, "camera", "no camera '" + camera + "' in '" + scene + "'" + did_you_mean(camera, cameras) + "; cameras: " +
                              join(cameras));
    }
    if (fovy_deg_ <= 0) fovy_deg_ = world_->camera_fovy_deg(camera_);
  }
  offset_ = pose_from_xyz_rpy_deg(p.get<std::vector<double>>("offset"));  // 6 values: checked by the loader

  width_ = int(p.get<std::int64_t>("width"));
  height_ = int(p.get<std::int64_t>("height"));
  period_ns_ = std::llround(1e9 / p.get<double>("fps"));
  last_k_ = -1;
  set_device_clock(0, 0, 0);  // the simulation's frame grid unless the sensor sets its own
  live_ = p.get<bool>("live");
  frame_id_ = p.get<std::string>("frame_id");
  masks_ = p.get<bool>("masks");
  visibility_ = masks_ && p.get<bool>("visibility");
  if (frame_id_.empty()) frame_id_ = ctx.node_name() + "_optical";
  calibrated_.reset();
  if (const std::string file = p.get<std::string>("calibration"); !file.empty()) {
    try {
      calibrated_ = calibration::to_camera_model(calibration::read_calibration(file));
    } catch (const std::exception& e) {
      fail(ctx, "calibration", e.what());
    }
    if (calibrated_->width != width_ || calibrated_->height != height_)
      fail(ctx, "calibration",
           "'" + file + "' is for " + std::to_string(calibrated_->width) + "x" + std::to_string(calibrated_->height) +
               " images, the node's are " + std::to_string(width_) + "x" + std::to_string(height_) +
               " (width, height)");
  }
  data_ = world_->make_data();
  try {
    renderer_ = std::make_unique<Renderer>(*world_, render_w, render_h);
  } catch (const SimError& e) {
    throw SimError("node '" + ctx.node_name() + "' (" + type_ + "): " + e.what());
  }
}

bool SensorNode::begin_frame(NodeContext& ctx) {
  const std::int64_t count = ctx.params().get<std::int64_t>("count");
  if (count >= 0 && ctx.invocation() >= count) {
    ctx.close();
    return false;
  }
  // Frame k of the clock; a live camera's next frame is the first one not before the simulation
  // clock (and after the previous one).
  const double period = double(period_ns_) * clock_scale_;
  std::int64_t k = ctx.invocation();
  if (live_) {
    const auto next = static_cast<std::int64_t>(std::ceil((world_->time() * 1e9 - clock_phase_ns_) / period - 1e-6));
    k = last_k_ < 0 ? std::max<std::int64_t>(0, next) : std::max(last_k_ + 1, next);
  }
  last_k_ = k;
  capture_ns_ = std::llround(clock_phase_ns_ + double(k) * period);
  ctx.set_timestamp(capture_ns_ + latency_ns_);
  world_->state_at(capture_ns_, data_.get());
  return true;
}

void SensorNode::declare_exposure(Contract& c, double exposure_s) {
  c.param<double>("exposure_time", exposure_s,
                  "realistic: exposure, s; while the camera or anything in its view moves, the image is the mean "
                  "over this window (motion blur)")
      .range(0, 0.2);
  c.param<std::int64_t>("blur_samples", 6, "realistic: most samples averaged for the motion blur of one frame").range(1, 32);
  c.param<std::string>("blur", "warp",
                       "realistic: how the blur's samples are made: warp (the frame's own render moved pixel by pixel "
                       "along each point's motion over the window, from its depth, the camera's motion and its body's: "
                       "one render whatever the motion; exact for steady rigid motion except along outlines, where what "
                       "a moving body uncovers is not rendered) or render (one render per sample: exact, up to "
                       "blur_samples times the cost)")
      .one_of({"warp", "render"});
}

int SensorNode::blur_plan(NodeContext& ctx, const RenderRequest& at_t) {
  const Params& p = ctx.params();
  const double exposure = p.get<double>("exposure_time");
  const std::int64_t t = capture_ns();
  blur_t0_ = std::max<std::int64_t>(0, t - std::int64_t(exposure * 1e9));
  blur_n_ = 1;
  if (blur_t0_ >= t) return blur_n_;
  if (!blur_data_) blur_data_ = world_->make_data();
  world_->state_at(blur_t0_, blur_data_.get());
  const Eigen::Isometry3d optical_t0 = sensor_pose(blur_data_.get());
  const Eigen::Isometry3d delta = optical_t0.inverse() * at_t.world_T_optical;
  // The camera's own motion: rotation x focal length, plus translation over a near scene (0.3 m).
  const double f = 0.5 * at_t.height / std::tan(0.5 * at_t.fovy_deg * kDeg);
  double pixels = f * (Eigen::AngleAxisd(delta.linear()).angle() + delta.translation().norm() / 0.3);
  // Bodies in front of the camera: how far each body's origin moved in the image.
  const mjModel* m = world_->model();
  const mjData* now = data_.get();
  const Eigen::Isometry3d to_t0 = optical_t0.inverse(), to_t = at_t.world_T_optical.inverse();
  for (int b = 1; b < m->nbody; ++b) {
    const Eigen::Vector3d q0 = to_t0 * Eigen::Vector3d(blur_data_->xpos + 3 * b), q1 = to_t * Eigen::Vector3d(now->xpos + 3 * b);
    if (q0.z() < 0.05 || q1.z() < 0.05) continue;
    const Eigen::Vector2d u0 = f * q0.head<2>() / q0.z(), u1 = f * q1.head<2>() / q1.z();
    const Eigen::Vector2d half(0.5 * at_t.width, 0.5 * at_t.height);
    if ((u0.cwiseAbs().array() > half.array()).any() && (u1.cwiseAbs().array() > half.array()).any()) continue;
    pixels = std::max(pixels, (u1 - u0).norm());
  }
  blur_n_ = int(std::min<double>(double(p.get<std::int64_t>("blur_samples")), std::ceil(pixels)));
  blur_warp_ = p.get<std::string>("blur") == "warp";
  return std::max(1, blur_n_);
}

namespace {

Eigen::Isometry3d body_pose(const mjData* d, int b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
  T.translation() = Eigen::Vector3d(d->xpos + 3 * b);
  return T;
}

}  // namespace

cv::Mat SensorNode::exposure_blurred(const RenderRequest& at_t, const RenderOutput& sharp) {
  const int n = blur_n_;
  if (n <= 1) return sharp.bgr;
  const std::int64_t t = capture_ns(), t0 = blur_t0_;
  const bool warp = blur_warp_ && !sharp.depth.empty() && !sharp.segment.empty();
  cv::Mat sum;
  sharp.bgr.convertTo(sum, CV_32FC3);
  if (!warp) {
    for (int k = 0; k + 1 < n; ++k) {
      const std::int64_t tk = t0 + (t - t0) * k / (n - 1);
      world_->state_at(tk, blur_data_.get());
      RenderRequest req = at_t;
      req.world_T_optical = sensor_pose(blur_data_.get());
      req.depth = req.segmentation = false;
      RenderOutput out;
      renderer_->render(blur_data_.get(), req, out);
      cv::accumulate(out.bgr, sum);
    }
  } else {
    // A point seen at t on body b, in the optical frame at t, is at M_b x in the optical frame at
    // the window's start t0: its image moved by D over the exposure. The samples lie along D (a
    // motion straight and steady over a few ms), and each pixel of a sample takes the colour its
    // point's motion carries to it, approximated by the motion of the point it shows at t (a
    // smooth flow: backward warping).
    const mjModel* m = world_->model();
    const int w = sharp.bgr.cols, h = sharp.bgr.rows;
    const double f = 0.5 * at_t.height / std::tan(0.5 * at_t.fovy_deg * kDeg), cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
    world_->state_at(t0, blur_data_.get());
    std::vector<Eigen::Matrix<float, 3, 4>> M(std::size_t(m->nbody));
    const Eigen::Isometry3d camera_0_inv = sensor_pose(blur_data_.get()).inverse();
    for (int b = 0; b < m->nbody; ++b)
      M[std::size_t(b)] =
          (camera_0_inv * body_pose(blur_data_.get(), b) * body_pose(data_.get(), b).inverse() * at_t.world_T_optical)
              .matrix()
              .topRows<3>()
              .cast<float>();
    cv::Mat dx(h, w, CV_32F), dy(h, w, CV_32F), gx(h, w, CV_32F), gy(h, w, CV_32F);
    for (int y = 0; y < h; ++y) {
      const float* d = sharp.depth.ptr<float>(y);
      const int* g = sharp.segment.ptr<int>(y);
      float *ox = dx.ptr<float>(y), *oy = dy.ptr<float>(y), *px = gx.ptr<float>(y), *py = gy.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        // Nothing hit: a point far away, which only the camera's turn moves.
        const float z = std::isfinite(d[x]) && d[x] > 0 ? d[x] : 1e4f;
        const int body = g[x] >= 0 && g[x] < m->ngeom ? m->geom_bodyid[g[x]] : 0;
        const Eigen::Vector3f X(float((x - cx) / f) * z, float((y - cy) / f) * z, z);
        const Eigen::Vector3f Y = M[std::size_t(body)] * X.homogeneous();
        px[x] = float(x), py[x] = float(y);
        ox[x] = oy[x] = 0.0f;
        if (Y.z() > 1e-4f) ox[x] = float(f) * Y.x() / Y.z() + float(cx) - float(x), oy[x] = float(f) * Y.y() / Y.z() + float(cy) - float(y);
      }
    }
    cv::Mat map_x, map_y, sample;
    for (int k = 0; k + 1 < n; ++k) {
      const double along = 1.0 - double(k) / double(n - 1);  // of the way back to t0
      cv::scaleAdd(dx, -along, gx, map_x);
      cv::scaleAdd(dy, -along, gy, map_y);
      cv::remap(sharp.bgr, sample, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      cv::accumulate(sample, sum);
    }
  }
  cv::Mat blurred;
  sum.convertTo(blurred, CV_8UC3, 1.0 / n);
  return blurred;
}

void SensorNode::warn_objects_without_material(NodeContext& ctx, const std::string& instead) const {
  for (const auto& o : world_->objects())
    if (std::any_of(o.geoms.begin(), o.geoms.end(), [&](int g) { return !world_->geom_material(g); }))
      ctx.log(LogLevel::Warn, "object '" + o.id + "' of scene '" + world_->scene_file() +
                                  "' has no material (<numeric name=\"material:" + o.id +
                                  "\" data=\"reflectance roughness\"/>): " + instead);
}

void SensorNode::set_device_clock(double phase_s, double drift_ppm, double latency_s) {
  clock_phase_ns_ = phase_s * 1e9;
  clock_scale_ = 1.0 + drift_ppm * 1e-6;
  latency_ns_ = std::llround(latency_s * 1e9);
}

Eigen::Isometry3d SensorNode::sensor_pose(const mjData* data) const {
  const Eigen::Isometry3d mount = body_ >= 0 ? world_->body_pose(data, body_) : world_->camera_optical_pose(data, camera_);
  return mount * offset_;
}

std::mt19937_64 SensorNode::frame_rng(const NodeContext& ctx) const {
  const auto seed = std::uint64_t(ctx.params().get<std::int64_t>("seed"));
  const std::uint64_t name = fnv1a(ctx.node_name());
  std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(name), std::uint32_t(name >> 32),
                    std::uint32_t(ctx.invocation())};
  return std::mt19937_64(seq);
}

GroundTruth SensorNode::ground_truth(const RenderRequest& request, const RenderOutput& out, const CameraModel& camera) const {
  GroundTruthInput in;
  in.world = world_.get();
  in.data = data_.get();
  in.world_T_sensor = request.world_T_optical;
  in.camera = camera;
  in.segment = out.segment;
  in.sensor_frame = frame_id_;
  std::vector<int> unoccluded;
  if (visibility_) {
    const auto visible = objects_in_view(*world_, data_.get(), request.world_T_optical, camera);
    std::vector<std::vector<int>> sets;
    for (int i : visible) sets.push_back(world_->objects()[std::size_t(i)].geoms);
    const auto counts = renderer_->unoccluded_pixels(request, sets);
    unoccluded.assign(world_->objects().size(), 0);
    for (std::size_t k = 0; k < visible.size(); ++k) unoccluded[std::size_t(visible[k])] = counts[k];
    in.unoccluded = &unoccluded;
  }
  return compute_ground_truth(in);
}

void SensorNode::stop(NodeContext&) {
  blur_data_.reset();
  renderer_.reset();
  data_.reset();
  world_.reset();  // the world itself lives until the run's resources go
}

namespace {

// Why `d` (k1 k2 p1 p2 k3) is not a lens over `camera`'s image, or "". Coefficients are judged by
// what they do inside the field of view, not by size: a narrow lens's calibration has large,
// mutually cancelling k2 and k3 ([UR10e-binpick] §3.2: k2 -2.81, k3 45.1 on a 12 mm lens, under
// 0.3 % of radial distortion in the image). Over the image's half-diagonal the radial factor must
// stay within 0.5..1.5 and the distorted radius keep growing (no fold: every pixel has one source).
std::string lens_problem(const CameraModel& camera, const std::vector<double>& d) {
  for (double k : d)
    if (!std::isfinite(k)) return "coefficients must be finite (k1 k2 p1 p2 k3)";
  if (std::abs(d[2]) > 0.1 || std::abs(d[3]) > 0.1) return "tangential coefficients p1, p2 beyond +-0.1";
  const double x = std::max(camera.cx, camera.width - camera.cx) / camera.fx;
  const double y = std::max(camera.cy, camera.height - camera.cy) / camera.fy;
  const double r_max = 1.05 * std::hypot(x, y);
  double last = 0;
  for (int i = 1; i <= 200; ++i) {
    const double r = r_max * i / 200, r2 = r * r, g = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
    char at[96];
    std::snprintf(at, sizeof(at), " at %.0f %% of the image's half-diagonal", 100 * r / (r_max / 1.05));
    if (g < 0.5 || g > 1.5) return "the radial distortion scales the image by " + std::to_string(g) + at + " (a lens: 0.5..1.5)";
    if (r * g <= last) return std::string("the radial distortion folds the image back") + at;
    last = r * g;
  }
  return "";
}

}  // namespace

void ColourRealism::declare(Contract& c, const std::vector<double>& distortion, const std::string& source) {
  c.param<std::string>("realism", "ideal",
                       "ideal: the pinhole render with the constant noise of `noise`; realistic: the sensor model of "
                       "docs/simulator.md (lens distortion, noise by brightness, exposure and white-balance drift, and "
                       "what the sensor adds: depth, blur)")
      .one_of({"ideal", "realistic"});
  c.param<std::vector<double>>("distortion", distortion,
                               "realistic: lens distortion the images are delivered with, k1 k2 p1 p2 k3 (OpenCV; default: " +
                                   source + "); the outputs' CameraModel carries it unless `calibration` is set")
      .size(5);
  c.param<double>("shot_noise", 3e-4, "realistic: shot-noise variance per unit of linear intensity (0..1 scale)").range(0, 0.05);
  c.param<double>("read_noise", 1e-6, "realistic: signal-independent noise variance (linear, 0..1 scale)").range(0, 0.01);
  c.param<double>("exposure_drift", 0.03, "realistic: relative amplitude of the auto exposure's drift").range(0, 0.5);
  c.param<double>("white_balance_drift", 0.01, "realistic: relative amplitude of each channel's white-balance drift")
      .range(0, 0.2);
}

void ColourRealism::start(const Params& p, const CameraModel& camera,
                          const std::function<void(const std::string&, const std::string&)>& fail) {
  on_ = p.get<std::string>("realism") == "realistic";
  if (!on_) return;
  distortion_ = p.get<std::vector<double>>("distortion");
  const std::string lens = lens_problem(camera, distortion_);
  if (!lens.empty()) fail("distortion", lens);
  if (std::any_of(distortion_.begin(), distortion_.end(), [](double k) { return k != 0; }))
    distortion_maps(camera, distortion_, map_x_, map_y_);
  else
    distortion_.clear();  // an ideal lens: no remap, no coefficients on the outputs
  noise_.shot = p.get<double>("shot_noise");
  noise_.read = p.get<double>("read_noise");
  exposure_drift_ = p.get<double>("exposure_drift");
  white_balance_drift_ = p.get<double>("white_balance_drift");
  seed_ = std::uint64_t(p.get<std::int64_t>("seed"));
}

void ColourRealism::apply(cv::Mat& image, double t_s, std::mt19937_64& rng) const {
  if (!map_x_.empty()) {
    cv::Mat distorted;
    cv::remap(image, distorted, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    image = distorted;
  }
  expose_colour(image, exposure_gains(t_s, exposure_drift_, white_balance_drift_, seed_), noise_, rng);
}

cv::Mat ColourRealism::distort_nearest(const cv::Mat& image, const cv::Scalar& outside) const {
  if (map_x_.empty()) return image;
  cv::Mat out;
  cv::remap(image, out, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, outside);
  return out;
}

CameraModel ColourRealism::shown(CameraModel c, bool calibrated) const {
  // Ideal: the pinhole render has no lens, so a calibration's distortion (made of the realistic
  // camera) is not claimed for it; its K stays, which the cell's other calibrations go with.
  if (!on_) c.distortion.clear();
  else if (!calibrated && c.distortion.empty() && !distortion_.empty()) c.distortion = distortion_;
  return c;
}

void add_image_noise(cv::Mat& image, double sigma, std::mt19937_64& rng) {
  if (sigma <= 0) return;
  std::normal_distribution<double> n(0.0, sigma);
  for (int y = 0; y < image.rows; ++y) {
    auto* row = image.ptr<unsigned char>(y);
    for (int x = 0; x < image.cols * image.channels(); ++x) row[x] = cv::saturate_cast<unsigned char>(row[x] + n(rng));
  }
}

}  // namespace graspflow::sim
