#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "graspflow/testing.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/features.hpp"
#include "graspflow/types/image.hpp"
#include "sift.hpp"
#include "textures.hpp"

namespace graspflow::test {
namespace {

using features::RoiTracker;

Image textured(int w, int h, std::uint64_t seed) {
  Image img;
  img.mat = testdata::procedural_texture(w, h, seed);
  img.frame_id = "cam";
  return img;
}

Detections one_box(cv::Rect2d box) {
  Detections d;
  Detection det;
  det.box = box;
  d.items.push_back(det);
  return d;
}

TEST(ToGrey, RejectsEmptyUnknownAndMismatchedEncodings) {
  EXPECT_THROW(features::to_grey(cv::Mat(), "bgr8", "input 'image'"), std::invalid_argument);
  const cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar::all(9));
  try {
    features::to_grey(bgr, "yuv422", "input 'image'");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("input 'image': encoding 'yuv422' is not supported"), std::string::npos);
  }
  EXPECT_THROW(features::to_grey(bgr, "mono8", "input 'image'"), std::invalid_argument);
  EXPECT_EQ(features::to_grey(bgr, "bgr8", "x").type(), CV_8UC1);
  const cv::Mat m16(4, 4, CV_16UC1, cv::Scalar(256 * 7));
  EXPECT_EQ(features::to_grey(m16, "mono16", "x").at<uchar>(0, 0), 7);
}

TEST(RoiTracker, LastBoxPlusBorderThenFullFrameWhenLost) {
  RoiTracker t(50, 0);
  const cv::Size size(640, 480);
  EXPECT_TRUE(t.next(std::nullopt, size).empty()) << "first frame: whole image";
  const cv::Rect r = t.next(std::vector<cv::Rect2d>{{100.5, 200, 80, 60}}, size);
  EXPECT_EQ(r, cv::Rect(50, 150, 181, 160));  // floor(100.5)-50 .. ceil(180.5)+50
  EXPECT_EQ(t.next(std::vector<cv::Rect2d>{{600, 450, 30, 20}}, size), cv::Rect(550, 400, 90, 80)) << "clipped";
  EXPECT_TRUE(t.next(std::vector<cv::Rect2d>{}, size).empty()) << "lost: whole image";
  EXPECT_TRUE(t.next(std::vector<cv::Rect2d>{{-500, -500, 10, 10}}, size).empty()) << "box outside the image";
  EXPECT_EQ(t.next(std::vector<cv::Rect2d>{{10, 10, 5, 5}, {300, 300, 5, 5}}, size), cv::Rect(0, 0, 355, 355))
      << "several boxes: their union";
}

TEST(RoiTracker, GrowsStepByStepWhenConfigured) {
  RoiTracker t(10, 100);
  const cv::Size size(640, 480);
  const cv::Rect r0 = t.next(std::vector<cv::Rect2d>{{300, 200, 20, 20}}, size);
  EXPECT_EQ(r0, cv::Rect(290, 190, 40, 40));
  const cv::Rect r1 = t.next(std::vector<cv::Rect2d>{}, size);
  EXPECT_EQ(r1, cv::Rect(190, 90, 240, 240));
  int steps = 1;
  cv::Rect r = r1;
  while (!r.empty() && steps < 20) {
    const cv::Rect n = t.next(std::vector<cv::Rect2d>{}, size);
    if (!n.empty()) {
      EXPECT_TRUE((n & r) == r) << "each step contains the last";
    }
    r = n;
    ++steps;
  }
  EXPECT_TRUE(r.empty()) << "reaches the full frame";
  EXPECT_LE(steps, 5);
}

