// graspflow_render_views: training views of one object, rendered by a sim camera node, with the
// object's mask and depth from the sensor's own ground truth, and the pixel and depth of its 3D
// centre (NNN_centre.txt) — the input `graspflow train-views` needs (image, --mask, --depth,
// --centre). Used by tools/train_wood_cube.sh and tools/train_handover_box.sh.
//
// View i is rendered (a one-node graph through the embedding API) with the world randomised from seed + i (yaw and light jitter turn the object
// and change the light); --offset moves the sensor in its mount frame, e.g. straight above the
// object, so that the mask centroid — the centre the model's features point to — is the centre
// of the object's top face.
//
//   graspflow_render_views --scene plugins/sim/scenes/ur5_kinect.xml --camera kinect --object wood_cube
//       --offset -0.2,0,0,0,0,0 --count 12 --yaw-jitter 180 --light-jitter 0.2 --out /tmp/views
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspflow/runtime.hpp"
#include "graspflow/types/ground_truth.hpp"
#include "graspflow/types/image.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Renders training views of one sim object: image, mask and depth per view (for graspflow train-views)"};
  std::string scene, camera = "kinect", object, out_dir, plugin_dir;
  std::vector<double> offset{0, 0, 0, 0, 0, 0};
  int count = 12;
  int width = 640, height = 480;
  std::int64_t seed = 0;
  double yaw_jitter = 0, light_jitter = 0, rgb_noise = 0, turn_step = 0;
  int erode = 0;
  app.add_option("--scene", scene, "MJCF scene file")->required()->check(CLI::ExistingFile);
  app.add_option("--camera", camera, "model camera of the sim_rgbd_camera")->capture_default_str();
  app.add_option("--object", object, "ground-truth id of the object (body obj_<id>)")->required();
  app.add_option("--offset", offset, "sensor offset in the mount frame: x,y,z (m), roll,pitch,yaw (deg)")
      ->delimiter(',')->expected(6);
  app.add_option("--count", count, "views to render")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "view i uses seed + i")->capture_default_str();
  app.add_option("--yaw-jitter", yaw_jitter, "+- degrees of object rotation about z")->capture_default_str();
  app.add_option("--turn-step", turn_step,
                 "view i is also turned i x this many degrees about the optical axis (offset yaw): even coverage of "
                 "in-plane angles, which SIFT at a few dozen pixels is not invariant to")
      ->capture_default_str();
  app.add_option("--erode", erode,
                 "shrink the mask by this many pixels: keypoints on the silhouette describe a box's corner against "
                 "the table, which every cube of that size shares")
      ->capture_default_str()->check(CLI::Range(0, 50));
  app.add_option("--light-jitter", light_jitter, "relative light intensity jitter")->capture_default_str();
  app.add_option("--rgb-noise", rgb_noise, "colour noise, grey levels")->capture_default_str();
  app.add_option("--width", width, "image width, px (the size the recognising camera sees the object at matters)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--height", height, "image height, px")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--plugin-path", plugin_dir, "directory of libgraspflow_sim.so (default: the search path)");
  app.add_option("--out", out_dir, "output directory")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    fs::create_directories(out_dir);
    graspflow::PluginRegistry registry;
    std::vector<std::string> errors;
    registry.load_directories(graspflow::plugin_search_path(plugin_dir.empty() ? std::vector<std::string>{}
                                                                               : std::vector<std::string>{plugin_dir}),
                              errors);
    if (!errors.empty()) throw std::runtime_error(errors.front());
    const std::string graph = "graph: render_views\nresources:\n  world: {type: sim_world, params: {scene: '" +
                              fs::absolute(scene).string() + "', yaw_jitter: " + std::to_string(yaw_jitter) +
                              ", light_jitter: " + std::to_string(light_jitter) + "}}\nnodes:\n  camera: {type: sim_rgbd_camera, "
                              "params: {camera: " + camera + ", rgb_noise: " + std::to_string(rgb_noise) + ", count: 1, width: " +
                              std::to_string(width) + ", height: " + std::to_string(height) + "}}\nedges: []\n";
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    for (int i = 0; i < count; ++i) {
      char off[200];
      std::snprintf(off, sizeof off, "[%.9g, %.9g, %.9g, %.9g, %.9g, %.9g]", offset[0], offset[1], offset[2], offset[3],
                    offset[4], std::remainder(offset[5] + i * turn_step, 360.0));
      graspflow::LoadOptions load;
      load.overrides = {"world.seed=" + std::to_string(seed + i), "camera.seed=" + std::to_string(seed + i),
                        std::string("camera.offset=") + off};
      const auto loaded = graspflow::load_graph_text(graph, "<render_views>", registry, load);
      if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.front().str());
      graspflow::Packet rgb, depth_packet, truth;
      graspflow::RunOptions run;
      run.threads = 1;
      run.observe["camera.image"] = [&](const graspflow::Packet& p) { rgb = p; };
      run.observe["camera.depth"] = [&](const graspflow::Packet& p) { depth_packet = p; };
      run.observe["camera.ground_truth"] = [&](const graspflow::Packet& p) { truth = p; };
      const auto result = graspflow::run_graph(*loaded.model, run);
      if (!result.ok) throw std::runtime_error("view " + std::to_string(i) + ": " + result.error);
      const auto& image = rgb.get<graspflow::Image>();
      const auto& depth = depth_packet.get<graspflow::DepthImage>().depth;
      const auto& gt = truth.get<graspflow::GroundTruth>();
      const graspflow::GroundTruthObject* o = nullptr;
      for (const auto& g : gt.objects)
        if (g.id == object) o = &g;
      if (!o) throw std::runtime_error("no object '" + object + "' in the ground truth of '" + scene + "'");
      if (o->mask.empty() || cv::countNonZero(o->mask) == 0)
        throw std::runtime_error("view " + std::to_string(i) + ": '" + object + "' is not visible");
      size = o->size;
      cv::Mat mask = o->mask;
      if (erode > 0) cv::erode(o->mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * erode + 1, 2 * erode + 1)));
      char stem[32];
      std::snprintf(stem, sizeof stem, "%03d", i);
      const fs::path base = fs::path(out_dir) / stem;
      // Depth in millimetres, 16 bit, 0 = unknown: what train-views reads (--depth).
      const cv::Mat mm = graspflow::depth_to_millimetres(depth);
      if (!cv::imwrite(base.string() + ".png", image.mat) || !cv::imwrite(base.string() + "_mask.png", mask) ||
          !cv::imwrite(base.string() + "_depth.png", mm))
        throw std::runtime_error("cannot write into '" + out_dir + "'");
      // The object's 3D centre in this view: its pixel and depth (train-views --centre).
      const Eigen::Vector3d c = o->pose_sensor.translation();
      if (image.camera && image.camera->valid() && c.z() > 0) {
        const auto px = image.camera->project(c);
        std::ofstream(base.string() + "_centre.txt") << std::setprecision(9) << px->x() << ' ' << px->y() << ' ' << c.z() << '\n';
      }
    }
    std::ofstream(fs::path(out_dir) / "object_size.txt") << size.x() << ',' << size.y() << ',' << size.z() << '\n';
    std::printf("wrote %d views of '%s' (size %.3f x %.3f x %.3f m) to %s\n", count, object.c_str(), size.x(), size.y(),
                size.z(), out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspflow_render_views: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
