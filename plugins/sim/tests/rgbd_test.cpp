// sim_rgbd_camera on the ur5_kinect cell: the wood cube appears where its true pose projects to,
// at the true metric depth; ground truth agrees; bad parameters give clear errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"
#include "sim_test_util.hpp"
#include "world.hpp"

namespace gf = graspflow;
using sim_test::plugin_node;
using sim_test::scene;

namespace {

// The Kinect v2 camera_info of [UR5-Kinect] (§3.3, Figure 39): fx = fy = 589.367 at 640x480. The
// principal point is the image centre in MuJoCo: (W - 1) / 2 with integer pixel centres.
constexpr double kF = 589.3671569219632, kCx = 319.5, kCy = 239.5;

struct Truth {
  Eigen::Isometry3d world_T_optical;
  Eigen::Isometry3d world_T_cube;
};

// Truth straight from the scene's state, independent of the node.
Truth truth_of(const std::string& body) {
  graspflow::sim::World world(scene("ur5_kinect.xml"));
  auto data = world.make_data();
  world.state_at(0, data.get());
  return {world.camera_optical_pose(data.get(), world.camera_id("kinect")),
          world.body_pose(data.get(), world.body_id(body))};
}

Eigen::Vector2d project(const Eigen::Vector3d& p) { return {kF * p.x() / p.z() + kCx, kF * p.y() / p.z() + kCy}; }

}  // namespace

