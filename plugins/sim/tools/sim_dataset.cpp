// graspflow_sim_dataset: writes N labelled frames of a sim cell for training and benchmarks.
//
// Frame i is rendered by the plugin's own camera node in a one-node graph run through the embedding
// API (runtime.hpp), with the world randomised from seed + i, so the same seed always gives the
// same data set. Per frame:
//   NNNNNN.png         colour image (bgr8, or mono8 for a mono camera)
//   NNNNNN_depth.png   depth in millimetres, 16 bit, 0 = unknown (RGB-D cameras only)
//   NNNNNN.json        ground truth: camera model, per object id, class, poses, size, boxes, angle, visibility
//   NNNNNN.txt         darknet/YOLO labels: class cx cy w h (normalised), objects >= --min-visible
//   NNNNNN.obb.txt     the same objects' oriented boxes, the first side along the object's x axis in
//                      the image (docs/web.md "Label files": class cx cy w h angle_deg, pixels)
// and classes.txt (one class per line: the YOLO class index is the line number). A class is an
// object's id without its instance number (screw_0 ... screw_5 are all "screw"), or with
// --labels instance the id itself.
//
//   graspflow_sim_dataset --scene plugins/sim/scenes/ur5_kinect.xml --camera kinect --count 100
//       --seed 1 --pose-jitter 0.05 --yaw-jitter 180 --light-jitter 0.3 --texture-jitter 0.2 --out /tmp/ur5_set
//
// A camera on an arm shoots from the scene's initial joints, or with --arm and --shot-tcp from the
// pose a graph moves the arm to (station_pick's bin_shot_tcp / station_shot_tcp: TCP at x, y, z in
// the arm's base frame, which is the scene's world frame, pointing down, turned by yaw). --set passes
// any other parameter of the world or the camera (world.keep_apart=true, world.place=[...]).
// --undistort FILE adds the calibration plugin's undistort node (FILE's K kept) after the camera:
// a realistic camera's frames through its lens, undistorted as a graph on that lens would, with
// the labels of the distortion-free ground truth.
//
// A frame whose physics blew up (MuJoCo resets an unstable model to its initial state: the arm
// leaves the shot pose and the camera sees something else) is drawn again with another world seed
// (seed + i + k * 10^9, k = 1, 2, 3; the JSON's "world_seed"), so every frame written is a frame of
// the shot pose.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/imgcodecs.hpp>

#include "graspflow/progress.hpp"
#include "graspflow/runtime.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"
#include "ik.hpp"
#include "labels.hpp"
#include "robot_model.hpp"
#include "sim_arm.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

// "screw_3" -> "screw": the class of an object instance (ids without a trailing _N stay as they are).
std::string class_of(const std::string& id) {
  const auto u = id.find_last_of('_');
  if (u == std::string::npos || u + 1 == id.size() || id.find_first_not_of("0123456789", u + 1) != std::string::npos) return id;
  return id.substr(0, u);
}

// The oriented box of an object's visible pixels with its first side along `angle_deg` (the
// object's x axis in the image): the extents of the mask along and across that direction. A pixel
// (u, v) covers [u, u + 1) x [v, v + 1).
graspflow::labels::Box oriented_box(const cv::Mat& mask, double angle_deg, int cls) {
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  const double t = angle_deg * CV_PI / 180, c = std::cos(t), s = std::sin(t);
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
  for (const auto& p : points) {
    const double x = p.x + 0.5, y = p.y + 0.5, a = x * c + y * s, b = -x * s + y * c;
    a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b);
  }
  // Half a pixel beyond the outermost pixel centres on each side.
  const double am = (a0 + a1) / 2, bm = (b0 + b1) / 2;
  return {cls, am * c - bm * s, am * s + bm * c, a1 - a0 + 1, b1 - b0 + 1, graspflow::labels::wrap_degrees(angle_deg)};
}

