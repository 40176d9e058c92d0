// Frames: translation + rpy and quaternion entries give the right transforms (checked on points
// worked out by hand), lookups across branches of the tree, calibration files.
#include <cmath>
#include <filesystem>
#include <fstream>

#include "loader_support.hpp"

namespace graspflow::test {
namespace {

// A valid graph with the given `frames:` list.
FrameTree frames_of(const std::string& frames) {
  const auto g = load_text("nodes: {src: {type: counter}, sink: {type: record}}\nedges: [src.value -> sink.in]\nframes:\n" +
                           frames);
  if (!g.ok()) throw std::runtime_error("graph did not load:\n" + all_diagnostics(g));
  return g.model->frames;
}

void expect_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_LT((got - want).norm(), 1e-9) << "got " << got.transpose() << ", want " << want.transpose();
}

TEST(Frames, TranslationAndYaw) {
  const auto t = frames_of("  - {parent: world, child: base, translation: [1, 2, 3], rpy: [0, 0, 1.5707963267948966]}\n");
  // Yaw 90 degrees: the base's x axis is the world's y axis.
  expect_near(t.lookup("world", "base") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 3, 3));
  expect_near(t.lookup("base", "world") * Eigen::Vector3d(1, 3, 3), Eigen::Vector3d(1, 0, 0));
}

TEST(Frames, RollPitchYawAreFixedAxes) {
  // R = Rz(yaw) * Ry(pitch) * Rx(roll), as in URDF.
  const auto roll = frames_of("  - {parent: w, child: r, rpy: [1.5707963267948966, 0, 0]}\n");
  expect_near(roll.lookup("w", "r") * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
  const auto pitch = frames_of("  - {parent: w, child: p, rpy: [0, 1.5707963267948966, 0]}\n");
  expect_near(pitch.lookup("w", "p") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1));
  // Roll then yaw (both 90 degrees): y -> z (roll), z stays z under yaw.
  const auto both = frames_of("  - {parent: w, child: b, rpy: [1.5707963267948966, 0, 1.5707963267948966]}\n");
  expect_near(both.lookup("w", "b") * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
  expect_near(both.lookup("w", "b") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
}

TEST(Frames, QuaternionIsXyzw) {
  const double s = std::sqrt(0.5);
  const auto t = frames_of("  - {parent: world, child: cam, translation: [0, 0, 1], quaternion: [0, 0, " +
                           std::to_string(s) + ", " + std::to_string(s) + "]}\n");
  expect_near(t.lookup("world", "cam") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1));
  // Not normalized: [0, 0, 2, 2] is the same rotation.
  const auto u = frames_of("  - {parent: world, child: cam, quaternion: [0, 0, 2, 2]}\n");
  expect_near(u.lookup("world", "cam") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
}

TEST(Frames, LookupBetweenTwoBranches) {
  // world -> base_link -> camera (looking down) and world -> table -> cube.
  const auto t = frames_of(
      "  - {parent: world, child: base_link, translation: [0, 0, 1]}\n"
      "  - {parent: base_link, child: camera, translation: [0.4, 0, 0], rpy: [3.141592653589793, 0, 0]}\n"
      "  - {parent: world, child: table, translation: [1, 0, 0]}\n"
      "  - {parent: table, child: cube, translation: [0, 0.5, 0.8]}\n");
  // The cube's origin is at (1, 0.5, 0.8) in the world, the camera at (0.4, 0, 1) with y and z
  // flipped: in the camera, the cube is at (0.6, -0.5, 0.2).
  expect_near(t.lookup("camera", "cube") * Eigen::Vector3d::Zero(), Eigen::Vector3d(0.6, -0.5, 0.2));
  expect_near(t.lookup("cube", "camera") * Eigen::Vector3d(0.6, -0.5, 0.2), Eigen::Vector3d::Zero());
  // A point 10 cm above the cube (cube z is world z).
  expect_near(t.lookup("camera", "cube") * Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0.6, -0.5, 0.1));
  EXPECT_TRUE(t.lookup("table", "table").isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Frames, UnconnectedFramesHaveNoTransform) {
  const auto t = frames_of("  - {parent: a, child: b}\n  - {parent: c, child: d}\n");
  EXPECT_FALSE(t.find("b", "d").has_value());
  EXPECT_THROW(t.lookup("b", "d"), FrameError);
}

TEST(Frames, FromCalibrationFile) {
  const auto g = load_graph_file(graphs_dir() + "/valid/hand_eye.yaml", test_registry());
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  // tool0_T_camera: 90 degrees about z and 5 cm along z.
  expect_near(g.model->frames.lookup("tool0", "camera") * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0.05));
}

TEST(Frames, CalibrationFileMustHoldARigidTransform) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "graspflow_frames";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scaled.yml") << "%YAML:1.0\n---\nT: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
                                        "   data: [ 2., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]\n";
  const auto g = load_text(
      "nodes: {src: {type: counter}, sink: {type: record}}\nedges: [src.value -> sink.in]\n"
      "frames: [{parent: tool0, child: camera, file: scaled.yml}, {parent: a, child: b, file: scaled.yml, key: H}]\n",
      {}, dir.string());
  ASSERT_EQ(g.diagnostics.size(), 2u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].message, "frame file 'scaled.yml': 'T' is not a rigid transform");
  EXPECT_EQ(g.diagnostics[1].message, "frame file 'scaled.yml' has no 4x4 matrix 'H'");
}

