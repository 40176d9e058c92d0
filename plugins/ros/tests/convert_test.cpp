// The conversions both ways, without a ROS master: every field, the encodings, NaN handling,
// and a serialisation round trip of graspflow_msgs/Detections.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <cmath>
#include <limits>

#include "convert.hpp"

namespace graspflow::rosconv {
namespace {

constexpr Timestamp kStamp = 1700000000123456789LL;

TEST(RosConvert, TimestampsMapOneToOne) {
  const ros::Time t = to_ros_time(kStamp);
  EXPECT_EQ(t.sec, 1700000000u);
  EXPECT_EQ(t.nsec, 123456789u);
  EXPECT_EQ(from_ros_time(t), kStamp);
  EXPECT_THROW(to_ros_time(-1), ConvertError);
}

TEST(RosConvert, ColourImageKeepsPixelsEncodingAndFrame) {
  Image img;
  img.mat = cv::Mat(4, 6, CV_8UC3);
  cv::randu(img.mat, 0, 255);
  img.encoding = "rgb8";
  img.frame_id = "kinect_rgb_optical";
  const sensor_msgs::Image msg = to_image_msg(img, kStamp);
  EXPECT_EQ(msg.encoding, "rgb8");
  EXPECT_EQ(msg.width, 6u);
  EXPECT_EQ(msg.height, 4u);
  EXPECT_EQ(msg.header.frame_id, "kinect_rgb_optical");
  EXPECT_EQ(from_ros_time(msg.header.stamp), kStamp);
  const Image back = image_from_msg(msg);
  EXPECT_EQ(back.encoding, "rgb8");
  EXPECT_EQ(back.frame_id, "kinect_rgb_optical");
  EXPECT_EQ(cv::norm(back.mat, img.mat, cv::NORM_INF), 0.0);
}

TEST(RosConvert, GreyAndSixteenBitImages) {
  for (const auto& [enc, type] : std::vector<std::pair<std::string, int>>{{"mono8", CV_8UC1}, {"mono16", CV_16UC1}}) {
    Image img;
    img.mat = cv::Mat(3, 5, type, cv::Scalar(1000 % (type == CV_8UC1 ? 256 : 65536)));
    img.encoding = enc;
    const Image back = image_from_msg(to_image_msg(img, kStamp));
    EXPECT_EQ(back.encoding, enc);
    EXPECT_EQ(back.mat.type(), type);
    EXPECT_EQ(cv::norm(back.mat, img.mat, cv::NORM_INF), 0.0);
  }
}

TEST(RosConvert, BgraBecomesBgrAndBadInputIsNamed) {
  sensor_msgs::Image msg;
  msg.encoding = "bgra8";
  msg.width = 2;
  msg.height = 1;
  msg.step = 8;
  msg.data = {1, 2, 3, 255, 4, 5, 6, 255};
  const Image img = image_from_msg(msg);
  EXPECT_EQ(img.encoding, "bgr8");
  EXPECT_EQ(img.mat.at<cv::Vec3b>(0, 1), cv::Vec3b(4, 5, 6));

  msg.data.resize(5);  // truncated
  try {
    image_from_msg(msg);
    FAIL() << "expected ConvertError";
  } catch (const ConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("5 bytes of data"), std::string::npos) << e.what();
  }
  msg.encoding = "32FC1";
  msg.step = 8;
  msg.data.resize(8);
  EXPECT_THROW(image_from_msg(msg), ConvertError);
  Image wrong;
  wrong.mat = cv::Mat(2, 2, CV_8UC1);
  wrong.encoding = "bgr8";
  EXPECT_THROW(to_image_msg(wrong, 0), ConvertError);
}

TEST(RosConvert, CameraInfoBothWays) {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = 589.37;
  c.fy = 589.37;
  c.cx = 320.5;
  c.cy = 240.5;
  c.distortion = {0.1, -0.2, 0.001, 0.002};
  const sensor_msgs::CameraInfo info = to_camera_info(c, kStamp, "kinect");
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  ASSERT_EQ(info.D.size(), 5u);
  EXPECT_DOUBLE_EQ(info.K[0], 589.37);
  EXPECT_DOUBLE_EQ(info.K[2], 320.5);
  EXPECT_DOUBLE_EQ(info.P[6], 240.5);
  const CameraModel back = camera_from_info(info);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.height, 480);
  EXPECT_DOUBLE_EQ(back.fy, 589.37);
  EXPECT_DOUBLE_EQ(back.cy, 240.5);
  ASSERT_EQ(back.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(back.distortion[1], -0.2);
  EXPECT_DOUBLE_EQ(back.distortion[4], 0.0);

  c.distortion.clear();  // no distortion: zeros out, nothing back
  EXPECT_TRUE(camera_from_info(to_camera_info(c, 0, "")).distortion.empty());
  c.distortion.assign(8, 0.01);
  EXPECT_EQ(to_camera_info(c, 0, "").distortion_model, "rational_polynomial");

  sensor_msgs::CameraInfo fisheye = info;
  fisheye.distortion_model = "equidistant";
  EXPECT_THROW(camera_from_info(fisheye), ConvertError);
  sensor_msgs::CameraInfo uncalibrated;
  uncalibrated.width = 640;
  uncalibrated.height = 480;
  EXPECT_THROW(camera_from_info(uncalibrated), ConvertError);
}

TEST(RosConvert, DepthMillimetresBecomeMetresAndZeroBecomesNan) {
  sensor_msgs::Image msg;
  msg.encoding = "16UC1";
  msg.width = 3;
  msg.height = 1;
  msg.step = 6;
  const std::uint16_t mm[3] = {1500, 0, 65535};
  msg.data.resize(6);
  std::memcpy(msg.data.data(), mm, 6);
  msg.header.frame_id = "depth";
  const DepthImage d = depth_from_msg(msg);
  ASSERT_EQ(d.depth.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(d.depth.at<float>(0, 0), 1.5f);
  EXPECT_TRUE(std::isnan(d.depth.at<float>(0, 1)));
  EXPECT_FLOAT_EQ(d.depth.at<float>(0, 2), 65.535f);
  EXPECT_EQ(d.frame_id, "depth");

  // 32FC1 keeps NaN; 16UC1 out writes NaN as 0.
  DepthImage m;
  m.depth = (cv::Mat_<float>(1, 2) << 0.75f, std::numeric_limits<float>::quiet_NaN());
  const DepthImage f = depth_from_msg(to_depth_msg(m, kStamp));
  EXPECT_FLOAT_EQ(f.depth.at<float>(0, 0), 0.75f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 1)));
  const sensor_msgs::Image mm_msg = to_depth_msg(m, kStamp, DepthEncoding::Millimetres16U);
  EXPECT_EQ(mm_msg.encoding, "16UC1");
  const DepthImage g = depth_from_msg(mm_msg);
  EXPECT_FLOAT_EQ(g.depth.at<float>(0, 0), 0.75f);
  EXPECT_TRUE(std::isnan(g.depth.at<float>(0, 1)));
  msg.encoding = "mono8";
  EXPECT_THROW(depth_from_msg(msg), ConvertError);
}

