// detections_to_grasps: oriented 2D detections of parts lying on a surface -> top grasps in the
// robot's base frame ([UR10e-binpick] §3.6 and §6): the picking point's ray from the camera meets
// the surface at a predefined height (one shot: "the robot has a pre-defined height"), or is cut at
// the depth that two_shot_depth measured (§4.1.1); the part's image axis becomes the tool's yaw.
//
//   to_grasps: {type: detections_to_grasps, params: {surface_z: 0.01, widths: [0.008, 0.012, 0.016]}}
//   edges:
//     - head_tail.detections -> to_grasps.detections
//     - camera.image -> to_grasps.image          # its CameraModel and optical frame
//     - two_shot.depth -> to_grasps.depth        # optional
//
// The tool pose of a target: z down (the approach), x along the part's axis pointing the way the
// detection's angle points (tail -> head once head_tail has run), the fingers closing along y,
// across the part. A parallel gripper does not care about x's sign; the station strategy does.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "detections_to_grasps.hpp"
#include "graspflow/types/image.hpp"

namespace graspflow::geometry {

Contract DetectionsToGrasps::describe() {
  Contract c("Oriented detections of parts on a surface -> top GraspTargets in the target frame: the picking point's "
             "ray meets the surface at a predefined height, or stops at a measured depth ([UR10e-binpick] §6, "
             "§4.1.1); camera -> target from the graph's frames at the image's timestamp");
  c.input<Detections>("detections", "oriented detections (rotated: picking point and axis); size 0: not picked");
  c.input<Image>("image", "the image they were found in: its CameraModel and optical frame (frame_id)");
  c.optional_input<std::vector<double>>("depth", "per detection, metres along the optical axis to the part's top "
                                                 "(two_shot_depth); NaN or absent: the surface height");
  c.optional_input<std::vector<double>>("head_confidence", "per detection, head_tail's confidence (0: head unknown), "
                                                           "for head_known_in");
  c.primary_output<GraspTargets>("targets", "top grasps in target_frame: those with clear jaws first (jaw_opening_m), "
                                            "then nearest first with depths, else best score");
  c.param<std::string>("target_frame", "base_link", "frame of the targets (the arm's base frame)")
      .check<std::string>([](const std::string& v) { return !v.empty(); }, "must not be empty");
  c.param<std::string>("camera_frame", "", "the camera's optical frame; empty: the image's frame_id");
  c.param<double>("surface_z", 0.0, "height of the surface the parts lie on, m in target_frame");
  c.param<std::vector<double>>("heights", std::vector<double>{},
                               "per class id: the grasp height above the surface, m (half the part's thickness); "
                               "empty or missing class: default_height")
      .range(0, 1);
  c.param<double>("default_height", 0.005, "grasp height above the surface of a class without one, m").range(0, 1);
  c.param<std::vector<double>>("widths", std::vector<double>{},
                               "per class id: the part's width across the fingers, m; empty or missing class: default_width")
      .range(0, 1);
  c.param<double>("default_width", 0.02, "width of a class without one, m").range(0, 1);
  c.param<double>("width_margin", 0.01, "m added to the part's width for the opening").range(0, 1);
  c.param<double>("max_width", 0.16, "widest opening (OnRobot RG6: 160 mm); wider parts get no target").range(0, 10);
  c.param<double>("min_score", 0.0, "detections scored lower get no target").range(0, 1);
  c.param<std::vector<double>>("head_known_in", std::vector<double>{},
                               "areas x_min y_min x_max y_max (m, target_frame), 4 values each: a grasp in one of them "
                               "needs its head told (head_confidence > 0), else no target - on an intermediate "
                               "station the head decides which way the part is turned and placed; empty: off")
      .check<std::vector<double>>([](const std::vector<double>& v) { return v.size() % 4 == 0; }, "needs 4 values per area");
  c.param<double>("jaw_opening_m", 0.0,
                  "the gripper's smallest opening at the pick, m (it opens to at least the part's width + "
                  "jaw_margin_m); > 0: a part with another detection in what the jaws sweep "
                  "(jaw_length_m along its axis; the opening and both jaws across) is ranked after the parts with "
                  "clear jaws (it would be closed on too, or lie under a jaw); 0: not checked")
      .range(0, 1);
  c.param<std::string>("blocked", "last",
                       "what a part with another detection in its jaws' sweep gets: ranked last, or skipped (no "
                       "target: the jaws would come down on another part)")
      .one_of({"last", "skip"});
  c.param<std::vector<double>>("keep_in", std::vector<double>{},
                               "areas in target_frame the jaws must come down in, 4 values each: x_min, y_min, x_max, "
                               "y_max (a bin's inner floor: a part whose jaws' sweep reaches over a wall gets no target); "
                               "empty: anywhere")
      .check<std::vector<double>>([](const std::vector<double>& v) { return v.size() % 4 == 0; },
                                  "needs 4 values per area");
  c.param<double>("grip_slide_m", 0.0,
                  "when the jaws are blocked (jaw_opening_m) or reach out of keep_in at the picking point: how far "
                  "along the part's axis, m, the grasp may move each way to a place where they are clear, the pads "
                  "kept on the part (its box's chord) and head_clearance_m off its head; 0: the picking point only")
      .range(0, 1);
  c.param<double>("grip_slide_step_m", 0.004, "step of that search, m").range(1e-4, 1);
  c.param<std::vector<double>>("head_clearance_m", std::vector<double>{},
                               "per class id: how far the pads stay from the part's end farther from the picking "
                               "point when sliding (a screw's head, whose picking point is the thread's centre), or "
                               "from both ends for a class with grip_from_head_m, m; empty or missing class: 0")
      .range(0, 1);
  c.param<std::vector<double>>("grip_from_head_m", std::vector<double>{},
                               "per class id: > 0: the grasp on the part's axis this far back from its head end (the "
                               "end of its box's chord the detection's angle points to, after head_tail), m, instead "
                               "of the picking point: a part held a known distance from its head goes into a socket "
                               "at a known height; empty, missing class or 0: the picking point")
      .range(0, 1);
  c.param<double>("jaw_margin_m", 0.01, "m the gripper opens wider than the part (station_pick's open_margin)")
      .range(0, 1);
  c.param<double>("jaw_length_m", 0.024, "a jaw's pad along the part's axis, m (OnRobot RG6: 24 mm)").range(0.001, 1);
  c.param<double>("jaw_thickness_m", 0.01, "a jaw's pad across the part's axis, m").range(0.001, 1);
  return c;
}

namespace {
// Areas x_min y_min x_max y_max each: the minima below the maxima, else an error naming the parameter.
void check_areas(const char* param, const std::vector<double>& areas) {
  for (std::size_t k = 0; k + 3 < areas.size(); k += 4)
    if (!(areas[k] < areas[k + 2] && areas[k + 1] < areas[k + 3]))
      throw std::invalid_argument(std::string("parameter '") + param + "': area " + std::to_string(k / 4) +
                                  " needs x_min < x_max and y_min < y_max");
}
}  // namespace

void DetectionsToGrasps::start(NodeContext& ctx) {
  const auto& p = ctx.params();
  target_frame_ = p.get<std::string>("target_frame");
  camera_frame_ = p.get<std::string>("camera_frame");
  grasp_.surface_z = p.get<double>("surface_z");
  grasp_.heights = p.get<std::vector<double>>("heights");
  grasp_.widths = p.get<std::vector<double>>("widths");
  grasp_.default_height = p.get<double>("default_height");
  grasp_.default_width = p.get<double>("default_width");
  grasp_.width_margin = p.get<double>("width_margin");
  grasp_.max_width = p.get<double>("max_width");
  min_score_ = p.get<double>("min_score");
  head_known_in_ = p.get<std::vector<double>>("head_known_in");
  check_areas("head_known_in", head_known_in_);
  grip_.jaws.opening = p.get<double>("jaw_opening_m");
  grip_.jaws.margin = p.get<double>("jaw_margin_m");
  skip_blocked_ = p.get<std::string>("blocked") == "skip";
  grip_.keep_in = p.get<std::vector<double>>("keep_in");
  check_areas("keep_in", grip_.keep_in);
  if (!grip_.keep_in.empty() && !(grip_.jaws.opening > 0))
    throw std::invalid_argument("parameter 'keep_in' needs 'jaw_opening_m' (the jaws' sweep it checks)");
  grip_.slide = p.get<double>("grip_slide_m");
  grip_.slide_step = p.get<double>("grip_slide_step_m");
  grip_.head_clearance = p.get<std::vector<double>>("head_clearance_m");
  grip_.from_head = p.get<std::vector<double>>("grip_from_head_m");
  if (grip_.slide > 0 && !(grip_.jaws.opening > 0))
    throw std::invalid_argument("parameter 'grip_slide_m' needs 'jaw_opening_m' (the jaws' sweep it clears)");
  grip_.jaws.length = p.get<double>("jaw_length_m");
  grip_.jaws.thickness = p.get<double>("jaw_thickness_m");
}

void DetectionsToGrasps::process(NodeContext& ctx) {
  const auto& dets = ctx.in<Detections>("detections");
  const auto& img = ctx.in<Image>("image");
  const std::vector<double>* depth = ctx.has("depth") ? &ctx.in<std::vector<double>>("depth") : nullptr;
  if (depth && depth->size() != dets.items.size())
    throw std::invalid_argument("input 'depth' has " + std::to_string(depth->size()) + " values for " +
                                std::to_string(dets.items.size()) + " detections: both must come from one frame");
  const std::vector<double>* head = ctx.has("head_confidence") ? &ctx.in<std::vector<double>>("head_confidence") : nullptr;
  if (!head_known_in_.empty() && !head)
    throw std::invalid_argument("parameter 'head_known_in' needs input 'head_confidence' (head_tail.confidence)");
  if (head && head->size() != dets.items.size())
    throw std::invalid_argument("input 'head_confidence' has " + std::to_string(head->size()) + " values for " +
                                std::to_string(dets.items.size()) + " detections: both must come from one frame");
  if (!img.camera || !img.camera->valid())
    throw std::invalid_argument("input 'image' has no CameraModel: calibrate the camera (docs/calibration.md) or give "
                                "the sensor its calibration file");
  const CameraModel& K = *img.camera;
  const std::string cam_frame = camera_frame_.empty() ? img.frame_id : camera_frame_;
  if (cam_frame.empty())
    throw std::invalid_argument("input 'image' has no frame_id: set parameter 'camera_frame' to its optical frame");
  const auto T = ctx.frames().find(target_frame_, cam_frame, ctx.timestamp());
  GraspTargets out;
  out.frame_id = target_frame_;
  if (!T) {
    // A robot's changing frames may not be known yet for this time: no target, not a failure.
    if (log_.first("no transform " + target_frame_ + " <- " + cam_frame))
      ctx.log(LogLevel::Warn, "no transform from camera frame '" + cam_frame + "' to '" + target_frame_ +
                                  "' at t=" + std::to_string(ctx.timestamp()) + " ns: no targets from this frame");
    ctx.emit("targets", std::move(out));
    return;
  }
  struct Ranked {
    GraspTarget target;
    double distance;
    bool blocked;
  };
  int blocked = 0, outside = 0, slides = 0;
  std::vector<Ranked> ranked;
  std::string why;  // per detection, for the debug log: what it got
  const auto note = [&](std::size_t i, const Detection& d, const char* what) {
    why += (why.empty() ? "" : ", ") + std::to_string(i) + " '" + d.label + "' " + what;
  };
  for (std::size_t i = 0; i < dets.items.size(); ++i) {
    const Detection& d = dets.items[i];
    if (d.score < min_score_) {
      note(i, d, "scored low");
      continue;
    }
    const double z = depth ? (*depth)[i] : std::numeric_limits<double>::quiet_NaN();
    const GripChoice c = choose_grip(dets, i, K, *T, z, grasp_, grip_);
    const PartGrasp& g = c.grasp;
    if (g.failure == PartGrasp::Failure::NoOrientation && log_.first("no orientation " + d.label))
      ctx.log(LogLevel::Info, "a '" + d.label + "' without an orientation (no lines in its box): not picked");
    if (g.failure == PartGrasp::Failure::TooWide && log_.first("wide " + d.label))
      ctx.log(LogLevel::Warn, "'" + d.label + "' needs " + std::to_string(g.width) + " m, wider than max_width: not picked");
    if (!g.target) {
      note(i, d, g.failure == PartGrasp::Failure::NoOrientation ? "no orientation"
                 : g.failure == PartGrasp::Failure::TooWide   ? "too wide"
                                                              : "its ray misses the surface");
      continue;
    }
    if (head && !((*head)[i] > 0) && in_areas(head_known_in_, g.target->pose.translation())) {
      if (log_.first("head unknown " + d.label))
        ctx.log(LogLevel::Info, "a '" + d.label + "' in head_known_in whose head is not told: not picked from such a frame");
      note(i, d, "head unknown");
      continue;
    }
    const bool jaws = c.blocked, inside = c.inside, slid = c.slid;
    blocked += jaws;
    if (jaws && skip_blocked_) {
      note(i, d, "another part in the jaws' sweep");
      continue;
    }
    if (!inside) {
      ++outside;
      note(i, d, "jaws outside keep_in");
      continue;
    }
    if (slid) ++slides;
    note(i, d, jaws ? "target, jaws blocked" : slid ? "target, slid along its axis" : "target");
    ranked.push_back({*g.target, std::isfinite(z) && z > 0 ? z : std::numeric_limits<double>::infinity(), jaws});
  }
  // Clear jaws first (jaw_opening_m), then the nearest (the top of a pile, [UR10e-binpick] §6's
  // two-shot run), then the best score.
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.blocked != b.blocked) return !a.blocked;
    return a.distance != b.distance ? a.distance < b.distance : a.target.score > b.target.score;
  });
  for (auto& r : ranked) out.targets.push_back(std::move(r.target));
  if (!dets.items.empty()) {
    const Eigen::Vector3d cam = T->translation(), look = T->linear().col(2);
    char at[96];
    std::snprintf(at, sizeof at, " (camera at %.3f %.3f %.3f, looking %.2f %.2f %.2f)", cam.x(), cam.y(), cam.z(), look.x(),
                  look.y(), look.z());
    ctx.log(LogLevel::Debug, std::to_string(dets.items.size()) + " detections: " + why + at);
  }
  ctx.record("grasp_targets", static_cast<double>(out.targets.size()));
  if (grip_.jaws.opening > 0) ctx.record("grasp_targets_blocked", blocked);
  if (!grip_.keep_in.empty()) ctx.record("grasp_targets_outside", outside);
  if (grip_.slide > 0) ctx.record("grasp_targets_slid", slides);
  ctx.emit("targets", std::move(out));
}


}  // namespace graspflow::geometry
