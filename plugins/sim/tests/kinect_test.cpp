// The Kinect v2 sensor model (realism: realistic) measured against the figures it is built from:
// depth noise on planes at 0.8, 1.5 and 3 m and tilted against [Kinect2-noise]'s axial model,
// dropouts on a black and on a glossy surface and at grazing angles, flying pixels at an edge,
// the lens distortion's round trip, colour noise against its Poisson-Gaussian variance; then the
// sim_rgbd_camera node in realistic mode on the ur5_kinect cell.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"
#include "kinect_model.hpp"
#include "sim_test_util.hpp"
#include "world.hpp"

namespace gf = graspflow;
using gf::sim::KinectDepthParams;

namespace {

// The Kinect v2 colour camera of the ur5_kinect cell: 640x480, f = 589.37 px.
gf::CameraModel kinect() {
  gf::CameraModel c;
  c.width = 640, c.height = 480, c.fx = c.fy = 589.37, c.cx = 319.5, c.cy = 239.5;
  return c;
}

// Depth of a plane through (0, 0, z0) whose normal is tilted by `tilt` about the camera's y axis.
cv::Mat plane(const gf::CameraModel& c, double z0, double tilt_rad) {
  cv::Mat d(c.height, c.width, CV_32F);
  const double s = std::sin(tilt_rad), k = std::cos(tilt_rad);  // normal (s, 0, -k) . p = -k z0
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const double rx = (x - c.cx) / c.fx;
      d.at<float>(y, x) = float(k * z0 / (k - s * rx));
    }
  return d;
}

cv::Mat uniform_material(const cv::Size& size, double reflectance, double roughness) {
  return cv::Mat(size, CV_32FC2, cv::Scalar(reflectance, roughness));
}

// Noise only: no lateral jitter, no registration offset (a plane's depth changes across it).
KinectDepthParams axial_only() {
  KinectDepthParams p;
  p.lateral_sigma_px = 0;
  p.registration_shift_px = {0, 0};
  return p;
}

// 1 sigma of (measured - ideal) and the share of invalid pixels in a centred window.
std::pair<double, double> sigma_and_invalid(const cv::Mat& measured, const cv::Mat& ideal, int half) {
  const int cx = measured.cols / 2, cy = measured.rows / 2;
  double sum = 0, sum2 = 0;
  int n = 0, invalid = 0;
  for (int y = cy - half; y < cy + half; ++y)
    for (int x = cx - half; x < cx + half; ++x) {
      const float m = measured.at<float>(y, x);
      if (!std::isfinite(m)) {
        ++invalid;
        continue;
      }
      const double e = m - ideal.at<float>(y, x);
      sum += e, sum2 += e * e, ++n;
    }
  const double mean = n ? sum / n : 0;
  return {n > 1 ? std::sqrt(sum2 / n - mean * mean) : 0.0, double(invalid) / (4.0 * half * half)};
}

}  // namespace

// [Kinect2-noise]'s indoor axial model at theta = 0: 1.29 mm at 0.8 m, 1.43 mm at 1.5 m, 2.70 mm
// at 3 m (values of its formula); at 60 deg and 1.5 m 2.16 mm. Measured over 40 000 pixels each:
// within 5 %.
TEST(KinectModel, DepthNoiseOnPlanesFollowsTheAxialModel) {
  const auto cam = kinect();
  struct Case {
    double z, tilt_deg, published_mm;
  };
  std::mt19937_64 rng(1);
  std::printf("Kinect v2 depth noise on a white plane (1 sigma, mm): [Kinect2-noise] model vs simulated\n");
  for (const Case c : {Case{0.8, 0, 1.29}, Case{1.5, 0, 1.43}, Case{3.0, 0, 2.70}, Case{1.5, 60, 2.16}}) {
    const cv::Mat ideal = plane(cam, c.z, c.tilt_deg * M_PI / 180);
    // The formula at the window's centre (the tilted plane's depth varies over the window).
    EXPECT_NEAR(gf::sim::kinect_axial_sigma(c.z, c.tilt_deg * M_PI / 180) * 1e3, c.published_mm, 0.01);
    const cv::Mat measured =
        gf::sim::simulate_kinect_depth(ideal, uniform_material(ideal.size(), 0.8, 1.0), cam, axial_only(), rng);
    const auto [sigma, invalid] = sigma_and_invalid(measured, ideal, c.tilt_deg > 0 ? 20 : 100);
    std::printf("  z %.1f m, %2.0f deg: model %.2f, simulated %.2f\n", c.z, c.tilt_deg, c.published_mm, sigma * 1e3);
    EXPECT_NEAR(sigma * 1e3, c.published_mm, 0.05 * c.published_mm) << "z " << c.z << " tilt " << c.tilt_deg;
    EXPECT_EQ(invalid, 0.0);
  }
}

