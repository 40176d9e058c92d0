#include "calibration_file.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "atomic_file.hpp"

namespace graspflow::calibration {

namespace fs = std::filesystem;

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

void check(const CameraCalibration& c, const std::string& path) {
  if (c.K.rows != 3 || c.K.cols != 3 || c.dist.empty() || c.image_size.area() <= 0)
    throw std::runtime_error(path + ": nothing to write (no camera matrix, distortion or image size)");
}


std::string row(const cv::Mat& m) {
  std::ostringstream s;
  s << std::setprecision(12);
  for (int i = 0; i < static_cast<int>(m.total()); ++i) s << (i ? ", " : "") << m.at<double>(i);
  return s.str();
}

cv::Mat matrix_node(const YAML::Node& n, const std::string& key, const std::string& path, int rows, int cols) {
  const YAML::Node m = n[key];
  if (!m || !m["data"] || !m["data"].IsSequence())
    throw std::runtime_error(path + ": '" + key + "' with a 'data' list is missing");
  const YAML::Node d = m["data"];
  if (rows > 0 && static_cast<int>(d.size()) != rows * cols)
    throw std::runtime_error(path + ":" + std::to_string(m.Mark().line + 1) + ": '" + key + "' has " + std::to_string(d.size()) +
                             " values, expected " + std::to_string(rows * cols));
  cv::Mat out(1, static_cast<int>(d.size()), CV_64F);
  for (std::size_t i = 0; i < d.size(); ++i) out.at<double>(static_cast<int>(i)) = d[i].as<double>();
  return rows > 0 ? out.reshape(1, rows) : out;
}

// FileStorage readers that name the file and key: a key of the wrong kind (text where a matrix
// belongs) makes OpenCV throw its own message, which names neither. Missing keys read as empty.
cv::Mat fs_matrix(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  cv::Mat m;
  try {
    const cv::FileNode n = fs[key];
    if (n.empty()) return m;
    if (!n.isMap() && !n.isSeq()) throw std::runtime_error(path + ": '" + key + "' is not a matrix");
    n >> m;
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": '" + key + "' is not a matrix (" + e.err + ")");
  }
  if (!m.empty()) m.convertTo(m, CV_64F);
  return m;
}

double fs_real(const cv::FileStorage& fs, const std::string& key, const std::string& path, double fallback) {
  const cv::FileNode n = fs[key];
  if (n.empty()) return fallback;
  if (!n.isReal() && !n.isInt()) throw std::runtime_error(path + ": '" + key + "' is not a number");
  return n.real();
}

int fs_int(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  return static_cast<int>(fs_real(fs, key, path, 0));
}

std::string fs_string(const cv::FileStorage& fs, const std::string& key, const std::string& path,
                      const std::string& fallback) {
  const cv::FileNode n = fs[key];
  if (n.empty()) return fallback;
  if (!n.isString()) throw std::runtime_error(path + ": '" + key + "' is not text");
  return n.string();
}

// A camera OpenCV can undistort with: finite, positive focal lengths, a coefficient count that
// cv::undistort knows.
void check_camera(const cv::Mat& K, const cv::Mat& dist, const std::string& path, const std::string& k_key,
                  const std::string& d_key) {
  if (!cv::checkRange(K) || K.at<double>(0, 0) <= 0 || K.at<double>(1, 1) <= 0)
    throw std::runtime_error(path + ": '" + k_key + "' has no finite, positive focal lengths");
  const std::size_t n = dist.total();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw std::runtime_error(path + ": '" + d_key + "' has " + std::to_string(n) + " coefficients (4, 5, 8, 12 or 14)");
  if (!cv::checkRange(dist)) throw std::runtime_error(path + ": '" + d_key + "' is not finite");
}

bool is_rotation(const cv::Mat& R) {
  if (!cv::checkRange(R)) return false;
  return cv::norm(R * R.t(), cv::Mat::eye(3, 3, CV_64F)) < 1e-3 && cv::determinant(R) > 0;
}

// An OpenCV FileStorage file opened for reading; `what` ("calibration file") names it in errors.
void open_storage(cv::FileStorage& fs, const std::string& path, const std::string& what) {
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a " + what + " (" + e.err + ")");
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": not a " + what + " (OpenCV FileStorage YAML)");
}

}  // namespace