// Each bad calibration file is reported at its `file:` value, so an editor jumps to the entry.
TEST(Frames, BadCalibrationFilesAreErrorsAtTheirEntry) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "graspflow_frames_at";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scaled.yml") << "%YAML:1.0\n---\nT: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
                                        "   data: [ 2., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]\n";
  std::ofstream(dir / "broken.yml") << "%YAML:1.0\n---\nT: !!opencv-matrix\n   rows: 4\n   cols: [4\n";
  const auto g = load_text(
      "nodes: {src: {type: counter}, sink: {type: record}}\nedges: [src.value -> sink.in]\nframes:\n"
      "  - {parent: tool0, child: camera, file: missing.yml}\n"
      "  - {parent: a, child: b, file: scaled.yml, key: H}\n"
      "  - {parent: c, child: d, file: scaled.yml}\n"
      "  - {parent: e, child: f, file: broken.yml}\n",
      {}, dir.string());
  ASSERT_EQ(g.diagnostics.size(), 4u) << all_diagnostics(g);
  EXPECT_EQ(g.diagnostics[0].str(), "test.yaml:4:42: error: frame file 'missing.yml' not found (looked for " +
                                        (dir / "missing.yml").string() + ")");
  EXPECT_EQ(g.diagnostics[1].str(), "test.yaml:5:33: error: frame file 'scaled.yml' has no 4x4 matrix 'H'");
  EXPECT_EQ(g.diagnostics[2].str(), "test.yaml:6:33: error: frame file 'scaled.yml': 'T' is not a rigid transform");
  EXPECT_EQ(g.diagnostics[3].str().rfind("test.yaml:7:33: error: frame file 'broken.yml' cannot be read: ", 0), 0u)
      << g.diagnostics[3].str();
}