TEST(SimRgbdCamera, WoodCubeCentreAndDepthMatchItsTruePose) {
  auto runner = plugin_node("sim_rgbd_camera");
  runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{camera: kinect, count: 1}");
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(runner.outputs("image").size(), 1u);
  const auto& rgb = runner.outputs("image")[0].get<gf::Image>();
  const auto& depth = runner.outputs("depth")[0].get<gf::DepthImage>();
  ASSERT_EQ(rgb.mat.size(), cv::Size(640, 480));
  ASSERT_TRUE(rgb.camera.has_value());
  EXPECT_NEAR(rgb.camera->fx, kF, 0.01);
  EXPECT_NEAR(rgb.camera->fy, kF, 0.01);
  EXPECT_DOUBLE_EQ(rgb.camera->cx, kCx);
  EXPECT_DOUBLE_EQ(rgb.camera->cy, kCy);

  const Truth t = truth_of("obj_wood_cube");
  // The camera is where the cell says: (0.4, 0, 1), looking down, image right = world -y.
  EXPECT_LT((t.world_T_optical.translation() - Eigen::Vector3d(0.4, 0, 1)).norm(), 1e-9);
  EXPECT_LT((t.world_T_optical.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  EXPECT_LT((t.world_T_optical.linear().col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-6);

  // Top face centre of the 5 cm cube, in the optical frame: fronto-parallel, so it projects to the
  // centroid of the top face's image.
  const Eigen::Vector3d top = t.world_T_optical.inverse() * (t.world_T_cube * Eigen::Vector3d(0, 0, 0.025));
  const Eigen::Vector2d expected = project(top);

  // Measured from the rendered depth alone: pixels at the top face's depth (within 0.5 mm), the
  // connected region nearest the expected position.
  cv::Mat on_top = (cv::abs(depth.depth - top.z()) < 0.0005);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(on_top, labels, stats, centroids);
  double best = 1e9;
  Eigen::Vector2d measured(0, 0);
  int area = 0;
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector2d c(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
    if ((c - expected).norm() < best) best = (c - expected).norm(), measured = c, area = stats.at<int>(i, cv::CC_STAT_AREA);
  }
  EXPECT_LT(best, 0.5) << "measured " << measured.transpose() << " expected " << expected.transpose();
  // Tighter: the rasteriser fills the pixels whose centres lie inside the projected square, so
  // the region's centroid is the mean of those centres (catches a half-pixel convention error,
  // which the 0.5 px bound alone could miss).
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (double dx : {-0.025, 0.025})
    for (double dy : {-0.025, 0.025}) {
      const Eigen::Vector2d c =
          project(t.world_T_optical.inverse() * (t.world_T_cube * Eigen::Vector3d(dx, dy, 0.025)));
      u0 = std::min(u0, c.x()), u1 = std::max(u1, c.x()), v0 = std::min(v0, c.y()), v1 = std::max(v1, c.y());
    }
  const Eigen::Vector2d raster(0.5 * (std::ceil(u0) + std::ceil(u1) - 1), 0.5 * (std::ceil(v0) + std::ceil(v1) - 1));
  EXPECT_LT((measured - raster).norm(), 0.05) << "measured " << measured.transpose() << " raster " << raster.transpose();
  const double side_px = kF * 0.05 / top.z();
  EXPECT_NEAR(area, side_px * side_px, 0.1 * side_px * side_px);

  const int u = int(std::lround(expected.x())), v = int(std::lround(expected.y()));
  const double depth_error = std::abs(depth.depth.at<float>(v, u) - top.z());
  EXPECT_LT(depth_error, 0.001);
  RecordProperty("centre_error_px", std::to_string(best));
  RecordProperty("depth_error_mm", std::to_string(depth_error * 1000));
  std::printf("wood cube: centre error %.4f px, depth error %.4f mm at %.4f m\n", best, depth_error * 1000, top.z());

  // The wood texture is there: brownish (R > G > B) and not flat.
  cv::Scalar mean, stddev;
  cv::meanStdDev(rgb.mat(cv::Rect(u - 10, v - 10, 21, 21)), mean, stddev);
  EXPECT_GT(mean[2], mean[1]);
  EXPECT_GT(mean[1], mean[0]);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
}

TEST(SimRgbdCamera, GroundTruthAgreesWithTheScene) {
  auto runner = plugin_node("sim_rgbd_camera");
  runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{camera: kinect, count: 1}");
  ASSERT_TRUE(runner.run().ok);
  const auto& gt = runner.outputs("ground_truth")[0].get<gf::GroundTruth>();
  ASSERT_EQ(gt.objects.size(), 3u);
  for (const auto& o : gt.objects) {
    const Truth t = truth_of("obj_" + o.id);
    EXPECT_LT((o.pose_world.translation() - t.world_T_cube.translation()).norm(), 1e-9) << o.id;
    EXPECT_LT((o.pose_sensor.translation() - (t.world_T_optical.inverse() * t.world_T_cube).translation()).norm(), 1e-9);
    EXPECT_LT((o.size - Eigen::Vector3d::Constant(0.05)).norm(), 1e-9);
    EXPECT_GT(o.visible_fraction, 0.95) << o.id;
    const Eigen::Vector2d c = project(o.pose_sensor.translation());
    EXPECT_TRUE(o.box.contains(cv::Point2d(c.x(), c.y()))) << o.id;
    // The oriented box hugs the mask (pixel centres: a little smaller than the pixel count).
    EXPECT_NEAR(o.obb.size.area(), cv::countNonZero(o.mask), 0.2 * cv::countNonZero(o.mask)) << o.id;
    EXPECT_GT(cv::countNonZero(o.mask), 1000) << o.id;
  }
  // The pink cube sits right under the camera: its mask is the top face, centred on its projection.
  const auto pink = std::find_if(gt.objects.begin(), gt.objects.end(), [](const auto& o) { return o.id == "pink_cube"; });
  ASSERT_NE(pink, gt.objects.end());
  const cv::Moments m = cv::moments(pink->mask, true);
  const Eigen::Vector2d c = project(pink->pose_sensor * Eigen::Vector3d(0, 0, 0.025));
  EXPECT_NEAR(m.m10 / m.m00, c.x(), 0.5);
  EXPECT_NEAR(m.m01 / m.m00, c.y(), 0.5);
}

TEST(SimRgbdCamera, SameSeedSameFramesOtherSeedOtherFrames) {
  auto render = [](int seed) {
    auto runner = plugin_node("sim_rgbd_camera");
    const std::string s = std::to_string(seed);
    runner.resources(sim_test::world(scene("ur5_kinect.xml"), ", seed: " + s + ", pose_jitter: 0.03, yaw_jitter: 45"))
        .params("{camera: kinect, count: 1, width: 160, height: 120, seed: " + s + ", noise: 0.002, rgb_noise: 3}");
    EXPECT_TRUE(runner.run().ok);
    return runner.outputs("image")[0].get<gf::Image>().mat.clone();
  };
  const cv::Mat a = render(7), b = render(7), c = render(8);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 1000.0);
}

TEST(SimRgbdCamera, TextureJitterChangesTheObjectsNotTheScenery) {
  auto render = [](int seed, double jitter) {
    auto runner = plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world(scene("ur5_kinect.xml"), ", seed: " + std::to_string(seed) +
                                                                   ", texture_jitter: " + std::to_string(jitter)))
        .params("{camera: kinect, count: 1, width: 160, height: 120, seed: " + std::to_string(seed) + "}");
    EXPECT_TRUE(runner.run().ok);
    cv::Mat objects = cv::Mat::zeros(120, 160, CV_8U);
    for (const auto& o : runner.outputs("ground_truth")[0].get<gf::GroundTruth>().objects)
      if (!o.mask.empty()) objects |= o.mask;
    return std::make_pair(runner.outputs("image")[0].get<gf::Image>().mat.clone(), objects);
  };
  const auto [plain, mask] = render(3, 0.0);
  const auto [a, mask_a] = render(3, 0.5);
  const auto [b, mask_b] = render(3, 0.5);
  const auto [c, mask_c] = render(4, 0.5);
  ASSERT_GT(cv::countNonZero(mask), 100);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0) << "same seed, same appearance";
  cv::Mat scenery;
  cv::bitwise_not(mask, scenery);
  cv::erode(scenery, scenery, cv::Mat(), cv::Point(-1, -1), 2);  // away from anti-aliased edges
  EXPECT_EQ(cv::norm(plain, a, cv::NORM_L1, scenery), 0.0) << "poses, lights and scenery untouched";
  EXPECT_GT(cv::norm(plain, a, cv::NORM_L1, mask), 20.0 * cv::countNonZero(mask)) << "objects look different";
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1, mask), 5.0 * cv::countNonZero(mask)) << "another seed, another look";
}

