// two_shot_depth: [UR10e-binpick] §4.1.1 "two shots": depth of the detected parts from the
// current frame and an earlier one taken baseline_m away (see two_shot.hpp for the geometry).
#include "two_shot_node.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/image.hpp"
#include "inputs.hpp"

namespace graspflow::orientation {

Contract TwoShotDepthNode::describe() {
  Contract c(
      "[UR10e-binpick] §4.1.1: depth of each detected part from two shots of one moving camera. Recent frames are "
      "kept; when the current frame's camera (its pose in base_frame at the frame's timestamp, from the graph's "
      "frames) is baseline_m +- baseline_tolerance_m from a kept one and turned by at most max_rotation_deg, the "
      "items of the two are paired (same class, where the camera motion puts them) and each pair's disparity d "
      "gives Z = f B / d (eq. 4.1; B = the actual translation, projected on the image plane). NaN where unknown");
  c.input<Image>("image", "bgr8, rgb8, mono8 or mono16 with its CameraModel; frame_id = the camera's optical frame");
  c.input<Detections>("detections",
                      "the frame's items (canny_hough_orientation: rotated.center = the picking point, needed by "
                      "method picking_point)");
  c.output<Detections>("detections", "the current frame's items, unchanged");
  c.primary_output<std::vector<double>>("depth",
                                "one per item, in order: metres along the camera's optical axis; NaN when the frame "
                                "has no partner shot, the item no pair or too few matches");
  c.param<double>("baseline_m", 0.06, "the move between the two shots, m (§4.1.1: 6 cm along the robot's y)")
      .range(1e-3, 10);
  c.param<double>("baseline_tolerance_m", 0.005, "a kept frame pairs when its camera is baseline_m +- this away")
      .range(0, 10);
  c.param<double>("max_rotation_deg", 1.0,
                  "largest rotation between the shots (compensated by the infinite homography K R K^-1)")
      .range(0, 10);
  c.param<std::string>("base_frame", "base_link", "the fixed frame the camera poses are looked up in");
  c.param<std::string>("method", "features",
                       "features: median disparity of features matched in the two boxes; picking_point: the "
                       "difference of the picking points, as the paper")
      .one_of({"features", "picking_point"});
  c.param<std::int64_t>("history", 30, "frames kept as candidate first shots").range(1, 1000);
  c.param<std::string>("features", "sift", "feature detector and descriptor").one_of({"sift", "orb"});
  c.param<double>("ratio", 0.8, "Lowe's ratio test: nearest / second-nearest descriptor distance").range(0.1, 1.0);
  c.param<double>("epipolar_px", 1.5, "largest distance of a match from its epipolar line, px").range(0.1, 50);
  c.param<std::int64_t>("min_matches", 5, "fewer inlier matches in a pair: no depth").range(1, 100000);
  c.param<std::int64_t>("max_features", 500, "features per box").range(10, 100000);
  c.param<double>("box_margin_px", 4.0, "features this far outside a box still count, px").range(0, 100);
  c.param<bool>("subpixel", true, "refine each match along its epipolar line by patch correlation");
  c.param<double>("min_depth_m", 0.2, "nearest depth a part may have, m (bounds the pairing search)").range(1e-3, 100);
  c.param<double>("max_depth_m", 2.0, "farthest depth a part may have, m").range(1e-3, 1000);
  c.param<double>("min_box_iou", 0.3, "overlap of the predicted and the found box needed to pair").range(0, 1);
  return c;
}

void TwoShotDepthNode::start(NodeContext& ctx) {
  const Params& p = ctx.params();
  baseline_m_ = p.get<double>("baseline_m");
  tolerance_m_ = p.get<double>("baseline_tolerance_m");
  base_frame_ = p.get<std::string>("base_frame");
  history_ = static_cast<std::size_t>(p.get<std::int64_t>("history"));
  params_.max_rotation_deg = p.get<double>("max_rotation_deg");
  params_.method = p.get<std::string>("method") == "picking_point" ? DisparityMethod::PickingPoint : DisparityMethod::Features;
  params_.features = p.get<std::string>("features") == "orb" ? FeatureType::Orb : FeatureType::Sift;
  params_.ratio = p.get<double>("ratio");
  params_.epipolar_px = p.get<double>("epipolar_px");
  params_.min_matches = p.get<int>("min_matches");
  params_.max_features = p.get<int>("max_features");
  params_.box_margin_px = p.get<double>("box_margin_px");
  params_.subpixel = p.get<bool>("subpixel");
  params_.min_depth_m = p.get<double>("min_depth_m");
  params_.max_depth_m = p.get<double>("max_depth_m");
  params_.min_box_iou = p.get<double>("min_box_iou");
  if (!(params_.min_depth_m < params_.max_depth_m))
    throw std::invalid_argument("parameters 'min_depth_m'/'max_depth_m': needs min_depth_m < max_depth_m");
  if (base_frame_.empty()) throw std::invalid_argument("parameter 'base_frame': must name a frame");
  stored_.clear();
}

const TwoShotDepthNode::Stored* TwoShotDepthNode::partner(const Shot& current, NodeContext& ctx) {
  for (auto it = stored_.rbegin(); it != stored_.rend(); ++it) {
    const Eigen::Isometry3d cur_T_old = current.base_T_camera.inverse() * it->shot.base_T_camera;
    const double moved = cur_T_old.translation().norm();
    const double turned = Eigen::AngleAxisd(cur_T_old.linear()).angle() * 180.0 / 3.14159265358979323846;
    if (std::abs(moved - baseline_m_) > tolerance_m_ || turned > params_.max_rotation_deg) continue;
    const CameraModel &a = it->shot.camera, &b = current.camera;
    if (a.fx != b.fx || a.fy != b.fy || a.cx != b.cx || a.cy != b.cy || a.distortion != b.distortion) continue;
    if (it->shot.gray.size() != current.gray.size()) {
      if (!warned_size_)
        ctx.log(LogLevel::Warn, "a frame baseline_m away has another image size (" + std::to_string(it->shot.gray.cols) +
                                    "x" + std::to_string(it->shot.gray.rows) + " vs " + std::to_string(current.gray.cols) +
                                    "x" + std::to_string(current.gray.rows) + "): not paired (warned once)");
      warned_size_ = true;
      continue;
    }
    return &*it;
  }
  return nullptr;
}

void TwoShotDepthNode::process(NodeContext& ctx) {
  const Image& img = ctx.in<Image>("image");
  const Detections& dets = ctx.in<Detections>("detections");
  ctx.emit("detections", ctx.input("detections"));  // the same packet: nothing is copied or changed
  std::vector<double> depth(dets.items.size(), std::numeric_limits<double>::quiet_NaN());
  const auto finish = [&](bool paired) {
    ctx.record("two_shot_paired", paired ? 1.0 : 0.0);
    ctx.emit("depth", std::move(depth));
  };
  Shot shot;
  shot.gray = gray_of(img);
  if (shot.gray.empty()) {
    ctx.log(LogLevel::Warn, "input 'image' is empty: depths NaN, frame not kept");
    return finish(false);
  }
  if (!img.camera || !img.camera->valid())
    throw std::invalid_argument("input 'image' has no valid CameraModel: two_shot_depth needs the intrinsics (fx, fy, "
                                "cx, cy) for Z = f B / d; give the camera source a calibration");
  if (img.camera->width != shot.gray.cols || img.camera->height != shot.gray.rows)
    throw std::invalid_argument("input 'image' is " + std::to_string(shot.gray.cols) + "x" + std::to_string(shot.gray.rows) +
                                " but its CameraModel " + std::to_string(img.camera->width) + "x" +
                                std::to_string(img.camera->height));
  if (dets.image_size.area() > 0 && dets.image_size != shot.gray.size()) {
    if (!warned_size_)
      ctx.log(LogLevel::Warn, "input 'detections' is for a " + std::to_string(dets.image_size.width) + "x" +
                                  std::to_string(dets.image_size.height) + " image, input 'image' is " +
                                  std::to_string(shot.gray.cols) + "x" + std::to_string(shot.gray.rows) +
                                  ": depths NaN (warned once)");
    warned_size_ = true;
    return finish(false);
  }
  const auto pose = img.frame_id.empty() ? std::nullopt : ctx.frames().find(base_frame_, img.frame_id, ctx.timestamp());
  if (!pose) {
    if (!warned_pose_)
      ctx.log(LogLevel::Warn, "no pose of the camera frame '" + img.frame_id + "' in base_frame '" + base_frame_ +
                                  "' at this frame's timestamp (frames: of the graph): depths NaN while it is unknown "
                                  "(warned once)");
    warned_pose_ = true;
    return finish(false);
  }
  shot.base_T_camera = *pose;
  shot.camera = *img.camera;
  shot.detections = dets;

  bool paired = false;
  if (const Stored* other = partner(shot, ctx); other && !dets.items.empty()) {
    TwoShotResult r;
    try {
      r = two_shot_depth(shot, other->shot, params_);
      paired = true;
    } catch (const std::invalid_argument& e) {
      ctx.log(LogLevel::Warn, std::string("frames not paired: ") + e.what());
    }
    for (std::size_t i = 0; i < r.items.size(); ++i) {
      depth[i] = r.items[i].depth_m;
      ctx.record("two_shot_depth_found", std::isfinite(depth[i]) ? 1.0 : 0.0);
      if (std::isfinite(depth[i])) ctx.record("two_shot_matches", r.items[i].matches);
    }
    ctx.record("two_shot_baseline_m", r.geometry.baseline_m);
  }
  stored_.push_back({ctx.timestamp(), std::move(shot)});
  while (stored_.size() > history_) stored_.pop_front();
  finish(paired);
}

}  // namespace graspflow::orientation