// 'JOINT VALUE' entries for sim_world's `joints`: the IK solution of `model` (with a TCP `tcp_offset`
// along the flange z) nearest its "shot" pose for the TCP at tcp = x, y, z (m), yaw (deg), pointing down.
std::vector<std::string> shot_joints(const std::string& model_name, double tcp_offset, const std::vector<double>& tcp) {
  namespace arms = graspflow::arms;
  arms::RobotModel model = arms::robot_by_name(model_name);
  model.tool = Eigen::Isometry3d::Identity();
  model.tool.translation().z() = tcp_offset;
  const Eigen::Isometry3d pose = arms::downward_tool_pose(tcp);
  const auto shot = model.poses.find("shot");
  const arms::JointVector seed = shot != model.poses.end() ? shot->second : arms::JointVector::Zero(int(model.dof()));
  const arms::IkResult r = arms::make_ik_solver(model)->nearest(pose, seed);
  if (!r.ok) throw std::invalid_argument("--shot-tcp: the " + model_name + " cannot reach it: " + r.error);
  const auto names = graspflow::sim::sim_arm_config(model_name).joints;
  std::vector<std::string> joints;
  for (std::size_t k = 0; k < names.size(); ++k) joints.push_back(names[k] + " " + std::to_string(r.q[int(k)]));
  return joints;
}

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() < 0.005 &&
         Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() < 0.5 * M_PI / 180;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes N labelled frames (images, depth, JSON ground truth, YOLO labels) of a sim cell"};
  std::string scene, camera = "kinect", node_type = "sim_rgbd_camera", out_dir, plugin_dir, encoding = "mono8";
  std::string undistort_file;
  int count = 10, width = 0, height = 0;
  std::int64_t seed = 0;
  double pose_jitter = 0, yaw_jitter = 0, light_jitter = 0, texture_jitter = 0, noise = 0, rgb_noise = 0, settle = 0.0, min_visible = 0.2;
  app.add_option("--scene", scene, "MJCF scene file")->required()->check(CLI::ExistingFile);
  app.add_option("--camera", camera, "model camera name")->capture_default_str();
  app.add_option("--node", node_type, "camera node type: sim_rgbd_camera or sim_mono_camera")->capture_default_str();
  app.add_option("--count", count, "frames to write")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "base seed: frame i uses seed + i")->capture_default_str();
  app.add_option("--width", width, "image width (0: the node's default)");
  app.add_option("--height", height, "image height (0: the node's default)");
  app.add_option("--pose-jitter", pose_jitter, "+- metres added to free objects' x, y");
  app.add_option("--yaw-jitter", yaw_jitter, "+- degrees of rotation about z");
  app.add_option("--light-jitter", light_jitter, "relative light intensity jitter");
  app.add_option("--texture-jitter", texture_jitter, "relative jitter of the objects' colours and texture scale");
  app.add_option("--noise", noise, "depth noise sigma, m (RGB-D) or image noise, grey levels (mono)");
  app.add_option("--rgb-noise", rgb_noise, "colour noise sigma, grey levels (RGB-D)");
  app.add_option("--settle", settle, "simulated seconds before the frame is taken (objects come to rest)");
  app.add_option("--min-visible", min_visible, "visible fraction an object needs for a YOLO label")->capture_default_str();
  app.add_option("--encoding", encoding, "mono camera image encoding: mono8 or bgr8")->capture_default_str();
  std::string label_kind = "class";
  app.add_option("--labels", label_kind, "YOLO classes: class (screw_0 ... screw_5 are one class, screw) or instance (one per object id)")
      ->capture_default_str()
      ->check(CLI::IsMember({"class", "instance"}));
  std::string arm;
  double tcp_offset = 0;
  std::vector<double> shot_tcp;
  std::vector<std::string> sets;
  app.add_option("--arm", arm, "the scene's arm model (ur10e ...), for --shot-tcp");
  app.add_option("--tcp-offset", tcp_offset, "m from the flange to the TCP along the flange z, for --shot-tcp")->capture_default_str();
  app.add_option("--shot-tcp", shot_tcp, "X Y Z YAW_DEG: the arm's TCP pose (pointing down) the camera shoots from")
      ->expected(4)
      ->needs("--arm");
  app.add_option("--set", sets, "KEY=VALUE: a parameter of the world or the camera node (world.keep_apart=true)");
  app.add_option("--undistort", undistort_file,
                 "calibration file: the frames go through the calibration plugin's undistort node (the calibrated K "
                 "kept, so the labels of the distortion-free ground truth fit), as a graph on a real lens runs; with "
                 "--set camera.realism=realistic")
      ->check(CLI::ExistingFile);
  app.add_option("--plugin-path", plugin_dir, "directory of libgraspflow_sim.so (default: the search path)");
  app.add_option("--out", out_dir, "output directory")->required();
  CLI11_PARSE(app, argc, argv);

  fs::create_directories(out_dir);
  std::vector<std::string> classes;
  const bool rgbd = node_type == "sim_rgbd_camera";
  if (rgbd && !undistort_file.empty()) {
    std::fprintf(stderr, "--undistort: for mono cameras (the depth images would keep their distortion)\n");
    return 2;
  }
  const std::string image_port = "image";
  const double fps = settle > 0 ? 1.0 / settle : 30.0;
  graspflow::print_progress(0, count);
  graspflow::PluginRegistry registry;
  std::vector<std::string> errors;
  registry.load_directories(graspflow::plugin_search_path(plugin_dir.empty() ? std::vector<std::string>{}
                                                                             : std::vector<std::string>{plugin_dir}),
                            errors);
  for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.c_str());
  if (!errors.empty()) return 3;
  // The camera and its world; per frame only the seeds change (--set).
  std::string params = "{world: world, camera: " + camera + ", noise: " + std::to_string(noise) +
                       ", fps: " + std::to_string(fps) + ", count: " + std::to_string(settle > 0 ? 2 : 1);
  if (rgbd) params += ", rgb_noise: " + std::to_string(rgb_noise);
  else params += ", encoding: " + encoding;
  if (width > 0) params += ", width: " + std::to_string(width);
  if (height > 0) params += ", height: " + std::to_string(height);
  const std::string graph = "graph: sim_dataset\nresources:\n  world: {type: sim_world, params: {scene: '" +
                            fs::absolute(scene).string() + "', pose_jitter: " + std::to_string(pose_jitter) +
                            ", yaw_jitter: " + std::to_string(yaw_jitter) + ", light_jitter: " + std::to_string(light_jitter) +
                            ", texture_jitter: " + std::to_string(texture_jitter) + "}}\nnodes:\n  camera: {type: " + node_type +
                            ", params: " + params + "}}\n" +
                            (undistort_file.empty()
                                 ? std::string("edges: []\n")
                                 : "  undistort: {type: undistort, params: {calibration: '" +
                                       fs::absolute(undistort_file).string() +
                                       "', keep_camera_matrix: true}}\nedges: [camera.image -> undistort.image]\n");
  std::vector<std::string> fixed = sets;
  if (!shot_tcp.empty()) {
    try {
      std::string list;
      for (const auto& j : shot_joints(arm, tcp_offset, shot_tcp)) list += (list.empty() ? "'" : ", '") + j + "'";
      fixed.push_back("world.joints=[" + list + "]");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
  }
  constexpr int kRedraws = 3;
  constexpr std::int64_t kRedrawSeedStep = 1000000000;
  int redrawn = 0;
  for (int i = 0; i < count; ++i) {
    // With --settle the second frame (t = settle) is the one written: keep the last of each.
    graspflow::Packet image_packet, depth_packet, truth_packet;
    std::optional<Eigen::Isometry3d> first_camera;
    std::int64_t world_seed = seed + i;
    for (int attempt = 0;; ++attempt) {
      graspflow::LoadOptions load;
      load.overrides = fixed;
      load.overrides.push_back("world.seed=" + std::to_string(world_seed));
      load.overrides.push_back("camera.seed=" + std::to_string(seed + i));
      const auto loaded = graspflow::load_graph_text(graph, "<sim_dataset>", registry, load);
      if (!loaded.ok()) {
        for (const auto& d : loaded.diagnostics) std::fprintf(stderr, "%s\n", d.str().c_str());
        return 1;
      }
      first_camera.reset();
      graspflow::RunOptions run;
      run.threads = 1;
      run.observe[(undistort_file.empty() ? "camera." : "undistort.") + image_port] = [&](const graspflow::Packet& p) { image_packet = p; };
      run.observe["camera.ground_truth"] = [&](const graspflow::Packet& p) {
        truth_packet = p;
        if (!first_camera) first_camera = p.get<graspflow::GroundTruth>().world_T_sensor;
      };
      if (rgbd) run.observe["camera.depth"] = [&](const graspflow::Packet& p) { depth_packet = p; };
      const auto result = graspflow::run_graph(*loaded.model, run);
      if (!result.ok) {
        std::fprintf(stderr, "\nframe %d: %s\n", i, result.error.c_str());
        return 1;
      }
      if (same_pose(*first_camera, truth_packet.get<graspflow::GroundTruth>().world_T_sensor)) break;
      if (attempt == kRedraws) {
        std::fprintf(stderr, "\nframe %d: the physics was reset in %d draws (seeds %lld + k * %lld): the scene is unstable\n", i,
                     kRedraws + 1, static_cast<long long>(seed + i), static_cast<long long>(kRedrawSeedStep));
        return 1;
      }
      world_seed += kRedrawSeedStep;
      ++redrawn;
    }
    const auto& image = image_packet.get<graspflow::Image>();
    const auto& gt = truth_packet.get<graspflow::GroundTruth>();
    char stem[32];
    std::snprintf(stem, sizeof(stem), "%06d", i);
    const fs::path base = fs::path(out_dir) / stem;
    cv::imwrite(base.string() + ".png", image.mat);
    if (rgbd) {
      const cv::Mat mm = graspflow::depth_to_millimetres(depth_packet.get<graspflow::DepthImage>().depth);
      cv::imwrite(base.string() + "_depth.png", mm);
    }
    json j;
    const auto& cam = *image.camera;
    j["camera"] = {{"width", cam.width}, {"height", cam.height}, {"fx", cam.fx}, {"fy", cam.fy}, {"cx", cam.cx}, {"cy", cam.cy}};
    j["sensor_frame"] = gt.sensor_frame;
    j["seed"] = seed + i;
    j["world_seed"] = world_seed;
    std::ofstream labels(base.string() + ".txt");
    std::vector<graspflow::labels::Box> oriented;
    for (const auto& o : gt.objects) {
      const std::string name = label_kind == "class" ? class_of(o.id) : o.id;
      auto it = std::find(classes.begin(), classes.end(), name);
      if (it == classes.end()) it = classes.insert(classes.end(), name);
      const int cls = int(it - classes.begin());
      j["objects"].push_back({{"id", o.id}, {"class", cls}, {"class_name", name}, {"pose_world", pose_json(o.pose_world)},
                              {"pose_sensor", pose_json(o.pose_sensor)}, {"size", {o.size.x(), o.size.y(), o.size.z()}},
                              {"box", {o.box.x, o.box.y, o.box.width, o.box.height}},
                              {"obb", {{"center", {o.obb.center.x, o.obb.center.y}}, {"size", {o.obb.size.width, o.obb.size.height}},
                                       {"angle_deg", o.obb.angle}}},
                              {"angle_deg", o.angle_deg}, {"visible_fraction", o.visible_fraction}});
      if (o.box.area() <= 0 || o.visible_fraction < min_visible) continue;
      // darknet: box centre and size normalised by the image size; pixel (u) covers [u, u + 1) here.
      labels << cls << ' ' << (o.box.x + 0.5 * o.box.width) / cam.width << ' ' << (o.box.y + 0.5 * o.box.height) / cam.height
             << ' ' << o.box.width / cam.width << ' ' << o.box.height / cam.height << '\n';
      oriented.push_back(oriented_box(o.mask, o.angle_deg, cls));
    }
    graspflow::labels::write_obb(base.string() + ".png", oriented);
    std::ofstream(base.string() + ".json") << j.dump(1) << '\n';
    graspflow::print_progress(i + 1, count);
  }
  std::ofstream names(fs::path(out_dir) / "classes.txt");
  for (const auto& c : classes) names << c << '\n';
  std::printf("wrote %d frames to %s (%d drawn again: the physics was reset)\n", count, out_dir.c_str(), redrawn);
  return 0;
}
