// `graspflow-calibrate intrinsics` and `stereo` on rendered board images: the files they write,
// ChArUco boards, and bad input (a picture without the board, a wrong board size, images of
// different sizes; for stereo image counts that differ, no pair with the board, an unreadable
// image) with its message, exit status 1 and no calibration file written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "calibration_file.hpp"
#include "shell_run.hpp"
#include "synthetic_board.hpp"

namespace graspflow::calibration {
namespace {

namespace fs = std::filesystem;

using ToolRun = test_support::ShellRun;

ToolRun run(const std::string& args) { return test_support::shell(std::string(GRASPFLOW_CALIBRATE) + " " + args); }

std::string quoted(const std::vector<std::string>& paths) {
  std::string s;
  for (const std::string& p : paths) s += " '" + p + "'";
  return s;
}

// The images are rendered once per process (ctest runs each test in its own); each test writes
// only into its own files.
class CalibrateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: two runs of the tests at once (ctest -j, a second checkout) must not
    // delete each other's images.
    dir = fs::temp_directory_path() / ("graspflow_calibrate_cli_test_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    Board b;
    b.grid = {8, 5};
    b.square = 0.02;
    const cv::Matx33d K(410.0, 0, 163.4, 0, 412.5, 117.2, 0, 0, 1);
    const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.22, 0.09, 0.0012, -0.0008, 0.0);
    for (int i = 0; i < 8; ++i) {
      const double a = i * 0.8;
      const cv::Mat img = testing::render_board(b, K, dist, {320, 240}, {0.4 * std::sin(a), 0.45 * std::cos(a), 0.1},
                                                {-0.08 + 0.05 * std::cos(a), -0.05 + 0.04 * std::sin(a), 0.38 + 0.01 * i});
      const std::string name = (dir / ("board" + std::to_string(i) + ".png")).string();
      cv::imwrite(name, img);
      images += " '" + name + "'";
    }
    blank = (dir / "blank.png").string();
    cv::imwrite(blank, cv::Mat(240, 320, CV_8U, cv::Scalar(128)));

