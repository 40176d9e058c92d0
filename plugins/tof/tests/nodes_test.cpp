// The tof plugin's nodes through the loader and the scheduler (the node test harness, or a small
// graph where tof_to_camera needs the graph's frames): contracts, outputs carrying the camera
// model and frame, and the errors for bad input naming the node and port.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>

#include "graspflow/runtime.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"
#include "synthetic_tof.hpp"

namespace gf = graspflow;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

gf::testing::NodeRunner runner(const std::string& type) { return gf::testing::NodeRunner(type, {GRASPFLOW_PLUGIN_DIR}); }

gf::PointCloud wall_cloud(double z = 1.0) { return tof_test::tof_cloud({tof_test::plate(z, -9, 9, -9, 9, 2000)}); }

bool warned(const gf::testing::NodeRunner& r) {
  for (const auto& l : r.logs())
    if (l.level == gf::LogLevel::Warn) return true;
  return false;
}

TEST(TofVirtualCameraNode, EmitsMono8IrAndDepthWithTheVirtualCameraInTheCloudsFrame) {
  auto node = runner("tof_virtual_camera");
  node.params("{f: 260, k: 4}");
  node.push<gf::PointCloud>("cloud", wall_cloud(), 5);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(node.outputs("ir").size(), 1u);
  const auto& ir = node.outputs("ir")[0].get<gf::Image>();
  EXPECT_EQ(ir.encoding, "mono8");
  EXPECT_EQ(ir.mat.type(), CV_8U);
  EXPECT_EQ(ir.mat.size(), cv::Size(176, 144));
  EXPECT_EQ(ir.frame_id, "tof_optical_origin");
  ASSERT_TRUE(ir.camera);
  EXPECT_DOUBLE_EQ(ir.camera->fx, 260);
  EXPECT_DOUBLE_EQ(ir.camera->cx, 87.5);
  EXPECT_TRUE(ir.camera->distortion.empty());
  EXPECT_EQ(ir.mat.at<std::uint8_t>(72, 88), 255) << "a uniform wall is at full scale";
  const auto& d = node.outputs("depth")[0].get<gf::DepthImage>();
  EXPECT_EQ(d.frame_id, "tof_optical_origin");
  EXPECT_NEAR(d.depth.at<float>(72, 88), 1.0 - tof_test::kOriginOffset, 1e-5);
  EXPECT_EQ(node.outputs("depth")[0].timestamp(), 5);
  EXPECT_FALSE(node.contract().outputs().empty());
}

TEST(TofVirtualCameraNode, AnEmptyCloudWarnsAndGivesEmptyImages) {
  auto node = runner("tof_virtual_camera");
  node.push<gf::PointCloud>("cloud", gf::PointCloud{{}, "tof_optical_origin"}, 1);
  const auto r = node.run();
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(warned(node));
  const auto& ir = node.outputs("ir").at(0).get<gf::Image>();
  EXPECT_EQ(cv::countNonZero(ir.mat), 0);
  const auto& d = node.outputs("depth").at(0).get<gf::DepthImage>();
  EXPECT_EQ(cv::countNonZero(d.depth == d.depth), 0);
}

TEST(TofVirtualCameraNode, ParametersOutOfRangeAreLoadErrors) {
  auto node = runner("tof_virtual_camera");
  node.params("{weighting: gaussian}");
  node.push<gf::PointCloud>("cloud", wall_cloud(), 1);
  EXPECT_THROW(node.run(), std::runtime_error);
}