// A surface darker than the model's white targets is noisier (sqrt of the reflectance ratio), and
// black felt (reflectance 0.02) at 1.5 m returns too little light: no depth, as the Kinect's
// amplitude threshold drops it. A white surface at the same place keeps all its pixels.
TEST(KinectModel, DarkSurfacesAreNoisierAndBlackFeltDropsOut) {
  const auto cam = kinect();
  std::mt19937_64 rng(2);
  const cv::Mat ideal = plane(cam, 1.5, 0);
  const auto white = sigma_and_invalid(
      gf::sim::simulate_kinect_depth(ideal, uniform_material(ideal.size(), 0.8, 1.0), cam, axial_only(), rng), ideal, 100);
  const auto grey = sigma_and_invalid(
      gf::sim::simulate_kinect_depth(ideal, uniform_material(ideal.size(), 0.2, 1.0), cam, axial_only(), rng), ideal, 100);
  const auto felt = sigma_and_invalid(
      gf::sim::simulate_kinect_depth(ideal, uniform_material(ideal.size(), 0.02, 1.0), cam, axial_only(), rng), ideal, 100);
  std::printf("at 1.5 m: white sigma %.2f mm invalid %.1f%%; grey (0.2) %.2f mm %.1f%%; black felt (0.02) invalid %.1f%%\n",
              white.first * 1e3, 100 * white.second, grey.first * 1e3, 100 * grey.second, 100 * felt.second);
  EXPECT_EQ(white.second, 0.0);
  EXPECT_NEAR(grey.first / white.first, 2.0, 0.1);  // sqrt(0.8 / 0.2)
  EXPECT_EQ(grey.second, 0.0);
  EXPECT_GT(felt.second, 0.99);
}

// A glossy panel facing the camera mirrors the emitter back: saturated, no depth around the
// mirror point; turned by 30 degrees the lobe misses the camera and its diffuse part is measured.
// A matte floor seen at grazing angles beyond the cut-off has no depth.
TEST(KinectModel, GlossyAndGrazingSurfacesLoseDepthWhereTheRealSensorDoes) {
  const auto cam = kinect();
  std::mt19937_64 rng(3);
  const cv::Mat facing = plane(cam, 1.0, 0), turned = plane(cam, 1.0, 30 * M_PI / 180);
  const auto glossy = uniform_material(facing.size(), 0.8, 0.1);
  const auto at_facing = sigma_and_invalid(gf::sim::simulate_kinect_depth(facing, glossy, cam, axial_only(), rng), facing, 20);
  const auto at_turned = sigma_and_invalid(gf::sim::simulate_kinect_depth(turned, glossy, cam, axial_only(), rng), turned, 20);
  EXPECT_GT(at_facing.second, 0.99) << "saturated where the panel faces the camera";
  EXPECT_LT(at_turned.second, 0.01) << "turned away, the diffuse return is measured";

  // 85 degrees between the viewing ray and the normal at the centre: past the 82 degree cut-off.
  const cv::Mat grazing = plane(cam, 1.5, 85 * M_PI / 180);
  const auto at_grazing = sigma_and_invalid(
      gf::sim::simulate_kinect_depth(grazing, uniform_material(grazing.size(), 0.8, 1.0), cam, axial_only(), rng), grazing, 3);
  EXPECT_GT(at_grazing.second, 0.99);
}