void write_opencv_yaml(const CameraCalibration& c, const std::string& path) {
  check(c, path);
  write_atomically(path, [&](const std::string& tmp) {
    cv::FileStorage fs(tmp, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw std::runtime_error(path + ": cannot be written");
    fs << "camera_name" << c.camera_name;
    fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
    fs << "camera_matrix" << c.K << "distortion_coefficients" << c.dist;
    fs << "rms" << c.rms << "board" << c.board << "views" << c.views << "calibration_time" << c.date;
  });
}

void write_ros_camera_info(const CameraCalibration& c, const std::string& path) {
  check(c, path);
  const int n = static_cast<int>(c.dist.total());
  if (n != 5 && n != 8)
    throw std::runtime_error(path + ": ROS camera_info takes 5 (plumb_bob) or 8 (rational_polynomial) distortion coefficients, not " +
                             std::to_string(n));
  cv::Mat P = cv::Mat::zeros(3, 4, CV_64F);
  c.K.copyTo(P(cv::Rect(0, 0, 3, 3)));
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp);
    f << "image_width: " << c.image_size.width << "\nimage_height: " << c.image_size.height << "\ncamera_name: " << c.camera_name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << row(c.K) << "]\ndistortion_model: "
      << (n == 8 ? "rational_polynomial" : "plumb_bob") << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << n << "\n  data: ["
      << row(c.dist) << "]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << row(P) << "]\n";
    if (!f) throw std::runtime_error(path + ": cannot be written");
  });
}

CameraCalibration read_calibration(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path + ": no such calibration file");
  CameraCalibration c;
  std::string first;
  {
    std::ifstream in(path);
    in >> std::ws;
    std::getline(in, first);
  }
  // OpenCV FileStorage YAML starts with its "%YAML:1.0" directive; anything else is read as a
  // ROS camera_info file.
  const bool opencv = first.rfind("%YAML:", 0) == 0;
  YAML::Node ros;
  if (!opencv) {
    try {
      ros = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": not YAML (" + e.msg + ")");
    }
    if (!ros.IsMap() || !ros["camera_matrix"]) throw std::runtime_error(path + ": 'camera_matrix' is missing");
  }
  if (!opencv) {
    try {
      c.camera_name = ros["camera_name"] ? ros["camera_name"].as<std::string>() : "camera";
      if (!ros["image_width"] || !ros["image_height"]) throw std::runtime_error(path + ": 'image_width' / 'image_height' missing");
      c.image_size = {ros["image_width"].as<int>(), ros["image_height"].as<int>()};
      c.K = matrix_node(ros, "camera_matrix", path, 3, 3);
      c.dist = matrix_node(ros, "distortion_coefficients", path, 0, 0);
      // Both are OpenCV's coefficient order; any other model (equidistant, ...) would be read as
      // the wrong lens.
      const std::string model = ros["distortion_model"] ? ros["distortion_model"].as<std::string>() : "plumb_bob";
      if (model != "plumb_bob" && model != "rational_polynomial")
        throw std::runtime_error(path + ": distortion_model '" + model +
                                 "' is not supported (plumb_bob, rational_polynomial)");
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    if (c.image_size.width <= 0 || c.image_size.height <= 0)
      throw std::runtime_error(path + ": 'image_width' / 'image_height' must be positive");
    check_camera(c.K, c.dist, path, "camera_matrix", "distortion_coefficients");
    return c;
  }
  cv::FileStorage fs;
  open_storage(fs, path, "calibration file");
  c.K = fs_matrix(fs, "camera_matrix", path);
  c.dist = fs_matrix(fs, "distortion_coefficients", path);
  if (c.K.rows != 3 || c.K.cols != 3) throw std::runtime_error(path + ": 'camera_matrix' (3x3) is missing");
  if (c.dist.empty()) throw std::runtime_error(path + ": 'distortion_coefficients' is missing");
  c.dist = c.dist.reshape(1, 1);
  check_camera(c.K, c.dist, path, "camera_matrix", "distortion_coefficients");
  c.image_size = {fs_int(fs, "image_width", path), fs_int(fs, "image_height", path)};
  if (c.image_size.width <= 0 || c.image_size.height <= 0)
    throw std::runtime_error(path + ": 'image_width' / 'image_height' are missing");
  c.camera_name = fs_string(fs, "camera_name", path, c.camera_name);
  c.rms = fs_real(fs, "rms", path, c.rms);
  c.board = fs_string(fs, "board", path, c.board);
  c.views = static_cast<int>(fs_real(fs, "views", path, c.views));
  c.date = fs_string(fs, "calibration_time", path, c.date);
  return c;
}

CameraModel to_camera_model(const CameraCalibration& c) {
  CameraModel m = rectified_camera_model(c.K, c.image_size);  // K is P's first three columns
  m.distortion.assign(c.dist.begin<double>(), c.dist.end<double>());
  return m;
}

