// pose_error: metric ObjectPoses against GroundTruth -> run-report metrics, and a plain-language
// account of the run (what was found, where, how far from the truth, whether it was lifted).
//
// Example graph:
//   error: {type: pose_error, params: {object: wood_cube}}
//   edges:
//     - locate.objects -> error.objects
//     - kinect.ground_truth -> error.ground_truth
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "eval_nodes.hpp"
#include "pose_error.hpp"

namespace graspflow::eval {
namespace {

std::string vec(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.4f, %.4f, %.4f)", v.x(), v.y(), v.z());
  return b;
}

class PoseError : public Node {
 public:
  static Contract describe() {
    Contract c("Position error of metric ObjectPoses against ground truth, matched by id; records "
               "position_error_mm (Euclidean), position_error_x_mm/_y_mm/_z_mm (signed, estimate - truth, in "
               "the poses' frame) and detected (1/0) per frame; logs the first find, a summary and the lift at stop");
    c.input<ObjectPoses>("objects", "metric poses (pixel_to_world), any frame the graph's frames connect to the world");
    c.input<GroundTruth>("ground_truth", "from a sim sensor");
    c.param<std::string>("object", "", "ground-truth id to evaluate; empty: every pose whose id is a ground-truth object");
    c.param<std::string>("prefix", "", "prepended to the metric names (several pose_error nodes in one graph)");
    c.param<double>("rest_tolerance", 0.01,
                    "m: frames count only while the object is within this of where it was first seen (a cube in "
                    "the gripper is not what Table 3 measures); 0: every frame")
        .range(0, 100);
    c.param<double>("lift_height", 0.05, "m above the first sighting that counts as lifted, for the log at stop")
        .range(0, 10);
    c.param<double>("split_speed", 0.0,
                    "m/s: > 0 also records position_error_still_mm / position_error_moving_mm by whether the object's "
                    "true speed since the previous frame is below / above this (an object carried by a hand); 0: off")
        .range(0, 100);
    c.param<bool>("until_lifted", false, "stop evaluating once the object is lifted (lift_height above its first sighting): "
                                         "the frames after a grasp measure the arm, not the perception");
    return c;
  }

  void start(NodeContext& ctx) override {
    object_ = ctx.params().get<std::string>("object");
    prefix_ = ctx.params().get<std::string>("prefix");
    lift_height_ = ctx.params().get<double>("lift_height");
    rest_tolerance_ = ctx.params().get<double>("rest_tolerance");
    split_speed_ = ctx.params().get<double>("split_speed");
    until_lifted_ = ctx.params().get<bool>("until_lifted");
  }

  void process(NodeContext& ctx) override {
    const auto& poses = ctx.in<ObjectPoses>("objects");
    const auto& gt = ctx.in<GroundTruth>("ground_truth");
    track_lift(gt);
    const std::map<std::string, double> speed = split_speed_ > 0 ? speeds(gt, ctx.timestamp()) : std::map<std::string, double>{};
    if (!at_rest(gt) || (until_lifted_ && lifted())) return;
    bool detected = false;
    if (!poses.objects.empty()) {
      if (poses.frame_id.empty()) throw std::invalid_argument("input 'objects' has no frame_id");
      const Eigen::Isometry3d T = frame_T_world(ctx.frames(), poses.frame_id, gt);
      for (const auto& e : position_errors(poses, gt, T)) {
        if (!object_.empty() && e.id != object_) continue;
        if (rest_tolerance_ > 0 && moved(e.id, gt)) continue;
        detected = true;
        const Eigen::Vector3d d = e.delta() * 1000.0;
        ctx.record(prefix_ + "position_error_mm", d.norm());
        ctx.record(prefix_ + "position_error_x_mm", d.x());
        ctx.record(prefix_ + "position_error_y_mm", d.y());
        ctx.record(prefix_ + "position_error_z_mm", d.z());
        if (split_speed_ > 0 && speed.count(e.id))
          ctx.record(prefix_ + (speed.at(e.id) > split_speed_ ? "position_error_moving_mm" : "position_error_still_mm"), d.norm());
        errors_mm_.push_back(d.norm());
        ++found_;
        if (found_ == 1) {
          char b[160];
          std::snprintf(b, sizeof b, ": error %.2f mm (x %+.2f, y %+.2f, z %+.2f)", d.norm(), d.x(), d.y(), d.z());
          ctx.log(LogLevel::Info, "found '" + e.id + "' at " + vec(e.estimate) + " m in " + poses.frame_id +
                                      ", ground truth " + vec(e.truth) + b);
        }
      }
    }
    ++frames_;
    ctx.record(prefix_ + "detected", detected ? 1.0 : 0.0);
  }

