// The ur5_kinect graphs on a folder of recorded frames (camera=files, docs/setups/ur5_kinect.md):
// a few frames of the simulated Kinect recorded by graphs/ur5_kinect_record.yaml, replayed through
// the shipped SIFT and HSV graphs without ground truth and with the ideal arm, must locate the wood
// cube where the same graphs locate it on the simulator; a missing or empty folder is an error
// that names it. Everything goes through the `graspflow` CLI, as a user runs it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "shell_run.hpp"
#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"

namespace gf = graspflow;
namespace fs = std::filesystem;
using graspflow::test_support::shell;

namespace {

const std::string kGraphs = std::string(GRASPFLOW_SOURCE_DIR) + "/graphs";
constexpr int kFrames = 3;  // the cube rests in all of them: the ideal arm moves no physics

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// The recordings and outputs of a test process go with it.
const fs::path& work_dir() { return graspflow::test_support::process_work_dir("gf_ur5_files"); }

// The folder a user makes with the record graph and the camera_info copy (the two commands of the
// setup guide); recorded once for all tests.
const fs::path& recording() {
  static const fs::path rec = [] {
    const fs::path r = work_dir() / "rec";
    const auto run = shell(std::string(GRASPFLOW_CLI) + " run " + q(kGraphs + "/ur5_kinect_record.yaml") +
                           " -q --set out=" + q(r) + " --set kinect.count=" + std::to_string(kFrames));
    EXPECT_EQ(run.status, 0) << run.output;
    fs::copy_file(kGraphs + "/calibration/ur5_kinect_sim_camera_info.yaml", r / "camera_info.yaml");
    return r;
  }();
  return rec;
}

struct Located {
  double u = NAN, v = NAN;  // the recogniser's / centroid's pixel
  double x = NAN, y = NAN, z = NAN;  // base_link, m
};

// The wood cube per frame from the graph's `results` JSON lines (nullopt: not located).
std::vector<std::optional<Located>> read_results(const fs::path& file) {
  std::vector<std::optional<Located>> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    std::optional<Located> found;
    if (j.contains("objects"))
      for (const auto& o : j["objects"]["objects"])
        if (o["id"] == "wood_cube" && o["pixel"].is_array()) {
          const auto& t = o["pose"]["translation"];
          found = Located{o["pixel"][0], o["pixel"][1], t[0], t[1], t[2]};
        }
    out.push_back(found);
  }
  return out;
}

// One run of a shipped graph through the CLI: its results, its report and what it printed.
struct GraphRun {
  int status = -1;
  std::string output;
  std::vector<std::optional<Located>> located;
  nlohmann::json report;
};

GraphRun run_graph(const std::string& graph, const std::string& tag, const std::string& sets) {
  const fs::path results = work_dir() / (tag + ".jsonl"), report = work_dir() / (tag + "_report.json");
  const auto r = shell(std::string(GRASPFLOW_CLI) + " run " + q(kGraphs + "/" + graph + ".yaml") + " -q --report " +
                       q(report) + " --set robot=ideal --set results=" + q(results) + " --set draw.path=" +
                       q(work_dir() / (tag + ".png")) + " " + sets);
  GraphRun g{r.status, r.output, {}, {}};
  if (fs::exists(results)) g.located = read_results(results);
  if (std::ifstream in(report); in) g.report = nlohmann::json::parse(in, nullptr, false);
  return g;
}

bool has_metric(const GraphRun& r, const std::string& name) {
  return r.report.is_object() && r.report.contains("metrics") && r.report["metrics"].contains(name);
}

// The graph on the simulator and on the recording of the same frames: the colour PNGs are
// lossless, so the recogniser's pixel must be the same; the depth is stored in whole millimetres,
// which moves the window median by at most 0.5 mm along the viewing ray, i.e. the located centre
// by 0.5 mm x |ray| / z (under 0.6 mm anywhere in this view) - 1 mm leaves room for nothing else.
void expect_same_on_files_as_on_sim(const std::string& graph) {
  const GraphRun sim = run_graph(graph, graph + "_sim", "--set kinect.count=" + std::to_string(kFrames));
  ASSERT_EQ(sim.status, 0) << sim.output;
  const GraphRun files =
      run_graph(graph, graph + "_files", "--set camera=files --set frames=" + q(recording()) + " --set truth=none");
  ASSERT_EQ(files.status, 0) << files.output;
  ASSERT_EQ(sim.located.size(), std::size_t(kFrames)) << sim.output;
  ASSERT_EQ(files.located.size(), std::size_t(kFrames)) << files.output;

  // truth=none took the evaluation out; on the sim it is in.
  EXPECT_TRUE(has_metric(sim, "position_error_mm"));
  EXPECT_FALSE(has_metric(files, "position_error_mm")) << files.report.dump();
  EXPECT_FALSE(has_metric(files, "grasp_success"));

  for (int i = 0; i < kFrames; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    ASSERT_TRUE(sim.located[std::size_t(i)]) << "the sim run did not locate the cube:\n" << sim.output;
    ASSERT_TRUE(files.located[std::size_t(i)]) << "the recorded frames did not locate the cube:\n" << files.output;
    const Located &a = *sim.located[std::size_t(i)], &b = *files.located[std::size_t(i)];
    EXPECT_NEAR(a.u, b.u, 1e-6);
    EXPECT_NEAR(a.v, b.v, 1e-6);
    const double d_mm = 1000 * std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
    EXPECT_LT(d_mm, 1.0) << "sim (" << a.x << ", " << a.y << ", " << a.z << "), files (" << b.x << ", " << b.y << ", "
                         << b.z << ")";
  }
  // Same pick on the dry-run arm from both.
  EXPECT_NE(files.output.find("[arm] target 'wood_cube'"), std::string::npos) << files.output;
}