TEST(RosConvert, OrganizedCloudKeepsLayoutAndNan) {
  PointCloud pc;
  pc.frame_id = "tof";
  pc.cloud.width = 3;
  pc.cloud.height = 2;
  pc.cloud.is_dense = false;
  pc.cloud.points.resize(6);
  for (int i = 0; i < 6; ++i) {
    auto& p = pc.cloud.points[static_cast<std::size_t>(i)];
    p.x = 0.1f * static_cast<float>(i);
    p.y = -0.2f * static_cast<float>(i);
    p.z = 1.0f + static_cast<float>(i);
    p.intensity = 10.0f * static_cast<float>(i);
  }
  pc.cloud.points[4].x = pc.cloud.points[4].y = pc.cloud.points[4].z = std::numeric_limits<float>::quiet_NaN();
  const sensor_msgs::PointCloud2 msg = to_cloud_msg(pc, kStamp);
  EXPECT_EQ(msg.width, 3u);
  EXPECT_EQ(msg.height, 2u);
  EXPECT_EQ(msg.point_step, 16u);
  EXPECT_FALSE(msg.is_dense);
  const PointCloud back = cloud_from_msg(msg);
  EXPECT_EQ(back.frame_id, "tof");
  EXPECT_EQ(back.cloud.width, 3u);
  EXPECT_EQ(back.cloud.height, 2u);
  EXPECT_FLOAT_EQ(back.cloud.points[5].z, 6.0f);
  EXPECT_FLOAT_EQ(back.cloud.points[3].intensity, 30.0f);
  EXPECT_TRUE(std::isnan(back.cloud.points[4].x));

  // Intensity of another type, and a cloud without x is an error naming its fields.
  sensor_msgs::PointCloud2 no_i = msg;
  no_i.fields.pop_back();
  EXPECT_FLOAT_EQ(cloud_from_msg(no_i).cloud.points[3].intensity, 0.0f);
  sensor_msgs::PointCloud2 bad = msg;
  bad.fields[0].name = "u";
  try {
    cloud_from_msg(bad);
    FAIL() << "expected ConvertError";
  } catch (const ConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("fields: u y z intensity"), std::string::npos) << e.what();
  }
}