TEST(TofVarianceFilterNode, FiltersAndRefusesAnUnorganizedCloudNamingThePort) {
  {
    auto node = runner("tof_variance_filter");
    node.params("{frames: 3, max_sigma: 0.01}");
    for (int t = 1; t <= 3; ++t) node.push<gf::PointCloud>("cloud", wall_cloud(t == 3 ? 1.2 : 1.0), t);
    const auto r = node.run();
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(node.outputs("cloud").size(), 3u);
    // The third frame moved the wall by 20 cm: every pixel's window mixes two depths, dropped.
    const auto& last = node.outputs("cloud")[2].get<gf::PointCloud>();
    EXPECT_FALSE(std::isfinite(last.cloud.points[1000].z));
    EXPECT_TRUE(std::isfinite(node.outputs("cloud")[1].get<gf::PointCloud>().cloud.points[1000].z));
  }
  {
    auto node = runner("tof_variance_filter");
    gf::PointCloud flat = wall_cloud();
    flat.cloud.width = std::uint32_t(flat.cloud.size());
    flat.cloud.height = 1;
    node.push<gf::PointCloud>("cloud", flat, 1);
    const auto r = node.run();
    EXPECT_FALSE(r.ok);
    EXPECT_TRUE(contains(r.error, "tof_variance_filter")) << r.error;
    EXPECT_TRUE(contains(r.error, "input 'cloud'")) << r.error;
    EXPECT_TRUE(contains(r.error, "organized")) << r.error;
  }
}

// Frames further apart than max_gap_ms start the window again: the wall 20 cm nearer after a
// 1 s gap is the new depth, not a window mixing both (dropped), as it is without the gap rule.
TEST(TofVarianceFilterNode, AGapInTheFramesStartsTheWindowAgain) {
  for (const char* gap : {"0", "50"}) {
    auto node = runner("tof_variance_filter");
    node.params(std::string("{frames: 3, max_sigma: 0.01, max_gap_ms: ") + gap + "}");
    node.push<gf::PointCloud>("cloud", wall_cloud(1.0), 0);
    node.push<gf::PointCloud>("cloud", wall_cloud(1.0), 33'000'000);
    node.push<gf::PointCloud>("cloud", wall_cloud(1.2), 1'033'000'000);
    const auto r = node.run();
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(node.outputs("cloud").size(), 3u);
    const float z = node.outputs("cloud")[2].get<gf::PointCloud>().cloud.points[1000].z;
    if (std::string(gap) == "0") {
      EXPECT_FALSE(std::isfinite(z));
    } else {
      EXPECT_NEAR(z, wall_cloud(1.2).cloud.points[1000].z, 1e-5);  // the new frame as it came
    }
  }
}

// ------------------------------------------------------------------ tof_to_camera (in a graph: it needs frames)
gf::CameraModel lab_camera(int w = 640, int h = 480) {
  gf::CameraModel c;
  c.width = w, c.height = h;
  c.fx = c.fy = 659.4;
  c.cx = (w - 1) / 2.0, c.cy = (h - 1) / 2.0;
  return c;
}

struct Scene {
  gf::PointCloud cloud;
  gf::Image image;
};
Scene g_scene;
std::mutex g_mu;
std::vector<gf::DepthImage> g_depth;

class SceneSource : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("emits g_scene once");
    c.output<gf::PointCloud>("cloud", "");
    c.output<gf::Image>("image", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    if (ctx.invocation() > 0) return ctx.close();
    ctx.emit("cloud", g_scene.cloud);
    ctx.emit("image", g_scene.image);
  }
};

class DepthProbe : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("keeps the depth images");
    c.input<gf::DepthImage>("depth", "");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    std::lock_guard<std::mutex> l(g_mu);
    g_depth.push_back(ctx.in<gf::DepthImage>("depth"));
  }
};

struct GraphRun {
  bool loaded = false;
  std::string load_errors;
  gf::RunResult result;
};

// The rig of plugins/sim/scenes/handover.xml: the ToF 6 cm along the lab camera's x, the cloud's
// origin 2 cm in front of the ToF's lens.
GraphRun run_to_camera(const std::string& params, const std::string& frames =
                                                 "  - {parent: lab_optical, child: tof_optical_origin, translation: [0.06, 0, 0.02], "
                                                 "quaternion: [0, 0, 0, 1]}\n") {
  static gf::PluginRegistry reg;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<std::string> errors;
    reg.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
    reg.add_builtin({"tof_scene_source", &SceneSource::describe, &gf::create_node<SceneSource>});
    reg.add_builtin({"tof_depth_probe", &DepthProbe::describe, &gf::create_node<DepthProbe>});
  });
  g_depth.clear();
  const std::string text = R"(
graph: tof_to_camera_test
nodes:
  src: {type: tof_scene_source}
  to_lab: {type: tof_to_camera, params: )" + params + R"(}
  probe: {type: tof_depth_probe}
