// The sources on real data: Debian opencv-doc's photographs (the left01..14 chessboard views),
// its video (Megamind.avi) and the Middlebury 2006 "Aloe" pair with its structured-light
// ground-truth disparity (aloeGT.png), read back through the nodes and compared with OpenCV
// reading the same files directly.
#include <cmath>
#include <opencv2/videoio.hpp>

#include "io_test_support.hpp"

namespace graspflow::io::test {
namespace {

const fs::path kData = GRASPFLOW_OPENCV_SAMPLES;

TEST(RealData, ImageFilesOverPhotographs) {
  ASSERT_TRUE(fs::exists(kData / "left01.jpg")) << "needs Debian's opencv-doc";
  auto r = io_node("image_files");
  // left.jpg and left_intrinsics.yml share the prefix; the pattern keeps the numbered views.
  r.params("{path: " + q(kData / "left[0-9]*.jpg") + ", fps: 5}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const std::vector<std::string> expected = {"left01", "left02", "left03", "left04", "left05", "left06", "left07",
                                             "left08", "left09", "left11", "left12", "left13", "left14"};
  ASSERT_EQ(r.outputs("image").size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const cv::Mat direct = cv::imread((kData / (expected[i] + ".jpg")).string(), cv::IMREAD_UNCHANGED);
    const Image& img = r.outputs("image")[i].get<Image>();
    ASSERT_EQ(img.mat.size(), direct.size()) << expected[i];
    ASSERT_EQ(img.mat.type(), direct.type()) << expected[i];
    EXPECT_EQ(cv::norm(img.mat, direct, cv::NORM_INF), 0.0) << expected[i];
    EXPECT_EQ(r.outputs("image")[i].timestamp(), static_cast<Timestamp>(i) * 200'000'000);
  }
  // Colour photographs come as bgr8, the chessboard views are stored grey.
  auto colour = io_node("image_files");
  colour.params("{files: [" + q(kData / "box_in_scene.png") + ", " + q(kData / "graf1.png") + "]}");
  ASSERT_TRUE(colour.run().ok);
  EXPECT_EQ(r.outputs("image")[0].get<Image>().encoding, "mono8");
  EXPECT_EQ(colour.outputs("image")[1].get<Image>().encoding, "bgr8");
}

struct VideoTruth {
  std::vector<cv::Mat> frames;
  double fps = 0;
};
const VideoTruth& megamind() {
  static const VideoTruth t = [] {
    VideoTruth v;
    cv::VideoCapture cap((kData / "Megamind.avi").string());
    v.fps = cap.get(cv::CAP_PROP_FPS);
    for (cv::Mat f; cap.read(f);) v.frames.push_back(f.clone());
    return v;
  }();
  return t;
}

TEST(RealData, VideoSourceReadsEveryFrame) {
  const auto& truth = megamind();
  ASSERT_GT(truth.frames.size(), 100u) << "OpenCV reads no frames from Megamind.avi";
  auto r = io_node("video_source");
  r.params("{source: " + q(kData / "Megamind.avi") + "}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const auto& out = r.outputs("image");
  ASSERT_EQ(out.size(), truth.frames.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Image& img = out[i].get<Image>();
    ASSERT_EQ(img.mat.size(), truth.frames[i].size()) << "frame " << i;
    EXPECT_EQ(cv::norm(img.mat, truth.frames[i], cv::NORM_INF), 0.0) << "frame " << i;
    // The file's own frame times: frame i at i / fps (to a millisecond).
    EXPECT_NEAR(static_cast<double>(out[i].timestamp()), static_cast<double>(i) * 1e9 / truth.fps, 1e6) << "frame " << i;
  }
  EXPECT_EQ(out[0].timestamp(), 0);
}

TEST(RealData, VideoSourceCountAndLoop) {
  const auto& truth = megamind();
  const std::size_t n = truth.frames.size();
  auto few = io_node("video_source");
  few.params("{source: " + q(kData / "Megamind.avi") + ", count: 10, mode: mono8}");
  ASSERT_TRUE(few.run().ok);
  ASSERT_EQ(few.outputs("image").size(), 10u);
  EXPECT_EQ(few.outputs("image")[0].get<Image>().encoding, "mono8");

  auto loop = io_node("video_source");
  loop.params("{source: " + q(kData / "Megamind.avi") + ", loop: true, count: " + std::to_string(n + 5) + "}");
  const auto res = loop.run();
  ASSERT_TRUE(res.ok) << res.error;
  const auto& out = loop.outputs("image");
  ASSERT_EQ(out.size(), n + 5);
  EXPECT_EQ(cv::norm(out[n].get<Image>().mat, truth.frames[0], cv::NORM_INF), 0.0) << "the loop starts over";
  for (std::size_t i = 1; i < out.size(); ++i) ASSERT_GT(out[i].timestamp(), out[i - 1].timestamp()) << i;
  EXPECT_NEAR(static_cast<double>(out[n].timestamp() - out[n - 1].timestamp()), 1e9 / truth.fps, 1e6);
}

TEST(RealData, VideoSourceMissingFileOrDevice) {
  auto file = io_node("video_source");
  file.params("{source: " + q(kData / "no_such_video.avi") + "}");
  std::string err = failure_of(file);
  EXPECT_NE(err.find("no_such_video.avi"), std::string::npos) << err;
  auto dev = io_node("video_source");
  dev.params("{source: /dev/video97}");
  err = failure_of(dev);
  EXPECT_NE(err.find("/dev/video97"), std::string::npos) << err;
}

// Middlebury 2006 (Aloe, full size 1282x1110): the camera's focal length is 3740 px and the
// baseline 160 mm; aloeGT.png holds the left view's disparity in pixels, 0 = unknown.
constexpr double kFocal = 3740, kBaseline = 0.160;

// The best integer disparity by 11x11 SAD along the row of the right image.
int matched_disparity(const cv::Mat& L, const cv::Mat& R, int x, int y) {
  const cv::Mat patch = L(cv::Rect(x - 5, y - 5, 11, 11));
  int best = -1;
  double best_sad = 1e300;
  for (int d = 0; d + 6 <= x && d < 300; ++d) {
    const double sad = cv::norm(patch, R(cv::Rect(x - d - 5, y - 5, 11, 11)), cv::NORM_L1);
    if (sad < best_sad) best_sad = sad, best = d;
  }
  return best;
}

TEST(RealData, AloeDisparityIsInPixels) {
  // What the ground truth's scale is, checked on the photographs: at textured pixels the value
  // equals the disparity found by matching (not value / 4 or / 16).
  const cv::Mat gt = cv::imread((kData / "aloeGT.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat L = cv::imread((kData / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat R = cv::imread((kData / "aloeR.jpg").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(gt.type(), CV_8UC1);
  ASSERT_EQ(gt.size(), L.size());
  std::vector<double> errors;
  for (int y = 40; y < gt.rows - 40; y += 37)
    for (int x = 320; x < gt.cols - 40; x += 41) {
      const int v = gt.at<std::uint8_t>(y, x);
      cv::Scalar mean, sd;
      cv::meanStdDev(L(cv::Rect(x - 5, y - 5, 11, 11)), mean, sd);
      if (v == 0 || sd[0] < 20) continue;
      errors.push_back(std::abs(matched_disparity(L, R, x, y) - v));
    }
  ASSERT_GT(errors.size(), 50u);
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 1.0) << "median |matched - value| px";
}

TEST(RealData, DepthFromAloeGroundTruth) {
  // Depth derived from the ground truth, Z = f * B / d (without the dataset's disparity offset,
  // which opencv-doc does not ship), stored as a camera would: 16-bit mm PNG, 0 = unknown.
  const auto dir = temp_dir();
  const cv::Mat gt = cv::imread((kData / "aloeGT.png").string(), cv::IMREAD_UNCHANGED);
  cv::Mat mm(gt.size(), CV_16U, cv::Scalar(0));
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x)
      if (const int d = gt.at<std::uint8_t>(y, x))
        mm.at<std::uint16_t>(y, x) = cv::saturate_cast<std::uint16_t>(std::lround(kFocal * kBaseline / d * 1000));
  ASSERT_TRUE(cv::imwrite((dir / "aloe_depth_0.png").string(), mm));
  const std::string info = camera_info(dir / "aloe_info.yaml", gt.cols, gt.rows, kFocal, gt.cols / 2.0, gt.rows / 2.0);

  auto r = io_node("depth_files");
  r.params("{path: " + q(dir / "aloe_depth_*.png") + ", calibration: " + q(info) + "}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_EQ(r.outputs("depth").size(), 1u);
  const DepthImage& d = r.outputs("depth")[0].get<DepthImage>();
  ASSERT_TRUE(d.camera && d.camera->valid());
  EXPECT_DOUBLE_EQ(d.camera->fx, kFocal);
  int known = 0, checked = 0;
  for (int y = 0; y < gt.rows; y += 7)
    for (int x = 0; x < gt.cols; x += 7) {
      const int disp = gt.at<std::uint8_t>(y, x);
      const float z = d.depth.at<float>(y, x);
      if (disp == 0) {
        EXPECT_TRUE(std::isnan(z)) << x << "," << y;
        continue;
      }
      ++known;
      // Millimetre rounding of the file, nothing more.
      if (std::abs(z - kFocal * kBaseline / disp) > 0.0006) ++checked;
    }
  EXPECT_GT(known, 10000);
  EXPECT_EQ(checked, 0) << "pixels off the formula";
  // Two pixels by hand: the aloe's near leaf and the far background of the view.
  const cv::Point near_px(614, 40), far_px(120, 40);
  EXPECT_NEAR(d.depth.at<float>(near_px), kFocal * kBaseline / gt.at<std::uint8_t>(near_px), 0.0006);
  EXPECT_NEAR(d.depth.at<float>(far_px), kFocal * kBaseline / gt.at<std::uint8_t>(far_px), 0.0006);
  EXPECT_GT(d.depth.at<float>(far_px), d.depth.at<float>(near_px));

  // The photograph with its depth as a pair: both at one timestamp, of one size.
  auto pair = io_node("image_files");
  pair.params("{files: [" + q(kData / "aloeL.jpg") + "], depth_files: [" + q(dir / "aloe_depth_0.png") +
              "], pair_by: order, calibration: " + q(info) + "}");
  const auto pres = pair.run();
  ASSERT_TRUE(pres.ok) << pres.error;
  ASSERT_EQ(pair.outputs("depth").size(), 1u);
  EXPECT_EQ(pair.outputs("depth")[0].timestamp(), pair.outputs("image")[0].timestamp());
  EXPECT_EQ(pair.outputs("image")[0].get<Image>().mat.size(), gt.size());
}

}  // namespace
}  // namespace graspflow::io::test
