// graspflow_sim_dataset: N frames with images, depth, JSON ground truth and YOLO labels that agree
// with each other; the same seed writes the same files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <sys/wait.h>

#include <Eigen/Geometry>

#include "sim_test_util.hpp"

namespace fs = std::filesystem;

namespace {

fs::path write_set(const std::string& name, int seed) {
  const fs::path out = fs::temp_directory_path() / ("graspflow_sim_dataset_test_" + name);
  fs::remove_all(out);
  const std::string cmd = std::string(SIM_DATASET_TOOL) + " --scene '" + sim_test::scene("ur5_kinect.xml") +
                          "' --camera kinect --count 2 --width 160 --height 120 --seed " + std::to_string(seed) +
                          " --pose-jitter 0.04 --yaw-jitter 90 --light-jitter 0.3 --plugin-path '" GRASPFLOW_PLUGIN_DIR "'" +
                          " --out '" + out.string() + "' > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

std::string bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(SimDataset, LabelsAgreeWithGroundTruthAndTheSeedReproducesTheSet) {
  const fs::path a = write_set("a", 5), b = write_set("b", 5), c = write_set("c", 6);
  for (const char* stem : {"000000", "000001"}) {
    const cv::Mat image = cv::imread((a / (std::string(stem) + ".png")).string());
    ASSERT_EQ(image.size(), cv::Size(160, 120));
    const cv::Mat depth = cv::imread((a / (std::string(stem) + "_depth.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16U);
    const auto gt = nlohmann::json::parse(bytes(a / (std::string(stem) + ".json")));
    ASSERT_EQ(gt["objects"].size(), 3u);
    std::ifstream labels(a / (std::string(stem) + ".txt"));
    int cls, lines = 0;
    double cx, cy, w, h;
    while (labels >> cls >> cx >> cy >> w >> h) {
      ++lines;
      const auto& o = gt["objects"][std::size_t(cls)];
      const auto& box = o["box"];
      EXPECT_NEAR(cx * 160, box[0].get<double>() + box[2].get<double>() / 2, 1e-3);
      EXPECT_NEAR(cy * 120, box[1].get<double>() + box[3].get<double>() / 2, 1e-3);
      EXPECT_NEAR(w * 160, box[2].get<double>(), 1e-3);
      // Depth at the box centre is the object's (about 0.78 m away), in millimetres.
      const int u = int(cx * 160), v = int(cy * 120);
      EXPECT_NEAR(depth.at<std::uint16_t>(v, u), 760, 40);
    }
    EXPECT_EQ(lines, 3);
    // The oriented boxes: one per YOLO line, the first side along the object's image angle, the
    // centre inside the object's axis-aligned box.
    std::ifstream obb(a / (std::string(stem) + ".obb.txt"));
    std::string header;
    std::getline(obb, header);
    EXPECT_EQ(header.rfind("# graspflow oriented boxes v1", 0), 0u) << header;
    double angle;
    int oriented = 0;
    while (obb >> cls >> cx >> cy >> w >> h >> angle) {
      const auto& o = gt["objects"][std::size_t(oriented++)];
      EXPECT_EQ(cls, o["class"].get<int>());
      const double truth = o["angle_deg"].get<double>();
      EXPECT_NEAR(std::remainder(angle - truth, 360.0), 0, 1e-2);
      const auto& box = o["box"];
      EXPECT_GE(cx, box[0].get<double>());
      EXPECT_LE(cx, box[0].get<double>() + box[2].get<double>());
      EXPECT_GT(w, 0);
      EXPECT_GT(h, 0);
    }
    EXPECT_EQ(oriented, 3);
    EXPECT_EQ(bytes(a / (std::string(stem) + ".png")), bytes(b / (std::string(stem) + ".png")));
    EXPECT_NE(bytes(a / (std::string(stem) + ".png")), bytes(c / (std::string(stem) + ".png")));
  }
  EXPECT_NE(bytes(a / "000000.png"), bytes(a / "000001.png"));  // frame i uses seed + i
  EXPECT_EQ(bytes(a / "classes.txt"), "wood_cube\nblue_cube\npink_cube\n");
  for (const auto& p : {a, b, c}) fs::remove_all(p);
}

TEST(SimDataset, ObjectInstancesShareTheirClassUnlessAskedOtherwise) {
  const fs::path out = fs::temp_directory_path() / "graspflow_sim_dataset_test_classes";
  for (const std::string kind : {"class", "instance"}) {
    fs::remove_all(out);
    const std::string cmd = std::string(SIM_DATASET_TOOL) + " --scene '" + sim_test::scene("binpick_ur10e.xml") +
                            "' --node sim_mono_camera --camera overview --count 1 --width 160 --height 120 --labels " + kind +
                            " --plugin-path '" GRASPFLOW_PLUGIN_DIR "' --out '" + out.string() + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    if (kind == "class") EXPECT_EQ(bytes(out / "classes.txt"), "screw\nlighter\nmarker\n");
    else EXPECT_EQ(bytes(out / "classes.txt"), "screw_0\nscrew_1\nscrew_2\nscrew_3\nscrew_4\nscrew_5\nlighter\nmarker\n");
  }
  fs::remove_all(out);
}

namespace {

// The camera's position in the world from a frame's JSON: pose_world * pose_sensor^-1 of an object.
Eigen::Vector3d camera_position(const nlohmann::json& gt) {
  const auto pose = [](const nlohmann::json& p) {
    const auto& q = p["quaternion_wxyz"];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(p["position"][0].get<double>(), p["position"][1].get<double>(), p["position"][2].get<double>());
    return t;
  };
  const auto& o = gt["objects"][0];
  return (pose(o["pose_world"]) * pose(o["pose_sensor"]).inverse()).translation();
}

// The binpick wrist camera, 160 x 120; `extra` the options under test. The exit status.
int binpick_set(const fs::path& out, const std::string& extra) {
  fs::remove_all(out);
  const std::string cmd = std::string(SIM_DATASET_TOOL) + " --scene '" + sim_test::scene("binpick_ur10e.xml") +
                          "' --node sim_mono_camera --camera eye_in_hand --width 160 --height 120 --plugin-path '" GRASPFLOW_PLUGIN_DIR
                          "' --out '" + out.string() + "' " + extra + " > '" + out.string() + ".log' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// --shot-tcp puts the arm where station_pick's bin_shot_tcp does: the camera (75 mm along the
// flange's x) over the bin's centre (0.6, -0.25), not beside it as at the scene's initial joints.
TEST(SimDataset, ShotTcpMovesTheWristCameraToTheGraphsShotPose) {
  const fs::path out = fs::temp_directory_path() / "graspflow_sim_dataset_test_shot";
  ASSERT_EQ(binpick_set(out, "--count 1"), 0);
  const Eigen::Vector3d initial = camera_position(nlohmann::json::parse(bytes(out / "000000.json")));
  ASSERT_EQ(binpick_set(out, "--count 1 --arm ur10e --tcp-offset 0.225 --shot-tcp 0.525 -0.25 0.635 0"), 0);
  const Eigen::Vector3d shot = camera_position(nlohmann::json::parse(bytes(out / "000000.json")));
  EXPECT_GT((initial.head<2>() - Eigen::Vector2d(0.6, -0.25)).norm(), 0.05) << initial.transpose();
  EXPECT_LT((shot.head<2>() - Eigen::Vector2d(0.6, -0.25)).norm(), 0.005) << shot.transpose();
  // Unreachable, or without the arm: a usage error that names the option.
  EXPECT_EQ(binpick_set(out, "--count 1 --arm ur10e --tcp-offset 0.225 --shot-tcp 2.5 0 0.6 0"), 2);
  EXPECT_NE(bytes(out.string() + ".log").find("--shot-tcp"), std::string::npos) << bytes(out.string() + ".log");
  EXPECT_NE(binpick_set(out, "--count 1 --shot-tcp 0.525 -0.25 0.635 0"), 0);
  // A joint the scene lacks: the world's error names the parameter.
  EXPECT_NE(binpick_set(out, "--count 1 --set \"world.joints=['no_such_joint 0.1']\""), 0);
  EXPECT_NE(bytes(out.string() + ".log").find("no_such_joint"), std::string::npos) << bytes(out.string() + ".log");
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

// Six parts dropped onto one spot: the contacts blow the physics up in most draws and MuJoCo
// resets the model (the arm goes back to its zero joints). Such a draw is drawn again with another
// world seed, so every frame written is taken from the shot pose; without any randomisation every
// draw is the same, and the tool gives up with an error rather than write a wrong frame.
TEST(SimDataset, AFrameWhosePhysicsWasResetIsDrawnAgain) {
  const fs::path out = fs::temp_directory_path() / "graspflow_sim_dataset_test_reset";
  const std::string pile = " --settle 0.5 --arm ur10e --tcp-offset 0.225 --shot-tcp 0.525 -0.25 0.635 0 --set \"world.place=["
                           "'screw_0 0.6 -0.25 0', 'screw_1 0.6 -0.25 90', 'screw_2 0.6 -0.25 45', 'lighter 0.6 -0.25 0', "
                           "'marker 0.6 -0.25 30', 'screw_3 0.6 -0.25 10']\"";
  const int status = binpick_set(out, "--count 3 --seed 1 --pose-jitter 0.02 --yaw-jitter 180" + pile);
  ASSERT_EQ(status, 0) << bytes(out.string() + ".log");
  int redrawn = 0;
  for (int i = 0; i < 3; ++i) {
    const auto gt = nlohmann::json::parse(bytes(out / ("00000" + std::to_string(i) + ".json")));
    EXPECT_EQ(gt["seed"].get<std::int64_t>(), 1 + i);
    if (gt["world_seed"].get<std::int64_t>() != 1 + i) {
      ++redrawn;
      EXPECT_EQ((gt["world_seed"].get<std::int64_t>() - 1 - i) % 1000000000, 0);
    }
    EXPECT_LT((camera_position(gt).head<2>() - Eigen::Vector2d(0.6, -0.25)).norm(), 0.005) << "frame " << i;
  }
  EXPECT_GE(redrawn, 1) << "the premise: some draws of the pile blow up";
  EXPECT_NE(bytes(out.string() + ".log").find(std::to_string(redrawn) + " drawn again"), std::string::npos);
  EXPECT_EQ(binpick_set(out, "--count 1" + pile), 1);
  EXPECT_NE(bytes(out.string() + ".log").find("the physics was reset in 4 draws"), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

// --undistort: the realistic camera's frames through a strong lens (k1 -0.28, OpenCV's sample
// camera) come back close to the pinhole render the labels describe, with the calibrated K on them;
// without it they stay bent. The ur5 cell's overview camera at 160 x 120, each set one frame of
// the same world; the images compared after a blur (the realistic noise differs from the ideal).
TEST(SimDataset, UndistortBringsARealisticLensBackToTheLabelsPinhole) {
  const fs::path base = fs::temp_directory_path() / "graspflow_sim_dataset_test_undistort";
  fs::remove_all(base);
  fs::create_directories(base);
  const auto set = [&](const std::string& name, const std::string& extra, const std::string& node = "sim_mono_camera") {
    const fs::path out = base / name;
    const std::string cmd = std::string(SIM_DATASET_TOOL) + " --scene '" + sim_test::scene("binpick_ur10e.xml") +
                            "' --node " + node + " --camera overview --encoding bgr8 --count 1 --width 160 --height 120"
                            " --plugin-path '" GRASPFLOW_PLUGIN_DIR "' --out '" + out.string() + "' " + extra + " > '" +
                            out.string() + ".log' 2>&1";
    const int status = std::system(cmd.c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, out);
  };
  const auto [ideal_status, ideal] = set("ideal", "");
  ASSERT_EQ(ideal_status, 0);
  const auto cam = nlohmann::json::parse(bytes(ideal / "000000.json"))["camera"];
  const std::string lens = "-0.28088, 0.02518, 0.00122, -0.00014, 0.16344";
  const fs::path calibration = base / "lens.yaml";
  {
    std::ofstream f(calibration);
    f << std::setprecision(17) << "%YAML:1.0\n---\nimage_width: 160\nimage_height: 120\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
         "   dt: d\n   data: [ "
      << cam["fx"].get<double>() << ", 0., " << cam["cx"].get<double>() << ", 0., " << cam["fy"].get<double>() << ", "
      << cam["cy"].get<double>() << ", 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n"
         "   dt: d\n   data: [ " << lens << " ]\n";
  }
  const std::string realistic = "--set camera.realism=realistic --set 'camera.distortion=[" + lens + "]'";
  const auto [bent_status, bent] = set("bent", realistic);
  const auto [straight_status, straight] = set("straight", realistic + " --undistort '" + calibration.string() + "'");
  ASSERT_EQ(bent_status, 0) << bytes(bent.string() + ".log");
  ASSERT_EQ(straight_status, 0) << bytes(straight.string() + ".log");
  const auto grey = [](const fs::path& png) {
    cv::Mat g = cv::imread(png.string(), cv::IMREAD_GRAYSCALE), f;
    g.convertTo(f, CV_32F);
    cv::GaussianBlur(f, f, cv::Size(5, 5), 1.5);
    return f(cv::Rect(8, 8, 144, 104)).clone();  // clear of the undistorted image's black rim
  };
  const cv::Mat reference = grey(ideal / "000000.png");
  const double before = cv::norm(grey(bent / "000000.png"), reference, cv::NORM_L1) / reference.total();
  const double after = cv::norm(grey(straight / "000000.png"), reference, cv::NORM_L1) / reference.total();
  std::printf("mean |realistic - ideal| after a blur: %.2f grey levels through the lens, %.2f undistorted\n", before, after);
  EXPECT_LT(after, 0.7 * before);
  const auto straight_cam = nlohmann::json::parse(bytes(straight / "000000.json"))["camera"];
  EXPECT_NEAR(straight_cam["fx"].get<double>(), cam["fx"].get<double>(), 1e-9) << "the calibrated K is kept";
  EXPECT_EQ(bytes(straight / "000000.txt"), bytes(ideal / "000000.txt")) << "the labels are the pinhole's";
  // A depth camera's depth would keep its distortion: refused.
  EXPECT_EQ(set("rgbd", "--undistort '" + calibration.string() + "'", "sim_rgbd_camera").first, 2);
  fs::remove_all(base);
}