TEST(SimRgbdCamera, BadParametersNameTheNodeAndParameter) {
  {
    // A scene file that does not exist is a load-time error of the world's parameter; a camera
    // without a world names the resource it looked for.
    auto runner = plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world("no_such_scene.xml")).params("{count: 1}");
    try {
      runner.run();
      ADD_FAILURE() << "a missing scene was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("resource 'world': parameter 'scene': file 'no_such_scene.xml' not found"),
                std::string::npos)
          << e.what();
    }
    auto lonely = plugin_node("sim_rgbd_camera");
    lonely.params("{count: 1}");
    try {
      lonely.run();
      ADD_FAILURE() << "a camera without a world was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("parameter 'world' names resource 'world', which the graph does not declare; "
                                           "declare it under 'resources:' with a type that provides it (sim_world)"),
                std::string::npos)
          << e.what();
    }
  }
  {
    auto runner = plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{camera: kinnect, count: 1}");
    const auto r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("parameter 'camera'"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("did you mean 'kinect'"), std::string::npos) << r.error;
  }
  {
    auto runner = plugin_node("sim_mono_camera");
    runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{body: base_lnk, fovy: 40, count: 1}");
    const auto r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("parameter 'body'"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("did you mean 'base_link'"), std::string::npos) << r.error;
  }
  {
    auto runner = plugin_node("sim_mono_camera");
    runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{body: base_link, count: 1}");
    const auto r = runner.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("parameter 'fovy'"), std::string::npos) << r.error;
  }
  {
    auto runner = plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{width: 0}");
    try {
      runner.run();
      ADD_FAILURE() << "a zero width was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
    }
  }
}