// A box 0.3 m in front of a wall: along its silhouette most pixels are removed (the edge filter),
// the rest lie between the two surfaces (flying pixels); away from the edge none do.
TEST(KinectModel, EdgesHaveFlyingPixelsBetweenTheSurfaces) {
  const auto cam = kinect();
  cv::Mat ideal(cam.height, cam.width, CV_32F, cv::Scalar(1.5f));
  ideal(cv::Rect(220, 140, 200, 200)).setTo(1.2f);
  std::mt19937_64 rng(4);
  const cv::Mat measured =
      gf::sim::simulate_kinect_depth(ideal, uniform_material(ideal.size(), 0.8, 1.0), cam, axial_only(), rng);
  int edge = 0, removed = 0, flying = 0, inner_flying = 0;
  for (int y = 100; y < 380; ++y)
    for (int x = 180; x < 460; ++x) {
      const bool on_edge = (x == 219 || x == 220 || x == 419 || x == 420) && y >= 140 && y < 340;
      const float m = measured.at<float>(y, x);
      const bool between = std::isfinite(m) && m > 1.22f && m < 1.48f;
      if (on_edge) {
        ++edge;
        removed += !std::isfinite(m);
        flying += between;
      } else if (y > 145 && y < 335) {
        inner_flying += between;
      }
    }
  std::printf("edge pixels: %d, removed %.0f%%, flying %.0f%%\n", edge, 100.0 * removed / edge, 100.0 * flying / edge);
  EXPECT_NEAR(double(removed) / edge, 0.7, 0.06);
  EXPECT_GT(double(flying) / edge, 0.2);
  EXPECT_EQ(inner_flying, 0);
}

// The maps turn an ideal render into the distorted image: a pixel of the distorted image, mapped
// to its ideal position and projected again with OpenCV's distortion model, lands back on itself.
TEST(KinectModel, DistortionMapsInvertOpenCvsModel) {
  const auto cam = kinect();
  const std::vector<double> d{0.07736, -0.14462, 0.002164, -5.88e-5, 0.06593};
  cv::Mat mx, my;
  gf::sim::distortion_maps(cam, d, mx, my);
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  double worst = 0, corner_shift = 0;
  for (int y = 0; y < cam.height; y += 37)
    for (int x = 0; x < cam.width; x += 41) {
      const cv::Point2f ideal(mx.at<float>(y, x), my.at<float>(y, x));
      std::vector<cv::Point3f> ray{{float((ideal.x - cam.cx) / cam.fx), float((ideal.y - cam.cy) / cam.fy), 1.f}};
      std::vector<cv::Point2f> back;
      cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, back);
      worst = std::max(worst, double(cv::norm(back[0] - cv::Point2f(float(x), float(y)))));
      corner_shift = std::max(corner_shift, double(cv::norm(ideal - cv::Point2f(float(x), float(y)))));
    }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(corner_shift, 0.5) << "the distortion moves the image's outer pixels";
}

// Sensor noise grows with brightness as variance a I + b in linear intensity ([Poisson-Gaussian]);
// in the 8-bit output that is sigma_out = (255 / gamma) I^(1 / gamma - 1) sqrt(a I + b).
TEST(KinectModel, ColourNoiseFollowsThePoissonGaussianVariance) {
  gf::sim::ColourNoiseParams p;
  std::mt19937_64 rng(5);
  for (int level : {40, 120, 220}) {
    cv::Mat img(200, 200, CV_8UC3, cv::Scalar(level, level, level));
    gf::sim::expose_colour(img, {1, 1, 1}, p, rng);
    cv::Scalar mean, sd;
    cv::meanStdDev(img.reshape(1), mean, sd);
    const double lin = std::pow(level / 255.0, p.gamma);
    const double predicted = 255.0 / p.gamma * std::pow(lin, 1 / p.gamma - 1) * std::sqrt(p.shot * lin + p.read);
    std::printf("level %3d: sigma %.2f, predicted %.2f grey levels\n", level, sd[0], predicted);
    EXPECT_NEAR(sd[0], predicted, 0.12 * predicted + 0.1) << level;
    EXPECT_NEAR(mean[0], level, 0.5);
  }
  // Exposure drift: within its amplitude, smooth over a frame period.
  for (double t = 0; t < 20; t += 0.5) {
    const auto g = gf::sim::exposure_gains(t, 0.03, 0.01, 7), h = gf::sim::exposure_gains(t + 1.0 / 30, 0.03, 0.01, 7);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(g[std::size_t(c)], 1.0, 0.0405);
      EXPECT_NEAR(g[std::size_t(c)], h[std::size_t(c)], 0.002);
    }
  }
}

