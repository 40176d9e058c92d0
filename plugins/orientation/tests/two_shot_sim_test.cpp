// two_shot_depth's algorithm on the binpick_ur10e cell rendered by the sim plugin's world: the
// wrist camera (its orientation at the shot pose) 50-60 cm above the bin's parts, the second shot
// 6 cm along the robot's y ([UR10e-binpick] §4.1.1), boxes from the simulator's segmentation (the
// detector left out: this measures the depth alone), true depths from the parts' poses. Twice: on
// the pinhole renders, and realistic as the cell's camera delivers them (the lens of
// [UR10e-binpick] §3.2, noise by brightness, exposure and white-balance drift: the sim plugin's
// colour model, kinect_model.hpp), then undistorted with Lanczos and the K kept, as the cell's
// `undistort` node does (here with the true lens; the cell uses its calibration).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <map>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <yaml-cpp/yaml.h>

#include "kinect_model.hpp"
#include "orientation.hpp"
#include "render.hpp"
#include "two_shot.hpp"
#include "world.hpp"

namespace graspflow::test {
namespace {

namespace ori = graspflow::orientation;
namespace gs = graspflow::sim;

// [UR10e-binpick]'s parts and their lengths (m), for eq. 4.2 of the picking point.
const std::map<std::string, std::pair<int, double>> kClasses{{"screw", {0, 0.068}}, {"lighter", {1, 0.087}}, {"marker", {2, 0.13}}};

std::string class_of(const std::string& id) { return id.substr(0, id.find('_')); }

struct Part {
  std::string id;
  double centre_depth = 0;   // of the part's centre (its pose), along the first camera's axis
  double surface_depth = 0;  // median rendered depth of its visible pixels: what two views can see
  bool in_both = false;      // an item in both shots (else no pair can exist)
};

// Pixels of world object k in a segmentation render.
cv::Mat object_mask(const gs::World& world, const cv::Mat& segment, int k) {
  cv::Mat mask(segment.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int g = segment.at<int>(y, x);
      if (g >= 0 && world.geom_object()[static_cast<std::size_t>(g)] == k) mask.at<std::uint8_t>(y, x) = 255;
    }
  return mask;
}

struct RenderedPair {
  ori::Shot first, second;
  std::vector<Part> parts;  // one per item of first.detections
};

// The items visible (>= 200 px, clear of the image border) in a render: box from the
// segmentation, picking point from §3.6 in the box.
Detections detections_of(const gs::World& world, const gs::RenderOutput& out, const cv::Mat& gray, double focal,
                         double distance, std::vector<int>* object_of_item) {
  Detections d;
  d.image_size = out.segment.size();
  const auto& objects = world.objects();
  for (int k = 0; k < static_cast<int>(objects.size()); ++k) {
    const cv::Mat mask = object_mask(world, out.segment, k);
    const cv::Rect box = cv::boundingRect(mask);
    const std::string cls = class_of(objects[static_cast<std::size_t>(k)].id);
    if (cv::countNonZero(mask) < 200 || box.x <= 1 || box.y <= 1 || box.br().x >= mask.cols - 1 ||
        box.br().y >= mask.rows - 1 || !kClasses.count(cls))
      continue;
    Detection item;
    item.class_id = kClasses.at(cls).first;
    item.label = cls;
    item.score = 1;
    item.box = cv::Rect2d(box);
    ori::OrientationParams op;
    op.hough.min_length_px = ori::min_line_length_px_from_focal(kClasses.at(cls).second, focal, distance);
    const ori::Orientation o = ori::estimate_orientation(gray, item.box, op);
    if (o.found)
      item.rotated = cv::RotatedRect(cv::Point2f(o.axis.picking_point),
                                     cv::Size2f(static_cast<float>(o.axis.along_px), static_cast<float>(o.axis.across_px)),
                                     static_cast<float>(o.axis.angle_deg));
    d.items.push_back(item);
    object_of_item->push_back(k);
  }
  return d;
}

// The wrist camera's lens, as the cell's graph sets it ([UR10e-binpick] §3.2's calibration).
const std::vector<double>& wrist_lens() {
  static const std::vector<double> lens =
      YAML::LoadFile(std::string(GRASPFLOW_SOURCE_DIR) + "/graphs/binpick_ur10e/cell.yaml")["nodes"]["wrist"]["params"]["distortion"]
          .as<std::vector<double>>();
  return lens;
}

// A render as the realistic wrist camera delivers it at time t_s, then undistorted as the cell does.
void through_the_camera(cv::Mat& bgr, const CameraModel& cam, double t_s, std::uint64_t seed) {
  const std::vector<double>& lens = wrist_lens();
  cv::Mat map_x, map_y, distorted, undistorted;
  gs::distortion_maps(cam, lens, map_x, map_y);
  cv::remap(bgr, distorted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  std::mt19937_64 rng(seed);
  gs::expose_colour(distorted, gs::exposure_gains(t_s, 0.03, 0.01, seed), gs::ColourNoiseParams{}, rng);
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat ux, uy;
  cv::initUndistortRectifyMap(K, lens, cv::noArray(), K, distorted.size(), CV_32FC1, ux, uy);
  cv::remap(distorted, undistorted, ux, uy, cv::INTER_LANCZOS4, cv::BORDER_CONSTANT);
  bgr = undistorted;
}

// The bin of world `seed` from the wrist camera `height` m above the parts, and 6 cm along y;
// `realistic`: each shot through the camera, with the noise of `seed`.
RenderedPair render_pair(gs::World& world, gs::Renderer& renderer, const Eigen::Vector2d& xy, double height,
                         bool realistic, std::uint64_t seed) {
  auto data = world.make_data();
  // The parts where the seeded world put them (no physics step: the truth is their pose either way).
  world.state_at(0, data.get());
  // The wrist camera's orientation at the shot pose, moved down to `height` over `xy`.
  Eigen::Isometry3d world_T_first = world.camera_optical_pose(data.get(), world.camera_id("eye_in_hand"));
  world_T_first.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.82 + height);
  Eigen::Isometry3d world_T_second = world_T_first;
  world_T_second.translation().y() += 0.06;  // base_link's axes are the world's
  Eigen::Isometry3d base_T_world = Eigen::Isometry3d::Identity();
  base_T_world.translation() = Eigen::Vector3d(0, 0, -0.8);  // base_link at world z = 0.8

  const CameraModel cam = gs::camera_model_from_fovy(640, 480, world.camera_fovy_deg(world.camera_id("eye_in_hand")));
  RenderedPair p;
  std::vector<int> first_objects, second_objects;
  gs::RenderOutput first;
  for (auto [shot, pose, objects] : {std::tuple{&p.first, world_T_first, &first_objects},
                                     std::tuple{&p.second, world_T_second, &second_objects}}) {
    gs::RenderRequest req;
    req.world_T_optical = pose;
    req.width = cam.width;
    req.height = cam.height;
    req.fovy_deg = world.camera_fovy_deg(world.camera_id("eye_in_hand"));
    req.depth = true;
    req.segmentation = true;
    gs::RenderOutput out;
    renderer.render(data.get(), req, out);
    // The two shots 2 s apart (the arm moves 6 cm between them), each with its own noise.
    if (realistic) through_the_camera(out.bgr, cam, shot == &p.first ? 10.0 : 12.0, seed * 2 + (shot == &p.first ? 0 : 1));
    cv::cvtColor(out.bgr, shot->gray, cv::COLOR_BGR2GRAY);
    shot->camera = cam;
    shot->base_T_camera = base_T_world * pose;
    shot->detections = detections_of(world, out, shot->gray, cam.fy, height, objects);
    if (shot == &p.first) first = out;
  }
  for (std::size_t i = 0; i < first_objects.size(); ++i) {
    const int k = first_objects[i];
    const gs::SimObject& o = world.objects()[static_cast<std::size_t>(k)];
    const Eigen::Vector3d centre = world.body_pose(data.get(), o.body) * o.center;
    std::vector<float> z;
    const cv::Mat mask = object_mask(world, first.segment, k);
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x)
        if (mask.at<std::uint8_t>(y, x) && std::isfinite(first.depth.at<float>(y, x))) z.push_back(first.depth.at<float>(y, x));
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    Part part{o.id, (world_T_first.inverse() * centre).z(), z[z.size() / 2], false};
    part.in_both = std::find(second_objects.begin(), second_objects.end(), k) != second_objects.end();
    p.parts.push_back(part);
  }
  return p;
}

struct Errors {
  int parts = 0, found = 0;
  double sum_mm = 0, max_mm = 0, sum_centre_mm = 0, max_centre_mm = 0;
  void add(double estimated, const Part& truth) {
    ++parts;
    if (!std::isfinite(estimated)) return;
    ++found;
    const double e = std::abs(estimated - truth.surface_depth) * 1e3, c = std::abs(estimated - truth.centre_depth) * 1e3;
    sum_mm += e;
    max_mm = std::max(max_mm, e);
    sum_centre_mm += c;
    max_centre_mm = std::max(max_centre_mm, c);
  }
  double mean_mm() const { return found ? sum_mm / found : NAN; }
  double mean_centre_mm() const { return found ? sum_centre_mm / found : NAN; }
};

// The bins through the pinhole renders or the realistic camera; prints the table, asserts the goal.
void measure_two_shot(bool realistic) {
  SCOPED_TRACE(realistic ? "the realistic camera" : "the ideal camera");
  std::map<std::string, Errors> errors;
  double min_depth = 1, max_depth = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    gs::WorldOptions options;
    options.seed = seed;
    options.pose_jitter_m = 0.03;
    options.yaw_jitter_deg = 180;
    gs::World world(std::string(GRASPFLOW_SOURCE_DIR) + "/plugins/sim/scenes/binpick_ur10e.xml", options);
    gs::Renderer renderer(world, 640, 480);
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.55, -0.30), Eigen::Vector2d(0.66, -0.30), Eigen::Vector2d(0.55, -0.24),
                                     Eigen::Vector2d(0.66, -0.24)})
      for (double height : {0.50, 0.55, 0.60}) {
        const RenderedPair p = render_pair(world, renderer, xy, height, realistic, seed * 100 + std::uint64_t(height * 100));
        for (const auto& [name, method] : {std::pair{"features", ori::DisparityMethod::Features},
                                           std::pair{"picking_point", ori::DisparityMethod::PickingPoint}}) {
          ori::TwoShotParams params;
          params.method = method;
          const auto r = ori::two_shot_depth(p.first, p.second, params);
          for (std::size_t i = 0; i < p.parts.size(); ++i) {
            if (!p.parts[i].in_both) continue;
            errors[name].add(r.items[i].depth_m, p.parts[i]);
            min_depth = std::min(min_depth, p.parts[i].centre_depth);
            max_depth = std::max(max_depth, p.parts[i].centre_depth);
            if (std::getenv("TWO_SHOT_VERBOSE"))
              std::printf("seed %lu xy %.2f %.2f h %.2f %-13s %-10s centre %.4f surface %.4f est %.4f d %.2f n %d %s\n",
                          static_cast<unsigned long>(seed), xy.x(), xy.y(), height, name, p.parts[i].id.c_str(),
                          p.parts[i].centre_depth, p.parts[i].surface_depth, r.items[i].depth_m, r.items[i].disparity_px,
                          r.items[i].matches, r.items[i].why.c_str());
          }
        }
      }
  }
  std::printf("two_shot_depth on the binpick cell, %s camera: parts' centres at %.3f-%.3f m, 6 cm baseline along base y "
              "(paper: ~5 mm)\n", realistic ? "realistic (undistorted)" : "ideal", min_depth, max_depth);
  std::printf("| method | parts in both shots | with a depth | error vs visible surface, mean / max (mm) | "
              "vs part centre, mean / max (mm) |\n|---|---|---|---|---|\n");
  for (const auto& [name, e] : errors)
    std::printf("| %s | %d | %d | %.2f / %.2f | %.2f / %.2f |\n", name.c_str(), e.parts, e.found, e.mean_mm(), e.max_mm,
                e.mean_centre_mm(), e.max_centre_mm);
  const Errors& f = errors["features"];
  ASSERT_GT(f.parts, 20);
  EXPECT_GE(f.found, f.parts * 7 / 10) << "most parts get a depth";
  EXPECT_LE(f.mean_mm(), 2.5);
  EXPECT_GT(errors["picking_point"].found, 0);
  EXPECT_GE(min_depth, 0.49);
  EXPECT_LE(max_depth, 0.61);
}

TEST(TwoShotSim, FeaturesMeasureTheBinPartsDepthWithin2_5mm) {
  measure_two_shot(false);
  measure_two_shot(true);
}

}  // namespace
}  // namespace graspflow::test
