// The automatic hand-eye calibration of the binpick_ur10e cell in simulation, as a user runs it
// (graphs/calibration/binpick_hand_eye_sim.yaml through the CLI, the paper's 30 poses): the sim
// UR10e visits generated poses over the board, the node solves and writes T; against the
// simulator's truth (the wrist camera 75 mm beside the flange axis, looking along it) it is within
// the 2 mm / 0.2 deg. Then the offline path a real cell takes: `calibrate intrinsics` on
// the pictures the capture kept, `calibrate hand-eye` with that calibration — again within the
// bar, intrinsics within 0.5 % — and a graph's frames reading the result file.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <unistd.h>

#include "capture_lens.hpp"
#include "shell_run.hpp"

#include "graspflow/runtime.hpp"

namespace {

namespace fs = std::filesystem;

using graspflow::test_support::ShellRun;
using graspflow::test_support::shell;

const std::string kGraph = std::string(GRASPFLOW_SOURCE_DIR) + "/graphs/calibration/binpick_hand_eye_sim.yaml";

// The truth of the scene (plugins/arms/models/ur10e_rg6_body.xml): tool0_T_camera_optical.
const cv::Vec3d kTruthT(0.075, 0, 0);

cv::Mat read_T(const std::string& file) {
  cv::FileStorage fs(file, cv::FileStorage::READ);
  cv::Mat T;
  fs["T"] >> T;
  return T;
}

// One capture (the paper's 30 poses, ~10 s) serves the three checks; ctest runs each test in its
// own process, so they are one test.
TEST(HandEyeCaptureSim, AutomaticCaptureThenOfflineVerbsThenAGraphsFrames) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("graspflow_hand_eye_capture_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string report = (dir / "report.json").string();
  const ShellRun run = shell(std::string(GRASPFLOW_CLI) + " run '" + kGraph + "' -q --report '" + report + "' --set capture.views=30 --set capture.out='" +
                          (dir / "hand_eye.yaml").string() + "' --set capture.pictures='" + (dir / "pictures").string() + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  nlohmann::json metrics;
  {
    std::ifstream in(report);
    ASSERT_TRUE(in) << report;
    metrics = nlohmann::json::parse(in, nullptr, false)["metrics"];
  }
  auto metric = [&](const std::string& name) {
    return metrics.is_object() && metrics.contains(name) ? metrics[name]["mean"].get<double>() : -1;
  };

  // 1. The node's own solve, with the images' exact intrinsics.
  EXPECT_EQ(metric("hand_eye_views"), 30);
  std::printf("automatic capture (30 poses, the images' exact intrinsics): %.3f mm, %.4f deg from the truth; closed forms: "
              "tsai %.3f mm, shah %.3f mm\n",
              metric("hand_eye_error_mm"), metric("hand_eye_error_deg"), metric("hand_eye_error_mm.tsai"),
              metric("hand_eye_error_mm.shah"));
  EXPECT_GE(metric("hand_eye_error_mm"), 0);
  EXPECT_LT(metric("hand_eye_error_mm"), 2.0);
  EXPECT_LT(metric("hand_eye_error_deg"), 0.2);
  const cv::Mat T = read_T((dir / "hand_eye.yaml").string());
  ASSERT_EQ(T.rows, 4);
  EXPECT_NEAR(T.at<double>(0, 3), kTruthT[0], 0.002);
  EXPECT_NEAR(T.at<double>(1, 3), kTruthT[1], 0.002);
  EXPECT_NEAR(T.at<double>(2, 3), kTruthT[2], 0.002);
  EXPECT_TRUE(fs::exists(dir / "pictures" / "poses.yaml"));
  EXPECT_TRUE(fs::exists(dir / "pictures" / "pose_29.png"));

  // 2. A real cell's path: intrinsics from the pictures, then the hand-eye with them.
  const std::string pics = (dir / "pictures").string(), cam = (dir / "camera.yaml").string(), he = (dir / "offline.yaml").string();
  const ShellRun in = shell(std::string(GRASPFLOW_CALIBRATE) + " intrinsics '" + pics + "'/pose_*.png --board 8x5 --square 0.010 --out '" + cam + "'");
  ASSERT_EQ(in.status, 0) << in.output;
  cv::FileStorage fs(cam, cv::FileStorage::READ);
  cv::Mat K;
  fs["camera_matrix"] >> K;
  // The sim camera: fovy 19.96 deg at 640x480, square pixels, principal point at the centre.
  const double f = 240.0 / std::tan(19.96 / 2 * M_PI / 180);
  std::printf("intrinsics from the capture's pictures: fx %.2f fy %.2f (true %.2f), cx %.2f cy %.2f (pinhole 319.5 239.5)\n",
              K.at<double>(0, 0), K.at<double>(1, 1), f, K.at<double>(0, 2), K.at<double>(1, 2));
  EXPECT_NEAR(K.at<double>(0, 0), f, 0.005 * f);
  EXPECT_NEAR(K.at<double>(1, 1), f, 0.005 * f);
  const ShellRun h = shell(std::string(GRASPFLOW_CALIBRATE) + " hand-eye '" + pics + "'/pose_*.png --poses '" + pics + "/poses.yaml' --intrinsics '" +
                        cam + "' --out '" + he + "'");
  ASSERT_EQ(h.status, 0) << h.output;
  const cv::Mat T2 = read_T(he);
  ASSERT_EQ(T2.rows, 4);
  const cv::Vec3d t(T2.at<double>(0, 3), T2.at<double>(1, 3), T2.at<double>(2, 3));
  const cv::Matx33d R = cv::Mat(T2(cv::Rect(0, 0, 3, 3)));
  const double angle = std::acos(std::clamp((cv::trace(R) - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  std::printf("offline hand-eye with the calibrated intrinsics: %.3f mm, %.4f deg from the truth\n", cv::norm(t - kTruthT) * 1000, angle);
  EXPECT_LT(cv::norm(t - kTruthT), 0.002);
  EXPECT_LT(angle, 0.2);
  // The camera is realistic, through the lens of [UR10e-binpick] §3.2 (the graph's `distortion`).
  // Its tangential p2 trades against the principal point (cx comes out ~3 px off, p2 close to the
  // truth), and a principal point off is a camera turned a little, which the hand-eye takes up:
  // so the calibration is judged as the cell uses it, intrinsics and hand-eye together. Points
  // 0.45 m in front of the true camera (the board's distance), over the whole image, are put
  // through the calibrated chain and land within a pixel of where the true camera images them
  // (the corners, where no board was seen, further off).
  {
    cv::Mat D;
    fs["distortion_coefficients"] >> D;
    const cv::Matx33d K_true(f, 0, 319.5, 0, f, 239.5, 0, 0, 1);
    // The true lens: the capture graph's camera, as it rendered the pictures.
    const std::vector<double> D_true = graspflow::test_support::capture_lens(kGraph, "camera");
    ASSERT_EQ(D_true.size(), 5u);
    ASSERT_NE(D_true[1], 0.0) << "the capture's camera renders through a lens";
    // camera_cal_T_camera_true = (tool0_T_cal)^-1 * tool0_T_true, the true mount turning nothing.
    const cv::Matx44d tool_T_cal = T2;
    cv::Matx44d tool_T_true = cv::Matx44d::eye();
    for (int k = 0; k < 3; ++k) tool_T_true(k, 3) = kTruthT[k];
    const cv::Matx44d cal_T_true = tool_T_cal.inv() * tool_T_true;
    std::vector<cv::Point2f> pixels, rays;
    for (int v = 0; v <= 480; v += 40)
      for (int u = 0; u <= 640; u += 40) pixels.emplace_back(float(u), float(v));
    cv::undistortPoints(pixels, rays, K_true, D_true);
    std::vector<cv::Point3f> in_cal;
    for (const auto& r : rays) {
      const cv::Vec4d p = cal_T_true * cv::Vec4d(0.45 * r.x, 0.45 * r.y, 0.45, 1);
      in_cal.emplace_back(float(p[0]), float(p[1]), float(p[2]));
    }
    std::vector<cv::Point2f> seen;
    cv::projectPoints(in_cal, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, seen);
    // Within the middle 80 % of the image each way the board was seen (the capture's coverage,
    // 88 % of the cells); beyond it, at the corners, the fit extrapolates the lens.
    double worst = 0, worst_inside = 0, sum = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const double e = cv::norm(seen[i] - pixels[i]);
      const bool inside = std::abs(pixels[i].x - 320) <= 256 && std::abs(pixels[i].y - 240) <= 192;
      worst = std::max(worst, e), sum += e;
      if (inside) worst_inside = std::max(worst_inside, e);
    }
    std::printf("the calibrated chain against the true camera, at 0.45 m: %.3f px mean over the image, %.3f px max in "
                "its middle 80 %%, %.3f px max at its edges\n",
                sum / double(pixels.size()), worst_inside, worst);
    EXPECT_LT(sum / double(pixels.size()), 0.7);
    EXPECT_LT(worst_inside, 1.0);
  }

  // 3. A graph's frames read the result file.
  graspflow::PluginRegistry registry;
  std::vector<std::string> errors;
  registry.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
  const std::string yaml = "graph: uses_hand_eye\nresources:\n  world: {type: sim_world, params: {scene: '" + std::string(GRASPFLOW_SOURCE_DIR) +
                           "/plugins/sim/scenes/binpick_ur10e.xml'}}\nnodes:\n  camera: {type: sim_mono_camera, params: {camera: "
                           "eye_in_hand}}\nframes:\n  - {parent: tool0, child: camera_optical, file: '" +
                           (dir / "hand_eye.yaml").string() + "', key: T}\n";
  const graspflow::LoadedGraph g = graspflow::load_graph_text(yaml, "uses_hand_eye.yaml", registry);
  std::string diags;
  for (const auto& d : g.diagnostics) diags += d.str() + "\n";
  ASSERT_TRUE(g.ok()) << diags;
  const Eigen::Isometry3d F = g.model->frames.lookup("tool0", "camera_optical");
  EXPECT_NEAR(F.translation().x(), kTruthT[0], 0.002);
  EXPECT_NEAR(F.translation().norm(), 0.075, 0.002);
  fs::remove_all(dir);
}

TEST(HandEyeCaptureErrors, NoBoardAtTheStartPoseIsAClearErrorAndNothingIsWritten) {
  const fs::path out = fs::path(::testing::TempDir()) / "hand_eye_no_board.yaml";
  fs::remove(out);
  // Over the bin instead of the board.
  const ShellRun r = shell(std::string(GRASPFLOW_CLI) + " run '" + kGraph + "' -q --set 'capture.start_pose=[0.6, -0.25, 0.86, 180, 0, 0]' --set capture.out='" +
                   out.string() + "' --set capture.pictures=''");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("in the picture at the start pose: put the board in view"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("capture"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(HandEyeCaptureErrors, ASymmetricBoardIsRefusedAtLoad) {
  const ShellRun r = shell(std::string(GRASPFLOW_CLI) + " validate '" + kGraph + "' --set capture.board=9x7");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("one count even and one odd"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("node 'capture': parameter 'board'"), std::string::npos) << r.output;
}

}  // namespace
