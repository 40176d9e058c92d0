// hsv_segmentation on a real photograph (Debian's opencv-doc samples, GRASPFLOW_OPENCV_SAMPLES):
// smarties.png through tests/graphs/hsv_in_photo.yaml (image_files -> hsv_segmentation, every
// blob -> json_writer) with one HSV range per colour; the blobs' moment centroids against the
// disc centres labelled by hand in tests/data/smarties_labels.yaml.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "shell_run.hpp"

namespace fs = std::filesystem;
using graspflow::test_support::shell;

namespace {

const fs::path kSamples = GRASPFLOW_OPENCV_SAMPLES;
const fs::path kHere = fs::path(GRASPFLOW_SOURCE_DIR) / "plugins/color/tests";

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string list(const std::vector<int>& v) {
  return "[" + std::to_string(v.at(0)) + ", " + std::to_string(v.at(1)) + ", " + std::to_string(v.at(2)) + "]";
}

TEST(ColorPhotos, SmartiesCentroidsMatchTheHandLabels) {
  if (!fs::exists(kSamples / "smarties.png")) GTEST_SKIP() << "no " << kSamples << " (Debian package opencv-doc)";
  cv::FileStorage labels((kHere / "data/smarties_labels.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(labels.isOpened());
  const fs::path out = fs::temp_directory_path() / ("gf_color_photos_" + std::to_string(::getpid()) + ".jsonl");
  std::printf("\nsmarties.png: hsv_segmentation centroids against hand-labelled disc centres\n"
              "| colour | labelled | found | error px |\n|---|---|---|---|\n");
  int checked = 0;
  for (const auto& colour : labels["colours"]) {
    const std::string name = colour["name"];
    std::vector<int> lower, upper;
    colour["lower"] >> lower;
    colour["upper"] >> upper;
    const auto run = shell(std::string(GRASPFLOW_CLI) + " run " + q(kHere / "graphs/hsv_in_photo.yaml") + " -q --set image=" +
                           q(kSamples / "smarties.png") + " --set 'hsv.lower=" + list(lower) + "' --set 'hsv.upper=" +
                           list(upper) + "' --set out=" + q(out));
    ASSERT_EQ(run.status, 0) << run.output;
    std::ifstream in(out);
    std::string line;
    ASSERT_TRUE(std::getline(in, line)) << run.output;
    std::vector<cv::Point2d> blobs;
    const auto j = nlohmann::json::parse(line);
    if (j.contains("objects"))
      for (const auto& o : j["objects"]["objects"]) blobs.emplace_back(o["pixel"][0], o["pixel"][1]);
    fs::remove(out);
    // One blob per smartie of that colour: no other colour passes the range, no smartie splits.
    EXPECT_EQ(int(blobs.size()), int(colour["count"])) << name;
    for (const auto& c : colour["centres"]) {
      const cv::Point2d label{double(c[0]), double(c[1])};
      double best = std::numeric_limits<double>::infinity();
      cv::Point2d found;
      for (const auto& b : blobs)
        if (cv::norm(b - label) < best) best = cv::norm(b - label), found = b;
      std::printf("| %s | (%.1f, %.1f) | (%.1f, %.1f) | %.2f |\n", name.c_str(), label.x, label.y, found.x, found.y, best);
      // The labels are good to about half a pixel; the range drops the discs' 1-2 px soft rim,
      // unevenly where the light differs around it: under a pixel more.
      EXPECT_LT(best, 2.0) << name << " at (" << label.x << ", " << label.y << ")";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
