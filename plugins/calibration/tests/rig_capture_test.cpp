// The handover cell's lab camera and ToF <-> lab camera calibration in simulation, as a user runs
// them ([ToF-handover] §II.A: the lab camera's intrinsics first, then the stereo calibration). The
// lab camera is realistic, through its lens: graphs/calibration/handover_lab_intrinsics_sim.yaml
// waves the board over its whole image and `graspflow calibrate intrinsics` finds the lens
// (checked against the lens the capture rendered through). Then handover_tof_lab_sim.yaml (14
// views and no ToF supersampling for speed: mixed pixels at depth edges do not matter to a board
// in front of the rig) keeps the pairs with the board in both cameras, and `graspflow calibrate
// stereo` with both cameras' intrinsics kept finds the rig's truth: the ToF 60 mm to the right of
// the lab camera, optical axes parallel (plugins/sim/scenes/handover.xml) — within the issue's
// 2 mm / 0.2 deg.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <unistd.h>

#include "capture_lens.hpp"
#include "shell_run.hpp"

namespace {

namespace fs = std::filesystem;

using graspflow::test_support::capture_lens;
using graspflow::test_support::ShellRun;
using graspflow::test_support::shell;

TEST(RigCaptureSim, TheLabCamerasLensThenTheTofToLabExtrinsicsAreWithinTheBar) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("graspflow_rig_capture_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string src = GRASPFLOW_SOURCE_DIR;

  // 1. The lab camera's intrinsics, from its own 30 views.
  const std::string lab_graph = src + "/graphs/calibration/handover_lab_intrinsics_sim.yaml";
  const std::string lab_pics = (dir / "lab_pictures").string(), lab = (dir / "lab.yaml").string();
  const ShellRun cap = shell(std::string(GRASPFLOW_CLI) + " run '" + lab_graph + "' -q --set capture.pictures='" + lab_pics + "'");
  ASSERT_EQ(cap.status, 0) << cap.output;
  const ShellRun in = shell(std::string(GRASPFLOW_CALIBRATE) + " intrinsics '" + lab_pics +
                            "'/lab_*.png --board 8x5 --square 0.040 --camera-name handover_lab --out '" + lab + "'");
  ASSERT_EQ(in.status, 0) << in.output;
  {
    cv::FileStorage f(lab, cv::FileStorage::READ);
    cv::Mat K, D;
    f["camera_matrix"] >> K;
    f["distortion_coefficients"] >> D;
    ASSERT_EQ(D.total(), 5u);
    // The true lens: the capture graph's camera as it rendered (sim_mono_camera's default).
    const std::vector<double> D_true = capture_lens(lab_graph, "lab");
    ASSERT_EQ(D_true.size(), 5u);
    ASSERT_LT(D_true[0], -0.1) << "the capture's camera renders through a lens";
    const double f_true = 240 / std::tan(20 * M_PI / 180);  // the scene's lab_camera: fovy 40
    const cv::Matx33d K_true(f_true, 0, 319.5, 0, f_true, 239.5, 0, 0, 1);
    // Rays through a grid over the whole true image, imaged by the calibrated camera: where they
    // land against where the true camera put them.
    std::vector<cv::Point2f> pixels, rays, seen;
    for (int v = 0; v <= 480; v += 40)
      for (int u = 0; u <= 640; u += 40) pixels.emplace_back(float(u), float(v));
    cv::undistortPoints(pixels, rays, K_true, D_true);
    std::vector<cv::Point3f> points;
    for (const auto& r : rays) points.emplace_back(r.x, r.y, 1.0f);
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, seen);
    double worst = 0, worst_inside = 0, sum = 0, bent = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const double e = cv::norm(seen[i] - pixels[i]);
      const bool inside = std::abs(pixels[i].x - 320) <= 256 && std::abs(pixels[i].y - 240) <= 192;
      worst = std::max(worst, e), sum += e;
      if (inside) worst_inside = std::max(worst_inside, e);
      bent = std::max(bent, double(cv::norm(cv::Point2f(float(f_true * rays[i].x + 319.5), float(f_true * rays[i].y + 239.5)) - pixels[i])));
    }
    std::printf("lab camera from 30 simulated views: the lens bends up to %.1f px; the calibrated camera images rays "
                "%.3f px from the true one on average, %.3f px at most in the middle 80 %% of the image, %.3f px at "
                "its very corners\n",
                bent, sum / double(pixels.size()), worst_inside, worst);
    EXPECT_GT(bent, 20.0);
    EXPECT_LT(sum / double(pixels.size()), 0.6);
    EXPECT_LT(worst_inside, 1.0);
    EXPECT_LT(worst, 3.0);
  }

  // 2. The rig: pairs of the lab image and the ToF's virtual infrared image.
  const std::string pics = (dir / "pictures").string();
  // One frame a second: the board holds each pose 1 s, so every frame is a new pose (the graph's
  // 4 fps keep only one of four, and tof_virtual_camera's KNN is most of a frame's time).
  const ShellRun run = shell(std::string(GRASPFLOW_CLI) + " run '" + GRASPFLOW_SOURCE_DIR +
                          "/graphs/calibration/handover_tof_lab_sim.yaml' -q --set capture.count=14 --set lab.fps=1 --set tof.fps=1 --set capture.pictures='" + pics + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  ASSERT_TRUE(fs::exists(fs::path(pics) / "tof_13.png"));
  // The ToF pictures are tof_virtual_camera's infrared images ([ToF-handover] §II.A: a camera at
  // the cloud's origin), mono8 for the board detector.
  const cv::Mat tof = cv::imread((fs::path(pics) / "tof_00.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(tof.type(), CV_8UC1);
  EXPECT_EQ(tof.size(), cv::Size(176, 144));

  // The virtual camera's intrinsics are exact by construction (f 260, the image centre, no
  // distortion): kept, as tools/calibrate_sim_cells.sh does, and so are the lab camera's.
  const std::string intrinsics = (dir / "virtual.yaml").string();
  {
    cv::FileStorage v(intrinsics, cv::FileStorage::WRITE);
    v << "image_width" << 176 << "image_height" << 144;
    v << "camera_matrix" << (cv::Mat_<double>(3, 3) << 260, 0, 87.5, 0, 260, 71.5, 0, 0, 1);
    v << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  const std::string out = (dir / "tof_lab.yaml").string();
  const ShellRun st = shell(std::string(GRASPFLOW_CALIBRATE) + " stereo --left '" + pics + "'/lab_*.png --right '" + pics +
                         "'/tof_*.png --left-intrinsics '" + lab + "' --right-intrinsics '" + intrinsics +
                         "' --board 8x5 --square 0.040 --out '" + out + "'");
  ASSERT_EQ(st.status, 0) << st.output;
  cv::FileStorage fs(out, cv::FileStorage::READ);
  cv::Mat R, T;
  fs["R"] >> R;
  fs["T"] >> T;
  ASSERT_EQ(T.total(), 3u);
  const cv::Vec3d t(T.reshape(1, 3));
  const double angle = std::acos(std::clamp((cv::trace(R)[0] - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
  // x_tof = R x_lab + T: the ToF's cloud origin is 0.06 m along the lab camera's +x and 0.02 m in
  // front of the ToF's lens.
  const cv::Vec3d truth(-0.06, 0, -0.02);
  std::printf("ToF <-> lab camera from 14 simulated pairs: T [%.4f %.4f %.4f] m (true [-0.06 0 -0.02]), %.3f mm off, rotation %.3f deg "
              "(true 0)\n",
              t[0], t[1], t[2], cv::norm(t - truth) * 1000, angle);
  EXPECT_LT(cv::norm(t - truth), 0.002);
  EXPECT_LT(angle, 0.2);
  fs::remove_all(dir);
}

}  // namespace
