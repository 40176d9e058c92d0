// image_files and depth_files on folders of files written here: order, timestamps, looping,
// colour + depth pairs, calibrations, and the errors for bad input. The file-list helpers directly.
#include <cmath>
#include <regex>

#include "file_list.hpp"
#include "io_test_support.hpp"

namespace graspflow::io::test {
namespace {

std::vector<int> first_pixel_values(const NodeRunner& r) {
  std::vector<int> v;
  for (const auto& p : r.outputs("image")) v.push_back(p.get<Image>().mat.at<cv::Vec3b>(0, 0)[0]);
  return v;
}

std::vector<Timestamp> stamps(const NodeRunner& r, const std::string& port) {
  std::vector<Timestamp> t;
  for (const auto& p : r.outputs(port)) t.push_back(p.timestamp());
  return t;
}

TEST(FileList, NaturalOrder) {
  EXPECT_TRUE(natural_less("frame2.png", "frame10.png"));
  EXPECT_FALSE(natural_less("frame10.png", "frame2.png"));
  EXPECT_TRUE(natural_less("a/frame_9", "a/frame_0010"));
  EXPECT_TRUE(natural_less("img1_2", "img1_10"));
  EXPECT_TRUE(natural_less("abc", "abd"));
  EXPECT_TRUE(natural_less("x99999999999999999999998", "x99999999999999999999999"));  // beyond int64
}

TEST(FileList, NumbersInNames) {
  const std::regex last(R"(([0-9]+(?:\.[0-9]+)?)[^0-9]*$)");
  EXPECT_EQ(number_in_name("frame_0042", last, "ns"), 42);
  EXPECT_EQ(number_in_name("cam1_1500", last, "ms"), 1'500'000'000);
  EXPECT_EQ(number_in_name("1690000000.25", last, "s"), 1'690'000'000'250'000'000);
  EXPECT_EQ(number_in_name("t12us", last, "us"), 12'000);
  EXPECT_FALSE(number_in_name("no_digits", last, "ns").has_value());
  EXPECT_FALSE(number_in_name("99999999999999", last, "s").has_value());  // beyond int64 ns
}

TEST(ImageFiles, NaturalOrderAndFpsTimestamps) {
  const auto dir = temp_dir();
  for (int i : {10, 2, 1, 9}) cv::imwrite((dir / ("frame" + std::to_string(i) + ".png")).string(), tagged_image(i * 10));
  write_text(dir / "notes.txt", "not an image: ignored by extension");
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + ", fps: 10, frame_id: cam_optical}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(first_pixel_values(r), (std::vector<int>{10, 20, 90, 100}));
  EXPECT_EQ(stamps(r, "image"), (std::vector<Timestamp>{0, 100'000'000, 200'000'000, 300'000'000}));
  const Image& img = r.outputs("image")[0].get<Image>();
  EXPECT_EQ(img.encoding, "bgr8");
  EXPECT_EQ(img.frame_id, "cam_optical");
  EXPECT_FALSE(img.camera.has_value());
}

TEST(ImageFiles, GlobAndListedFiles) {
  const auto dir = temp_dir();
  for (int i : {3, 1, 2}) cv::imwrite((dir / ("a_" + std::to_string(i) + ".png")).string(), tagged_image(i));
  cv::imwrite((dir / "b_1.png").string(), tagged_image(77));
  auto glob = io_node("image_files");
  glob.params("{path: " + q(dir / "a_*.png") + "}");
  ASSERT_TRUE(glob.run().ok);
  EXPECT_EQ(first_pixel_values(glob), (std::vector<int>{1, 2, 3}));
  // A list keeps the order it is given in.
  auto list = io_node("image_files");
  list.params("{files: [" + q(dir / "a_3.png") + ", " + q(dir / "b_1.png") + ", " + q(dir / "a_1.png") + "]}");
  ASSERT_TRUE(list.run().ok);
  EXPECT_EQ(first_pixel_values(list), (std::vector<int>{3, 77, 1}));
}

TEST(ImageFiles, TimestampsFromNamesAndLoop) {
  const auto dir = temp_dir();
  for (int ms : {3000, 1000, 1500}) cv::imwrite((dir / ("t_" + std::to_string(ms) + ".png")).string(), tagged_image(ms / 100));
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + ", timestamps: name, timestamp_unit: ms, loop: true}").frames(7);
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  // Second pass: span 2 s + mean gap 1 s later.
  EXPECT_EQ(stamps(r, "image"), (std::vector<Timestamp>{1'000'000'000, 1'500'000'000, 3'000'000'000, 4'000'000'000,
                                                        4'500'000'000, 6'000'000'000, 7'000'000'000}));
  EXPECT_EQ(first_pixel_values(r), (std::vector<int>{10, 15, 30, 10, 15, 30, 10}));
}

TEST(ImageFiles, LoopWithFpsKeepsCounting) {
  const auto dir = temp_dir();
  for (int i : {1, 2}) cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), tagged_image(i));
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + ", loop: true, fps: 4}").frames(5);
  ASSERT_TRUE(r.run().ok);
  EXPECT_EQ(first_pixel_values(r), (std::vector<int>{1, 2, 1, 2, 1}));
  EXPECT_EQ(stamps(r, "image").back(), 1'000'000'000);
  // Without loop the source ends after its files.
  auto once = io_node("image_files");
  once.params("{path: " + q(dir) + "}").frames(5);
  ASSERT_TRUE(once.run().ok);
  EXPECT_EQ(once.outputs("image").size(), 2u);
}

TEST(ImageFiles, NameTimestampsMustIncrease) {
  const auto dir = temp_dir();
  cv::imwrite((dir / "a_5.png").string(), tagged_image(1));
  cv::imwrite((dir / "b_2.png").string(), tagged_image(2));
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + ", timestamps: name}");
  const std::string err = failure_of(r);
  EXPECT_NE(err.find("b_2.png"), std::string::npos) << err;
  EXPECT_NE(err.find("a_5.png"), std::string::npos) << err;
}

TEST(ImageFiles, ColourAndDepthPairs) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  for (int i : {1, 2, 3}) {
    // rgb_0001.png pairs with depth_1.png: the same number.
    char name[32];
    std::snprintf(name, sizeof name, "rgb_%04d.png", i);
    cv::imwrite((dir / "rgb" / name).string(), tagged_image(i));
    cv::Mat mm(24, 32, CV_16U, cv::Scalar(500 * i));
    mm.at<std::uint16_t>(5, 7) = 0;  // unknown
    cv::imwrite((dir / "depth" / ("depth_" + std::to_string(i) + ".png")).string(), mm);
  }
  auto r = io_node("image_files");
  r.params("{path: " + q(dir / "rgb") + ", depth_path: " + q(dir / "depth") + ", fps: 2}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_EQ(r.outputs("depth").size(), 3u);
  EXPECT_EQ(stamps(r, "depth"), stamps(r, "image"));
  for (int i = 0; i < 3; ++i) {
    const auto& d = r.outputs("depth")[static_cast<std::size_t>(i)].get<DepthImage>();
    ASSERT_EQ(d.depth.type(), CV_32F);
    EXPECT_FLOAT_EQ(d.depth.at<float>(0, 0), 0.5f * static_cast<float>(i + 1));
    EXPECT_TRUE(std::isnan(d.depth.at<float>(5, 7)));
    EXPECT_EQ(r.outputs("image")[static_cast<std::size_t>(i)].get<Image>().mat.at<cv::Vec3b>(0, 0)[0], i + 1);
  }

  // By stem with a substitution: rgb_0002 -> depth_0002.
  const auto d2 = temp_dir() / "stems";
  fs::create_directories(d2);
  cv::imwrite((d2 / "rgb_0002.png").string(), tagged_image(2));
  cv::imwrite((d2 / "depth_0002.png").string(), cv::Mat(24, 32, CV_16U, cv::Scalar(1234)));
  auto s = io_node("image_files");
  s.params("{path: " + q(d2 / "rgb_*.png") + ", depth_path: " + q(d2 / "depth_*.png") +
           ", pair_by: stem, stem_replace: [rgb, depth]}");
  ASSERT_TRUE(s.run().ok);
  ASSERT_EQ(s.outputs("depth").size(), 1u);
  EXPECT_FLOAT_EQ(s.outputs("depth")[0].get<DepthImage>().depth.at<float>(3, 3), 1.234f);
}

TEST(ImageFiles, ColourWithoutDepthPartnerNamesBoth) {
  const auto dir = temp_dir();
  fs::create_directories(dir / "depth");
  cv::imwrite((dir / "rgb_1.png").string(), tagged_image(1));
  cv::imwrite((dir / "rgb_2.png").string(), tagged_image(2));
  cv::imwrite((dir / "depth" / "d_1.png").string(), cv::Mat(24, 32, CV_16U, cv::Scalar(1)));
  auto r = io_node("image_files");
  r.params("{path: " + q(dir / "rgb_*.png") + ", depth_path: " + q(dir / "depth") + "}");
  const std::string err = failure_of(r);
  EXPECT_NE(err.find("rgb_2.png"), std::string::npos) << err;
  EXPECT_NE(err.find((dir / "depth").string()), std::string::npos) << err;
  EXPECT_NE(err.find("numbered 2"), std::string::npos) << err;
}

TEST(ImageFiles, BadFileIsNamedOrSkipped) {
  const auto dir = temp_dir();
  cv::imwrite((dir / "f1.png").string(), tagged_image(1));
  write_text(dir / "f2.png", "this is no PNG");
  std::vector<unsigned char> png;
  cv::imencode(".png", tagged_image(3), png);
  write_text(dir / "f3.png", std::string(png.begin(), png.begin() + static_cast<long>(png.size() / 2)));  // truncated
  cv::imwrite((dir / "f4.png").string(), tagged_image(4));

  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + "}");
  const std::string err = failure_of(r);
  EXPECT_NE(err.find((dir / "f2.png").string()), std::string::npos) << err;
  EXPECT_EQ(r.outputs("image").size(), 1u);

  auto skip = io_node("image_files");
  skip.params("{path: " + q(dir) + ", on_bad_file: skip, fps: 1}");
  const auto res = skip.run();
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(first_pixel_values(skip), (std::vector<int>{1, 4}));
  // The timestamps are those of the files' places in the list.
  EXPECT_EQ(stamps(skip, "image"), (std::vector<Timestamp>{0, 3'000'000'000}));
  int warnings = 0;
  for (const auto& l : skip.logs())
    if (l.level == LogLevel::Warn && (l.message.find("f2.png") != std::string::npos || l.message.find("f3.png") != std::string::npos))
      ++warnings;
  EXPECT_EQ(warnings, 2);

  // Nothing but bad files, looping: an error, not an endless loop.
  const auto bad = temp_dir() / "bad";
  write_text(bad / "x1.png", "garbage");
  auto all_bad = io_node("image_files");
  all_bad.params("{path: " + q(bad) + ", on_bad_file: skip, loop: true}");
  EXPECT_NE(failure_of(all_bad).find("unreadable"), std::string::npos);
}

TEST(ImageFiles, EmptyFolderOrNoMatchNamesThePattern) {
  const auto dir = temp_dir();
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + "}");
  std::string err = failure_of(r);
  EXPECT_NE(err.find(dir.string()), std::string::npos) << err;
  EXPECT_NE(err.find("no files"), std::string::npos) << err;
  auto g = io_node("image_files");
  g.params("{path: " + q(dir / "*.jpg") + "}");
  err = failure_of(g);
  EXPECT_NE(err.find((dir / "*.jpg").string()), std::string::npos) << err;
  auto none = io_node("image_files");
  EXPECT_NE(failure_of(none).find("set a path"), std::string::npos);
}

TEST(ImageFiles, Calibration) {
  const auto dir = temp_dir();
  cv::imwrite((dir / "f1.png").string(), tagged_image(1, 32, 24));
  const std::string info = camera_info(dir / "cam.yaml", 32, 24, 40.0, 15.5, 11.5);
  auto r = io_node("image_files");
  r.params("{path: " + q(dir / "*.png") + ", calibration: " + q(info) + "}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  const auto& cam = r.outputs("image")[0].get<Image>().camera;
  ASSERT_TRUE(cam.has_value());
  EXPECT_DOUBLE_EQ(cam->fx, 40.0);
  EXPECT_DOUBLE_EQ(cam->cy, 11.5);

  // A calibration for another image size.
  const std::string other = camera_info(dir / "other.yaml", 640, 480, 500.0, 320, 240);
  auto wrong = io_node("image_files");
  wrong.params("{path: " + q(dir / "*.png") + ", calibration: " + q(other) + "}");
  std::string err = failure_of(wrong);
  EXPECT_NE(err.find("other.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("f1.png"), std::string::npos) << err;
  EXPECT_NE(err.find("640x480"), std::string::npos) << err;

  // A calibration file that is not there, and one that is no calibration.
  auto missing = io_node("image_files");
  missing.params("{path: " + q(dir / "*.png") + ", calibration: " + q(dir / "nope.yaml") + "}");
  err = failure_of(missing);
  EXPECT_NE(err.find("nope.yaml"), std::string::npos) << err;
  write_text(dir / "junk.yaml", "hello: world\n");
  auto junk = io_node("image_files");
  junk.params("{path: " + q(dir / "*.png") + ", calibration: " + q(dir / "junk.yaml") + "}");
  err = failure_of(junk);
  EXPECT_NE(err.find("junk.yaml"), std::string::npos) << err;
}

TEST(ImageFiles, GreyAndSixteenBitAsStored) {
  const auto dir = temp_dir();
  cv::Mat m16(10, 12, CV_16U);
  cv::randu(m16, 0, 65535);
  cv::imwrite((dir / "a1.png").string(), m16);
  cv::imwrite((dir / "a2.png").string(), cv::Mat(10, 12, CV_8U, cv::Scalar(77)));
  auto r = io_node("image_files");
  r.params("{path: " + q(dir) + "}");
  ASSERT_TRUE(r.run().ok);
  ASSERT_EQ(r.outputs("image").size(), 2u);
  const Image& a = r.outputs("image")[0].get<Image>();
  EXPECT_EQ(a.encoding, "mono16");
  EXPECT_EQ(cv::norm(a.mat, m16, cv::NORM_INF), 0.0);
  EXPECT_EQ(r.outputs("image")[1].get<Image>().encoding, "mono8");
  auto bgr = io_node("image_files");
  bgr.params("{path: " + q(dir) + ", mode: bgr8}");
  ASSERT_TRUE(bgr.run().ok);
  for (const auto& p : bgr.outputs("image")) EXPECT_EQ(p.get<Image>().mat.type(), CV_8UC3);
}

TEST(DepthFiles, MillimetresAndMetres) {
  const auto dir = temp_dir();
  cv::Mat mm(24, 32, CV_16U, cv::Scalar(1500));
  mm.at<std::uint16_t>(2, 3) = 0;
  cv::imwrite((dir / "d1.png").string(), mm);
  cv::Mat m(24, 32, CV_32F, cv::Scalar(0.75f));
  m.at<float>(4, 4) = std::numeric_limits<float>::quiet_NaN();
  m.at<float>(5, 5) = -1.0f;
  ASSERT_TRUE(cv::imwrite((dir / "d2.tiff").string(), m));
  const std::string info = camera_info(dir / "depth_info.yaml", 32, 24, 30.0, 16, 12);
  auto r = io_node("depth_files");
  r.params("{path: " + q(dir) + ", calibration: " + q(info) + ", frame_id: tof}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_EQ(r.outputs("depth").size(), 2u);
  const auto& a = r.outputs("depth")[0].get<DepthImage>();
  EXPECT_FLOAT_EQ(a.depth.at<float>(0, 0), 1.5f);
  EXPECT_TRUE(std::isnan(a.depth.at<float>(2, 3)));
  EXPECT_EQ(a.frame_id, "tof");
  ASSERT_TRUE(a.camera.has_value());
  EXPECT_DOUBLE_EQ(a.camera->fx, 30.0);
  const auto& b = r.outputs("depth")[1].get<DepthImage>();
  EXPECT_FLOAT_EQ(b.depth.at<float>(0, 0), 0.75f);
  EXPECT_TRUE(std::isnan(b.depth.at<float>(4, 4)));
  EXPECT_TRUE(std::isnan(b.depth.at<float>(5, 5)));

  // units and scale: the 16-bit file in units of 0.1 mm.
  auto scaled = io_node("depth_files");
  scaled.params("{files: [" + q(dir / "d1.png") + "], scale: 0.1}");
  ASSERT_TRUE(scaled.run().ok);
  EXPECT_NEAR(scaled.outputs("depth")[0].get<DepthImage>().depth.at<float>(0, 0), 0.15f, 1e-6);
  auto as_mm = io_node("depth_files");
  as_mm.params("{files: [" + q(dir / "d2.tiff") + "], units: mm}");
  ASSERT_TRUE(as_mm.run().ok);
  EXPECT_FLOAT_EQ(as_mm.outputs("depth")[0].get<DepthImage>().depth.at<float>(0, 0), 0.00075f);
}

TEST(DepthFiles, ColourFileIsNoDepth) {
  const auto dir = temp_dir();
  cv::imwrite((dir / "c.png").string(), tagged_image(5));
  auto r = io_node("depth_files");
  r.params("{path: " + q(dir) + "}");
  const std::string err = failure_of(r);
  EXPECT_NE(err.find("c.png"), std::string::npos) << err;
  EXPECT_NE(err.find("one channel"), std::string::npos) << err;
}

}  // namespace
}  // namespace graspflow::io::test