  void stop(NodeContext& ctx) override {
    if (frames_ == 0) return;
    char b[256];
    std::snprintf(b, sizeof b, "%s in %lld of %lld frames at rest", object_.empty() ? "objects found" : ("'" + object_ + "' found").c_str(),
                  static_cast<long long>(found_), static_cast<long long>(frames_));
    std::string msg = b;
    if (found_) {
      // The median too: frames in which the arm's gripper covers the cube give a few large errors.
      std::vector<double> e = errors_mm_;
      std::sort(e.begin(), e.end());
      double sum = 0;
      for (double v : e) sum += v;
      std::snprintf(b, sizeof b, ", position error median %.2f mm, mean %.2f mm, max %.2f mm", e[e.size() / 2],
                    sum / double(e.size()), e.back());
      msg += b;
    }
    ctx.log(LogLevel::Info, msg);
    for (const auto& [id, h] : heights_) {
      if (!object_.empty() && id != object_) continue;
      std::snprintf(b, sizeof b, "'%s' %s: highest %.3f m above where it was first seen (lifted means > %.3f m)",
                    id.c_str(), h.max - h.rest > lift_height_ ? "was lifted" : "was not lifted", h.max - h.rest,
                    lift_height_);
      ctx.log(LogLevel::Info, b);
    }
  }

 private:
  void track_lift(const GroundTruth& gt) {
    for (const auto& g : gt.objects) {
      const Eigen::Vector3d p = g.pose_world.translation();
      auto it = heights_.find(g.id);
      if (it == heights_.end()) heights_[g.id] = {p.z(), p.z(), p};
      else it->second.max = std::max(it->second.max, p.z());
    }
  }
  // Each object's true speed since the previous frame (m/s); none on its first frame.
  std::map<std::string, double> speeds(const GroundTruth& gt, Timestamp t) {
    std::map<std::string, double> out;
    for (const auto& g : gt.objects) {
      const Eigen::Vector3d p = g.pose_world.translation();
      auto it = previous_.find(g.id);
      if (it != previous_.end() && t > it->second.first)
        out[g.id] = (p - it->second.second).norm() / (double(t - it->second.first) * 1e-9);
      previous_[g.id] = {t, p};
    }
    return out;
  }
  bool lifted() const {
    for (const auto& [id, h] : heights_)
      if ((object_.empty() || id == object_) && h.max - h.rest > lift_height_) return true;
    return false;
  }
  bool moved(const std::string& id, const GroundTruth& gt) const {
    const auto it = heights_.find(id);
    for (const auto& g : gt.objects)
      if (g.id == id && it != heights_.end()) return (g.pose_world.translation() - it->second.first_seen).norm() > rest_tolerance_;
    return false;
  }
  // The frame counts when the evaluated object (with `object` set) still rests where it was first seen.
  bool at_rest(const GroundTruth& gt) const { return object_.empty() || rest_tolerance_ <= 0 || !moved(object_, gt); }
  struct Height {
    double rest = 0, max = 0;
    Eigen::Vector3d first_seen = Eigen::Vector3d::Zero();
  };
  std::string object_, prefix_;
  double lift_height_ = 0.05, rest_tolerance_ = 0.01, split_speed_ = 0;
  bool until_lifted_ = false;
  std::map<std::string, std::pair<Timestamp, Eigen::Vector3d>> previous_;
  std::vector<double> errors_mm_;
  std::int64_t frames_ = 0, found_ = 0;
  std::map<std::string, Height> heights_;
};

}  // namespace

NodeType pose_error_type() { return GRASPFLOW_NODE(PoseError, "pose_error"); }

}  // namespace graspflow::eval