TEST(RosConvert, JointStateByNameAndOrder) {
  sensor_msgs::JointState js;
  js.name = {"elbow", "shoulder"};
  js.position = {1.0, 2.0};
  js.velocity = {0.1, 0.2};
  const ArmState all = arm_from_joint_state(js);
  EXPECT_EQ(all.q, (std::vector<double>{1.0, 2.0}));
  const ArmState picked = arm_from_joint_state(js, {"shoulder", "elbow"});
  EXPECT_EQ(picked.q, (std::vector<double>{2.0, 1.0}));
  EXPECT_EQ(picked.qd, (std::vector<double>{0.2, 0.1}));
  EXPECT_THROW(arm_from_joint_state(js, {"wrist"}), ConvertError);
  const sensor_msgs::JointState out = to_joint_state(picked, kStamp, {"shoulder", "elbow"});
  EXPECT_EQ(out.name[1], "elbow");
  EXPECT_EQ(out.position[0], 2.0);
}

TEST(RosConvert, PosesFirstMetricAndBestGrasp) {
  ObjectPoses poses;
  poses.frame_id = "base_link";
  ObjectPose image_plane;
  image_plane.id = "cube";
  poses.objects.push_back(image_plane);
  ObjectPose located;
  located.id = "cube";
  located.metric = true;
  located.pose.translation() = Eigen::Vector3d(0.4, 0.2, 0.8);
  located.pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  poses.objects.push_back(located);
  const auto msg = first_pose_msg(poses, kStamp);
  ASSERT_TRUE(msg);
  EXPECT_EQ(msg->header.frame_id, "base_link");
  EXPECT_DOUBLE_EQ(msg->pose.position.y, 0.2);
  EXPECT_NEAR(msg->pose.orientation.z, std::sin(0.25), 1e-12);
  EXPECT_TRUE(pose_from_msg(msg->pose).isApprox(located.pose, 1e-12));
  EXPECT_FALSE(first_pose_msg(poses, kStamp, "sphere"));
  EXPECT_EQ(to_pose_array(poses, kStamp).poses.size(), 1u);

  GraspTargets grasps;
  grasps.frame_id = "base_link";
  EXPECT_FALSE(best_pose_msg(grasps, kStamp));
  GraspTarget g;
  g.pose.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  grasps.targets = {g, GraspTarget{}};
  EXPECT_DOUBLE_EQ(best_pose_msg(grasps, kStamp)->pose.position.z, 0.3);
  EXPECT_EQ(to_pose_array(grasps, kStamp).poses.size(), 2u);
  geometry_msgs::Pose zero;
  zero.orientation.w = 0;
  EXPECT_THROW(pose_from_msg(zero), ConvertError);
}

TEST(RosConvert, DetectionsSurviveSerialisation) {
  Detections d;
  d.frame_id = "cam";
  d.image_size = cv::Size(640, 480);
  Detection a;
  a.class_id = 3;
  a.label = "wood_cube";
  a.score = 0.875;
  a.box = cv::Rect2d(10.5, 20.25, 30, 40);
  a.rotated = cv::RotatedRect(cv::Point2f(25.5f, 40.25f), cv::Size2f(30, 40), 12.5f);
  d.items = {a, Detection{}};
  const graspflow_msgs::Detections msg = to_detections_msg(d, kStamp);
  // Through the wire format, as a subscriber or a bag gets it.
  std::vector<std::uint8_t> buf(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
  ros::serialization::serialize(out, msg);
  graspflow_msgs::Detections read;
  ros::serialization::IStream in(buf.data(), static_cast<std::uint32_t>(buf.size()));
  ros::serialization::deserialize(in, read);
  const Detections back = detections_from_msg(read);
  EXPECT_EQ(from_ros_time(read.header.stamp), kStamp);
  EXPECT_EQ(back.frame_id, "cam");
  EXPECT_EQ(back.image_size, cv::Size(640, 480));
  ASSERT_EQ(back.items.size(), 2u);
  EXPECT_EQ(back.items[0].class_id, 3);
  EXPECT_EQ(back.items[0].label, "wood_cube");
  EXPECT_DOUBLE_EQ(back.items[0].score, 0.875);
  EXPECT_EQ(back.items[0].box, a.box);
  EXPECT_FLOAT_EQ(back.items[0].rotated.angle, 12.5f);
  EXPECT_FLOAT_EQ(back.items[0].rotated.center.y, 40.25f);
  EXPECT_EQ(back.items[1].class_id, -1);
  EXPECT_EQ(std::string(ros::message_traits::DataType<graspflow_msgs::Detections>::value()), "graspflow_msgs/Detections");
}

}  // namespace
}  // namespace graspflow::rosconv
