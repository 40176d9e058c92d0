#include "io_files.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration_file.hpp"

namespace fs = std::filesystem;

namespace graspflow::io {
namespace {

cv::Mat imread_checked(const std::string& path, int flags) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw BadFile("'" + path + "': no such file");
  if (fs::file_size(path, ec) == 0) throw BadFile("'" + path + "': empty file");
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw BadFile("'" + path + "': cannot be decoded (" + e.msg + ")");
  }
  if (m.empty()) {
    std::string hint;
    if (lower_extension(path) == ".exr")
      hint = "; OpenCV reads EXR only with the environment variable OPENCV_IO_ENABLE_OPENEXR=1";
    throw BadFile("'" + path + "': not an image OpenCV can decode (corrupt or unsupported)" + hint);
  }
  return m;
}

}  // namespace

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

cv::Mat read_image(const std::string& path, const std::string& mode, std::string& encoding) {
  cv::Mat m = imread_checked(path, cv::IMREAD_UNCHANGED);
  if (m.depth() == CV_16U && m.channels() > 1) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U && !(m.depth() == CV_16U && m.channels() == 1))
    throw BadFile("'" + path + "': pixel type " + cv::typeToString(m.type()) +
                  " is not an image type (8-bit grey or colour, 16-bit grey); depth files go to depth_files");
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  else if (m.channels() == 2) throw BadFile("'" + path + "': grey + alpha images are not supported");
  if (mode == "bgr8" && m.channels() == 1) {
    if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
    cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  } else if (mode == "mono8") {
    if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  }
  encoding = m.channels() == 3 ? "bgr8" : m.depth() == CV_16U ? "mono16" : "mono8";
  return m;
}

cv::Mat read_depth_metres(const std::string& path, const std::string& units, double scale) {
  const cv::Mat raw = imread_checked(path, cv::IMREAD_UNCHANGED);
  if (raw.channels() != 1)
    throw BadFile("'" + path + "': a depth file has one channel, this one has " + std::to_string(raw.channels()));
  double to_m = 1.0;
  if (raw.depth() == CV_16U) to_m = units == "m" ? 1.0 : 0.001;
  else if (raw.depth() == CV_32F) to_m = units == "mm" ? 0.001 : 1.0;
  else
    throw BadFile("'" + path + "': depth must be 16-bit (millimetres) or 32-bit float (metres), not " +
                  cv::typeToString(raw.type()));
  cv::Mat m;
  raw.convertTo(m, CV_32F, to_m * scale);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.forEach<float>([nan](float& v, const int*) {
    if (!std::isfinite(v) || v <= 0) v = nan;
  });
  return m;
}

CameraModel load_camera(const std::string& path) {
  CameraModel cam;
  try {
    cam = calibration::to_camera_model(calibration::read_calibration(path));
  } catch (const std::exception& e) {
    throw std::runtime_error("calibration '" + path + "': " + e.what());
  }
  if (!cam.valid()) throw std::runtime_error("calibration '" + path + "': no valid camera (image size, fx, fy)");
  return cam;
}

void check_camera_size(const CameraModel& cam, cv::Size size, const std::string& what, const std::string& calibration) {
  if (cam.width != size.width || cam.height != size.height)
    throw std::runtime_error("'" + what + "' is " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                             " but calibration '" + calibration + "' is for " + std::to_string(cam.width) + "x" +
                             std::to_string(cam.height) + " images");
}

namespace {

std::string expand_placeholders(const std::string& pattern, std::int64_t frame, Timestamp ts, const std::string& node,
                                bool& per_frame) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const auto end = pattern.find('}', i);
    if (end == std::string::npos) throw std::invalid_argument("path '" + pattern + "': '{' without '}'");
    std::string name = pattern.substr(i + 1, end - i - 1);
    std::size_t width = 0;
    if (const auto colon = name.find(':'); colon != std::string::npos) {
      const std::string w = name.substr(colon + 1);
      if (w.empty() || w.size() > 2 || w.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("path '" + pattern + "': '{" + name + "}' needs a width of 1-99 digits");
      width = std::stoul(w);
      name = name.substr(0, colon);
    }
    std::string value;
    if (name == "frame") value = std::to_string(frame), per_frame = true;
    else if (name == "timestamp") value = std::to_string(ts), per_frame = true;
    else if (name == "node" && width == 0) value = node;
    else
      throw std::invalid_argument("path '" + pattern + "': unknown placeholder '{" + pattern.substr(i + 1, end - i - 1) +
                                  "}' (known: {frame}, {frame:N}, {timestamp}, {timestamp:N}, {node})");
    if (value.size() < width) value.insert(value[0] == '-' ? 1 : 0, width - value.size(), '0');
    out += value;
    i = end;
  }
  return out;
}

}  // namespace

PathPattern::PathPattern(std::string pattern) : pattern_(std::move(pattern)) {
  if (pattern_.empty()) throw std::invalid_argument("the output path is empty");
  // Checks every placeholder now, so that a typo fails at start() and not at the first frame.
  expand_placeholders(pattern_, 0, 0, "n", per_frame_);
}

std::string PathPattern::format(std::int64_t frame, Timestamp ts, const std::string& node) const {
  bool per_frame = false;
  return expand_placeholders(pattern_, frame, ts, node, per_frame);
}

void make_parent_dirs(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::runtime_error("cannot create the folder '" + dir.string() + "': " + ec.message());
}

void write_file_atomically(const std::string& file, const std::vector<unsigned char>& bytes) {
  const fs::path p(file);
  const std::string tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + file + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + file + "': " + ec.message());
  }
}

}  // namespace graspflow::io
