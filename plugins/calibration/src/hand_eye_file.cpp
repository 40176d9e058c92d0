#include "hand_eye_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <stdexcept>

#include "atomic_file.hpp"

namespace graspflow::calibration {

namespace {

std::string at(const std::string& path, const YAML::Node& n) { return path + ":" + std::to_string(n.Mark().line + 1); }

std::vector<double> numbers(const std::string& path, const YAML::Node& n, const char* key, std::size_t count) {
  const YAML::Node v = n[key];
  if (!v.IsSequence() || (count && v.size() != count))
    throw std::runtime_error(at(path, v ? v : n) + ": '" + key + "' must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const YAML::Node& x : v) {
    try {
      out.push_back(x.as<double>());
    } catch (const YAML::Exception&) {
      throw std::runtime_error(at(path, x) + ": '" + key + "' has '" + x.Scalar() + "', not a number");
    }
    if (!std::isfinite(out.back())) throw std::runtime_error(at(path, x) + ": '" + key + "' has a value that is not finite");
  }
  return out;
}

RobotPose read_pose(const std::string& path, const YAML::Node& e) {
  if (!e.IsMap()) throw std::runtime_error(at(path, e) + ": a pose is a map {image, translation, quaternion} or {image, matrix}");
  RobotPose p;
  if (e["image"]) p.image = e["image"].as<std::string>();
  if (e["joints"]) p.joints = numbers(path, e, "joints", 0);
  if (e["matrix"]) {
    const std::vector<double> m = numbers(path, e, "matrix", 16);
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = m[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || std::abs(R.determinant() - 1) > 1e-4 ||
        (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
      throw std::runtime_error(at(path, e["matrix"]) + ": 'matrix' is not a rigid transform (rotation and translation)");
    p.base_T_tool.matrix() = M;
    return p;
  }
  if (!e["translation"] || !e["quaternion"])
    throw std::runtime_error(at(path, e) + ": the pose needs 'translation' + 'quaternion' (x y z w) or 'matrix'");
  const std::vector<double> t = numbers(path, e, "translation", 3), q = numbers(path, e, "quaternion", 4);
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (std::abs(quat.norm() - 1) > 1e-3)
    throw std::runtime_error(at(path, e["quaternion"]) + ": 'quaternion' (x y z w) has norm " + std::to_string(quat.norm()) +
                             ", not 1");
  p.base_T_tool.linear() = quat.normalized().toRotationMatrix();
  p.base_T_tool.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return p;
}

cv::Mat cv_matrix(const Eigen::Isometry3d& T) {
  cv::Mat m;
  cv::eigen2cv(Eigen::Matrix4d(T.matrix()), m);
  return m;
}

}  // namespace

std::vector<RobotPose> read_robot_poses(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": not YAML (" + e.msg + ")");
  }
  if (!root.IsMap() || !root["poses"] || !root["poses"].IsSequence())
    throw std::runtime_error(path + ": expected a list 'poses:' of robot poses (base_T_tool)");
  std::vector<RobotPose> out;
  try {
    for (const YAML::Node& e : root["poses"]) out.push_back(read_pose(path, e));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return out;
}

void write_robot_poses(const std::vector<RobotPose>& poses, const std::string& path) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp);
    f << "# base_T_tool at each picture (robot base frame, m; quaternion x y z w)\nposes:\n" << std::setprecision(10);
    for (const RobotPose& p : poses) {
      const Eigen::Quaterniond q(p.base_T_tool.linear());
      const Eigen::Vector3d t = p.base_T_tool.translation();
      f << "  - {image: " << p.image << ", translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "], quaternion: [" << q.x()
        << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]";
      if (!p.joints.empty()) {
        f << ", joints: [";
        for (std::size_t i = 0; i < p.joints.size(); ++i) f << (i ? ", " : "") << p.joints[i];
        f << "]";
      }
      f << "}\n";
    }
    if (!f) throw std::runtime_error(path + ": cannot be written");
  });
}

void write_hand_eye(const HandEyeResult& r, const HandEyeFileInfo& info, const std::string& path) {
  const HandEyeSolution& s = r.chosen();
  write_atomically(path, [&](const std::string& tmp) {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw std::runtime_error(path + ": cannot be written");
    fs.writeComment(" T: " + info.parent_frame + "_T_" + info.child_frame + " (maps points in " + info.child_frame + " into " +
                    info.parent_frame + "); a graph reads it with frames: {parent: " + info.parent_frame + ", child: " +
                    info.child_frame + ", file: <this file>, key: T}");
    fs << "T" << cv_matrix(s.X);
    fs << "parent_frame" << info.parent_frame << "child_frame" << info.child_frame;
    fs << "setup" << to_string(r.setup) << "method" << s.method;
    fs << (r.setup == HandEyeSetup::EyeInHand ? "base_T_board" : "tool_T_board") << cv_matrix(s.Z);
    fs << "reprojection_rms" << s.reprojection_rms << "board_spread_mm" << s.spread_mm << "board_spread_deg" << s.spread_deg;
    fs << "rotation_range_deg" << r.rotation_range_deg << "views" << info.views << "board" << info.board;
    fs << "intrinsics" << info.intrinsics << "calibration_time" << info.date;
    fs << "methods" << "[";
    for (const HandEyeSolution& m : r.solutions) {
      fs << "{" << "method" << m.method << "ok" << static_cast<int>(m.ok);
      if (m.ok) fs << "T" << cv_matrix(m.X) << "reprojection_rms" << m.reprojection_rms << "board_spread_mm" << m.spread_mm;
      else fs << "error" << m.error;
      fs << "}";
    }
    fs << "]";
  });
}

}  // namespace graspflow::calibration