    // A stereo rig: the right camera 0.06 m to the right, turned by ~1.5 degrees.
    const testing::RenderCamera left(K, dist, {320, 240});
    const testing::RenderCamera right({402.0, 0, 158.2, 0, 403.1, 121.5, 0, 0, 1},
                                      (cv::Mat_<double>(1, 5) << -0.18, 0.05, -0.0006, 0.0011, 0.0), {320, 240});
    cv::Matx33d R;
    cv::Rodrigues(cv::Vec3d(0.01, -0.025, 0.005), R);
    const cv::Vec3d T = -(R * cv::Vec3d(0.06, 0, 0));
    const auto poses = testing::board_poses(b, {0.03, 0.0, 0.42}, {0.04, 0.04}, 0.4);
    for (std::size_t i = 0; i < poses.size(); i += 3) {
      const auto [rr, tr] = testing::pose_in(R, T, poses[i].first, poses[i].second);
      lefts.push_back((dir / ("left" + std::to_string(i) + ".png")).string());
      rights.push_back((dir / ("right" + std::to_string(i) + ".png")).string());
      cv::imwrite(lefts.back(), left.render(b, poses[i].first, poses[i].second));
      cv::imwrite(rights.back(), right.render(b, rr, tr));
    }
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  static inline fs::path dir;
  static inline std::string images, blank;
  static inline std::vector<std::string> lefts, rights;
};

TEST_F(CalibrateCli, WritesBothFilesAndThePictures) {
  const std::string out = (dir / "camera.yaml").string(), ros = (dir / "camera_info.yaml").string();
  const ToolRun r = run("intrinsics" + images + " '" + blank + "' --board 8x5 --square 0.02 --out '" + out + "' --ros '" + ros +
                    "' --pictures '" + (dir / "pictures").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("skipped " + blank + ": no chessboard 8x5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("8 of 9 images used, RMS"), std::string::npos) << r.output;
  const CameraCalibration c = read_calibration(out);
  EXPECT_NEAR(c.K.at<double>(0, 0), 410.0, 0.01 * 410.0);
  EXPECT_EQ(c.views, 8);
  EXPECT_EQ(c.board, "chessboard 8x5, 0.02 m");
  EXPECT_LT(cv::norm(read_calibration(ros).K, c.K), 1e-6);
  EXPECT_TRUE(fs::exists(dir / "pictures" / "board0_corners.png"));
  EXPECT_TRUE(fs::exists(dir / "pictures" / "coverage.png"));
}

TEST_F(CalibrateCli, BadInputIsAClearErrorAndWritesNothing) {
  const std::string out = (dir / "never.yaml").string();
  ToolRun r = run("intrinsics" + images + " --board 10x7 --square 0.02 --out '" + out + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("0 views with the board found; at least 5 are needed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no calibration file written"), std::string::npos) << r.output;
  const std::string big = (dir / "big.png").string();
  cv::imwrite(big, cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  r = run("intrinsics" + images + " '" + big + "' --out '" + out + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("big.png is 640x480"), std::string::npos) << r.output;
  r = run("intrinsics" + images + " --board 8by5 --out '" + out + "'");
  EXPECT_NE(r.output.find("expected COLSxROWS"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CalibrateCli, ChArUcoIntrinsicsSkipAnImageWithoutTheBoard) {
  Board b;
  b.pattern = Board::Pattern::Charuco;
  b.grid = {5, 4};
  b.square = 0.04;
  b.marker = 0.03;
  const cv::Matx33d K(410.0, 0, 163.4, 0, 412.5, 117.2, 0, 0, 1);
  const testing::RenderCamera camera(K, (cv::Mat_<double>(1, 5) << -0.22, 0.09, 0.0012, -0.0008, 0.0), {320, 240});
  std::vector<std::string> paths;
  const auto poses = testing::board_poses(b, {0.0, 0.0, 0.45}, {0.06, 0.05}, 0.4);
  for (std::size_t i = 0; i < poses.size(); i += 2) {
    paths.push_back((dir / ("charuco" + std::to_string(i) + ".png")).string());
    cv::imwrite(paths.back(), camera.render(b, poses[i].first, poses[i].second));
  }
  const std::string out = (dir / "charuco.yaml").string();
  const ToolRun r = run("intrinsics" + quoted(paths) + " '" + blank +
                        "' --pattern charuco --board 5x4 --square 0.04 --marker 0.03 --out '" + out + "' --pictures '" +
                        (dir / "charuco_pictures").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("skipped " + blank +
                          ": no charuco 5x4, 0.04 m, marker 0.03 m, DICT_4X4_50 found (at least 6 corners)"),
            std::string::npos)
      << r.output;
  const CameraCalibration c = read_calibration(out);
  EXPECT_NEAR(c.K.at<double>(0, 0), 410.0, 0.01 * 410.0);
  EXPECT_EQ(c.views, static_cast<int>(paths.size()));
  EXPECT_TRUE(fs::exists(dir / "charuco_pictures" / "charuco0_corners.png"));
}

TEST_F(CalibrateCli, StereoWritesEveryKeyAndSkipsAPairWithoutTheBoard) {
  const std::string out = (dir / "stereo.yaml").string();
  const ToolRun r =
      run("stereo --left" + quoted(lefts) + " '" + blank + "' --right" + quoted(rights) + " '" + rights.front() +
          "' --board 8x5 --square 0.02 --out '" + out + "' --pictures '" + (dir / "stereo_pictures").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(
      r.output.find("skipped " + blank + " + " + rights.front() + ": no chessboard 8x5, 0.02 m found in " + blank),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(std::to_string(lefts.size()) + " of " + std::to_string(lefts.size() + 1) + " pairs used"),
            std::string::npos)
      << r.output;
  cv::FileStorage f(out, cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  // The keys the issue lists, exactly as the rectify node reads them.
  const char* const keys[] = {"image_width_left",   "image_height_left",   "image_width_right", "image_height_right",
                              "camera_matrix_left", "distortion_left",     "camera_matrix_right", "distortion_right",
                              "R",                  "T",                   "E",                 "F",
                              "rms",                "epipolar_error_mean", "epipolar_error_max", "baseline",
                              "board",              "views",               "calibration_time",  "left_T_right",
                              "R1",                 "R2",                  "P1",                "P2",
                              "Q"};
  for (const char* key : keys)
    EXPECT_FALSE(f[key].empty()) << key;
  cv::Mat T, left_T_right;
  f["T"] >> T;
  f["left_T_right"] >> left_T_right;
  EXPECT_NEAR(f["baseline"].real(), 0.06, 0.002);
  EXPECT_NEAR(cv::norm(T), f["baseline"].real(), 1e-9);
  EXPECT_EQ(left_T_right.size(), cv::Size(4, 4));
  EXPECT_EQ(left_T_right.type(), CV_64F);
  EXPECT_EQ(static_cast<int>(f["views"].real()), static_cast<int>(lefts.size()));
  EXPECT_TRUE(fs::exists(dir / "stereo_pictures" / "left0_right0_rectified.png"));
}

TEST_F(CalibrateCli, StereoBadInputExitsOneAndWritesNothing) {
  const std::string out = (dir / "never_stereo.yaml").string();
  const std::string board = " --board 8x5 --square 0.02 --out '" + out + "'";
  auto expect_error = [&](const std::string& args, const std::string& message) {
    const ToolRun r = run("stereo " + args + board);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no calibration file written"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
    return r.output;
  };
  const std::vector<std::string> blanks(lefts.size(), blank);
  expect_error("--left" + quoted(lefts) + " --right" + quoted({rights.begin(), rights.end() - 1}),
               std::to_string(lefts.size()) + " left images and " + std::to_string(rights.size() - 1) +
                   " right images: the pairs are taken by position");
  // No board in any right image: the right camera cannot be calibrated.
  expect_error("--left" + quoted(lefts) + " --right" + quoted(blanks),
               "right camera: 0 views with the board found; at least 5");
  // With both cameras' intrinsics given, the pairs themselves: none has the board in both images.
  CameraCalibration c;
  c.image_size = {320, 240};
  c.K = (cv::Mat_<double>(3, 3) << 410.0, 0, 163.4, 0, 412.5, 117.2, 0, 0, 1);
  c.dist = cv::Mat::zeros(1, 5, CV_64F);
  const std::string given = (dir / "given.yaml").string();
  write_opencv_yaml(c, given);
  const std::string both_given = " --left-intrinsics '" + given + "' --right-intrinsics '" + given + "'";
  const std::string none = expect_error("--left" + quoted(blanks) + " --right" + quoted(rights) + both_given,
                                        "0 image pairs with the board in both images; at least 5 are needed");
  EXPECT_NE(none.find("skipped " + blank + " + " + rights.back() + ": no chessboard 8x5, 0.02 m found in " + blank),
            std::string::npos)
      << none;
  // Intrinsics for another resolution name their file.
  c.image_size = {640, 480};
  const std::string wrong = (dir / "wrong_size.yaml").string();
  write_opencv_yaml(c, wrong);
  expect_error("--left" + quoted(lefts) + " --right" + quoted(rights) + " --left-intrinsics '" + wrong + "'",
               wrong + " is for 640x480 images, the left images are 320x240");
  // An image that cannot be read, and one that is not there.
  const std::string text = (dir / "not_an_image.png").string();
  std::ofstream(text) << "not a PNG\n";
  std::vector<std::string> bad(rights);
  bad[1] = text;
  expect_error("--left" + quoted(lefts) + " --right" + quoted(bad),
               "right image " + text + ": not an image that can be read");
  bad[1] = (dir / "missing.png").string();
  expect_error("--left" + quoted(lefts) + " --right" + quoted(bad), "right image " + bad[1] + ": no such file");
}

// hand-eye: the counts of pictures and poses differ, a pose that is not rigid (FILE:LINE), a board
// whose pose is ambiguous, intrinsics for another image size — each exits 1, no file written.
TEST_F(CalibrateCli, HandEyeBadInputIsAClearErrorAndWritesNothing) {
  const std::string out = (dir / "hand_eye_never.yaml").string(), cam = (dir / "he_camera.yaml").string();
  ASSERT_EQ(run("intrinsics" + images + " --board 8x5 --square 0.02 --out '" + cam + "'").status, 0);
  auto poses_file = [&](const std::string& name, int count, const std::string& quaternion) {
    const std::string path = (dir / name).string();
    std::ofstream f(path);
    f << "poses:\n";
    for (int i = 0; i < count; ++i) f << "  - {translation: [0.1, 0.2, " << 0.3 + 0.01 * i << "], quaternion: " << quaternion << "}\n";
    return path;
  };
  ToolRun r = run("hand-eye" + images + " --poses '" + poses_file("seven.yaml", 7, "[0, 0, 0, 1]") + "' --intrinsics '" + cam +
                  "' --square 0.02 --min-views 3 --out '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("8 images but 7 robot poses"), std::string::npos) << r.output;
  r = run("hand-eye" + images + " --poses '" + poses_file("scaled.yaml", 8, "[0, 0, 0, 2]") + "' --intrinsics '" + cam +
          "' --square 0.02 --out '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("scaled.yaml:2: 'quaternion' (x y z w) has norm 2"), std::string::npos) << r.output;
  const std::string good = poses_file("eight.yaml", 8, "[0, 0, 0, 1]");
  r = run("hand-eye" + images + " --poses '" + good + "' --intrinsics '" + cam + "' --board 9x7 --square 0.02 --out '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("hand-eye calibration needs one count even and one odd"), std::string::npos) << r.output;
  const std::string big = (dir / "he_big.png").string();
  cv::imwrite(big, cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  r = run("hand-eye '" + big + "' --poses '" + poses_file("one.yaml", 1, "[0, 0, 0, 1]") + "' --intrinsics '" + cam +
          "' --square 0.02 --out '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("he_big.png is 640x480, " + cam + " is for 320x240"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace graspflow::calibration
