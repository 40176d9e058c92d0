// sensor_msgs/Image on the wire without the intermediate copies, for the bridges between the
// processes of a graph (bridge.hpp).
//
// roscpp serialises a message when it is published and deserialises it on the receiving side;
// with sensor_msgs::Image in between, an image is copied four times (Mat -> msg.data -> wire
// buffer, wire buffer -> msg.data -> Mat). These two types carry the same bytes as
// sensor_msgs/Image (same MD5 sum, data type and definition, so `rostopic echo`, rosbag and any
// sensor_msgs/Image subscriber read them) but serialise straight from a cv::Mat and deserialise
// straight into one: two copies, as a plain roscpp pair of sensor_msgs/Image has.
#pragma once

#include <ros/serialization.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "convert.hpp"
#include "graspflow/types/image.hpp"

namespace graspflow::ros_bridge {

// Published: the header, the encoding and the pixels, which it shares (no copy).
struct ImageOut {
  std_msgs::Header header;
  std::string encoding;
  cv::Mat mat;  // rows x cols of the encoding's type; need not be continuous (an ROI is fine)
};

// Received: the message's fields, with the pixels in `pixels`: a height x width Mat of the
// encoding's type when the data is dense (step = width x pixel size, data = step x height), else
// the data as it came, a 1 x N CV_8UC1 Mat (N bytes; empty when N is 0) for the slow path.
struct ImageIn {
  std_msgs::Header header;
  std::uint32_t height = 0, width = 0, step = 0;
  std::string encoding;
  std::uint8_t is_bigendian = 0;
  cv::Mat pixels;
  bool dense = false;
};

// The OpenCV type of an encoding this bridge takes without conversion, -1 for any other.
inline int direct_cv_type(const std::string& e) {
  if (e == "bgr8" || e == "rgb8" || e == "8UC3") return CV_8UC3;
  if (e == "mono8" || e == "8UC1") return CV_8UC1;
  if (e == "mono16" || e == "16UC1") return CV_16UC1;
  if (e == "32FC1") return CV_32FC1;
  return -1;
}

// The message as a sensor_msgs::Image (a copy of the pixels): for what the fast path does not
// take, so that the one conversion code (convert.hpp) handles it and reports what is wrong.
inline sensor_msgs::Image to_image_msg(const ImageIn& in) {
  sensor_msgs::Image m;
  m.header = in.header;
  m.height = in.height;
  m.width = in.width;
  m.encoding = in.encoding;
  m.is_bigendian = in.is_bigendian;
  m.step = in.step;
  if (!in.pixels.empty()) {
    const auto* p = in.pixels.ptr<std::uint8_t>();
    m.data.assign(p, p + in.pixels.total() * in.pixels.elemSize());
  }
  return m;
}

// To the wire, with what to_image_msg / to_depth_msg check (ConvertError); depth as 32FC1 metres.
inline void to_wire(const Image& v, Timestamp ts, ImageOut& m) {
  rosconv::check_image(v);
  m.header = rosconv::make_header(ts, v.frame_id);
  m.encoding = v.encoding;
  m.mat = v.mat;
}
inline void to_wire(const DepthImage& v, Timestamp ts, ImageOut& m) {
  rosconv::check_depth(v);
  m.header = rosconv::make_header(ts, v.frame_id);
  m.encoding = "32FC1";
  m.mat = v.depth;
}

// From the wire: the pixels are shared with the message when they came dense in an encoding
// kept as it is (bgr8, rgb8, mono8, mono16 and their 8UC3 / 8UC1 / 16UC1 names; 32FC1 depth);
// anything else goes through convert.hpp as a sensor_msgs::Image, which converts or names what
// is wrong, exactly as for any other sensor_msgs/Image.
inline Image image_from_wire(const ImageIn& m) {
  if (!m.dense || m.encoding == "32FC1") return rosconv::image_from_msg(to_image_msg(m));
  Image v;
  v.frame_id = m.header.frame_id;
  v.encoding = m.encoding == "8UC1" ? "mono8" : m.encoding == "16UC1" ? "mono16" : m.encoding == "8UC3" ? "bgr8" : m.encoding;
  v.mat = m.pixels;
  return v;
}
inline DepthImage depth_from_wire(const ImageIn& m) {
  if (!m.dense || m.encoding != "32FC1") return rosconv::depth_from_msg(to_image_msg(m));
  DepthImage v;
  v.frame_id = m.header.frame_id;
  v.depth = m.pixels;
  return v;
}

}  // namespace graspflow::ros_bridge

