#include "frames_parse.hpp"

#include <boost/filesystem.hpp>
#include <cmath>
#include <opencv2/core.hpp>

#include "param_parse.hpp"

namespace graspflow::detail {

namespace {
const std::vector<std::string> kFrameKeys = {"parent", "child", "translation", "rpy", "quaternion", "file", "key"};

bool numbers(const SourceFile& f, const YAML::Node& n, std::size_t count, const std::string& what,
             std::vector<double>& out, DiagnosticSink& sink) {
  const std::string form = what == "quaternion" ? " [x, y, z, w]" : what == "rpy" ? " [roll, pitch, yaw]" : " [x, y, z]";
  ParamSpec spec = option_spec(what, ParamType::DoubleList);
  ParamValue v;
  std::string err;
  int bad = -1;
  if (!parse_param(spec, n, v, err, &bad)) {
    sink.error(param_loc(f, n, bad), "frame '" + what + "' must be a list of " + std::to_string(count) + " numbers" + form +
                                         (bad >= 0 ? ": " + err : std::string()));
    return false;
  }
  out = std::get<std::vector<double>>(v);
  if (out.size() != count) {
    sink.error(loc_of(f, n), "frame '" + what + "' must be a list of " + std::to_string(count) + " numbers" + form +
                                 ", got " + std::to_string(out.size()));
    return false;
  }
  return true;
}

bool from_file(const SourceFile& f, const YAML::Node& entry, Eigen::Isometry3d& T, DiagnosticSink& sink) {
  const YAML::Node file = entry["file"];
  const YAML::Node key_node = entry["key"];
  if (!file.IsScalar() || file.Scalar().empty() || (key_node && !key_node.IsScalar())) {
    sink.error(loc_of(f, file.IsScalar() && key_node ? key_node : file),
               "frame 'file' must be a path and 'key' the name of a 4x4 matrix in it");
    return false;
  }
  const std::string key = key_node ? key_node.Scalar() : "T";
  boost::filesystem::path p(file.Scalar());
  if (p.is_relative()) p = boost::filesystem::path(f.dir) / p;
  boost::system::error_code ec;
  if (!boost::filesystem::is_regular_file(p, ec)) {
    sink.error(loc_of(f, file), "frame file '" + file.Scalar() + "' not found (looked for " + p.lexically_normal().string() + ")");
    return false;
  }
  try {
    cv::FileStorage fs(p.string(), cv::FileStorage::READ);
    cv::Mat m;
    fs[key] >> m;
    if (m.empty() || m.rows != 4 || m.cols != 4) {
      sink.error(loc_of(f, file), "frame file '" + file.Scalar() + "' has no 4x4 matrix '" + key + "'");
      return false;
    }
    m.convertTo(m, CV_64F);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m.at<double>(r, c);
    const Eigen::Matrix3d R = T.linear();
    // Written so that NaN fails too; a reflection (det -1) is orthogonal but not a pose.
    const bool rigid = (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() <= 1e-3 && R.determinant() > 0 &&
                       T.translation().allFinite() && (T.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() <= 1e-9;
    if (!rigid) {
      sink.error(loc_of(f, file), "frame file '" + file.Scalar() + "': '" + key + "' is not a rigid transform");
      return false;
    }
  } catch (const cv::Exception& e) {
    sink.error(loc_of(f, file), "frame file '" + file.Scalar() + "' cannot be read: " + e.msg);
    return false;
  }
  return true;
}
}  // namespace

void add_frame(const SourceFile& f, const YAML::Node& entry, FrameTree& tree, DiagnosticSink& sink) {
  if (!entry.IsMap()) {
    sink.error(loc_of(f, entry), "frame entry must be a map {parent, child, translation, rpy|quaternion}");
    return;
  }
  bool ok = check_keys(f, entry, kFrameKeys, "frame: ", sink);
  const YAML::Node parent = entry["parent"], child = entry["child"];
  if (!parent || !child || !parent.IsScalar() || !child.IsScalar() || parent.Scalar().empty() ||
      child.Scalar().empty()) {
    sink.error(loc_of(f, entry), "frame entry needs 'parent' and 'child' frame names");
    return;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (entry["file"]) {
    if (entry["translation"] || entry["rpy"] || entry["quaternion"]) {
      sink.error(loc_of(f, entry["file"]), "frame: give either 'file' or translation/rotation, not both");
      return;
    }
    if (!from_file(f, entry, T, sink)) return;
  } else {
    std::vector<double> v;
    if (entry["translation"]) {
      if (numbers(f, entry["translation"], 3, "translation", v, sink)) T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      else ok = false;
    }
    if (entry["rpy"] && entry["quaternion"]) {
      sink.error(loc_of(f, entry["quaternion"]), "frame: give 'rpy' or 'quaternion', not both");
      return;
    }
    if (entry["rpy"]) {
      if (numbers(f, entry["rpy"], 3, "rpy", v, sink)) T.linear() = rotation_from_rpy(v[0], v[1], v[2]);
      else ok = false;
    }
    if (entry["quaternion"]) {
      if (numbers(f, entry["quaternion"], 4, "quaternion", v, sink)) {
        Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);  // listed x, y, z, w
        if (q.norm() < 1e-9) {
          sink.error(loc_of(f, entry["quaternion"]), "frame 'quaternion' has zero length");
          ok = false;
        } else {
          T.linear() = q.normalized().toRotationMatrix();
        }
      } else {
        ok = false;
      }
    }
  }
  if (!ok) return;
  try {
    tree.add(parent.Scalar(), child.Scalar(), T);
  } catch (const FrameError& e) {
    const std::string why = e.what();
    sink.error(loc_of(f, child), why.rfind("frame ", 0) == 0 ? why : "frame: " + why);
  }
}

}  // namespace graspflow::detail
