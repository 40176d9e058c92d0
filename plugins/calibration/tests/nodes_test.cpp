// undistort through the real plugin (NodeRunner): boards rendered with a known lens are measured
// against their true distortion-free projection; depth keeps its values; bad input gives clear
// errors. rectify_test.cpp has the stereo node.
#include <cstdio>
#include <limits>
#include <regex>
#include <set>

#include "nodes_test_support.hpp"

namespace graspflow::calibration::nodes_test {
namespace {

TEST(Undistort, CornersLandOnTheDistortionFreeProjection) {
  const Board b = board_9x6();
  const auto poses = lens_poses(b);
  struct Case {
    const char* what;
    std::string params;
    const char* encoding;
    bool attach_model;
  };
  const std::vector<Case> cases = {
      {"OpenCV file, alpha 0, bgr8", "{calibration: '" + write_lens_file("lens.yaml", false) + "'}", "bgr8", false},
      {"ROS file, alpha 1, mono8", "{calibration: '" + write_lens_file("lens_info.yaml", true) + "', alpha: 1}",
       "mono8", false},
      {"image's model, alpha 0.5, cubic", "{alpha: 0.5, interpolation: cubic}", "mono8", true},
      {"OpenCV file, the calibrated K kept", "{calibration: '" + write_lens_file("lens_k.yaml", false) + "', keep_camera_matrix: true}",
       "bgr8", false},
  };
  std::printf(
      "| undistort | pose | before: px from pinhole (rms / max) | after (rms / max) | new fx "
      "|\n|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    NodeRunner runner("undistort", {GRASPFLOW_PLUGIN_DIR});
    runner.params(c.params);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      Image img = image_of(lens_views()[i], c.encoding);
      if (c.attach_model) img.camera = to_camera_model(lens_calibration());
      runner.push<Image>("image", img, static_cast<Timestamp>(10 * (i + 1)));
    }
    const auto result = runner.run();
    ASSERT_TRUE(result.ok) << c.what << ": " << result.error;
    ASSERT_EQ(runner.outputs("image").size(), poses.size()) << c.what;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Image& out = runner.outputs("image")[i].get<Image>();
      EXPECT_EQ(out.encoding, c.encoding);
      EXPECT_EQ(out.frame_id, "lab_camera_optical");
      EXPECT_EQ(out.mat.size(), kSize);
      ASSERT_TRUE(out.camera && out.camera->valid()) << c.what;
      EXPECT_TRUE(out.camera->distortion.empty());
      const auto before = find_board(lens_views()[i], b);
      const auto after = find_board(out.mat, b);
      ASSERT_TRUE(before && after) << c.what << ", pose " << i << ": board not found";
      const Residual r0 = residual(*before, project(b, poses[i].first, poses[i].second, kK));
      const Residual r1 = residual(*after, project(b, poses[i].first, poses[i].second, matrix_of(*out.camera)));
      std::printf("| %s | %zu | %.3f / %.3f | %.3f / %.3f | %.1f |\n", c.what, i, r0.rms, r0.max, r1.rms, r1.max,
                  out.camera->fx);
      EXPECT_GT(r0.rms, 1.0) << "the test lens hardly bends: it would not show an undistortion";
      EXPECT_LT(r1.rms, 0.15) << c.what << ", pose " << i;
      if (c.params.find("keep_camera_matrix") != std::string::npos) {
        const CameraModel calibrated = to_camera_model(lens_calibration());
        EXPECT_EQ(out.camera->fx, calibrated.fx);
        EXPECT_EQ(out.camera->cx, calibrated.cx);
        EXPECT_EQ(out.camera->cy, calibrated.cy);
      }
    }
  }
}