namespace ros::message_traits {

#define GRASPFLOW_AS_SENSOR_IMAGE(T)                                                                       \
  template <>                                                                                           \
  struct MD5Sum<T> {                                                                                    \
    static const char* value() { return MD5Sum<sensor_msgs::Image>::value(); }                          \
    static const char* value(const T&) { return value(); }                                              \
  };                                                                                                    \
  template <>                                                                                           \
  struct DataType<T> {                                                                                  \
    static const char* value() { return DataType<sensor_msgs::Image>::value(); }                        \
    static const char* value(const T&) { return value(); }                                              \
  };                                                                                                    \
  template <>                                                                                           \
  struct Definition<T> {                                                                                \
    static const char* value() { return Definition<sensor_msgs::Image>::value(); }                      \
    static const char* value(const T&) { return value(); }                                              \
  };                                                                                                    \
  template <>                                                                                           \
  struct HasHeader<T> : TrueType {};
GRASPFLOW_AS_SENSOR_IMAGE(graspflow::ros_bridge::ImageOut)
GRASPFLOW_AS_SENSOR_IMAGE(graspflow::ros_bridge::ImageIn)
#undef GRASPFLOW_AS_SENSOR_IMAGE

}  // namespace ros::message_traits

namespace ros::serialization {

// Field order of sensor_msgs/Image: header, height, width, encoding, is_bigendian, step, data.
template <>
struct Serializer<graspflow::ros_bridge::ImageOut> {
  using Out = graspflow::ros_bridge::ImageOut;
  static std::uint32_t row_bytes(const Out& m) { return static_cast<std::uint32_t>(m.mat.cols * m.mat.elemSize()); }

  template <typename Stream>
  static void write(Stream& s, const Out& m) {
    const std::uint32_t row = row_bytes(m);
    s.next(m.header);
    s.next(static_cast<std::uint32_t>(m.mat.rows));
    s.next(static_cast<std::uint32_t>(m.mat.cols));
    s.next(m.encoding);
    s.next(static_cast<std::uint8_t>(0));
    s.next(row);
    s.next(static_cast<std::uint32_t>(row * static_cast<std::uint32_t>(m.mat.rows)));
    if (m.mat.isContinuous()) {
      if (row > 0 && m.mat.rows > 0) std::memcpy(s.advance(row * static_cast<std::uint32_t>(m.mat.rows)), m.mat.data, row * static_cast<std::size_t>(m.mat.rows));
      return;
    }
    for (int y = 0; y < m.mat.rows; ++y) std::memcpy(s.advance(row), m.mat.ptr(y), row);
  }

  static std::uint32_t serializedLength(const Out& m) {
    return serializationLength(m.header) + 4 + 4 + serializationLength(m.encoding) + 1 + 4 + 4 +
           row_bytes(m) * static_cast<std::uint32_t>(m.mat.rows);
  }
};

template <>
struct Serializer<graspflow::ros_bridge::ImageIn> {
  using In = graspflow::ros_bridge::ImageIn;

  template <typename Stream>
  static void read(Stream& s, In& m) {
    s.next(m.header);
    s.next(m.height);
    s.next(m.width);
    s.next(m.encoding);
    s.next(m.is_bigendian);
    s.next(m.step);
    std::uint32_t n = 0;
    s.next(n);
    // advance() checks the length against what arrived before anything is allocated.
    const std::uint8_t* data = n > 0 ? s.advance(n) : nullptr;
    if (n > static_cast<std::uint32_t>(std::numeric_limits<int>::max()))
      throw ros::serialization::StreamOverrunException("sensor_msgs/Image data of " + std::to_string(n) + " bytes (2 GiB at most)");
    const int type = graspflow::ros_bridge::direct_cv_type(m.encoding);
    m.dense = false;
    if (type >= 0 && m.width > 0 && m.height > 0 && !(m.is_bigendian && CV_ELEM_SIZE(type) > 1)) {
      const std::uint64_t row = static_cast<std::uint64_t>(m.width) * CV_ELEM_SIZE(type);
      m.dense = m.step == row && n == row * m.height && m.height <= 1u << 30 && m.width <= 1u << 30;
    }
    if (m.dense) m.pixels.create(static_cast<int>(m.height), static_cast<int>(m.width), type);
    else if (n > 0) m.pixels.create(1, static_cast<int>(n), CV_8UC1);
    else m.pixels.release();
    if (n > 0) std::memcpy(m.pixels.data, data, n);
  }

  static std::uint32_t serializedLength(const In& m) {
    return serializationLength(m.header) + 4 + 4 + serializationLength(m.encoding) + 1 + 4 + 4 +
           static_cast<std::uint32_t>(m.pixels.total() * m.pixels.elemSize());
  }
};

}  // namespace ros::serialization
