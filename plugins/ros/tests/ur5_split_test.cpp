// The UR5 + Kinect SIFT graph (graphs/ur5_kinect_sift.yaml) split into two processes on one
// machine over loopback: `cell` (the simulated world with the Kinect, the arm and the grasp
// outcome) and `main` (SIFT, recognition, pixel -> base_link, the error against truth). The same
// located cube and grasp success as in one process; the cell process dying mid-run ends the
// perception process cleanly, reporting what it lost.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "ros_fixture.hpp"

namespace graspflow::rostest {
namespace {

const std::string kGraph = std::string(GRASPFLOW_SOURCE_DIR) + "/graphs/ur5_kinect_sift.yaml";

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "graspflow_ur5split_" + name; }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

// The first located cube (base_link, m) in a results file of the graph (json_writer lines).
std::vector<double> first_located(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("objects")) continue;
    for (const auto& o : j["objects"]["objects"])
      if (o.value("metric", false)) return o["pose"]["translation"].get<std::vector<double>>();
  }
  return {};
}

class Ur5Split : public RosTest {
 protected:
  std::vector<std::string> cli(const std::string& process, const std::string& tag) {
    std::vector<std::string> argv = {GRASPFLOW_CLI, "--plugin-path", GRASPFLOW_PLUGIN_DIR, "run", kGraph, "-q",
                                     "--report", temp_path(tag + ".json"), "--set", "draw.path=" + temp_path(tag + ".png"),
                                     "--set", "results=" + temp_path(tag + ".jsonl")};
    if (!process.empty()) argv.insert(argv.end(), {"--process", process});
    return argv;
  }
};

TEST_F(Ur5Split, TwoProcessesLocateTheCubeAndLiftItAsOneDoes) {
  RosPeer& whole = peer(cli("", "whole"));
  ASSERT_TRUE(whole.wait_exit(120s)) << whole.output();
  ASSERT_EQ(whole.exit_code(), 0) << whole.output();
  RosPeer& main = peer(cli("main", "main"));
  RosPeer& cell = peer(cli("cell", "cell"));
  ASSERT_TRUE(cell.wait_exit(120s)) << cell.output();
  ASSERT_TRUE(main.wait_exit(30s)) << main.output();
  ASSERT_EQ(cell.exit_code(), 0) << cell.output();
  ASSERT_EQ(main.exit_code(), 0) << main.output();

  const auto w = read_json(temp_path("whole.json")), c = read_json(temp_path("cell.json")), m = read_json(temp_path("main.json"));
  // The arm and the outcome ran in the cell process, the perception in main.
  EXPECT_TRUE(c["nodes"].contains("arm") && !c["nodes"].contains("sift")) << c["nodes"].dump();
  EXPECT_TRUE(m["nodes"].contains("sift") && !m["nodes"].contains("arm")) << m["nodes"].dump();
  EXPECT_EQ(c["metrics"]["grasp_success"]["mean"].get<double>(), 1.0);
  EXPECT_EQ(w["metrics"]["grasp_success"]["mean"].get<double>(), 1.0);
  // The cube located in the first frames (at rest, before the arm is in view) is the same.
  const auto a = first_located(temp_path("whole.jsonl")), b = first_located(temp_path("main.jsonl"));
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-4) << i;
  EXPECT_LT(m["metrics"]["position_error_mm"]["min"].get<double>(), 1.0);
  // Every frame of the Kinect reached the perception process (block edges: nothing dropped).
  EXPECT_EQ(m["metrics"]["located"]["count"].get<int>(), 120) << m["metrics"].dump();
}

TEST_F(Ur5Split, TheCellProcessDyingEndsThePerceptionCleanly) {
  RosPeer& main = peer(cli("main", "main2"));
  RosPeer& cell = peer(cli("cell", "cell2"));
  RosPeer& echo = peer({"rostopic", "echo", "-n", "1", "/graspflow/ur5_kinect_sift/kinect/image/ack"});
  ASSERT_TRUE(echo.wait_exit(60s)) << echo.output() << cell.output();
  cell.kill_now();  // the arm's process dies mid-run (a real UR's watchdog then stops the arm)
  ASSERT_TRUE(main.wait_exit(30s)) << main.output();
  EXPECT_EQ(main.exit_code(), 0) << main.output();
  EXPECT_NE(main.output().find("sender of topic '/graspflow/ur5_kinect_sift/kinect/image' lost before the end of its stream"),
            std::string::npos)
      << main.output();
  EXPECT_NE(main.output().find("receiver of topic '/graspflow/ur5_kinect_sift/locate/targets' lost"), std::string::npos)
      << main.output();
}

TEST_F(Ur5Split, InterruptingTheCellProcessStopsTheArmCleanly) {
  RosPeer& main = peer(cli("main", "main3"));
  RosPeer& cell = peer(cli("cell", "cell3"));
  RosPeer& echo = peer({"rostopic", "echo", "-n", "1", "/graspflow/ur5_kinect_sift/kinect/image/ack"});
  ASSERT_TRUE(echo.wait_exit(60s)) << echo.output() << cell.output();
  cell.interrupt();  // Ctrl-C: the sources stop, the arm's stop() makes it safe, the process reports
  ASSERT_TRUE(cell.wait_exit(60s)) << cell.output();
  EXPECT_EQ(cell.exit_code(), 130) << cell.output();
  EXPECT_NE(cell.output().find("interrupted; stopped cleanly"), std::string::npos) << cell.output();
  ASSERT_TRUE(main.wait_exit(30s)) << main.output();
  EXPECT_EQ(main.exit_code(), 0) << main.output();
}

// The real-camera override (cells/ur5_camera_kinect2.yaml): a run's Kinect images and depth,
// recorded and played back under kinect2_bridge's topic names, locate the cube where the
// simulator run does.
TEST_F(Ur5Split, Kinect2BridgeTopicsLocateTheCubeAsTheSimulatorDoes) {
  const std::string bag = temp_path("kinect.bag");
  std::remove(bag.c_str());
  auto sim = cli("", "sim");
  sim.insert(sim.end(), {"--set", "kinect.count=10", "--record", bag, "--record-port", "kinect.image", "--record-port",
                         "kinect.depth"});
  RosPeer& rec = peer(sim);
  ASSERT_TRUE(rec.wait_exit(120s)) << rec.output();
  ASSERT_EQ(rec.exit_code(), 0) << rec.output();
  auto real = cli("", "kinect2");
  real.insert(real.end(), {"--set", "camera=kinect2", "--set", "robot=ideal", "--set", "kinect.end_after_s=2"});
  RosPeer& graph = peer(real);
  const std::string from = "/graspflow/ur5_kinect_sift/kinect/";
  // Only what the bridge publishes (--wait-for-subscribers waits for every topic played).
  RosPeer& play = peer({"rosbag", "play", "-q", "--wait-for-subscribers", bag, "--topics", from + "image",
                        from + "image/camera_info", from + "depth", from + "image:=/kinect2/qhd/image_color_rect",
                        from + "image/camera_info:=/kinect2/qhd/camera_info", from + "depth:=/kinect2/qhd/image_depth_rect"});
  ASSERT_TRUE(graph.wait_exit(60s)) << graph.output() << play.output();
  ASSERT_EQ(graph.exit_code(), 0) << graph.output();
  const auto a = first_located(temp_path("sim.jsonl")), b = first_located(temp_path("kinect2.jsonl"));
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u) << graph.output();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-4) << i;
}

}  // namespace
}  // namespace graspflow::rostest
