// The bridges' image wire types (image_wire.hpp) against ROS's own sensor_msgs/Image code: what
// ImageOut writes is byte for byte what the generated sensor_msgs::Image serialiser writes, and
// ImageIn reads what that serialiser wrote (messages built field by field here, not by our
// encoder), the fast path sharing the pixels, every other case converted or refused like any
// sensor_msgs/Image.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <cmath>
#include <vector>

#include "image_wire.hpp"

namespace graspflow::ros_bridge {
namespace {

namespace ser = ros::serialization;
constexpr Timestamp kStamp = 1700000000123456789LL;

template <class M>
std::vector<std::uint8_t> bytes(const M& m) {
  const ros::SerializedMessage s = ser::serializeMessage(m);
  return {s.message_start, s.buf.get() + s.num_bytes};
}

ImageIn read(const std::vector<std::uint8_t>& wire) {
  ImageIn in;
  ser::IStream stream(const_cast<std::uint8_t*>(wire.data()), static_cast<std::uint32_t>(wire.size()));
  ser::deserialize(stream, in);
  return in;
}

// A sensor_msgs/Image as any publisher fills it.
sensor_msgs::Image ros_image(std::uint32_t w, std::uint32_t h, const std::string& encoding, std::uint32_t bytes_per_pixel,
                             std::uint32_t pad = 0) {
  sensor_msgs::Image m;
  m.header.stamp.fromNSec(static_cast<std::uint64_t>(kStamp));
  m.header.frame_id = "cam";
  m.header.seq = 7;
  m.width = w;
  m.height = h;
  m.encoding = encoding;
  m.step = w * bytes_per_pixel + pad;
  m.data.resize(static_cast<std::size_t>(m.step) * h);
  for (std::size_t i = 0; i < m.data.size(); ++i) m.data[i] = static_cast<std::uint8_t>(i * 37 + 11);
  return m;
}

TEST(ImageWire, TypesAreSensorImageOnTheWire) {
  namespace mt = ros::message_traits;
  EXPECT_STREQ(mt::md5sum<ImageOut>(), mt::md5sum<sensor_msgs::Image>());
  EXPECT_STREQ(mt::datatype<ImageIn>(), "sensor_msgs/Image");
  EXPECT_STREQ(mt::definition<ImageIn>(), mt::definition<sensor_msgs::Image>());
}

TEST(ImageWire, WritesTheBytesOfSensorImageFromAnyMat) {
  cv::Mat big(9, 12, CV_8UC3);
  cv::randu(big, 0, 255);
  for (const cv::Mat& mat : {big, big(cv::Rect(2, 1, 7, 5))}) {  // continuous, and an ROI (rows apart)
    Image img;
    img.mat = mat;
    img.encoding = "bgr8";
    img.frame_id = "kinect_rgb";
    ImageOut out;
    to_wire(img, kStamp, out);
    out.header.seq = 3;
    sensor_msgs::Image reference = rosconv::to_image_msg(img, kStamp);
    reference.header.seq = 3;
    EXPECT_EQ(bytes(out), bytes(reference)) << mat.cols << "x" << mat.rows;
    EXPECT_EQ(ser::serializationLength(out), ser::serializationLength(reference));
  }
  DepthImage depth;
  depth.depth = cv::Mat(4, 5, CV_32FC1, cv::Scalar(0.75f));
  depth.depth.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  ImageOut out;
  to_wire(depth, kStamp, out);
  EXPECT_EQ(bytes(out), bytes(rosconv::to_depth_msg(depth, kStamp)));
}

TEST(ImageWire, RefusesWhatSensorImageConversionRefuses) {
  Image img;
  img.mat = cv::Mat(3, 3, CV_8UC1);
  img.encoding = "bgr8";  // does not fit the Mat
  ImageOut out;
  EXPECT_THROW(to_wire(img, kStamp, out), rosconv::ConvertError);
  DepthImage empty;
  EXPECT_THROW(to_wire(empty, kStamp, out), rosconv::ConvertError);
}

TEST(ImageWire, ReadsSensorImageIntoSharedPixels) {
  const sensor_msgs::Image m = ros_image(6, 4, "rgb8", 3);
  const ImageIn in = read(bytes(m));
  EXPECT_TRUE(in.dense);
  EXPECT_EQ(in.header.seq, 7u);
  const Image img = image_from_wire(in);
  EXPECT_EQ(img.encoding, "rgb8");
  EXPECT_EQ(img.frame_id, "cam");
  EXPECT_EQ(img.mat.data, in.pixels.data) << "the fast path shares the message's pixels";
  const Image reference = rosconv::image_from_msg(m);
  EXPECT_EQ(cv::norm(img.mat, reference.mat, cv::NORM_INF), 0.0);

  const DepthImage d = depth_from_wire(read(bytes(ros_image(5, 3, "32FC1", 4))));
  EXPECT_EQ(d.depth.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(d.depth, rosconv::depth_from_msg(ros_image(5, 3, "32FC1", 4)).depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(image_from_wire(read(bytes(ros_image(5, 3, "16UC1", 2)))).encoding, "mono16");
}

TEST(ImageWire, OtherLayoutsAndEncodingsGoThroughTheConversion) {
  // Rows with padding at their ends: the pixels without the padding.
  const sensor_msgs::Image padded = ros_image(5, 3, "mono8", 1, 3);
  const ImageIn in = read(bytes(padded));
  EXPECT_FALSE(in.dense);
  EXPECT_EQ(cv::norm(image_from_wire(in).mat, rosconv::image_from_msg(padded).mat, cv::NORM_INF), 0.0);
  // bgra8 converts to bgr8; 16UC1 depth is millimetres, 0 is NaN.
  EXPECT_EQ(image_from_wire(read(bytes(ros_image(4, 2, "bgra8", 4)))).encoding, "bgr8");
  sensor_msgs::Image mm = ros_image(2, 1, "16UC1", 2);
  mm.data = {0xE8, 0x03, 0x00, 0x00};  // 1000 mm, 0
  const DepthImage d = depth_from_wire(read(bytes(mm)));
  EXPECT_FLOAT_EQ(d.depth.at<float>(0, 0), 1.0f);
  EXPECT_TRUE(std::isnan(d.depth.at<float>(0, 1)));
  // A colour image is no depth image and a depth image no colour image, whatever the path.
  EXPECT_THROW(depth_from_wire(read(bytes(ros_image(4, 2, "bgr8", 3)))), rosconv::ConvertError);
  EXPECT_THROW(image_from_wire(read(bytes(ros_image(4, 2, "32FC1", 4)))), rosconv::ConvertError);
}

TEST(ImageWire, BrokenMessagesAreErrorsNotReadsPastTheEnd) {
  // Fewer bytes than the rows need: refused by the conversion, naming the sizes.
  sensor_msgs::Image short_rows = ros_image(4, 4, "bgr8", 3);
  short_rows.data.resize(20);
  try {
    image_from_wire(read(bytes(short_rows)));
    ADD_FAILURE() << "no error";
  } catch (const rosconv::ConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("20 bytes of data"), std::string::npos) << e.what();
  }
  // A message cut short on the wire: the data length says more than there is.
  std::vector<std::uint8_t> wire = bytes(ros_image(8, 8, "mono8", 1));
  wire.resize(wire.size() - 10);
  EXPECT_THROW(read(wire), ser::StreamOverrunException);
  // No pixels at all.
  EXPECT_THROW(image_from_wire(read(bytes(ros_image(0, 0, "mono8", 1)))), rosconv::ConvertError);
}

}  // namespace
}  // namespace graspflow::ros_bridge
