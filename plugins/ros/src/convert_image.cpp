// Time, headers, images, camera models and depth (convert.hpp).
#include <cstring>
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "convert.hpp"

namespace graspflow::rosconv {

namespace enc = sensor_msgs::image_encodings;

ros::Time to_ros_time(Timestamp ns) {
  constexpr Timestamp max_ns = static_cast<Timestamp>(std::numeric_limits<std::uint32_t>::max()) * 1000000000LL + 999999999LL;
  if (ns < 0 || ns > max_ns)
    throw ConvertError("timestamp " + std::to_string(ns) + " ns is outside ros::Time's range (0 to 2^32 s)");
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}

Timestamp from_ros_time(const ros::Time& t) { return static_cast<Timestamp>(t.toNSec()); }

std_msgs::Header make_header(Timestamp ns, const std::string& frame_id) {
  std_msgs::Header h;
  h.stamp = to_ros_time(ns);
  h.frame_id = frame_id;
  return h;
}

namespace {

// cv_bridge builds a Mat over msg.data with msg.step and does not check that the buffer is that
// long: a truncated message (a broken bag, a hand-written publisher) would be read past its end.
void check_layout(const sensor_msgs::Image& msg, const std::string& what) {
  int channels = 0, bits = 0;
  try {
    channels = enc::numChannels(msg.encoding);
    bits = enc::bitDepth(msg.encoding);
  } catch (const std::exception&) {
    throw ConvertError(what + ": unknown encoding '" + msg.encoding + "'");
  }
  const std::uint64_t row = static_cast<std::uint64_t>(msg.width) * static_cast<std::uint64_t>(channels) * (bits / 8);
  if (msg.width == 0 || msg.height == 0) throw ConvertError(what + ": empty image (" + std::to_string(msg.width) + "x" + std::to_string(msg.height) + ")");
  if (msg.step < row)
    throw ConvertError(what + ": step " + std::to_string(msg.step) + " is shorter than a row of " + std::to_string(msg.width) +
                       " pixels of " + msg.encoding + " (" + std::to_string(row) + " bytes)");
  if (msg.data.size() < static_cast<std::uint64_t>(msg.step) * msg.height)
    throw ConvertError(what + ": " + std::to_string(msg.data.size()) + " bytes of data, " + std::to_string(msg.height) + " rows of " +
                       std::to_string(msg.step) + " need " + std::to_string(static_cast<std::uint64_t>(msg.step) * msg.height));
}

cv::Mat copy_pixels(const sensor_msgs::Image& msg, const std::string& to_encoding) {
  try {
    return cv_bridge::toCvCopy(msg, to_encoding)->image;
  } catch (const cv_bridge::Exception& e) {
    throw ConvertError("image of encoding '" + msg.encoding + "': " + e.what());
  }
}

}  // namespace

Image image_from_msg(const sensor_msgs::Image& msg) {
  check_layout(msg, "sensor_msgs/Image");
  Image out;
  out.frame_id = msg.header.frame_id;
  const std::string& e = msg.encoding;
  // Generic OpenCV-style encodings carry no colour order; the ROS convention is BGR.
  if (e == enc::BGR8 || e == enc::RGB8 || e == enc::MONO8 || e == enc::MONO16) out.encoding = e;
  else if (e == enc::TYPE_8UC1) out.encoding = enc::MONO8;
  else if (e == enc::TYPE_16UC1) out.encoding = enc::MONO16;
  else if (e == enc::TYPE_8UC3) out.encoding = enc::BGR8;
  else if (enc::isColor(e) || enc::isBayer(e) || e == enc::YUV422) out.encoding = enc::BGR8;
  else
    throw ConvertError("sensor_msgs/Image encoding '" + e +
                       "' is not a colour or grey image (bgr8, rgb8, mono8, mono16 and what converts to bgr8); depth "
                       "images (32FC1, 16UC1) are DepthImage");
  const bool same = out.encoding == e || e == enc::TYPE_8UC1 || e == enc::TYPE_16UC1 || e == enc::TYPE_8UC3;
  out.mat = copy_pixels(msg, same ? std::string() : out.encoding);
  return out;
}

// The pixels into `out.data`, reusing its buffer when the size is the same (a stream of frames
// then allocates, and page-faults, once).
void fill_image_msg(const cv::Mat& mat, const std::string& encoding, const std_msgs::Header& header, sensor_msgs::Image& out) {
  out.header = header;
  out.height = static_cast<std::uint32_t>(mat.rows);
  out.width = static_cast<std::uint32_t>(mat.cols);
  out.encoding = encoding;
  out.is_bigendian = 0;
  const std::size_t row = static_cast<std::size_t>(mat.cols) * mat.elemSize();
  out.step = static_cast<std::uint32_t>(row);
  out.data.resize(row * static_cast<std::size_t>(mat.rows));
  for (int y = 0; y < mat.rows; ++y) std::memcpy(out.data.data() + row * static_cast<std::size_t>(y), mat.ptr(y), row);
}

sensor_msgs::Image to_image_msg(const Image& image, Timestamp ts) {
  sensor_msgs::Image msg;
  to_image_msg(image, ts, msg);
  return msg;
}

void check_image(const Image& image) {
  if (image.mat.empty()) throw ConvertError("Image: empty mat");
  int want = -1;
  if (image.encoding == enc::BGR8 || image.encoding == enc::RGB8) want = CV_8UC3;
  else if (image.encoding == enc::MONO8) want = CV_8UC1;
  else if (image.encoding == enc::MONO16) want = CV_16UC1;
  else throw ConvertError("Image encoding '" + image.encoding + "' (expected bgr8, rgb8, mono8 or mono16)");
  if (image.mat.type() != want)
    throw ConvertError("Image encoding '" + image.encoding + "' does not fit a Mat of " + std::to_string(image.mat.channels()) +
                       " channel(s) of depth " + std::to_string(image.mat.depth()));
}

void to_image_msg(const Image& image, Timestamp ts, sensor_msgs::Image& out) {
  check_image(image);
  fill_image_msg(image.mat, image.encoding, make_header(ts, image.frame_id), out);
}

void check_depth(const DepthImage& depth) {
  if (depth.depth.empty() || depth.depth.type() != CV_32FC1) throw ConvertError("DepthImage: expected a non-empty CV_32FC1 mat");
}

CameraModel camera_from_info(const sensor_msgs::CameraInfo& info) {
  CameraModel c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.fx = info.K[0];
  c.cx = info.K[2];
  c.fy = info.K[4];
  c.cy = info.K[5];
  if (!c.valid())
    throw ConvertError("sensor_msgs/CameraInfo " + std::to_string(info.width) + "x" + std::to_string(info.height) + " with fx " +
                       std::to_string(c.fx) + ", fy " + std::to_string(c.fy) + " is no calibrated camera");
  bool any = false;
  for (double d : info.D) any = any || d != 0.0;
  if (!any) return c;
  if (info.distortion_model != "plumb_bob" && info.distortion_model != "rational_polynomial")
    throw ConvertError("sensor_msgs/CameraInfo distortion_model '" + info.distortion_model +
                       "' has no pinhole equivalent (plumb_bob and rational_polynomial do)");
  c.distortion.assign(info.D.begin(), info.D.end());
  return c;
}

sensor_msgs::CameraInfo to_camera_info(const CameraModel& camera, Timestamp ts, const std::string& frame_id) {
  if (!camera.valid()) throw ConvertError("CameraModel is not valid (size and focal lengths must be positive)");
  sensor_msgs::CameraInfo info;
  info.header = make_header(ts, frame_id);
  info.width = static_cast<std::uint32_t>(camera.width);
  info.height = static_cast<std::uint32_t>(camera.height);
  info.K = {camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {camera.fx, 0, camera.cx, 0, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0};
  const std::size_t n = camera.distortion.size();
  if (n > 8)
    throw ConvertError("CameraModel with " + std::to_string(n) +
                       " distortion coefficients: camera_info has models for up to 8 (rational_polynomial)");
  info.distortion_model = n > 5 ? "rational_polynomial" : "plumb_bob";
  info.D.assign(n > 5 ? 8 : 5, 0.0);
  std::copy(camera.distortion.begin(), camera.distortion.end(), info.D.begin());
  return info;
}

DepthImage depth_from_msg(const sensor_msgs::Image& msg) {
  check_layout(msg, "depth image");
  DepthImage out;
  out.frame_id = msg.header.frame_id;
  if (msg.encoding == enc::TYPE_32FC1) {
    out.depth = copy_pixels(msg, std::string());
    return out;
  }
  if (msg.encoding != enc::TYPE_16UC1 && msg.encoding != enc::MONO16)
    throw ConvertError("depth image encoding '" + msg.encoding + "' (expected 32FC1 in metres or 16UC1 in millimetres)");
  const cv::Mat mm = copy_pixels(msg, std::string());
  out.depth.create(mm.size(), CV_32F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < mm.rows; ++y) {
    const auto* in = mm.ptr<std::uint16_t>(y);
    auto* o = out.depth.ptr<float>(y);
    for (int x = 0; x < mm.cols; ++x) o[x] = in[x] == 0 ? nan : static_cast<float>(in[x]) * 0.001f;
  }
  return out;
}

sensor_msgs::Image to_depth_msg(const DepthImage& depth, Timestamp ts, DepthEncoding encoding) {
  check_depth(depth);
  sensor_msgs::Image msg;
  to_depth_msg(depth, ts, msg, encoding);
  return msg;
}

void to_depth_msg(const DepthImage& depth, Timestamp ts, sensor_msgs::Image& out, DepthEncoding encoding) {
  check_depth(depth);
  const auto header = make_header(ts, depth.frame_id);
  if (encoding == DepthEncoding::Metres32F) fill_image_msg(depth.depth, enc::TYPE_32FC1, header, out);
  else fill_image_msg(depth_to_millimetres(depth.depth), enc::TYPE_16UC1, header, out);
}

}  // namespace graspflow::rosconv