// A calibration file makes the cameras attach its K and distortion, not the simulator's exact
// camera: fx 3 % off the truth, as a slightly wrong calibration would be. Both file formats.
// Under realism: ideal the render has no lens, so its K comes without the distortion.
TEST(SimCameras, CalibrationFileGivesTheOutputsItsCameraModel) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "graspflow_sim_calibration";
  std::filesystem::create_directories(dir);
  // At 160x120 the true focal length is kF / 4 = 147.34 px; short decimals survive the ROS text.
  const double fx = 151.75, fy = 150.25, cx = 80.75, cy = 58.5;
  const std::string opencv_file = (dir / "kinect.yaml").string(), ros_file = (dir / "camera_info.yaml").string();
  {
    cv::FileStorage f(opencv_file, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    f << "image_width" << 160 << "image_height" << 120;
    f << "camera_matrix" << (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
    f << "distortion_coefficients" << (cv::Mat_<double>(1, 5) << -0.05, 0.01, 0, 0, 0);
  }
  std::ofstream(ros_file) << "image_width: 160\nimage_height: 120\ncamera_name: lab\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
                          << "  data: [" << fx << ", 0, " << cx << ", 0, " << fy << ", " << cy << ", 0, 0, 1]\n"
                          << "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
                          << "  data: [-0.05, 0.01, 0, 0, 0]\n";
  auto expect_file_model = [&](const gf::CameraModel& m, const std::string& what, bool lens = false) {
    EXPECT_NEAR(m.fx, fx, 1e-6) << what;
    EXPECT_NEAR(m.fy, fy, 1e-6) << what;
    EXPECT_NEAR(m.cx, cx, 1e-6) << what;
    EXPECT_NEAR(m.cy, cy, 1e-6) << what;
    const std::vector<double> expected = lens ? std::vector<double>{-0.05, 0.01, 0, 0, 0} : std::vector<double>();
    EXPECT_EQ(m.distortion, expected) << what;
  };
  auto rgbd = plugin_node("sim_rgbd_camera");
  rgbd.resources(sim_test::world(scene("ur5_kinect.xml")))
      .params("{camera: kinect, count: 1, width: 160, height: 120, calibration: '" + opencv_file + "'}");
  const auto r = rgbd.run();
  ASSERT_TRUE(r.ok) << r.error;
  const auto& rgb = rgbd.outputs("image")[0].get<gf::Image>();
  ASSERT_TRUE(rgb.camera.has_value());
  expect_file_model(*rgb.camera, "rgb");
  expect_file_model(*rgbd.outputs("depth")[0].get<gf::DepthImage>().camera, "depth");
  std::printf("calibrated sim camera: fx %.3f from the file, the simulator's is %.3f\n", rgb.camera->fx, kF / 4);

  auto mono = plugin_node("sim_mono_camera");
  mono.resources(sim_test::world(scene("ur5_kinect.xml")))
      .params("{camera: kinect, count: 1, width: 160, height: 120, masks: false, calibration: '" + ros_file + "'}");
  const auto m = mono.run();
  ASSERT_TRUE(m.ok) << m.error;
  expect_file_model(*mono.outputs("image")[0].get<gf::Image>().camera, "mono (ROS file)");
  // Realistic: the images come through a lens, and the file's distortion is the one they carry.
  for (const char* type : {"sim_rgbd_camera", "sim_mono_camera"}) {
    auto real = plugin_node(type);
    real.resources(sim_test::world(scene("ur5_kinect.xml")))
        .params("{camera: kinect, count: 1, width: 160, height: 120, masks: false, realism: realistic, calibration: '" +
                opencv_file + "'}");
    const auto rr = real.run();
    ASSERT_TRUE(rr.ok) << rr.error;
    expect_file_model(*real.outputs("image")[0].get<gf::Image>().camera, std::string(type) + ", realistic", true);
  }

  // A file for another image size names the node, the file and both sizes; a malformed one its key.
  auto other = plugin_node("sim_rgbd_camera");
  other.resources(sim_test::world(scene("ur5_kinect.xml"))).params("{camera: kinect, count: 1, calibration: '" + opencv_file + "'}");
  const auto e = other.run();
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("node 'node' (sim_rgbd_camera): parameter 'calibration': '" + opencv_file +
                         "' is for 160x120 images, the node's are 640x480"),
            std::string::npos)
      << e.error;
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "image_width: 160\nimage_height: 120\n";
  auto broken = plugin_node("sim_mono_camera");
  broken.resources(sim_test::world(scene("ur5_kinect.xml")))
      .params("{camera: kinect, count: 1, width: 160, height: 120, calibration: '" + bad + "'}");
  const auto b = broken.run();
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.error.find("parameter 'calibration': " + bad + ": 'camera_matrix' is missing"), std::string::npos) << b.error;
}