// Keypoints found in a ROI are the full-frame keypoints of that area, in full-image coordinates.
TEST(SiftExtractor, RoiKeypointsAreInFullImageCoordinates) {
  const Image img = textured(400, 300, 3);
  const cv::Mat grey = features::to_grey(img.mat, img.encoding, "image");
  features::SiftExtractor sift;
  const Features full = sift.detect(grey);
  const cv::Rect roi(120, 80, 200, 150);
  const Features part = sift.detect(grey, roi);
  EXPECT_TRUE(full.roi.empty());
  EXPECT_EQ(part.roi, roi);
  EXPECT_EQ(part.image_size, grey.size());
  ASSERT_GT(part.keypoints.size(), 20u);
  EXPECT_LT(part.keypoints.size(), full.keypoints.size());
  ASSERT_EQ(part.descriptors.rows, static_cast<int>(part.keypoints.size()));
  const cv::Rect inner(roi.x + 25, roi.y + 25, roi.width - 50, roi.height - 50);
  int inside = 0, found = 0;
  for (const auto& k : part.keypoints) {
    EXPECT_TRUE(cv::Rect2f(roi).contains(k.pt)) << k.pt;
    if (!inner.contains(k.pt)) continue;
    ++inside;
    for (const auto& f : full.keypoints)
      if (cv::norm(f.pt - k.pt) < 0.5 && std::abs(f.size - k.size) < 0.1 * k.size) {
        ++found;
        break;
      }
  }
  ASSERT_GT(inside, 10);
  EXPECT_GE(found, inside * 9 / 10) << "ROI keypoints away from its border coincide with full-frame ones";
}

TEST(SiftFeaturesNode, SearchesTheRoiThenTheWholeFrameWhenLost) {
  testing::NodeRunner node("sift_features", {GRASPFLOW_PLUGIN_DIR});
  node.params("{roi_border: 20}");
  const Image img = textured(320, 240, 5);
  node.push<Image>("image", img, 1).push<Image>("image", img, 2).push<Image>("image", img, 3);
  node.push<Detections>("roi", one_box({100, 100, 40, 30}), 2).push<Detections>("roi", Detections{}, 3);
  ASSERT_TRUE(node.run().ok);
  const auto& out = node.outputs("features");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(out[0].get<Features>().roi.empty());
  const Features& tracked = out[1].get<Features>();
  EXPECT_EQ(tracked.roi, cv::Rect(80, 80, 80, 70));
  EXPECT_EQ(tracked.frame_id, "cam");
  for (const auto& k : tracked.keypoints) EXPECT_TRUE(cv::Rect2f(tracked.roi).contains(k.pt));
  EXPECT_TRUE(out[2].get<Features>().roi.empty());
  EXPECT_EQ(out[2].get<Features>().keypoints.size(), out[0].get<Features>().keypoints.size());
  EXPECT_LT(tracked.keypoints.size(), out[0].get<Features>().keypoints.size());
}

TEST(SiftFeaturesNode, BadInputsAreClearErrors) {
  {
    testing::NodeRunner node("sift_features", {GRASPFLOW_PLUGIN_DIR});
    Image img = textured(64, 64, 1);
    img.encoding = "mono8";
    node.push<Image>("image", img, 7);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("type 'sift_features') failed at timestamp 7: input 'image': encoding 'mono8' needs"),
              std::string::npos)
        << r.error;
  }
  {
    testing::NodeRunner node("sift_features", {GRASPFLOW_PLUGIN_DIR});
    node.push<Image>("image", Image{}, 1);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("input 'image' is empty"), std::string::npos) << r.error;
  }
  {
    testing::NodeRunner node("sift_features", {GRASPFLOW_PLUGIN_DIR});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    node.push<Image>("image", textured(64, 64, 1), 1).push<Detections>("roi", one_box({nan, 0, 5, 5}), 1);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("input 'roi': detection 0 has a non-finite box"), std::string::npos) << r.error;
  }
  {
    testing::NodeRunner node("sift_features", {GRASPFLOW_PLUGIN_DIR});
    node.params("{octave_layers: 0}").push<Image>("image", textured(64, 64, 1), 1);
    EXPECT_THROW(node.run(), std::runtime_error) << "out-of-range parameter is a load-time error";
  }
}

}  // namespace
}  // namespace graspflow::test
