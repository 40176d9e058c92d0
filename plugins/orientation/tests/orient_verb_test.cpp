// graspflow orient: drawn screws in a folder with their boxes as YOLO labels go in, oriented label
// files with the angle from tail to head and the picking point come out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "labels.hpp"
#include "synthetic_screw.hpp"

namespace fs = std::filesystem;
namespace gt = graspflow::test;
namespace gl = graspflow::labels;

TEST(OrientVerb, WritesEachBoxsAngleHeadAndPickingPoint) {
  const fs::path d = fs::temp_directory_path() / ("graspflow_orient_verb_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "images");
  const std::vector<gt::Screw> screws{{{110, 100}, 30}, {{220, 230}, -120}};
  cv::Mat img = gt::bin_image({320, 320});
  std::vector<gl::Box> boxes;
  for (const auto& s : screws) {
    const cv::Rect2d r = gt::draw_screw(img, s);
    boxes.push_back({0, r.x + r.width / 2, r.y + r.height / 2, r.width, r.height, 0});
  }
  gt::add_noise(img, 4, 1);
  cv::imwrite((d / "images" / "a.png").string(), img);
  gl::write_labels((d / "images" / "a.png").string(), img.size(), boxes);
  fs::remove(gl::obb_path((d / "images" / "a.png").string()));  // only YOLO boxes, as a detector gives
  std::ofstream(d / "images" / "classes.txt") << "screw\n";
  // A 120 px screw: f * L / Z = 120 with f 1200, L 0.05, Z 0.5.
  const std::string cmd = std::string(ORIENT_TOOL) + " --images '" + (d / "images").string() + "' --out '" + (d / "out").string() +
                          "' --focal-px 1200 --distance-m 0.5 --length screw=0.05 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto got = gl::read_obb((d / "out" / "a.obb.txt").string());
  ASSERT_EQ(got.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT(std::fabs(std::remainder(got[i].angle_deg - screws[i].head_deg, 360.0)), 2.0) << i << ": " << got[i].angle_deg;
    EXPECT_LT(std::hypot(got[i].cx - screws[i].centre.x, got[i].cy - screws[i].centre.y), 25.0) << i;  // on the shank
  }
  // The node's settings: with --head-busier (and colour edges, a margin) the head flips; a length
  // factor outside (0.05, 1] is refused.
  const std::string base = std::string(ORIENT_TOOL) + " --images '" + (d / "images").string() + "' --out '" +
                           (d / "out").string() + "' --focal-px 1200 --distance-m 0.5 --length screw=0.05 ";
  ASSERT_EQ(std::system((base + "--head-busier screw --colour-edges --box-margin-px 4 > /dev/null").c_str()), 0);
  const auto flipped = gl::read_obb((d / "out" / "a.obb.txt").string());
  ASSERT_EQ(flipped.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_LT(std::fabs(std::remainder(flipped[i].angle_deg - screws[i].head_deg - 180, 360.0)), 2.0) << i;
  EXPECT_NE(std::system((base + "--length-factor 2 > /dev/null 2>&1").c_str()), 0);  // outside (0.05, 1]
  // A class without --length is an error naming it.
  const std::string bad = std::string(ORIENT_TOOL) + " --images '" + (d / "images").string() + "' --out '" + (d / "out").string() +
                          "' --focal-px 1200 --length lighter=0.08 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  fs::remove_all(d);
}