// The node in realistic mode on the ur5_kinect cell: the image carries the lens distortion in its
// CameraModel; the wood cube's top face, found where its centre projects through that
// distortion, is measured within the noise; realism has changed the pictures; ideal is the
// previous model exactly.
TEST(SimRgbdCameraRealistic, DeliversDistortedImagesAndKinectDepthOfTheCell) {
  auto frame = [](const std::string& realism) {
    auto runner = sim_test::plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world(sim_test::scene("ur5_kinect.xml")))
        .params("{camera: kinect, count: 1, realism: " + realism + "}");
    const auto result = runner.run();
    EXPECT_TRUE(result.ok) << result.error;
    return std::make_tuple(runner.outputs("image")[0].get<gf::Image>(), runner.outputs("depth")[0].get<gf::DepthImage>(),
                           runner.outputs("ground_truth")[0].get<gf::GroundTruth>());
  };
  const auto [image, depth, truth] = frame("realistic");
  const auto [ideal_image, ideal_depth, ideal_truth] = frame("ideal");
  ASSERT_TRUE(image.camera && depth.camera);
  ASSERT_EQ(image.camera->distortion.size(), 5u);
  EXPECT_NEAR(image.camera->distortion[0], 0.07736, 1e-9);
  EXPECT_TRUE(ideal_image.camera->distortion.empty());
  EXPECT_GT(cv::norm(image.mat, ideal_image.mat, cv::NORM_L1) / double(image.mat.total()), 1.0);

  const auto cube = std::find_if(truth.objects.begin(), truth.objects.end(), [](const auto& o) { return o.id == "wood_cube"; });
  ASSERT_NE(cube, truth.objects.end());
  const Eigen::Vector3d top = cube->pose_sensor * Eigen::Vector3d(0, 0, 0.025);
  const cv::Matx33d K(image.camera->fx, 0, image.camera->cx, 0, image.camera->fy, image.camera->cy, 0, 0, 1);
  std::vector<cv::Point2f> px;
  cv::projectPoints(std::vector<cv::Point3f>{cv::Point3f(float(top.x()), float(top.y()), float(top.z()))}, cv::Vec3d(0, 0, 0),
                    cv::Vec3d(0, 0, 0), K, image.camera->distortion, px);
  std::vector<float> values;
  for (int dy = -5; dy <= 5; ++dy)
    for (int dx = -5; dx <= 5; ++dx) {
      const float v = depth.depth.at<float>(int(std::lround(px[0].y)) + dy, int(std::lround(px[0].x)) + dx);
      if (std::isfinite(v)) values.push_back(v);
    }
  ASSERT_GT(values.size(), 100u);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  EXPECT_NEAR(values[values.size() / 2], top.z(), 0.002);
  // Dropouts (edges, the range) where the ideal depth has values: the realistic frame has more holes.
  int lost = 0;
  for (int y = 0; y < depth.depth.rows; ++y)
    for (int x = 0; x < depth.depth.cols; ++x)
      lost += !std::isfinite(depth.depth.at<float>(y, x)) && std::isfinite(ideal_depth.depth.at<float>(y, x));
  EXPECT_GT(lost, 100);
}