TEST(Frames, ErrorsInSeveralEntriesAreAllReported) {
  const auto g = load_text(
      "nodes: {src: {type: counter}, sink: {type: record}}\nedges: [src.value -> sink.in]\nframes:\n"
      "  - {parent: world, child: e}\n"
      "  - {parent: world, child: a, translation: [0, 0]}\n"
      "  - {parent: world, child: b, rpy: [0, 0, 0], quaternion: [0, 0, 0, 1]}\n"
      "  - {parent: world, child: c, quaternion: [0, 0, 0, 0]}\n"
      "  - {parent: table, child: e}\n"
      "  - {parent: world, chld: d}\n");
  std::vector<std::string> got;
  for (const auto& d : g.diagnostics) got.push_back(d.str());
  EXPECT_EQ(got, (std::vector<std::string>{
                     "test.yaml:5:44: error: frame 'translation' must be a list of 3 numbers [x, y, z], got 2",
                     "test.yaml:6:59: error: frame: give 'rpy' or 'quaternion', not both",
                     "test.yaml:7:43: error: frame 'quaternion' has zero length",
                     "test.yaml:8:28: error: frame 'e' already has parent 'world'",
                     "test.yaml:9:5: error: frame entry needs 'parent' and 'child' frame names",
                     "test.yaml:9:21: error: frame: unknown key 'chld' (did you mean 'child'?); allowed: parent, child, "
                     "translation, rpy, quaternion, file, key",
                 }));
}

// `- {tf: RESOURCE}`: a resource's changing transforms join the static chains at their roots, and
// nodes look them up at the packet's timestamp.
TEST(Frames, TfSourceIsLookedUpAtThePacketTimestamp) {
  // tool moves along world x at 1e-9 m per ns: counter timestamps 0, 1e6, 2e6 ns -> x 0, 1, 2 mm.
  const auto g = load_text(
      "resources: {tf: {type: moving_tf, params: {parent: world, child: tool, speed: 1.0e-9}}}\n"
      "nodes: {src: {type: counter, params: {count: 3}}, probe: {type: frame_probe, params: {target: world, source: camera}}}\n"
      "edges: [src.value -> probe.in]\n"
      "frames:\n"
      "  - {tf: tf}\n"
      "  - {parent: tool, child: camera, translation: [0, 0.5, 0]}\n");
  ASSERT_TRUE(g.ok()) << all_diagnostics(g);
  ASSERT_EQ(g.model->tf_sources.size(), 1u);
  // The static part alone cannot answer: the graph model holds no dynamic source.
  EXPECT_FALSE(g.model->frames.find("world", "camera").has_value());
  const RunResult r = run_graph(*g.model);
  ASSERT_TRUE(r.ok) << r.error;
  const auto& x = r.report.metrics.at("probe_x");
  EXPECT_EQ(x.count, 3);
  EXPECT_NEAR(x.min, 0.0, 1e-12);
  EXPECT_NEAR(x.max, 0.002, 1e-12);
  EXPECT_NEAR(x.mean, 0.001, 1e-12);
  EXPECT_NEAR(r.report.metrics.at("probe_y").mean, 0.5, 1e-12);
}

TEST(Frames, TfEntryMustNameAResourceThatProvidesTransforms) {
  const auto g = load_text(
      "resources: {tf: {type: moving_tf}, box: {type: store}}\n"
      "nodes: {src: {type: counter}, sink: {type: record}}\nedges: [src.value -> sink.in]\nframes:\n"
      "  - {tf: tff}\n"
      "  - {tf: box}\n"
      "  - {tf: tf, parent: a}\n");
  std::vector<std::string> got;
  for (const auto& d : g.diagnostics) got.push_back(d.str());
  ASSERT_EQ(got.size(), 3u) << all_diagnostics(g);
  EXPECT_EQ(got[0], "test.yaml:5:10: error: frame 'tf': unknown resource 'tff' (did you mean 'tf'?)");
  EXPECT_EQ(got[1].rfind("test.yaml:6:10: error: frame 'tf': resource 'box' (type 'store') provides ", 0), 0u) << got[1];
  EXPECT_NE(got[1].find("not transforms (graspflow::TransformSource)"), std::string::npos) << got[1];
  EXPECT_EQ(got[2].rfind("test.yaml:7:14: error: frame: unknown key 'parent'", 0), 0u) << got[2];
}

}  // namespace
}  // namespace graspflow::test