CameraModel rectified_camera_model(const cv::Mat& P, cv::Size size) {
  CameraModel m;
  m.width = size.width;
  m.height = size.height;
  m.fx = P.at<double>(0, 0);
  m.fy = P.at<double>(1, 1);
  m.cx = P.at<double>(0, 2);
  m.cy = P.at<double>(1, 2);
  return m;
}

StereoCalibration read_stereo_calibration(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path + ": no such stereo calibration file");
  cv::FileStorage fs;
  open_storage(fs, path, "stereo calibration file");
  StereoCalibration s;
  auto size_of = [&](const std::string& side) {
    const cv::Size size(fs_int(fs, "image_width_" + side, path), fs_int(fs, "image_height_" + side, path));
    if (size.width <= 0 || size.height <= 0)
      throw std::runtime_error(path + ": 'image_width_" + side + "' / 'image_height_" + side + "' are missing");
    return size;
  };
  s.left_size = size_of("left");
  s.right_size = size_of("right");
  for (const char* side : {"left", "right"}) {
    const std::string k = std::string("camera_matrix_") + side, d = std::string("distortion_") + side;
    cv::Mat K = fs_matrix(fs, k, path), dist = fs_matrix(fs, d, path);
    if (K.rows != 3 || K.cols != 3) throw std::runtime_error(path + ": '" + k + "' (3x3) is missing");
    if (dist.empty()) throw std::runtime_error(path + ": '" + d + "' is missing");
    dist = dist.reshape(1, 1);
    check_camera(K, dist, path, k, d);
    (side[0] == 'l' ? s.K_left : s.K_right) = K;
    (side[0] == 'l' ? s.dist_left : s.dist_right) = dist;
  }
  s.R = fs_matrix(fs, "R", path);
  s.T = fs_matrix(fs, "T", path);
  if (s.R.rows != 3 || s.R.cols != 3 || !is_rotation(s.R))
    throw std::runtime_error(path + ": 'R' (a 3x3 rotation) is missing");
  if (s.T.total() != 3 || !cv::checkRange(s.T)) throw std::runtime_error(path + ": 'T' (3 values, m) is missing");
  s.T = s.T.reshape(1, 3);
  s.E = fs_matrix(fs, "E", path);
  s.F = fs_matrix(fs, "F", path);
  s.left_T_right = fs_matrix(fs, "left_T_right", path);
  if (!s.left_T_right.empty() && (s.left_T_right.rows != 4 || s.left_T_right.cols != 4))
    throw std::runtime_error(path + ": 'left_T_right' is not 4x4");

  // The rectification is all five matrices or none.
  // cv::Size is (cols, rows).
  const std::pair<const char*, cv::Size> rect[] = {
      {"R1", {3, 3}}, {"R2", {3, 3}}, {"P1", {4, 3}}, {"P2", {4, 3}}, {"Q", {4, 4}}};
  cv::Mat* dst[] = {&s.R1, &s.R2, &s.P1, &s.P2, &s.Q};
  int present = 0;
  for (int i = 0; i < 5; ++i) {
    *dst[i] = fs_matrix(fs, rect[i].first, path);
    if (dst[i]->empty()) continue;
    ++present;
    if (dst[i]->size() != rect[i].second || !cv::checkRange(*dst[i]))
      throw std::runtime_error(path + ": '" + rect[i].first + "' is not a finite " +
                               std::to_string(rect[i].second.height) + "x" + std::to_string(rect[i].second.width) +
                               " matrix");
  }
  if (present != 0 && present != 5)
    throw std::runtime_error(path + ": the rectification is incomplete (R1, R2, P1, P2 and Q go together)");
  if (present == 5 && s.left_size != s.right_size)
    throw std::runtime_error(path + ": a rectification for cameras of different sizes");
  if (present == 5 && (s.P1.at<double>(0, 0) <= 0 || s.P2.at<double>(0, 0) <= 0))
    throw std::runtime_error(path + ": 'P1' / 'P2' have no positive focal length");

  s.rms = fs_real(fs, "rms", path, s.rms);
  s.epipolar_error_mean = fs_real(fs, "epipolar_error_mean", path, s.epipolar_error_mean);
  s.epipolar_error_max = fs_real(fs, "epipolar_error_max", path, s.epipolar_error_max);
  s.baseline = fs_real(fs, "baseline", path, s.baseline);
  s.board = fs_string(fs, "board", path, s.board);
  s.views = static_cast<int>(fs_real(fs, "views", path, s.views));
  s.date = fs_string(fs, "calibration_time", path, s.date);
  return s;
}

}  // namespace graspflow::calibration