TEST(Undistort, DepthIsRemappedWithInputValuesOnly) {
  // 1.2 m background, a box at 0.8 m, a disc at 0.55 m, a strip of unknown depth.
  cv::Mat depth(kSize, CV_32F, cv::Scalar(1.2f));
  depth(cv::Rect(40, 30, 120, 90)).setTo(0.8f);
  cv::circle(depth, {220, 150}, 45, cv::Scalar(0.55f), -1);
  depth(cv::Rect(0, 200, 320, 12)).setTo(std::numeric_limits<float>::quiet_NaN());
  const std::set<float> values = {1.2f, 0.8f, 0.55f};

  NodeRunner runner("undistort", {GRASPFLOW_PLUGIN_DIR});
  runner.params("{calibration: '" + write_lens_file("lens.yaml", false) + "'}");
  runner.push<Image>("image", image_of(lens_views()[0], "mono8"), 5)
      .push<DepthImage>("depth", DepthImage{depth, "tof", {}}, 5);
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(runner.outputs("depth").size(), 1u);
  const DepthImage& out = runner.outputs("depth")[0].get<DepthImage>();
  ASSERT_EQ(out.depth.type(), CV_32F);
  ASSERT_TRUE(out.camera.has_value());
  EXPECT_EQ(out.frame_id, "tof");
  const CameraModel& m = *out.camera;
  EXPECT_EQ(m.fx, runner.outputs("image")[0].get<Image>().camera->fx);

  // Every output pixel is an input depth or unknown; each one is the input at the pixel its ray
  // came from (the output pixel through the new camera, then the lens), where that is not within
  // half a pixel of a depth edge.
  int foreign = 0, valid = 0, checked = 0, wrong = 0;
  std::vector<cv::Point3f> rays;
  std::vector<cv::Point> pixels;
  for (int v = 0; v < kSize.height; ++v)
    for (int u = 0; u < kSize.width; ++u) {
      const float d = out.depth.at<float>(v, u);
      if (std::isnan(d)) continue;
      ++valid;
      if (!values.count(d)) ++foreign;
      if (u % 7 == 0 && v % 7 == 0)
        rays.emplace_back(static_cast<float>((u - m.cx) / m.fx), static_cast<float>((v - m.cy) / m.fy), 1.f),
            pixels.emplace_back(u, v);
    }
  std::vector<cv::Point2f> source;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kK, lens(), source);
  for (std::size_t i = 0; i < source.size(); ++i) {
    const cv::Point s(static_cast<int>(std::lround(source[i].x)), static_cast<int>(std::lround(source[i].y)));
    if (s.x < 1 || s.y < 1 || s.x >= kSize.width - 1 || s.y >= kSize.height - 1) continue;
    cv::Mat around = depth(cv::Rect(s.x - 1, s.y - 1, 3, 3));
    double lo, hi;
    cv::minMaxIdx(around, &lo, &hi);
    if (lo != hi || cv::countNonZero(around != around) > 0) continue;  // an edge, or unknown nearby
    ++checked;
    if (out.depth.at<float>(pixels[i]) != depth.at<float>(s)) ++wrong;
  }
  std::printf("depth: %d valid pixels of %d, %d not an input depth; %d sampled pixels, %d from the wrong place\n",
              valid, kSize.area(), foreign, checked, wrong);
  EXPECT_EQ(foreign, 0);
  EXPECT_GT(valid, kSize.area() * 8 / 10);
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(wrong, 0);

  // A depth image of another type or size is an error naming the input.
  NodeRunner bad("undistort", {GRASPFLOW_PLUGIN_DIR});
  bad.params("{calibration: '" + write_lens_file("lens.yaml", false) + "'}");
  bad.push<Image>("image", image_of(lens_views()[0], "mono8"), 5)
      .push<DepthImage>("depth", DepthImage{cv::Mat(120, 160, CV_32F, cv::Scalar(1)), "tof", {}}, 5);
  EXPECT_NE(error_of(bad).find("input 'depth' is 160x120, input 'image' is 320x240"), std::string::npos)
      << error_of(bad);
}

// Without a file the maps follow the images' model: a camera that changes (here from the test
// lens to the same camera without distortion) gets new maps, not the old ones.
TEST(Undistort, NewMapsWhenTheImagesModelChanges) {
  const Image lensed = image_of(lens_views()[0], "mono8");
  const CameraModel lens_model = to_camera_model(lens_calibration());
  CameraModel no_lens = lens_model;
  no_lens.distortion.clear();
  Image with_lens = lensed, plain = lensed;
  with_lens.camera = lens_model;
  plain.camera = no_lens;
  NodeRunner runner("undistort", {GRASPFLOW_PLUGIN_DIR});
  runner.push<Image>("image", with_lens, 1).push<Image>("image", plain, 2).push<Image>("image", with_lens, 3);
  const auto result = runner.run();
  ASSERT_TRUE(result.ok) << result.error;
  ASSERT_EQ(runner.outputs("image").size(), 3u);
  const Image& a = runner.outputs("image")[0].get<Image>();
  const Image& b = runner.outputs("image")[1].get<Image>();
  const Image& c = runner.outputs("image")[2].get<Image>();
  // No distortion: the camera is kept and the image comes out as it went in.
  EXPECT_EQ(b.camera->fx, kK(0, 0));
  EXPECT_EQ(b.camera->cx, kK(0, 2));
  EXPECT_TRUE(b.camera->distortion.empty());
  const double unchanged = cv::norm(b.mat, lensed.mat, cv::NORM_L1) / kSize.area();
  const double moved = cv::norm(a.mat, lensed.mat, cv::NORM_L1) / kSize.area();
  std::printf("model change: mean grey difference to the input %.2f without distortion, %.2f with it\n", unchanged,
              moved);
  EXPECT_EQ(unchanged, 0.0);
  EXPECT_GT(moved, 5.0);
  EXPECT_GT(std::abs(a.camera->fx - b.camera->fx), 10.0);
  EXPECT_EQ(cv::norm(a.mat, c.mat, cv::NORM_L1), 0.0) << "the same model again gives the same image";
}

