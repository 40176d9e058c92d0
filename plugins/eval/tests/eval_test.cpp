// pose_error against hand-computed cases, and draw_detections writing its picture.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"
#include "pose_error.hpp"

namespace gf = graspflow;
namespace ev = graspflow::eval;

namespace {

// Ground truth: the cube at (0.4, 0.2, 0.22) in the world; the sensor 1 m above (0.4, 0, 0),
// looking down (optical axes: x = world -y, y = world -x, z = world -z).
gf::GroundTruth truth() {
  gf::GroundTruth gt;
  gt.sensor_frame = "cam_optical";
  gt.world_T_sensor.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  gt.world_T_sensor.translation() = Eigen::Vector3d(0.4, 0, 1);
  gf::GroundTruthObject o;
  o.id = "cube";
  o.pose_world.translation() = Eigen::Vector3d(0.4, 0.2, 0.22);
  o.pose_sensor = gt.world_T_sensor.inverse() * o.pose_world;
  gt.objects.push_back(o);
  gf::GroundTruthObject other = o;
  other.id = "other";
  other.pose_world.translation() = Eigen::Vector3d(0.4, -0.2, 0.22);
  gt.objects.push_back(other);
  return gt;
}

gf::ObjectPoses estimate(const std::string& frame, const Eigen::Vector3d& p, const std::string& id = "cube") {
  gf::ObjectPoses ps;
  ps.frame_id = frame;
  gf::ObjectPose o;
  o.id = id;
  o.metric = true;
  o.pose.translation() = p;
  ps.objects.push_back(o);
  return ps;
}

TEST(PoseError, HandComputedThroughTheGraphFrames) {
  // base_link sits at (0.1, 0, 0) in the world, turned 90 deg about z: a world point p is
  // Rz(-90) (p - (0.1, 0, 0)) in base_link, so the cube is at (0.2, -0.3, 0.22) there.
  gf::FrameTree frames;
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  world_T_base.translate(Eigen::Vector3d(0.1, 0, 0)).rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  frames.add("world", "base_link", world_T_base);
  const auto gt = truth();
  const Eigen::Isometry3d T = ev::frame_T_world(frames, "base_link", gt);
  const auto e = ev::position_errors(estimate("base_link", {0.203, -0.304, 0.232}), gt, T);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_LT((e[0].truth - Eigen::Vector3d(0.2, -0.3, 0.22)).norm(), 1e-12);
  EXPECT_LT((e[0].delta() - Eigen::Vector3d(0.003, -0.004, 0.012)).norm(), 1e-12);
  EXPECT_NEAR(e[0].norm(), 0.013, 1e-12);  // sqrt(3^2 + 4^2 + 12^2) = 13 mm
}

TEST(PoseError, FallsBackToWorldTSensorAndNamesFramesItCannotReach) {
  const auto gt = truth();
  gf::FrameTree none;
  // In the sensor's own frame: world_T_sensor inverted. The cube is at (-0.2, 0, 0.78) there.
  const auto e = ev::position_errors(estimate("cam_optical", {-0.2, 0.001, 0.78}), gt,
                                     ev::frame_T_world(none, "cam_optical", gt));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].norm(), 0.001, 1e-12);
  // A frame linked to the sensor frame only: composed with world_T_sensor.
  gf::FrameTree linked;
  linked.add("rig", "cam_optical", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5)));
  const Eigen::Isometry3d T = ev::frame_T_world(linked, "rig", gt);
  EXPECT_LT((T * Eigen::Vector3d(0.4, 0.2, 0.22) - Eigen::Vector3d(-0.2, 0, 1.28)).norm(), 1e-12);
  try {
    ev::frame_T_world(none, "base_link", gt);
    FAIL() << "expected a FrameError";
  } catch (const gf::FrameError& x) {
    EXPECT_NE(std::string(x.what()).find("'base_link'"), std::string::npos) << x.what();
    EXPECT_NE(std::string(x.what()).find("'world'"), std::string::npos) << x.what();
  }
  // Image-plane poses and unknown ids are not compared.
  auto p = estimate("cam_optical", {0, 0, 0});
  p.objects[0].metric = false;
  EXPECT_TRUE(ev::position_errors(p, gt, Eigen::Isometry3d::Identity()).empty());
  EXPECT_TRUE(ev::position_errors(estimate("cam_optical", {0, 0, 0}, "ghost"), gt, Eigen::Isometry3d::Identity()).empty());
}

