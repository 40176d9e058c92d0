// The bytes of cross-process packets: every type comes back equal, and short, corrupt or
// other-version bytes are a CodecError, never a crash or a huge allocation.
#include <gtest/gtest.h>

#include "packet_codec.hpp"

namespace graspflow::ros_bridge {
namespace {

Eigen::Isometry3d pose(double x, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, -2 * x, 0.5);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

TEST(PacketCodec, ObjectPosesRoundTrip) {
  ObjectPoses v;
  v.frame_id = "base_link";
  ObjectPose o;
  o.id = "wood_cube";
  o.pose = pose(0.4, 0.3);
  o.size = {0.05, 0.05, 0.05};
  o.confidence = 0.8;
  o.metric = true;
  o.pixel = {320.5, 240.25};
  o.box = {300, 220, 41, 40};
  o.inliers = 17;
  o.votes = {{{321, 241}, 0.01, {300, 250}}, {{319, 239}, std::nan("")}};
  v.objects = {o, ObjectPose{}};
  const auto back = decode<ObjectPoses>(encode(v));
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.frame_id, "base_link");
  const auto& b = back.objects[0];
  EXPECT_EQ(b.id, "wood_cube");
  EXPECT_TRUE(b.pose.isApprox(o.pose, 0));
  EXPECT_EQ(b.size, o.size);
  EXPECT_TRUE(b.metric);
  EXPECT_EQ(b.pixel, o.pixel);
  EXPECT_EQ(b.box, o.box);
  EXPECT_EQ(b.inliers, 17);
  ASSERT_EQ(b.votes.size(), 2u);
  EXPECT_EQ(b.votes[0].centre, cv::Point2d(321, 241));
  EXPECT_TRUE(std::isnan(b.votes[1].relative_depth));
  EXPECT_EQ(b.votes[0].feature, cv::Point2d(300, 250));
  EXPECT_EQ(b.votes[1].feature, cv::Point2d(-1, -1));
  EXPECT_FALSE(back.objects[1].metric);
}

TEST(PacketCodec, GraspTargetsAndArmStateRoundTrip) {
  GraspTargets g;
  g.frame_id = "base_link";
  g.targets.push_back({"cube", pose(0.1, 1.0), {0, 0, -1}, 0.05, 0.9});
  const auto gb = decode<GraspTargets>(encode(g));
  ASSERT_EQ(gb.targets.size(), 1u);
  EXPECT_EQ(gb.targets[0].object_id, "cube");
  EXPECT_TRUE(gb.targets[0].pose.isApprox(g.targets[0].pose, 0));
  EXPECT_EQ(gb.targets[0].width, 0.05);
  EXPECT_EQ(gb.targets[0].score, 0.9);

  ArmState a;
  a.q = {0.1, -1.2, 1.3, 0, 0.5, 3.1};
  a.qd = {0, 0, 0.2, 0, 0, 0};
  a.tcp = pose(0.3, 0.1);
  a.gripper_width = 0.085;
  a.moving = true;
  a.frame_id = "base";
  const auto ab = decode<ArmState>(encode(a));
  EXPECT_EQ(ab.q, a.q);
  EXPECT_EQ(ab.qd, a.qd);
  EXPECT_TRUE(ab.tcp.isApprox(a.tcp, 0));
  EXPECT_TRUE(ab.moving);
  EXPECT_FALSE(ab.holding);
  EXPECT_EQ(ab.frame_id, "base");
}

TEST(PacketCodec, GroundTruthAndDetectionsKeepTheirMasks) {
  GroundTruth t;
  t.sensor_frame = "kinect_optical";
  t.world_T_sensor = pose(0.4, 3.0);
  GroundTruthObject o;
  o.id = "cube";
  o.pose_world = pose(0.4, 0.2);
  o.pose_sensor = pose(0.01, 0.2);
  o.obb = cv::RotatedRect({100, 120}, {30, 20}, 15);
  o.visible_fraction = 0.75;
  o.mask = cv::Mat::zeros(48, 64, CV_8U);
  o.mask(cv::Rect(10, 10, 5, 7)) = 255;
  t.objects = {o};
  const auto tb = decode<GroundTruth>(encode(t));
  ASSERT_EQ(tb.objects.size(), 1u);
  EXPECT_TRUE(tb.world_T_sensor.isApprox(t.world_T_sensor, 0));
  EXPECT_EQ(tb.objects[0].obb.angle, 15.f);
  EXPECT_EQ(tb.objects[0].visible_fraction, 0.75);
  EXPECT_TRUE(same(tb.objects[0].mask, o.mask));

  Detections d;
  d.image_size = {64, 48};
  d.frame_id = "cam";
  Detection det;
  det.class_id = 3;
  det.label = "screw";
  det.score = 0.6;
  det.box = {1, 2, 3, 4};
  det.mask = o.mask;
  d.items = {det};
  const auto db = decode<Detections>(encode(d));
  ASSERT_EQ(db.items.size(), 1u);
  EXPECT_EQ(db.items[0].label, "screw");
  EXPECT_EQ(db.items[0].box, det.box);
  EXPECT_TRUE(same(db.items[0].mask, det.mask));
  EXPECT_EQ(db.image_size, d.image_size);
}

TEST(PacketCodec, FeaturesContoursAndDisparityRoundTrip) {
  Features f;
  f.keypoints = {cv::KeyPoint(10.5f, 20.25f, 3.f, 45.f, 0.01f, 2, -1)};
  f.descriptors = cv::Mat(1, 128, CV_32F);
  cv::randu(f.descriptors, 0, 255);
  f.image_size = {640, 480};
  f.roi = {100, 50, 200, 150};
  const auto fb = decode<Features>(encode(f));
  ASSERT_EQ(fb.keypoints.size(), 1u);
  EXPECT_EQ(fb.keypoints[0].pt, f.keypoints[0].pt);
  EXPECT_EQ(fb.keypoints[0].octave, 2);
  EXPECT_TRUE(same(fb.descriptors, f.descriptors));
  EXPECT_EQ(fb.roi, f.roi);

  Contours c;
  c.items = {{{1, 2}, {3, 4}, {5, 6}}, {}};
  c.image_size = {10, 10};
  const auto cb = decode<Contours>(encode(c));
  EXPECT_EQ(cb.items, c.items);

  Disparity d;
  d.disparity = cv::Mat(4, 5, CV_32F, cv::Scalar(7.5));
  d.focal_px = 400;
  d.baseline_m = 0.12;
  CameraModel cam;
  cam.width = 5, cam.height = 4, cam.fx = cam.fy = 400, cam.cx = 2, cam.cy = 1.5;
  cam.distortion = {0.1, -0.01, 0, 0, 0};
  d.camera = cam;
  const auto dback = decode<Disparity>(encode(d));
  EXPECT_TRUE(same(dback.disparity, d.disparity));
  ASSERT_TRUE(dback.camera.has_value());
  EXPECT_EQ(dback.camera->distortion, cam.distortion);
  EXPECT_EQ(dback.baseline_m, 0.12);
}

TEST(PacketCodec, BadBytesAreErrors) {
  GraspTargets g;
  g.targets.resize(3);
  const Bytes good = encode(g);
  // Every truncation fails cleanly.
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_THROW(decode<GraspTargets>(Bytes(good.begin(), good.begin() + static_cast<long>(n))), CodecError) << n;
  // Trailing bytes, another format version, the bytes of another type.
  Bytes longer = good;
  longer.push_back(0);
  EXPECT_THROW(decode<GraspTargets>(longer), CodecError);
  Bytes other = good;
  other[0] = 99;
  EXPECT_THROW(decode<GraspTargets>(other), CodecError);
  EXPECT_THROW(decode<ObjectPoses>(good), CodecError);
  // A count of 2^32 - 1 elements in a few bytes: refused before anything is allocated.
  Bytes huge = {1, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff};
  EXPECT_THROW(decode<GraspTargets>(huge), CodecError);
  // A matrix header claiming more pixels than there are bytes.
  Disparity d;
  d.disparity = cv::Mat(2, 2, CV_32F, cv::Scalar(1));
  Bytes cut = encode(d);
  cut.resize(4 + 12 + 8);
  EXPECT_THROW(decode<Disparity>(cut), CodecError);
}

}  // namespace
}  // namespace graspflow::ros_bridge
