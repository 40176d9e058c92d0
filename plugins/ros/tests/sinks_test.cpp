// The sinks against a private master, read back by `rostopic echo` and the roscpp peer.
#include <cmath>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "ros_fixture.hpp"

namespace graspflow::rostest {
namespace {

TEST_F(RosTest, PosePublisherSendsTheFirstMetricPose) {
  RosPeer& echo = peer({"rostopic", "echo", "-n", "1", "/objection_position_pose"});
  ObjectPoses poses;
  poses.frame_id = "base_link";
  ObjectPose image_plane;  // no 3D pose: never sent
  image_plane.id = "cube";
  ObjectPose cube;
  cube.id = "cube";
  cube.metric = true;
  cube.pose.translation() = Eigen::Vector3d(0.4, -0.2, 0.8);
  cube.pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  poses.objects = {image_plane, cube};
  auto r = runner("ros_pose_publisher");
  r.params("{latch: true, wait_subscribers_s: 10}").push<ObjectPoses>("poses", poses, 5250000000LL);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_TRUE(echo.wait_exit(10s)) << echo.output();
  const std::string out = echo.output();
  EXPECT_EQ(yaml_number(out, "secs"), 5) << out;
  EXPECT_EQ(yaml_number(out, "nsecs"), 250000000) << out;
  EXPECT_NE(out.find("frame_id: \"base_link\""), std::string::npos) << out;
  const auto position = out.find("position:");
  EXPECT_DOUBLE_EQ(yaml_number(out, "x", position), 0.4) << out;
  EXPECT_DOUBLE_EQ(yaml_number(out, "y", position), -0.2) << out;
  EXPECT_DOUBLE_EQ(yaml_number(out, "z", position), 0.8) << out;
  const auto orientation = out.find("orientation:");
  EXPECT_NEAR(yaml_number(out, "z", orientation), std::sqrt(0.5), 1e-9) << out;
  EXPECT_NEAR(yaml_number(out, "w", orientation), std::sqrt(0.5), 1e-9) << out;
  EXPECT_EQ(result.report.metrics.at("node.published").sum, 1);
}

TEST_F(RosTest, PosePublisherSendsTheBestGraspAndRefusesOtherTypes) {
  RosPeer& echo = peer({"rostopic", "echo", "-n", "1", "/grasp"});
  GraspTargets grasps;
  grasps.frame_id = "base";
  GraspTarget best;
  best.pose.translation() = Eigen::Vector3d(0.5, 0.1, 0.27);
  grasps.targets = {best, GraspTarget{}};
  auto r = runner("ros_pose_publisher");
  r.params("{topic: /grasp, latch: true, wait_subscribers_s: 10, frame_id: world}").push<GraspTargets>("poses", grasps, 1000);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_TRUE(echo.wait_exit(10s)) << echo.output();
  const std::string out = echo.output();
  EXPECT_NE(out.find("frame_id: \"world\""), std::string::npos) << out;
  EXPECT_DOUBLE_EQ(yaml_number(out, "z", out.find("position:")), 0.27) << out;

  auto bad = runner("ros_pose_publisher");
  bad.params("{topic: /grasp2}").push<double>("poses", 1.0, 10);
  const auto failed = bad.run();
  ASSERT_FALSE(failed.ok);
  EXPECT_NE(failed.error.find("ros_pose_publisher takes ObjectPoses or GraspTargets"), std::string::npos) << failed.error;
}

TEST_F(RosTest, DetectionsRoundTrip) {
  RosPeer& echo = peer({GRASPFLOW_ROS_TEST_PEER, "echo-detections", "/graspflow/detections"});
  ASSERT_TRUE(echo.wait_output("subscribed", 10s)) << echo.output();
  Detections d;
  d.frame_id = "cam";
  d.image_size = cv::Size(640, 480);
  Detection a;
  a.class_id = 2;
  a.label = "wood_cube";
  a.score = 0.75;
  a.box = cv::Rect2d(10, 20, 30, 40);
  a.rotated = cv::RotatedRect(cv::Point2f(25, 40), cv::Size2f(30, 40), 15);
  d.items = {a};
  auto r = runner("ros_detections");
  r.params("{latch: true, wait_subscribers_s: 10}").push<Detections>("detections", d, 2000000001LL);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_TRUE(echo.wait_exit(10s)) << echo.output();
  EXPECT_EQ(echo.exit_code(), 0);
  const std::string out = echo.output();
  EXPECT_NE(out.find("header 2 1 cam 640 480\n"), std::string::npos) << out;
  EXPECT_NE(out.find("item 2 wood_cube 0.750000 10.000000 20.000000 30.000000 40.000000 25.000000 40.000000 30.000000 "
                     "40.000000 15.000000\n"),
            std::string::npos)
      << out;
}

TEST_F(RosTest, ImagePublisherSendsImageAndCameraInfo) {
  RosPeer& image_echo = peer({"rostopic", "echo", "-n", "1", "--noarr", "/view/image"});
  RosPeer& info_echo = peer({"rostopic", "echo", "-n", "1", "/view/camera_info"});
  Image img;
  img.mat = cv::Mat(3, 5, CV_8UC1, cv::Scalar(7));
  img.encoding = "mono8";
  img.frame_id = "cam";
  CameraModel cam;
  cam.width = 5;
  cam.height = 3;
  cam.fx = cam.fy = 100;
  cam.cx = 2.5;
  cam.cy = 1.5;
  img.camera = cam;
  auto r = runner("ros_image_publisher");
  r.params("{topic: /view/image, latch: true, wait_subscribers_s: 10}").push<Image>("image", img, 42);
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_TRUE(image_echo.wait_exit(10s)) << image_echo.output();
  ASSERT_TRUE(info_echo.wait_exit(10s)) << info_echo.output();
  const std::string image = image_echo.output(), info = info_echo.output();
  EXPECT_EQ(yaml_number(image, "nsecs"), 42) << image;
  EXPECT_EQ(yaml_number(image, "width"), 5) << image;
  EXPECT_NE(image.find("encoding: \"mono8\""), std::string::npos) << image;
  EXPECT_NE(info.find("K: [100.0, 0.0, 2.5, 0.0, 100.0, 1.5, 0.0, 0.0, 1.0]"), std::string::npos) << info;
}

}  // namespace
}  // namespace graspflow::rostest
