// Shared by the io tests: a fresh temporary folder per test, small file writers, the plugin's
// nodes through NodeRunner, and a shell runner for the CLI test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"

namespace graspflow::io::test {

namespace fs = std::filesystem;
using graspflow::testing::NodeRunner;

// A folder under the system temp dir named after the running test, emptied first.
inline fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / "graspflow_io_test" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A w x h bgr8 image whose every pixel is (v, 255 - v, v / 2): frames told apart by their value.
inline cv::Mat tagged_image(int v, int w = 32, int h = 24) {
  return cv::Mat(h, w, CV_8UC3, cv::Scalar(v, 255 - v, v / 2));
}

// A ROS camera_info file for a w x h camera.
inline std::string camera_info(const fs::path& p, int w, int h, double f, double cx, double cy) {
  char b[1024];
  std::snprintf(b, sizeof b,
                "image_width: %d\nimage_height: %d\ncamera_name: test_camera\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
                "  data: [%g, 0, %g, 0, %g, %g, 0, 0, 1]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n"
                "  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\nrectification_matrix:\n  rows: 3\n  cols: 3\n"
                "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\nprojection_matrix:\n  rows: 3\n  cols: 4\n"
                "  data: [%g, 0, %g, 0, 0, %g, %g, 0, 0, 0, 1, 0]\n",
                w, h, f, cx, f, cy, f, cx, f, cy);
  write_text(p, b);
  return p.string();
}

inline NodeRunner io_node(const std::string& type) { return NodeRunner(type, {GRASPFLOW_PLUGIN_DIR}); }

// Quotes a path for a YAML flow map.
inline std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

struct Shell {
  int status = -1;
  std::string output;  // stdout and stderr
};
inline Shell run_shell(const std::string& command) {
  Shell s;
  if (FILE* p = popen((command + " 2>&1").c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) s.output.append(buf, n);
    const int st = pclose(p);
    s.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  return s;
}

// The error of a run that must fail: the loader's diagnostics (thrown) or the run's error.
inline std::string failure_of(NodeRunner& r) {
  try {
    const auto res = r.run();
    return res.ok ? std::string() : res.error;
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace graspflow::io::test
