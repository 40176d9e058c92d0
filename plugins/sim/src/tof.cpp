// sim_tof_camera: the SR4000 model of tof_model.hpp on a supersampled render.
#include "graspflow/types/image.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "nodes.hpp"

#include <opencv2/imgproc.hpp>

namespace graspflow::sim {

Contract TofCamera::describe() {
  Contract c("Simulated Mesa SR4000 time-of-flight camera: organized cloud (x, y, z, amplitude), amplitude image, ground truth");
  c.output<PointCloud>("cloud", "organized width x height cloud in the origin frame (<frame_id>_origin); NaN = no valid return");
  c.output<Image>("amplitude", "mono16 amplitude (infrared return) image, for calibration against a lab camera");
  c.output<GroundTruth>("ground_truth", "objects in the ToF optical frame, masks at the ToF resolution");
  c.output<Eigen::Isometry3d>("sensor_pose", "world_T_optical of the ToF camera at this frame");
  // SR4000: 176 x 144 pixels, about 30 fps in the seed paper's set-up.
  declare_common(c, 176, 144, 30.0, "tof");
  c.param<std::vector<double>>("origin_offset", std::vector<double>{0, 0, 0.02},
                               "position of the cloud origin in the optical frame, m (just in front of the lens)")
      .size(3);
  c.param<double>("white_noise", 0.002, "range noise independent of the signal, 1 sigma, m").at_least(0);
  c.param<double>("amplitude_noise", 0.004, "range noise at the reference amplitude (a white wall at 2 m), m; grows as 1/amplitude").at_least(0);
  c.param<double>("min_amplitude", 200.0, "returns weaker than this are invalid (NaN)").at_least(0);
  c.param<double>("modulation_mhz", 30.0, "modulation frequency (30 MHz: 5 m non-ambiguous range)").range(1, 1000);
  c.param<std::int64_t>("supersample", 3, "sub-pixels per pixel side; mixed pixels at depth edges need >= 2").range(1, 8);
  return c;
}

void TofCamera::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  supersample_ = int(p.get<std::int64_t>("supersample"));
  const auto offset = p.get<std::vector<double>>("origin_offset");  // 3 values: checked by the loader
  tof_.origin_offset = Eigen::Vector3d(offset[0], offset[1], offset[2]);
  tof_.white_noise_m = p.get<double>("white_noise");
  tof_.amplitude_noise_m = p.get<double>("amplitude_noise");
  tof_.min_amplitude = p.get<double>("min_amplitude");
  tof_.modulation_hz = p.get<double>("modulation_mhz") * 1e6;
  const int w = int(p.get<std::int64_t>("width")), h = int(p.get<std::int64_t>("height"));
  start_sensor(ctx, w * supersample_, h * supersample_);
}

void TofCamera::process(NodeContext& ctx) {
  if (!begin_frame(ctx)) return;
  const Eigen::Isometry3d pose = sensor_pose();
  const CameraModel cam = camera_model_from_fovy(width(), height(), fovy_deg());

  RenderRequest fine;
  fine.world_T_optical = pose;
  fine.width = width() * supersample_;
  fine.height = height() * supersample_;
  fine.fovy_deg = fovy_deg();
  RenderOutput ss;
  renderer_->render(data_.get(), fine, ss);
  // Ground truth at the native resolution (pixel centres), rendered last for the unoccluded passes.
  RenderRequest native = fine;
  native.width = width();
  native.height = height();
  native.color = native.depth = false;
  native.segmentation = masks();
  RenderOutput seg;
  if (masks()) renderer_->render(data_.get(), native, seg);
  GroundTruth gt = ground_truth(native, seg, cam);
  gt.sensor_frame = frame_id();

  cv::Mat albedo;
  cv::cvtColor(ss.bgr, albedo, cv::COLOR_BGR2GRAY);
  auto rng = frame_rng(ctx);
  const bool noisy = tof_.white_noise_m > 0 || tof_.amplitude_noise_m > 0;
  TofFrame frame = simulate_tof(ss.depth, albedo, supersample_, cam, tof_, noisy ? &rng : nullptr);
  frame.cloud.frame_id = frame_id() + "_origin";
  ctx.emit("cloud", std::move(frame.cloud));
  // The cloud is the sensor's own measurement; the amplitude image carries the calibrated camera
  // (`calibration`), which is what a cell registering it to another camera works with.
  ctx.emit("amplitude", Image{frame.amplitude, "mono16", frame_id(), output_camera(cam)});
  ctx.emit("ground_truth", std::move(gt));
  ctx.emit("sensor_pose", pose);
}

}  // namespace graspflow::sim
