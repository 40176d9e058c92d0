// json_writer and image_writer through NodeRunner, read back with nlohmann-json and OpenCV.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/object_poses.hpp"
#include "io_test_support.hpp"

namespace graspflow::io::test {
namespace {

std::vector<nlohmann::json> read_lines(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

ObjectPoses one_object() {
  ObjectPose o;
  o.id = "wood_cube";
  o.pose = Eigen::Translation3d(0.1, -0.2, 0.75) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  o.size = {0.05, 0.05, 0.05};
  o.confidence = 0.9;
  o.metric = true;
  o.pixel = {320.5, 240.25};
  o.box = {300, 220, 41, 40};
  return ObjectPoses{{o}, "kinect_rgb_optical"};
}

TEST(JsonWriter, LinesParseBackToTheValues) {
  const auto dir = temp_dir();
  const auto file = dir / "sub" / "results.jsonl";
  Detections dets;
  Detection d;
  d.class_id = 3;
  d.label = "cup";
  d.score = 0.75;
  d.box = {10, 20, 30, 40};
  d.rotated = cv::RotatedRect({25, 40}, {30, 20}, 15);
  dets.items.push_back(d);
  dets.image_size = {640, 480};
  dets.frame_id = "cam";
  GraspTargets targets;
  GraspTarget t;
  t.object_id = "wood_cube";
  t.pose = Eigen::Translation3d(0.4, 0.0, 0.1) * Eigen::Isometry3d::Identity();
  t.approach = {0, 0, -1};
  t.width = 0.06;
  t.score = std::numeric_limits<double>::quiet_NaN();
  targets.targets.push_back(t);
  targets.frame_id = "base_link";
  ArmState arm;
  arm.q = {0, -1.57, 1.2, 0, 0.5, 0};
  arm.gripper_width = 0.085;
  arm.holding = true;
  arm.frame_id = "base_link";

  auto r = io_node("json_writer");
  r.params("{path: " + q(file) + "}")
      .push<ObjectPoses>("objects", one_object(), 100)
      .push<Detections>("detections", dets, 100)
      .push<GraspTargets>("targets", targets, 100)
      .push<ArmState>("arm", arm, 100)
      .push<ObjectPoses>("objects", ObjectPoses{{}, "kinect_rgb_optical"}, 200)
      .push<Detections>("detections", dets, 200)
      .push<GraspTargets>("targets", targets, 200)
      .push<ArmState>("arm", arm, 200);
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const auto lines = read_lines(file);
  ASSERT_EQ(lines.size(), 2u);
  const auto& l = lines[0];
  EXPECT_EQ(l["timestamp_ns"], 100);
  EXPECT_EQ(l["frame"], 0);
  EXPECT_EQ(l["node"], "node");  // NodeRunner names the node under test "node"
  const auto& o = l["objects"]["objects"][0];
  EXPECT_EQ(l["objects"]["frame_id"], "kinect_rgb_optical");
  EXPECT_EQ(o["id"], "wood_cube");
  EXPECT_EQ(o["pose"]["translation"], (std::vector<double>{0.1, -0.2, 0.75}));
  EXPECT_EQ(o["pose"]["frame"], "kinect_rgb_optical");
  const auto qv = o["pose"]["quaternion"].get<std::vector<double>>();
  ASSERT_EQ(qv.size(), 4u);
  EXPECT_NEAR(qv[2], std::sin(M_PI / 4), 1e-12);  // z
  EXPECT_NEAR(qv[3], std::cos(M_PI / 4), 1e-12);  // w
  EXPECT_EQ(o["pixel"], (std::vector<double>{320.5, 240.25}));
  EXPECT_EQ(o["box"], (std::vector<double>{300, 220, 41, 40}));
  EXPECT_DOUBLE_EQ(o["confidence"].get<double>(), 0.9);
  EXPECT_TRUE(o["metric"].get<bool>());
  const auto& det = l["detections"]["detections"][0];
  EXPECT_EQ(det["class_id"], 3);
  EXPECT_EQ(det["label"], "cup");
  EXPECT_DOUBLE_EQ(det["score"].get<double>(), 0.75);
  EXPECT_EQ(det["rotated"]["size"], (std::vector<double>{30, 20}));
  EXPECT_DOUBLE_EQ(det["rotated"]["angle_deg"].get<double>(), 15.0);
  EXPECT_EQ(l["detections"]["image_size"], (std::vector<int>{640, 480}));
  const auto& tg = l["targets"]["targets"][0];
  EXPECT_EQ(tg["pose"]["translation"], (std::vector<double>{0.4, 0.0, 0.1}));
  EXPECT_EQ(tg["approach"], (std::vector<double>{0, 0, -1}));
  EXPECT_DOUBLE_EQ(tg["width"].get<double>(), 0.06);
  EXPECT_TRUE(tg["score"].is_null()) << "NaN is written as null";
  EXPECT_EQ(l["arm"]["q"][1], -1.57);
  EXPECT_TRUE(l["arm"]["holding"].get<bool>());
  EXPECT_EQ(lines[1]["timestamp_ns"], 200);
  EXPECT_TRUE(lines[1]["objects"]["objects"].empty());
}

TEST(JsonWriter, AppendAndOptionalInputs) {
  const auto dir = temp_dir();
  const auto file = dir / "log.jsonl";
  write_text(file, "{\"earlier\": true}\n");
  auto r = io_node("json_writer");
  r.params("{path: " + q(file) + ", append: true}").push<ObjectPoses>("objects", one_object(), 5);
  ASSERT_TRUE(r.run().ok);
  auto lines = read_lines(file);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(lines[0]["earlier"].get<bool>());
  EXPECT_FALSE(lines[1].contains("detections")) << "an input without a value is left out";
  // Without append the file starts over.
  auto again = io_node("json_writer");
  again.params("{path: " + q(file) + "}").push<ObjectPoses>("objects", one_object(), 7);
  ASSERT_TRUE(again.run().ok);
  lines = read_lines(file);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["timestamp_ns"], 7);
}

TEST(JsonWriter, UnwritablePathIsNamed) {
  const auto dir = temp_dir();
  write_text(dir / "blocker", "x");
  auto r = io_node("json_writer");
  r.params("{path: " + q(dir / "blocker" / "out.jsonl") + "}").push<ObjectPoses>("objects", one_object(), 1);
  const std::string err = failure_of(r);
  EXPECT_NE(err.find((dir / "blocker").string()), std::string::npos) << err;
}

Image image(cv::Mat m, const std::string& encoding) {
  Image i;
  i.mat = std::move(m);
  i.encoding = encoding;
  return i;
}

TEST(ImageWriter, PngAndMono16AreExact) {
  const auto dir = temp_dir();
  cv::Mat colour(30, 40, CV_8UC3), mono16(30, 40, CV_16U);
  cv::randu(colour, 0, 255);
  cv::randu(mono16, 0, 65535);
  cv::Mat depth(30, 40, CV_32F, cv::Scalar(1.234f));
  depth.at<float>(3, 4) = std::numeric_limits<float>::quiet_NaN();
  auto r = io_node("image_writer");
  r.params("{path: " + q(dir / "out" / "{node}_{frame:4}_{timestamp}.png") + ", depth_path: " +
           q(dir / "out" / "depth_{frame}.png") + "}")
      .push<Image>("image", image(colour, "bgr8"), 1000)
      .push<DepthImage>("depth", DepthImage{depth, "cam", {}}, 1000)
      .push<Image>("image", image(mono16, "mono16"), 2000)
      .push<DepthImage>("depth", DepthImage{depth, "cam", {}}, 2000);
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const cv::Mat a = cv::imread((dir / "out" / "node_0000_1000.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat b = cv::imread((dir / "out" / "node_0001_2000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(cv::norm(a, colour, cv::NORM_INF), 0.0);
  ASSERT_EQ(b.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(b, mono16, cv::NORM_INF), 0.0);
  const cv::Mat mm = cv::imread((dir / "out" / "depth_1.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 1234);
  EXPECT_EQ(mm.at<std::uint16_t>(3, 4), 0);
  // No temporary files are left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "out")) ++files;
  EXPECT_EQ(files, 4);
}

TEST(ImageWriter, JpegAndRgb) {
  const auto dir = temp_dir();
  cv::Mat rgb(30, 40, CV_8UC3, cv::Scalar(200, 100, 10));  // R=200, G=100, B=10
  auto r = io_node("image_writer");
  r.params("{path: " + q(dir / "f{frame}.jpg") + ", jpeg_quality: 100}").push<Image>("image", image(rgb, "rgb8"), 1);
  ASSERT_TRUE(r.run().ok);
  const cv::Mat back = cv::imread((dir / "f0.jpg").string());
  ASSERT_FALSE(back.empty());
  const cv::Vec3b px = back.at<cv::Vec3b>(15, 20);
  EXPECT_NEAR(px[0], 10, 3);  // stored as BGR
  EXPECT_NEAR(px[2], 200, 3);
  auto bad = io_node("image_writer");
  bad.params("{path: " + q(dir / "m{frame}.jpg") + "}").push<Image>("image", image(cv::Mat(4, 4, CV_16U), "mono16"), 1);
  EXPECT_NE(failure_of(bad).find("losslessly"), std::string::npos);
}

TEST(ImageWriter, VideoFileReadsBack) {
  const auto dir = temp_dir();
  auto r = io_node("image_writer");
  r.params("{path: " + q(dir / "movie.avi") + ", fps: 10}");
  for (int i = 0; i < 12; ++i) {
    cv::Mat f(96, 128, CV_8UC3, cv::Scalar(20 * i, 100, 255 - 20 * i));
    r.push<Image>("image", image(f, "bgr8"), (i + 1) * 100);
  }
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  cv::VideoCapture cap((dir / "movie.avi").string());
  ASSERT_TRUE(cap.isOpened());
  int n = 0;
  for (cv::Mat f; cap.read(f); ++n) {
    EXPECT_EQ(f.size(), cv::Size(128, 96));
    EXPECT_NEAR(f.at<cv::Vec3b>(48, 64)[0], 20 * n, 8) << "frame " << n;
  }
  EXPECT_EQ(n, 12);
}

TEST(ImageWriter, BadPathsAreNamed) {
  const auto dir = temp_dir();
  write_text(dir / "blocker", "x");
  auto r = io_node("image_writer");
  r.params("{path: " + q(dir / "blocker" / "f{frame}.png") + "}").push<Image>("image", image(cv::Mat(4, 4, CV_8U), "mono8"), 1);
  std::string err = failure_of(r);
  EXPECT_NE(err.find((dir / "blocker").string()), std::string::npos) << err;
  auto typo = io_node("image_writer");
  typo.params("{path: 'f{frame_nr}.png'}").push<Image>("image", image(cv::Mat(4, 4, CV_8U), "mono8"), 1);
  err = failure_of(typo);
  EXPECT_NE(err.find("{frame_nr}"), std::string::npos) << err;
}

}  // namespace
}  // namespace graspflow::io::test