namespace {
// Sharpness along the rig's motion (image x): the variance of the x derivative of a grey image.
double sharpness(const cv::Mat& grey) {
  cv::Mat lap;
  cv::Sobel(grey, lap, CV_64F, 1, 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(lap, mean, sd);
  return sd[0] * sd[0];
}

cv::Mat mono_frame(const std::string& mount, double exposure, int frame) {
  auto runner = sim_test::plugin_node("sim_mono_camera");
  runner.resources(sim_test::world(sim_test::test_scene("moving_camera.xml")))
      .params("{" + mount + ", fps: 10, count: " + std::to_string(frame + 1) +
              ", realism: realistic, exposure_time: " + std::to_string(exposure) + ", masks: false, visibility: false}");
  const auto result = runner.run();
  EXPECT_TRUE(result.ok) << result.error;
  return runner.outputs("image").back().get<gf::Image>().mat.clone();
}
}  // namespace

// The realistic mono camera (the wrist camera's model): on a rig flying at 1 m/s, a 20 ms
// exposure smears the checkerboard along the motion (20 mm at 0.5 m: ~10 px); the still camera's
// frame is the same with or without the exposure window (same noise seed).
TEST(SimMonoCameraRealistic, BlursWhileTheCameraMovesAndNotAtRest) {
  const std::string rig = "body: rig, fovy: 45, offset: [0, 0, 0, 180, 0, 0]";
  const cv::Mat moving_sharp = mono_frame(rig, 0.0, 5), moving_blurred = mono_frame(rig, 0.02, 5);  // t = 0.5 s
  const double ratio = sharpness(moving_blurred) / sharpness(moving_sharp);
  std::printf("moving camera: sharpness with a 20 ms exposure / without: %.2f\n", ratio);
  EXPECT_LT(ratio, 0.5);
  const cv::Mat still_sharp = mono_frame("camera: still", 0.0, 5), still_blurred = mono_frame("camera: still", 0.02, 5);
  EXPECT_EQ(cv::norm(still_sharp, still_blurred, cv::NORM_L1), 0.0);
  // At rest (t = 0.1 s, before the rig starts), the rig's camera is not blurred either.
  EXPECT_EQ(cv::norm(mono_frame(rig, 0.0, 1), mono_frame(rig, 0.02, 1), cv::NORM_L1), 0.0);
}

TEST(SimMonoCameraRealistic, BlursAnObjectMovingInFrontOfAStillCameraAndNothingElse) {
  // t = 1.3 s: the puck slides at 1 m/s under the still camera, 0.46 m away (its left third of
  // the image, u ~ 56..206); a 20 ms exposure smears it by ~25 px. The right half of the
  // picture shows only the still floor.
  const cv::Mat sharp = mono_frame("camera: still", 0.0, 13), blurred = mono_frame("camera: still", 0.02, 13);
  const cv::Rect puck(40, 160, 190, 160), floor(400, 0, 240, 480);
  const double ratio = sharpness(blurred(puck)) / sharpness(sharp(puck));
  std::printf("still camera, moving puck: sharpness of its region with a 20 ms exposure / without: %.2f\n", ratio);
  EXPECT_LT(ratio, 0.7);
  EXPECT_EQ(cv::norm(sharp(floor), blurred(floor), cv::NORM_L1), 0.0) << "the still floor was blurred too";
}

// The blur's samples warped from the frame's own render by its depth and each body's motion (the
// default) against the samples rendered one by one: on the flying camera and on the sliding puck,
// the warp's difference from the renders is small against what the blur itself changes, and it
// blurs as much.
TEST(SimMonoCameraRealistic, WarpedBlurIsCloseToRenderedBlur) {
  const std::string rig = "body: rig, fovy: 45, offset: [0, 0, 0, 180, 0, 0]";
  struct Case {
    std::string mount;
    int frame;
    cv::Rect region;
  };
  for (const Case& c : {Case{rig, 5, cv::Rect(0, 0, 640, 480)}, Case{"camera: still", 13, cv::Rect(40, 160, 190, 160)}}) {
    const cv::Mat sharp = mono_frame(c.mount, 0.0, c.frame)(c.region);
    const cv::Mat warped = mono_frame(c.mount + ", blur: warp", 0.02, c.frame)(c.region);
    const cv::Mat rendered = mono_frame(c.mount + ", blur: render", 0.02, c.frame)(c.region);
    const double blur = cv::norm(rendered, sharp, cv::NORM_L1) / double(sharp.total());
    const double error = cv::norm(warped, rendered, cv::NORM_L1) / double(sharp.total());
    const double s_warp = sharpness(warped) / sharpness(sharp), s_render = sharpness(rendered) / sharpness(sharp);
    std::printf("%s: the blur changes a pixel by %.2f grey levels on average; warped against rendered: %.2f; "
                "sharpness left %.2f warped, %.2f rendered\n",
                c.mount.c_str(), blur, error, s_warp, s_render);
    EXPECT_GT(blur, 1.0);
    EXPECT_LT(error, 0.25 * blur);
    EXPECT_NEAR(s_warp, s_render, 0.1);
  }
}

// The lens is judged by what it does inside the image: the narrow lens of [UR10e-binpick] §3.2
// (k2 -2.81, k3 45.1 at fovy 20 deg) moves the corners by under 2 px and is taken; the same
// coefficients at fovy 90 deg fold the image, and a radial factor far from 1 is no lens: errors
// naming the parameter.
TEST(SimMonoCameraRealistic, ALensIsJudgedOverItsFieldOfView) {
  const std::string paper = "distortion: [-0.015848, -2.8086, 0.00021425, 0.0038741, 45.146]";
  const auto run = [](const std::string& extra) {
    auto runner = sim_test::plugin_node("sim_mono_camera");
    runner.resources(sim_test::world(sim_test::test_scene("moving_camera.xml")))
        .params("{camera: still, count: 1, width: 160, height: 120, realism: realistic, masks: false, visibility: false, " +
                extra + "}");
    const auto result = runner.run();
    return std::make_pair(result, runner.outputs("image").size());
  };
  const auto [narrow, frames] = run(paper + ", fovy: 20");
  EXPECT_TRUE(narrow.ok) << narrow.error;
  EXPECT_EQ(frames, 1u);
  const auto wide = run(paper + ", fovy: 90").first;
  EXPECT_FALSE(wide.ok);
  EXPECT_NE(wide.error.find("distortion"), std::string::npos) << wide.error;
  EXPECT_NE(wide.error.find("radial distortion"), std::string::npos) << wide.error;
  const auto strong = run("distortion: [1.2, 0, 0, 0, 0], fovy: 90").first;
  EXPECT_FALSE(strong.ok);
  EXPECT_NE(strong.error.find("(a lens: 0.5..1.5)"), std::string::npos) << strong.error;
  const auto tangential = run("distortion: [0, 0, 0.3, 0, 0]").first;
  EXPECT_FALSE(tangential.ok);
  EXPECT_NE(tangential.error.find("tangential"), std::string::npos) << tangential.error;
}

// Materials: the scene's declarations reach the geoms (geom before body before object); an object
// without one is a warning naming it and the scene, with the default's values; a malformed or
// dangling declaration is an error naming the numeric.
TEST(SimMaterials, DeclaredPerGeomBodyOrObjectAndMissingOnesAreNamed) {
  {
    gf::sim::World world(sim_test::scene("ur5_kinect.xml"));
    const auto* m = world.model();
    const auto wood = world.geom_material(mj_name2id(m, mjOBJ_GEOM, "wood_cube"));
    ASSERT_TRUE(wood.has_value());
    EXPECT_DOUBLE_EQ(wood->reflectance, 0.55);
    EXPECT_DOUBLE_EQ(wood->roughness, 0.9);
    EXPECT_FALSE(world.geom_material(mj_name2id(m, mjOBJ_GEOM, "bench")).has_value());
  }
  {
    // lift.xml declares no materials: each object is named once, with the assumed values.
    auto runner = sim_test::plugin_node("sim_rgbd_camera");
    runner.resources(sim_test::world(sim_test::test_scene("lift.xml")))
        .params("{camera: top, count: 1, width: 160, height: 120, realism: realistic}");
    ASSERT_TRUE(runner.run().ok);
    int named = 0;
    for (const auto& l : runner.logs())
      if (l.level == gf::LogLevel::Warn && l.message.find("has no material") != std::string::npos) {
        ++named;
        EXPECT_NE(l.message.find("lift.xml"), std::string::npos) << l.message;
        EXPECT_NE(l.message.find("reflectance 0.50, roughness 1.00"), std::string::npos) << l.message;
      }
    EXPECT_EQ(named, 2) << "obj_held and obj_left";
  }
  const auto dir = std::filesystem::path(::testing::TempDir()) / "graspflow_materials";
  std::filesystem::create_directories(dir);
  auto scene_with = [&](const std::string& numeric) {
    const std::string path = (dir / "scene.xml").string();
    std::ofstream(path) << "<mujoco><worldbody><body name=\"obj_box\"><geom name=\"box\" type=\"box\" size=\"0.1 0.1 0.1\"/>"
                           "</body></worldbody><custom>"
                        << numeric << "</custom></mujoco>";
    return path;
  };
  for (const auto& [numeric, says] :
       std::vector<std::pair<std::string, std::string>>{{"<numeric name=\"material:box\" data=\"1.5 0.5\"/>", "two values in [0, 1]"},
                                                        {"<numeric name=\"material:box\" data=\"0.5\"/>", "two values in [0, 1]"},
                                                        {"<numeric name=\"material:boks\" data=\"0.5 0.5\"/>", "names 'boks'"}}) {
    try {
      gf::sim::World world(scene_with(numeric));
      ADD_FAILURE() << numeric << " was accepted";
    } catch (const gf::sim::SimError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  gf::sim::World ok(scene_with("<numeric name=\"material:box\" data=\"0.2 0.4\"/>"));
  EXPECT_DOUBLE_EQ(ok.geom_material(0)->reflectance, 0.2);
}
