// Transform tree of a graph: static transforms declared in `frames:` or read from calibration
// files, and optionally transforms that change over time (a robot's tf tree) from a resource
// named in `frames:` as `- {tf: RESOURCE}` (the ros plugin's `ros_tf`).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspflow {

// Fixed-axis roll, pitch, yaw (radians), as in URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The pose "x y z (m), roll pitch yaw (deg)" that node parameters spell as six numbers.
inline Eigen::Isometry3d pose_from_xyz_rpy_deg(const std::vector<double>& v) {
  constexpr double deg = 3.14159265358979323846 / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
  T.linear() = rotation_from_rpy(v.at(3) * deg, v.at(4) * deg, v.at(5) * deg);
  return T;
}

class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Transforms that change over time, looked up at a timestamp (ns, the packets' clock). Implemented
// by resources; must be safe to call from several nodes at once.
class TransformSource {
 public:
  static constexpr std::int64_t kLatest = std::numeric_limits<std::int64_t>::min();
  virtual ~TransformSource() = default;
  // target_T_source at time `at` (kLatest: the newest known); nullopt when not known (yet), or
  // not at that time.
  virtual std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source,
                                                std::int64_t at) const = 0;
  // The frames it knows now (for error messages).
  virtual std::vector<std::string> frames() const = 0;
};

// A forest of named frames; each child has one parent and the pose of the child in the parent
// (parent_T_child: maps points in the child frame into the parent frame).
class FrameTree {
 public:
  // Adds parent_T_child. Throws FrameError when `child` already has a parent or a cycle would form.
  void add(const std::string& parent, const std::string& child, const Eigen::Isometry3d& parent_T_child) {
    if (parent == child) throw FrameError("frame '" + child + "' cannot be its own parent");
    if (parents_.count(child))
      throw FrameError("frame '" + child + "' already has parent '" + parents_.at(child).parent + "'");
    for (std::string f = parent; parents_.count(f); f = parents_.at(f).parent)
      if (parents_.at(f).parent == child)
        throw FrameError("adding '" + parent + "' -> '" + child + "' would close a cycle");
    parents_[child] = {parent, parent_T_child};
  }

  // A frame of the static part.
  bool has(const std::string& frame) const {
    if (parents_.count(frame)) return true;
    for (const auto& kv : parents_)
      if (kv.second.parent == frame) return true;
    return false;
  }

  // Adds a source of changing transforms (see TransformSource). Static transforms hang off its
  // frames: a lookup that the static tree cannot answer joins the two static chains at their
  // roots through the source, so `{parent: tool0, child: camera, file: hand_eye.yml}` works with
  // tool0 coming from the robot's tf tree.
  void attach(std::shared_ptr<const TransformSource> source) {
    if (source) dynamic_.push_back(std::move(source));
  }
  bool has_dynamic() const { return !dynamic_.empty(); }

  // target_T_source: maps points expressed in `source` into `target`, at time `at` for the
  // attached sources (static transforms hold at every time).
  std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source,
                                        std::int64_t at = TransformSource::kLatest) const {
    const auto target_chain = to_root(target), source_chain = to_root(source);
    const auto& [target_root, root_T_target] = target_chain.back();
    const auto& [source_root, root_T_source] = source_chain.back();
    if (target_root == source_root) return root_T_target.inverse() * root_T_source;
    for (const auto& d : dynamic_)
      if (auto roots = d->find(target_root, source_root, at)) return root_T_target.inverse() * *roots * root_T_source;
    return std::nullopt;
  }
  Eigen::Isometry3d lookup(const std::string& target, const std::string& source,
                           std::int64_t at = TransformSource::kLatest) const {
    auto t = find(target, source, at);
    if (!t) throw FrameError("no transform between frames '" + target + "' and '" + source + "'");
    return *t;
  }

  // Every frame named, static and (as known now) dynamic.
  std::vector<std::string> frames() const {
    std::vector<std::string> out;
    for (const auto& kv : parents_) {
      out.push_back(kv.first);
      out.push_back(kv.second.parent);
    }
    for (const auto& d : dynamic_)
      for (auto& f : d->frames()) out.push_back(std::move(f));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

 private:
  struct Link {
    std::string parent;
    Eigen::Isometry3d parent_T_child;
  };
  // Every frame on the way to the root with root_T_frame.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> to_root(const std::string& frame) const {
    std::vector<std::pair<std::string, Eigen::Isometry3d>> chain{{frame, Eigen::Isometry3d::Identity()}};
    Eigen::Isometry3d root_T = Eigen::Isometry3d::Identity();
    for (std::string f = frame; parents_.count(f);) {
      const Link& l = parents_.at(f);
      root_T = l.parent_T_child * root_T;
      f = l.parent;
      chain.push_back({f, root_T});
    }
    return chain;
  }
  std::map<std::string, Link> parents_;
  std::vector<std::shared_ptr<const TransformSource>> dynamic_;
};

}  // namespace graspflow
