// The sources against a private master, fed by `rostopic pub` and the roscpp peer.
#include <cmath>
#include <cstring>
#include <limits>

#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "ros_fixture.hpp"

namespace graspflow::rostest {
namespace {

const char* kInfo =
    "{header: {stamp: {secs: 5, nsecs: 250000000}, frame_id: kinect_rgb}, width: 4, height: 2, distortion_model: plumb_bob, "
    "D: [0.1, -0.05, 0, 0, 0], K: [589.37, 0, 320.5, 0, 589.37, 240.5, 0, 0, 1]}";

TEST_F(RosTest, ImageCarriesItsCameraInfoAndHeaderStamp) {
  latched("/kinect/rgb/camera_info", "sensor_msgs/CameraInfo", kInfo);
  latched("/kinect/rgb/image_raw", "sensor_msgs/Image",
          "{header: {stamp: {secs: 5, nsecs: 250000000}, frame_id: kinect_rgb}, height: 2, width: 4, encoding: rgb8, step: 12, "
          "data: [1,2,3, 4,5,6, 7,8,9, 10,11,12, 13,14,15, 16,17,18, 19,20,21, 22,23,24]}");
  auto r = runner("ros_image");
  r.params("{topic: /kinect/rgb/image_raw, timeout_s: 10}").frames(1);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(r.outputs("image").size(), 1u);
  const auto& p = r.outputs("image")[0];
  EXPECT_EQ(p.timestamp(), 5250000000LL);
  const Image& img = p.get<Image>();
  EXPECT_EQ(img.encoding, "rgb8");
  EXPECT_EQ(img.frame_id, "kinect_rgb");
  EXPECT_EQ(img.mat.at<cv::Vec3b>(1, 3), cv::Vec3b(22, 23, 24));
  ASSERT_TRUE(img.camera);
  EXPECT_DOUBLE_EQ(img.camera->fx, 589.37);
  EXPECT_DOUBLE_EQ(img.camera->cy, 240.5);
  EXPECT_EQ(img.camera->width, 4);
  ASSERT_EQ(img.camera->distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(img.camera->distortion[1], -0.05);
}

TEST_F(RosTest, DepthMillimetresBecomeMetresWithNanHoles) {
  const std::uint16_t mm[4] = {800, 0, 1250, 65535};
  latched("/kinect/depth/camera_info", "sensor_msgs/CameraInfo", kInfo);
  latched("/kinect/depth/image_raw", "sensor_msgs/Image",
          "{header: {stamp: {secs: 7, nsecs: 0}, frame_id: kinect_depth}, height: 2, width: 2, encoding: 16UC1, step: 4, data: " +
              yaml_bytes(mm, sizeof mm) + "}");
  auto r = runner("ros_depth");
  r.params("{topic: /kinect/depth/image_raw}").frames(1);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(r.outputs("depth").size(), 1u);
  EXPECT_EQ(r.outputs("depth")[0].timestamp(), 7000000000LL);
  const DepthImage& d = r.outputs("depth")[0].get<DepthImage>();
  EXPECT_FLOAT_EQ(d.depth.at<float>(0, 0), 0.8f);
  EXPECT_TRUE(std::isnan(d.depth.at<float>(0, 1)));
  EXPECT_FLOAT_EQ(d.depth.at<float>(1, 0), 1.25f);
  EXPECT_FLOAT_EQ(d.depth.at<float>(1, 1), 65.535f);
  ASSERT_TRUE(d.camera);
  EXPECT_DOUBLE_EQ(d.camera->cx, 320.5);
}

TEST_F(RosTest, OrganizedCloudKeepsNanPoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float pts[2][2][4] = {{{0.1f, 0.2f, 1.0f, 5}, {nan, nan, nan, 0}}, {{-0.1f, 0.3f, 1.5f, 7}, {0.4f, -0.2f, 2.0f, 9}}};
  latched("/tof/points", "sensor_msgs/PointCloud2",
          "{header: {stamp: {secs: 3, nsecs: 5}, frame_id: tof}, height: 2, width: 2, fields: ["
          "{name: x, offset: 0, datatype: 7, count: 1}, {name: y, offset: 4, datatype: 7, count: 1}, "
          "{name: z, offset: 8, datatype: 7, count: 1}, {name: intensity, offset: 12, datatype: 7, count: 1}], "
          "is_bigendian: false, point_step: 16, row_step: 32, is_dense: false, data: " + yaml_bytes(pts, sizeof pts) + "}");
  auto r = runner("ros_cloud");
  r.params("{topic: /tof/points}").frames(1);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(r.outputs("cloud").size(), 1u);
  EXPECT_EQ(r.outputs("cloud")[0].timestamp(), 3000000005LL);
  const PointCloud& c = r.outputs("cloud")[0].get<PointCloud>();
  EXPECT_EQ(c.frame_id, "tof");
  ASSERT_EQ(c.cloud.width, 2u);
  ASSERT_EQ(c.cloud.height, 2u);
  EXPECT_TRUE(std::isnan(c.cloud.at(1, 0).x));
  EXPECT_FLOAT_EQ(c.cloud.at(0, 1).z, 1.5f);
  EXPECT_FLOAT_EQ(c.cloud.at(1, 1).intensity, 9.0f);
}

TEST_F(RosTest, JointStateInTheRequestedOrder) {
  latched("/joint_states", "sensor_msgs/JointState",
          "{header: {stamp: {secs: 12, nsecs: 0}, frame_id: base_link}, name: [elbow_joint, shoulder_pan_joint], "
          "position: [1.5, -0.25], velocity: [0.1, 0.2]}");
  auto r = runner("ros_joint_state");
  r.params("{joints: [shoulder_pan_joint, elbow_joint]}").frames(1);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(r.outputs("arm").size(), 1u);
  EXPECT_EQ(r.outputs("arm")[0].timestamp(), 12000000000LL);
  const ArmState& a = r.outputs("arm")[0].get<ArmState>();
  EXPECT_EQ(a.q, (std::vector<double>{-0.25, 1.5}));
  EXPECT_EQ(a.qd, (std::vector<double>{0.2, 0.1}));
  EXPECT_EQ(a.frame_id, "base_link");
}

// A burst faster than the graph: what is not emitted was dropped (oldest first) and counted.
TEST_F(RosTest, BurstIsEmittedOrCountedAsDropped) {
  peer({GRASPFLOW_ROS_TEST_PEER, "pub-images", "/burst", "30"});
  auto r = runner("ros_image");
  r.params("{topic: /burst, camera_info: none, queue_size: 2, end_after_s: 0.5}");
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  const auto& out = r.outputs("image");
  ASSERT_FALSE(out.empty());
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GT(out[i].timestamp(), out[i - 1].timestamp());
  EXPECT_EQ(out.back().timestamp(), 30000000000LL);  // the newest is never the one dropped
  const auto& dropped = result.report.metrics.at("node.dropped");
  EXPECT_EQ(static_cast<std::size_t>(dropped.sum) + out.size(), 30u);
}

}  // namespace
}  // namespace graspflow::rostest
