// The example graph through the built CLI: OpenCV's real photographs -> blur -> Canny -> PNGs
// and a video, counted and read back.
#include <opencv2/videoio.hpp>

#include "io_test_support.hpp"

namespace graspflow::io::test {
namespace {

TEST(IoGraph, FilesThroughImgprocToPng) {
  const auto dir = temp_dir();
  const fs::path data = GRASPFLOW_OPENCV_SAMPLES;
  const fs::path graph = fs::path(GRASPFLOW_SOURCE_DIR) / "plugins/io/tests/graphs/edges_to_png.yaml";
  const std::string cmd = std::string(GRASPFLOW_CLI) + " --plugin-path " + GRASPFLOW_PLUGIN_DIR + " run " +
                          graph.string() + " -q --threads 2 --set 'images=" + (data / "right0*.jpg").string() +
                          "' --set out=" + (dir / "out").string();
  const Shell s = run_shell(cmd);
  ASSERT_EQ(s.status, 0) << cmd << "\n" << s.output;
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
  std::sort(pngs.begin(), pngs.end());
  ASSERT_EQ(pngs.size(), 9u) << s.output;  // right01 .. right09
  EXPECT_EQ(pngs.front(), "edges_000.png");
  EXPECT_EQ(pngs.back(), "edges_008.png");
  const cv::Mat edges = cv::imread((dir / "out" / "edges_000.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat photo = cv::imread((data / "right01.jpg").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(edges.type(), CV_8UC1);
  EXPECT_EQ(edges.size(), photo.size());
  EXPECT_GT(cv::countNonZero(edges), 1000) << "a chessboard photograph has edges";
  cv::VideoCapture movie((dir / "out" / "blurred.avi").string());
  int frames = 0;
  for (cv::Mat f; movie.read(f);) ++frames;
  EXPECT_EQ(frames, 9);

  // A folder without images: the run fails, naming it.
  fs::create_directories(dir / "empty");
  const Shell bad = run_shell(std::string(GRASPFLOW_CLI) + " --plugin-path " + GRASPFLOW_PLUGIN_DIR + " run " +
                              graph.string() + " -q --set images=" + (dir / "empty").string() + " --set out=" +
                              (dir / "out2").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find((dir / "empty").string()), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace graspflow::io::test