TEST(PoseErrorNode, RecordsSignedAndEuclideanErrorsAndDetection) {
  gf::testing::NodeRunner r("pose_error", {GRASPFLOW_PLUGIN_DIR});
  r.params("{object: cube}");
  const auto gt = truth();
  // Frame 1: 3-4-12 mm off in the sensor frame; frame 2: nothing found; frame 3: the other object only.
  r.push("objects", estimate("cam_optical", {-0.2 + 0.003, -0.004, 0.78 + 0.012}), 1).push("ground_truth", gt, 1);
  r.push("objects", gf::ObjectPoses{{}, "cam_optical"}, 2).push("ground_truth", gt, 2);
  r.push("objects", estimate("cam_optical", {0.2, 0, 0.78}, "other"), 3).push("ground_truth", gt, 3);
  // Frame 4: the cube is in the gripper, 0.2 m up: not a frame at rest, so not counted.
  auto lifted = gt;
  lifted.objects[0].pose_world.translation().z() += 0.2;
  r.push("objects", estimate("cam_optical", {-0.2, 0, 0.58}), 4).push("ground_truth", lifted, 4);
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const auto& m = res.report.metrics;
  ASSERT_EQ(m.at("position_error_mm").count, 1);
  EXPECT_NEAR(m.at("position_error_mm").mean, 13.0, 1e-9);
  EXPECT_NEAR(m.at("position_error_x_mm").mean, 3.0, 1e-9);
  EXPECT_NEAR(m.at("position_error_y_mm").mean, -4.0, 1e-9);
  EXPECT_NEAR(m.at("position_error_z_mm").mean, 12.0, 1e-9);
  EXPECT_EQ(m.at("detected").count, 3);
  EXPECT_NEAR(m.at("detected").sum, 1.0, 1e-12);
  bool summary = false;
  for (const auto& l : r.logs()) summary |= l.message.find("'cube' found in 1 of 3 frames at rest") != std::string::npos;
  EXPECT_TRUE(summary);
  bool lift = false;
  for (const auto& l : r.logs()) lift |= l.message.find("'cube' was lifted: highest 0.200 m") != std::string::npos;
  EXPECT_TRUE(lift);
}

TEST(DrawDetectionsNode, WritesTheFirstFrameWithAFindAndRejectsBadPatterns) {
  const auto dir = std::filesystem::temp_directory_path() / ("gf_draw_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "out.png").string();
  gf::testing::NodeRunner r("draw_detections", {GRASPFLOW_PLUGIN_DIR});
  r.params("{path: '" + file + "'}");
  gf::Image img;
  img.mat = cv::Mat(120, 160, CV_8UC3, cv::Scalar(40, 40, 40));
  gf::ObjectPoses found;
  gf::ObjectPose o;
  o.id = "cube";
  o.pixel = {80, 60};
  o.box = {60, 40, 40, 40};
  found.objects.push_back(o);
  // Frame 1: nothing; frame 2: the find; frame 3: a find elsewhere. `keep: first` writes frame 2.
  r.push("image", img, 1).push("objects", gf::ObjectPoses{}, 1);
  r.push("image", img, 2).push("objects", found, 2);
  auto later = found;
  later.objects[0].pixel = {20, 20};
  r.push("image", img, 3).push("objects", later, 3);
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const cv::Mat written = cv::imread(file);
  ASSERT_FALSE(written.empty());
  EXPECT_EQ(written.at<cv::Vec3b>(60, 80), cv::Vec3b(0, 0, 255));  // the centre marker of frame 2
  EXPECT_NE(written.at<cv::Vec3b>(20, 20), cv::Vec3b(0, 0, 255));   // not frame 3's
  ASSERT_EQ(r.outputs("image").size(), 3u);
  std::filesystem::remove_all(dir);

  gf::testing::NodeRunner bad("draw_detections", {GRASPFLOW_PLUGIN_DIR});
  bad.params("{path: 'x_%s.png'}").push("image", img, 1);
  const auto b = bad.run();
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.error.find("%d"), std::string::npos) << b.error;
}

}  // namespace
