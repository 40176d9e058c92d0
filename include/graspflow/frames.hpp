// Static transform tree declared in a graph (`frames:`) or read from calibration files.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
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

  bool has(const std::string& frame) const {
    if (parents_.count(frame)) return true;
    for (const auto& kv : parents_)
      if (kv.second.parent == frame) return true;
    return false;
  }

  // target_T_source: maps points expressed in `source` into `target`.
  std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source) const {
    const auto target_chain = to_root(target), source_chain = to_root(source);
    if (target_chain.back().first != source_chain.back().first) return std::nullopt;
    return target_chain.back().second.inverse() * source_chain.back().second;
  }
  Eigen::Isometry3d lookup(const std::string& target, const std::string& source) const {
    auto t = find(target, source);
    if (!t) throw FrameError("no transform between frames '" + target + "' and '" + source + "'");
    return *t;
  }

  std::vector<std::string> frames() const {
    std::vector<std::string> out;
    for (const auto& kv : parents_) {
      out.push_back(kv.first);
      out.push_back(kv.second.parent);
    }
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
};

}  // namespace graspflow