TEST(Ur5KinectFiles, RecordGraphWritesPairedFramesWithTheSimCamerasIntrinsics) {
  const fs::path& rec = recording();
  for (int i = 0; i < kFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    EXPECT_TRUE(fs::exists(rec / "rgb" / ("rgb_" + std::string(name)))) << name;
    EXPECT_TRUE(fs::exists(rec / "depth" / ("depth_" + std::string(name)))) << name;
  }
  // The shipped camera_info must be the model the sim camera gives its own images.
  gf::testing::NodeRunner cam("sim_rgbd_camera", {GRASPFLOW_PLUGIN_DIR});
  cam.resources("{world: {type: sim_world, params: {scene: '" + std::string(GRASPFLOW_SOURCE_DIR) +
                "/plugins/sim/scenes/ur5_kinect.xml'}}}")
      .params("{count: 1}");
  const auto rs = cam.run();
  ASSERT_TRUE(rs.ok) << rs.error;
  gf::testing::NodeRunner files("image_files", {GRASPFLOW_PLUGIN_DIR});
  files.params("{path: '" + (rec / "rgb").string() + "', depth_path: '" + (rec / "depth").string() +
               "', calibration: '" + (rec / "camera_info.yaml").string() + "'}");
  const auto rf = files.run();
  ASSERT_TRUE(rf.ok) << rf.error;
  ASSERT_EQ(files.outputs("image").size(), std::size_t(kFrames));
  ASSERT_EQ(files.outputs("depth").size(), std::size_t(kFrames));
  const auto& a = *cam.outputs("image").at(0).get<gf::Image>().camera;
  const auto& b = *files.outputs("image").at(0).get<gf::Image>().camera;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_NEAR(a.fx, b.fx, 1e-6);
  EXPECT_NEAR(a.fy, b.fy, 1e-6);
  EXPECT_NEAR(a.cx, b.cx, 1e-9);
  EXPECT_NEAR(a.cy, b.cy, 1e-9);
}

TEST(Ur5KinectFiles, SiftGraphLocatesTheCubeOnRecordedFramesAsOnTheSim) { expect_same_on_files_as_on_sim("ur5_kinect_sift"); }

TEST(Ur5KinectFiles, HsvGraphLocatesTheCubeOnRecordedFramesAsOnTheSim) { expect_same_on_files_as_on_sim("ur5_kinect_hsv"); }

TEST(Ur5KinectFiles, MissingOrEmptyFolderIsAnErrorNamingIt) {
  const auto run = [](const fs::path& dir) {
    return shell(std::string(GRASPFLOW_CLI) + " run " + q(kGraphs + "/ur5_kinect_sift.yaml") +
                 " -q --set camera=files --set robot=ideal --set frames=" + q(dir) + " --set results=" +
                 q(work_dir() / "none.jsonl") + " --set draw.path=" + q(work_dir() / "none.png"));
  };
  const fs::path missing = work_dir() / "no_such_recording";
  const auto r1 = run(missing);
  EXPECT_NE(r1.status, 0);
  EXPECT_NE(r1.output.find(missing.string()), std::string::npos) << r1.output;

  // A folder with its intrinsics but no frames: the image source names where it looked.
  const fs::path empty = work_dir() / "empty_recording";
  fs::create_directories(empty / "rgb");
  fs::create_directories(empty / "depth");
  fs::copy_file(kGraphs + "/calibration/ur5_kinect_sim_camera_info.yaml", empty / "camera_info.yaml");
  const auto r2 = run(empty);
  EXPECT_NE(r2.status, 0);
  EXPECT_NE(r2.output.find((empty / "rgb").string()), std::string::npos) << r2.output;
  EXPECT_EQ(r2.output.find("frames in"), std::string::npos) << "nothing ran:\n" << r2.output;
}

}  // namespace