TEST(Undistort, BadCalibrationAndBadImagesAreClearErrors) {
  const Image grey = image_of(lens_views()[0], "mono8");
  auto node = [&](const std::string& params, const Image& img) {
    NodeRunner r("undistort", {GRASPFLOW_PLUGIN_DIR});
    r.params(params).push<Image>("image", img, 7);
    return r;
  };
  // A missing file is a load-time error at the value's FILE:LINE:COL.
  const std::string missing = temp_dir() + "/no_such_lens.yaml";
  auto a = node("{calibration: '" + missing + "'}", grey);
  const std::string e1 = error_of(a);
  EXPECT_TRUE(std::regex_search(
      e1, std::regex(":[0-9]+:[0-9]+: error: .*parameter 'calibration': file '" + missing + "' not found")))
      << e1;
  // Malformed files: the run stops before any frame, naming the node, the parameter, the file and key.
  const std::string short_k = write_text("short_k.yaml",
                                         "image_width: 320\nimage_height: 240\ncamera_matrix:\n  rows: 3\n"
                                         "  cols: 3\n  data: [1, 2, 3]\n");
  auto b = node("{calibration: '" + short_k + "'}", grey);
  EXPECT_NE(error_of(b).find("node 'node' (type 'undistort') failed to start: parameter 'calibration': " + short_k +
                             ":4: 'camera_matrix' has 3 values, expected 9"),
            std::string::npos)
      << error_of(b);
  const std::string text_k = write_text("text_k.yaml",
                                        "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\n"
                                        "camera_matrix: \"none\"\ndistortion_coefficients: [0, 0]\n");
  auto c = node("{calibration: '" + text_k + "'}", grey);
  EXPECT_NE(
      error_of(c).find("failed to start: parameter 'calibration': " + text_k + ": 'camera_matrix' is not a matrix"),
      std::string::npos)
      << error_of(c);
  // No file and no model on the image.
  auto d = node("{}", grey);
  EXPECT_NE(
      error_of(d).find("node 'node' (type 'undistort') failed at timestamp 7: input 'image' has no CameraModel and "
                       "parameter 'calibration' is not set"),
      std::string::npos)
      << error_of(d);
  // An image of another size than the calibration's, from the file or from the image's model.
  const std::string lens_file = write_lens_file("lens.yaml", false);
  Image small = grey;
  cv::resize(grey.mat, small.mat, {160, 120});
  auto e = node("{calibration: '" + lens_file + "'}", small);
  EXPECT_NE(
      error_of(e).find("input 'image' is 160x120, the calibration file '" + lens_file + "' is for 320x240 images"),
      std::string::npos)
      << error_of(e);
  small.camera = to_camera_model(lens_calibration());
  auto f = node("{}", small);
  EXPECT_NE(error_of(f).find("input 'image' is 160x120, the input image's CameraModel is for 320x240 images"),
            std::string::npos)
      << error_of(f);
  // An empty image.
  auto g = node("{calibration: '" + lens_file + "'}", Image{});
  EXPECT_NE(error_of(g).find("failed at timestamp 7: input 'image' is empty"), std::string::npos) << error_of(g);
  // Parameters out of their range are load-time errors.
  auto h = node("{calibration: '" + lens_file + "', alpha: 2}", grey);
  EXPECT_NE(error_of(h).find("parameter 'alpha' = 2 is out of range"), std::string::npos) << error_of(h);
}

TEST(Undistort, GraphFileNamesTheMissingCalibrationAtItsPlace) {
  PluginRegistry registry;
  std::vector<std::string> errors;
  registry.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
  ASSERT_TRUE(errors.empty()) << errors[0];
  const std::string graph =
      std::string(GRASPFLOW_SOURCE_DIR) + "/plugins/calibration/tests/graphs/undistort_missing_file.yaml";
  const auto g = load_graph_file(graph, registry);
  ASSERT_FALSE(g.ok());
  std::vector<std::string> errors_found;
  for (const auto& d : g.diagnostics)
    if (d.severity == Diagnostic::Severity::Error) errors_found.push_back(d.str());
  ASSERT_EQ(errors_found.size(), 1u) << (errors_found.empty() ? "" : errors_found[1]);
  EXPECT_EQ(errors_found[0], graph +
                                 ":7:61: error: node 'undistort': parameter 'calibration': file 'calib/camera.yaml' "
                                 "not found (looked for " +
                                 fs::path(graph).parent_path().string() + "/calib/camera.yaml)");
}

}  // namespace
}  // namespace graspflow::calibration::nodes_test