edges:
  - src.cloud -> to_lab.cloud
  - src.image -> to_lab.image
  - to_lab.depth -> probe.depth
frames:
)" + frames;
  GraphRun r;
  const auto g = gf::load_graph_text(text, "tof_to_camera_test.yaml", reg);
  for (const auto& d : g.diagnostics)
    if (d.severity == gf::Diagnostic::Severity::Error) r.load_errors += d.str() + "\n";
  if (!g.ok()) return r;
  r.loaded = true;
  gf::RunOptions opt;
  opt.threads = 1;
  opt.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
  r.result = gf::run_graph(*g.model, opt);
  return r;
}

Scene plate_scene(gf::CameraModel cam) {
  Scene s;
  // A plate at 0.8 m straight ahead of the lab camera (in the ToF frame 6 cm to -x), a wall at 1.5 m.
  s.cloud = tof_test::tof_cloud({tof_test::plate(0.8, -0.16, 0.04, -0.08, 0.08), tof_test::plate(1.5, -9, 9, -9, 9)});
  s.image.mat = cv::Mat::zeros(480, 640, CV_8U);
  s.image.encoding = "mono8";
  s.image.frame_id = "lab_optical";
  s.image.camera = cam;
  return s;
}

TEST(TofToCameraNode, TheDepthIsRegisteredToTheLabImageWithItsModelAndFrame) {
  g_scene = plate_scene(lab_camera());
  const GraphRun r = run_to_camera("{cell: 10}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_depth.size(), 1u);
  const auto& d = g_depth[0];
  EXPECT_EQ(d.frame_id, "lab_optical");
  ASSERT_TRUE(d.camera);
  EXPECT_DOUBLE_EQ(d.camera->fx, 659.4);
  EXPECT_EQ(d.depth.size(), cv::Size(640, 480));
  EXPECT_NEAR(d.depth.at<float>(240, 320), 0.8, 1e-4) << "the plate, straight ahead";
}

TEST(TofToCameraNode, AMissingTransformAndAWrongSizeCalibrationAreClearErrors) {
  g_scene = plate_scene(lab_camera());
  GraphRun r = run_to_camera("{cell: 10}", "  - {parent: lab_optical, child: other, translation: [0, 0, 0], quaternion: [0, 0, 0, 1]}\n");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  EXPECT_FALSE(r.result.ok);
  EXPECT_TRUE(contains(r.result.error, "to_lab")) << r.result.error;
  EXPECT_TRUE(contains(r.result.error, "tof_optical_origin")) << r.result.error;
  EXPECT_TRUE(contains(r.result.error, "lab_optical")) << r.result.error;

  g_scene = plate_scene(lab_camera(1280, 960));  // a calibration of another resolution
  r = run_to_camera("{cell: 10}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  EXPECT_FALSE(r.result.ok);
  EXPECT_TRUE(contains(r.result.error, "input 'image'")) << r.result.error;
  EXPECT_TRUE(contains(r.result.error, "1280x960")) << r.result.error;
}

TEST(TofToCameraNode, AnEmptyCloudGivesAllNaNAndTheCameraParameterStandsInForTheImage) {
  g_scene = plate_scene(lab_camera());
  g_scene.cloud = gf::PointCloud{{}, "tof_optical_origin"};
  g_scene.image.camera.reset();
  const GraphRun r = run_to_camera("{cell: 10, camera: [640, 480, 659.4, 659.4, 319.5, 239.5]}");
  ASSERT_TRUE(r.loaded) << r.load_errors;
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(g_depth.size(), 1u);
  EXPECT_EQ(cv::countNonZero(g_depth[0].depth == g_depth[0].depth), 0);
  ASSERT_TRUE(g_depth[0].camera);
  EXPECT_EQ(g_depth[0].camera->width, 640);

  const GraphRun bad = run_to_camera("{cell: 10, camera: [640, 480, 659.4]}");
  EXPECT_FALSE(bad.loaded);
  EXPECT_TRUE(contains(bad.load_errors, "camera")) << bad.load_errors;
}

}  // namespace
