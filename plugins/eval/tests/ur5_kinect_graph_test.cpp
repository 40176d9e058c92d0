// The ur5_kinect graphs as shipped (graphs/ur5_kinect_{hsv,sift}.yaml), run for a few frames: the
// wood cube must be found in every frame and located within a bound derived from the geometry of
// the view, not a tuned number.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "graspflow/runtime.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"

namespace gf = graspflow;
namespace fs = std::filesystem;

namespace {

const std::string kGraphs = std::string(GRASPFLOW_SOURCE_DIR) + "/graphs";

struct View {
  double pixel_mm = 0;     // footprint of one pixel on the cube's top face
  double side_mm = 0;      // projected height of the side face the camera sees beside the top face
};

// The cell's camera and cube, from one frame of the sim camera itself.
View wood_cube_view() {
  gf::testing::NodeRunner cam("sim_rgbd_camera", {GRASPFLOW_PLUGIN_DIR});
  cam.resources("{world: {type: sim_world, params: {scene: '" + std::string(GRASPFLOW_SOURCE_DIR) +
                "/plugins/sim/scenes/ur5_kinect.xml'}}}")
      .params("{count: 1}");
  const auto r = cam.run();
  EXPECT_TRUE(r.ok) << r.error;
  const auto& gt = cam.outputs("ground_truth").at(0).get<gf::GroundTruth>();
  const auto& K = *cam.outputs("image").at(0).get<gf::Image>().camera;
  for (const auto& o : gt.objects)
    if (o.id == "wood_cube") {
      const Eigen::Vector3d c = o.pose_sensor.translation();
      const double top = c.z() - 0.5 * o.size.z();  // depth of the top face
      // Off-axis, the camera sees a strip of the side face: depth x tan(angle off the axis).
      return {top / K.fx * 1000, o.size.z() * std::hypot(c.x(), c.y()) / top * 1000};
    }
  ADD_FAILURE() << "no wood_cube in the ground truth";
  return {};
}

gf::RunReport run(const std::string& graph, int frames) {
  static gf::PluginRegistry reg;
  static bool loaded = false;
  if (!loaded) {
    std::vector<std::string> errors;
    reg.load_directories({GRASPFLOW_PLUGIN_DIR}, errors);
    EXPECT_TRUE(errors.empty());
    loaded = true;
  }
  const auto png = fs::temp_directory_path() / ("gf_" + graph + "_" + std::to_string(::getpid()) + ".png");
  const auto results = fs::path(png).replace_extension(".jsonl");
  gf::LoadOptions lo;
  lo.overrides = {"kinect.count=" + std::to_string(frames), "draw.path=" + png.string(), "results=" + results.string()};
  const auto g = gf::load_graph_file(kGraphs + "/" + graph + ".yaml", reg, lo);
  std::string diag;
  for (const auto& d : g.diagnostics) diag += d.str() + "\n";
  EXPECT_TRUE(g.ok()) << diag;
  if (!g.ok()) return {};
  gf::RunOptions ro;
  ro.on_log = [](const std::string&, gf::LogLevel, const std::string&) {};
  const auto r = gf::run_graph(*g.model, ro);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(fs::exists(png)) << "no annotated image";
  fs::remove(png);
  EXPECT_TRUE(fs::exists(results)) << "no results file";
  fs::remove(results);
  return r.report;
}

TEST(Ur5KinectGraphs, HsvLocatesTheCubeWithinItsSilhouetteBias) {
  const View v = wood_cube_view();
  const auto rep = run("ur5_kinect_hsv", 3);
  ASSERT_TRUE(rep.metrics.count("position_error_mm"));
  EXPECT_EQ(rep.metrics.at("detected").mean, 1.0);
  // The moment centroid is the silhouette's: the visible side strip can pull it by up to half the
  // strip's height; plus 2 pixels for the boundary and the depth window.
  const double bound = 0.5 * v.side_mm + 2 * v.pixel_mm;
  EXPECT_LT(rep.metrics.at("position_error_mm").max, bound) << "bound " << bound << " mm";
}

TEST(Ur5KinectGraphs, SiftLocatesTheCubeToAboutAPixel) {
  const View v = wood_cube_view();
  const auto rep = run("ur5_kinect_sift", 3);
  ASSERT_TRUE(rep.metrics.count("position_error_mm"));
  EXPECT_EQ(rep.metrics.at("detected").mean, 1.0);
  // The features lie on the top face, parallel to the image: the similarity the recogniser fits
  // is exact there, and what is left is sub-pixel feature noise and the depth noise; 2 pixels.
  const double bound = 2 * v.pixel_mm;
  EXPECT_LT(rep.metrics.at("position_error_mm").max, bound) << "bound " << bound << " mm";
}

}  // namespace
