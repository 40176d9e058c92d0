// Whole graphs with ROS around them: tf lookups at packet timestamps, a rosbag played into a
// graph, and what goes wrong (no master, a topic of another type, a silent topic).
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "graspflow/runtime.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "ros_fixture.hpp"

namespace graspflow::rostest {
namespace {

struct Registry {
  PluginRegistry registry;
  Registry() {
    std::vector<std::string> errors;
    registry.load_library(std::string(GRASPFLOW_PLUGIN_DIR) + "/libgraspflow_ros.so", errors);
    registry.load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
    for (const auto& e : errors) ADD_FAILURE() << e;
  }
};

std::string all(const LoadedGraph& g) {
  std::string s;
  for (const auto& d : g.diagnostics) s += d.str() + "\n";
  return s;
}

// /tf_static world -> base, /tf base -> tool (x = t - 100 s), the graph's own tool -> camera:
// world -> camera at 100.2, 100.4, 100.6 s is x 1.2, 1.4, 1.6 m.
TEST_F(RosTest, TfIsLookedUpAtThePacketTimestamp) {
  RosPeer& tf = peer({GRASPFLOW_ROS_TEST_PEER, "pub-tf"});
  Registry reg;
  const auto g = load_graph_text(
      "resources: {tf: {type: ros_tf, params: {lookup_timeout_s: 5}}}\n"
      "nodes:\n"
      "  src: {type: counter, params: {count: 3, start_ns: 100200000000, step_ns: 200000000}}\n"
      "  probe: {type: frame_probe, params: {target: world, source: camera}}\n"
      "edges: [src.value -> probe.in]\n"
      "frames:\n"
      "  - {tf: tf}\n"
      "  - {parent: tool, child: camera, translation: [0, 0.5, 0]}\n",
      "tf.yaml", reg.registry);
  ASSERT_TRUE(g.ok()) << all(g);
  const RunResult r = run_graph(*g.model);
  ASSERT_TRUE(r.ok) << r.error << "\n" << tf.output();
  const auto& x = r.report.metrics.at("probe_x");
  EXPECT_EQ(x.count, 3);
  EXPECT_NEAR(x.min, 1.2, 1e-9);
  EXPECT_NEAR(x.max, 1.6, 1e-9);
  EXPECT_NEAR(x.mean, 1.4, 1e-9);
  EXPECT_NEAR(r.report.metrics.at("probe_y").mean, 0.5, 1e-9);
}

TEST_F(RosTest, TfWithoutTheFrameIsTheLookingNodesError) {
  Registry reg;
  const auto g = load_graph_text(
      "resources: {tf: {type: ros_tf}}\n"
      "nodes: {src: {type: counter, params: {count: 1}}, probe: {type: frame_probe, params: {target: world, source: nowhere}}}\n"
      "edges: [src.value -> probe.in]\nframes: [{tf: tf}]\n",
      "tf.yaml", reg.registry);
  ASSERT_TRUE(g.ok()) << all(g);
  const RunResult r = run_graph(*g.model);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no transform between frames 'world' and 'nowhere'"), std::string::npos) << r.error;
}

// `rosbag record` of five joint states (header stamps 10..14 s, sent 10 ms apart), then
// `rosbag play` into a graph that reads the topic to its end (end_after_s).
TEST_F(RosTest, RosbagPlayIntoAGraph) {
  const std::string bag_path = master_.home() + "/arm.bag";
  {
    RosPeer& record = peer({"rosbag", "record", "-q", "-O", bag_path, "/arm/joint_states"});
    RosPeer& pub = peer({GRASPFLOW_ROS_TEST_PEER, "pub-joints", "/arm/joint_states", "5"});
    ASSERT_TRUE(pub.wait_exit(20s)) << pub.output();
    ASSERT_EQ(pub.exit_code(), 0) << record.output();
    record.stop();  // SIGINT: the recorder closes the bag
    ASSERT_TRUE(std::filesystem::exists(bag_path)) << record.output();
  }
  RosPeer& play = peer({"rosbag", "play", "-q", "--wait-for-subscribers", bag_path});
  auto r = runner("ros_joint_state");
  r.params("{topic: /arm/joint_states, queue_size: 10, end_after_s: 1.0}");
  const auto result = r.run();
  ASSERT_TRUE(result.ok) << result.error << "\n" << play.output();
  const auto& out = r.outputs("arm");
  ASSERT_EQ(out.size(), 5u) << play.output();
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(out[static_cast<std::size_t>(i)].timestamp(), (10 + i) * 1000000000LL);
    EXPECT_DOUBLE_EQ(out[static_cast<std::size_t>(i)].get<ArmState>().q[1], -0.1 * i);
  }
  EXPECT_TRUE(play.wait_exit(10s)) << play.output();
}

TEST_F(RosTest, TopicOfAnotherTypeIsNamedWithBothTypes) {
  latched("/kinect/rgb/image_raw", "std_msgs/String", "{data: not an image}");
  auto r = runner("ros_image");
  r.params("{topic: /kinect/rgb/image_raw, camera_info: none, timeout_s: 8}").frames(1);
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = r.run();
  ASSERT_FALSE(result.ok);
  EXPECT_NE(result.error.find("topic '/kinect/rgb/image_raw' is published as 'std_msgs/String', node 'node' (ros_image) "
                              "expects 'sensor_msgs/Image'"),
            std::string::npos)
      << result.error;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 6s);
}

TEST_F(RosTest, SilentTopicTimesOutNamingIt) {
  auto r = runner("ros_joint_state");
  r.params("{topic: /quiet/joint_states, timeout_s: 0.5}").frames(1);
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = r.run();
  ASSERT_FALSE(result.ok);
  EXPECT_NE(result.error.find("no message on topic '/quiet/joint_states' (sensor_msgs/JointState) for 0.5 s (timeout_s)"),
            std::string::npos)
      << result.error;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
}

TEST(RosNoMaster, UnreachableMasterIsAnErrorNamingItsUri) {
  const std::string uri = "http://127.0.0.1:" + std::to_string(test_support::free_loopback_port()) + "/";
  setenv("ROS_MASTER_URI", uri.c_str(), 1);
  for (const std::string type : {"ros_joint_state", "ros_pose_publisher"}) {
    graspflow::testing::NodeRunner r(type, {GRASPFLOW_PLUGIN_DIR});
    r.params("{master_timeout_s: 1}");
    if (type == "ros_pose_publisher") r.push<GraspTargets>("poses", GraspTargets{}, 1);
    else r.frames(1);
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = r.run();
    ASSERT_FALSE(result.ok) << type;
    EXPECT_NE(result.error.find("ROS master " + uri + " (ROS_MASTER_URI) is not reachable"), std::string::npos) << result.error;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s) << type;
  }
}

}  // namespace
}  // namespace graspflow::rostest
