// Shared part of the simulated sensor nodes: the world (a sim_world resource) and mount parameters, the
// sensor's clock (timestamps = simulation time, or a device clock of its own), the per-frame noise
// generator and ground truth.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "graspflow/node.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "ground_truth.hpp"
#include "kinect_model.hpp"
#include "render.hpp"
#include "world.hpp"

namespace graspflow::sim {

class SensorNode : public Node {
 public:
  void stop(NodeContext& ctx) override;

 protected:
  explicit SensorNode(std::string type) : type_(std::move(type)) {}

  // Parameters every sim sensor has: world, mount (camera or body + offset), size, fovy, fps,
  // count, noise seed, frame_id, calibration.
  static void declare_common(Contract& c, int width, int height, double fps, const std::string& camera);

  // Takes the graph's world, resolves the mount and creates a renderer of render_w x render_h.
  void start_sensor(NodeContext& ctx, int render_w, int render_h);
  // Closes the source after `count` frames (returns false); else picks this frame's capture time
  // on the sensor's clock, stamps the frame (capture + latency) and brings the render copy of the
  // state to the capture time.
  bool begin_frame(NodeContext& ctx);
  // A free-running device clock instead of the simulation's frame grid: frame k is captured at
  // phase + k x period x (1 + drift_ppm 1e-6) and stamped `latency` later, when its data would
  // reach the host (a driver stamps on arrival). Call in start(), after start_sensor().
  void set_device_clock(double phase_s, double drift_ppm, double latency_s);
  // The capture time of the current frame, ns of simulation time (= the stamp without a device clock).
  std::int64_t capture_ns() const { return capture_ns_; }
  std::int64_t period_ns() const { return period_ns_; }

  // realistic colour: `exposure_time` (default `exposure_s`), `blur_samples` and `blur`.
  static void declare_exposure(Contract& c, double exposure_s);
  // Motion blur, in two steps around the frame's render. blur_plan (before it): how many samples
  // the exposure window [capture - exposure, capture] needs, one per pixel that anything moved in
  // the image during it (the camera, or a body in front of it: an object, a hand, the arm), at
  // most `blur_samples`; 1: nothing moved. With `blur: warp` and more than one sample, render the
  // frame with depth and segmentation. exposure_blurred (after it): the mean of the samples, each
  // the render of `at_t` warped along each point's motion over the window to its time (blur:
  // warp) or rendered at it (render); `sharp` as it is when one sample is enough.
  int blur_plan(NodeContext& ctx, const RenderRequest& at_t);
  bool blur_warps() const { return blur_n_ > 1 && blur_warp_; }
  cv::Mat exposure_blurred(const RenderRequest& at_t, const RenderOutput& sharp);

  // Warns, naming the object and the scene, of every object with a geom whose material the scene
  // does not declare (<numeric name="material:NAME" .../>); `instead` says what the sensor uses.
  void warn_objects_without_material(NodeContext& ctx, const std::string& instead) const;

  // A thrown error that names the node, its type and the parameter.
  [[noreturn]] void fail(const NodeContext& ctx, const std::string& param, const std::string& message) const;

  // The CameraModel the outputs carry: the `calibration` file's K and distortion when one is set
  // (a real cell runs on calibrated intrinsics, not on the true ones), else `exact`. Rendering
  // and ground truth always use the exact camera.
  CameraModel output_camera(const CameraModel& exact) const { return calibrated_ ? *calibrated_ : exact; }

  // world_T_optical of the sensor in the current state (after begin_frame), or in `data`.
  Eigen::Isometry3d sensor_pose() const { return sensor_pose(data_.get()); }
  Eigen::Isometry3d sensor_pose(const mjData* data) const;
  double fovy_deg() const { return fovy_deg_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& frame_id() const { return frame_id_; }
  // Noise generator of this frame: a function of (seed, node name, invocation) only, so the same
  // seed gives the same frames whatever the thread interleaving.
  std::mt19937_64 frame_rng(const NodeContext& ctx) const;

  // Ground truth for a view rendered with segmentation just before (same request).
  GroundTruth ground_truth(const RenderRequest& request, const RenderOutput& out, const CameraModel& camera) const;

 public:
  bool masks() const { return masks_; }
  bool calibrated() const { return calibrated_.has_value(); }

 protected:

  std::string type_;
  std::shared_ptr<World> world_;
  DataPtr data_;
  std::unique_ptr<Renderer> renderer_;

 private:
  int camera_ = -1, body_ = -1;
  Eigen::Isometry3d offset_ = Eigen::Isometry3d::Identity();
  double fovy_deg_ = 45;
  int width_ = 0, height_ = 0;
  std::int64_t period_ns_ = 0;
  bool live_ = false;
  std::int64_t last_k_ = -1;  // the previous frame's index on the clock (live cameras), before the first: none
  double clock_phase_ns_ = 0, clock_scale_ = 1;
  std::int64_t latency_ns_ = 0, capture_ns_ = 0;
  std::string frame_id_;
  bool masks_ = true, visibility_ = true;
  std::optional<CameraModel> calibrated_;
  DataPtr blur_data_;  // the states inside the exposure window (exposure_blurred)
  std::int64_t blur_t0_ = 0;  // blur_plan: the window's start, its samples, warp or render
  int blur_n_ = 1;
  bool blur_warp_ = true;
};

// The colour half of `realism: realistic` (docs/simulator.md "Realistic sensing"), shared by the
// cameras: the image through the lens (distortion; the outputs' CameraModel carries it), sensor
// noise by brightness, the auto exposure's and white balance's drift.
class ColourRealism {
 public:
  // `realism` and the colour parameters, the lens distortion defaulting to `distortion` (from `source`).
  static void declare(Contract& c, const std::vector<double>& distortion, const std::string& source);
  // Reads the parameters (throws through `fail` for bad ones); `camera` is the exact render camera.
  void start(const Params& p, const CameraModel& camera, const std::function<void(const std::string&, const std::string&)>& fail);
  bool on() const { return on_; }
  // Ideal render -> the delivered image: distorted (bilinear), exposed at time t_s, noisy.
  void apply(cv::Mat& image, double t_s, std::mt19937_64& rng) const;
  // An image registered to the colour one (depth, labels) through the same lens, nearest neighbour.
  cv::Mat distort_nearest(const cv::Mat& image, const cv::Scalar& outside) const;
  // The CameraModel the outputs carry: realistic, the distortion added unless a calibration file
  // set one; ideal, no distortion (the render has no lens), a calibration's K kept.
  CameraModel shown(CameraModel c, bool calibrated) const;

 private:
  bool on_ = false;
  std::vector<double> distortion_;
  cv::Mat map_x_, map_y_;
  ColourNoiseParams noise_;
  double exposure_drift_ = 0, white_balance_drift_ = 0;
  std::uint64_t seed_ = 0;
};

// Adds zero-mean Gaussian noise of `sigma` grey levels to an 8-bit image.
void add_image_noise(cv::Mat& image, double sigma, std::mt19937_64& rng);

}  // namespace graspflow::sim
