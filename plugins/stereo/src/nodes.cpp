// stereo: the structure-from-stereo chain of [Stereo-RT100] §4 as nodes: stereo_disparity,
// disparity_average, ground_removal, morph_open, region_growing, sift_database_match, box_model.
//
//   nodes:
//     match:   {type: stereo_disparity, params: {baseline: 0.10, num_disparities: 96}}
//     average: {type: disparity_average, params: {frames: 3}}
//     ground:  {type: ground_removal, params: {threshold: 1.5}}
//     open:    {type: morph_open}
//     regions: {type: region_growing, params: {threshold: 2, min_area: 150}}
//     find:    {type: sift_database_match, params: {models: [models/rt100_cube.yml.gz]}}
//     box:     {type: box_model, params: {target_frame: rt100_base, surface_z: 0.0}}
//   edges:
//     - camera.left -> match.left
//     - camera.right -> match.right
//     - match.disparity -> average.disparity
//     - average.disparity -> ground.disparity
//     - ground.disparity -> open.disparity
//     - open.disparity -> regions.disparity
//     - regions.regions -> find.regions
//     - camera.left -> find.image
//     - find.regions -> box.regions
//     - open.disparity -> box.disparity
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "box_model.hpp"
#include "graspflow/plugin.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/grasp_targets.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "pixel_to_world.hpp"
#include "plane_removal.hpp"
#include "recognizer.hpp"
#include "segmentation.hpp"
#include "sift.hpp"

namespace gf = graspflow;
namespace st = graspflow::stereo;

namespace {

// The camera model of a disparity map: its own, else the focal length and the image centre.
gf::CameraModel camera_of(const gf::Disparity& d) {
  if (d.camera && d.camera->valid()) return *d.camera;
  if (!(d.focal_px > 0)) throw std::invalid_argument("input 'disparity' has neither a camera model nor a focal length");
  gf::CameraModel c;
  c.width = d.disparity.cols, c.height = d.disparity.rows;
  c.fx = c.fy = d.focal_px;
  c.cx = (c.width - 1) / 2.0, c.cy = (c.height - 1) / 2.0;
  return c;
}

const gf::Disparity& checked_disparity(gf::NodeContext& ctx, const char* port = "disparity") {
  const auto& d = ctx.in<gf::Disparity>(port);
  if (d.disparity.empty()) throw std::invalid_argument(std::string("input '") + port + "' is an empty disparity map");
  if (d.disparity.type() != CV_32FC1) throw std::invalid_argument(std::string("input '") + port + "' must be CV_32F pixels");
  return d;
}

// A Disparity like `like` with other pixels.
gf::Disparity with_pixels(const gf::Disparity& like, cv::Mat pixels) {
  gf::Disparity out = like;
  out.disparity = std::move(pixels);
  return out;
}

// ------------------------------------------------------------------ stereo_disparity
class StereoDisparity : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Disparity of a rectified pair with OpenCV's StereoSGBM or StereoBM (a sensor that has its own, "
                   "like the Triclops, feeds its Disparity straight to the next node instead)");
    c.input<gf::Image>("left", "left rectified view (mono8, or colour: converted to grey); its camera model is the output's");
    c.input<gf::Image>("right", "right rectified view, same size");
    c.primary_output<gf::Disparity>("disparity", "CV_32F pixels of the left view, NaN where nothing matched");
    c.param<std::string>("algorithm", "sgbm", "matcher").one_of({"sgbm", "bm"});
    c.param<double>("baseline", 0.0, "m between the optical centres (> 0; the rectified pair's)").at_least(0);
    c.param<double>("focal_px", 0.0, "px, when the left view has no camera model (0: take the model's fx)").at_least(0);
    c.param<std::int64_t>("min_disparity", 0, "smallest disparity searched, px").range(-1024, 1024);
    c.param<std::int64_t>("num_disparities", 96, "disparities searched (multiple of 16)").range(16, 1024);
    c.param<std::int64_t>("block_size", 5, "matched block side, px (odd; bm: 5..255)").range(1, 255);
    c.param<std::int64_t>("p1", 0, "SGBM: penalty of a 1 px disparity change (0: 8 x block_size^2)").at_least(0);
    c.param<std::int64_t>("p2", 0, "SGBM: penalty of larger changes, > p1 (0: 32 x block_size^2)").at_least(0);
    c.param<std::int64_t>("disp12_max_diff", 1, "left-right check tolerance, px (-1: off)").range(-1, 1024);
    c.param<std::int64_t>("pre_filter_cap", 31, "clip of the prefiltered image (bm: 1..63)").range(1, 1024);
    c.param<std::int64_t>("uniqueness_ratio", 10, "% margin of the best match over the second").range(0, 100);
    c.param<std::int64_t>("speckle_window_size", 100, "largest speckle removed, px (0: off)").range(0, 100000);
    c.param<std::int64_t>("speckle_range", 2, "disparity variation within a speckle, px").range(0, 1024);
    c.param<std::string>("mode", "sgbm", "SGBM variant").one_of({"sgbm", "hh", "sgbm_3way", "hh4"});
    c.param<std::int64_t>("texture_threshold", 10, "bm: least texture for a match").range(0, 100000);
    c.param<double>("lr_tolerance", 1.0,
                    "px: left-right check against the right view's own match (the pair mirrored; twice the "
                    "matching time); -1: off, OpenCV's disp12_max_diff only")
        .range(-1, 1000);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    st::MatcherParams m;
    m.algorithm = p.get<std::string>("algorithm");
    m.min_disparity = p.get<int>("min_disparity");
    m.num_disparities = p.get<int>("num_disparities");
    m.block_size = p.get<int>("block_size");
    m.p1 = p.get<int>("p1");
    m.p2 = p.get<int>("p2");
    m.disp12_max_diff = p.get<int>("disp12_max_diff");
    m.pre_filter_cap = p.get<int>("pre_filter_cap");
    m.uniqueness_ratio = p.get<int>("uniqueness_ratio");
    m.speckle_window_size = p.get<int>("speckle_window_size");
    m.speckle_range = p.get<int>("speckle_range");
    m.mode = p.get<std::string>("mode");
    m.texture_threshold = p.get<int>("texture_threshold");
    m.lr_tolerance = p.get<double>("lr_tolerance");
    if (!(p.get<double>("baseline") > 0)) throw std::invalid_argument("parameter 'baseline' must be set (> 0 m)");
    matcher_ = std::make_unique<st::DisparityMatcher>(m);
  }

  void process(gf::NodeContext& ctx) override {
    const auto& l = ctx.in<gf::Image>("left");
    const auto& r = ctx.in<gf::Image>("right");
    const cv::Mat lg = gf::features::to_grey(l.mat, l.encoding, "input 'left'");
    const cv::Mat rg = gf::features::to_grey(r.mat, r.encoding, "input 'right'");
    gf::Disparity out;
    try {
      out.disparity = matcher_->compute(lg, rg);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("inputs 'left' and 'right': ") + e.what());
    }
    const double f = ctx.params().get<double>("focal_px");
    if (f > 0) out.focal_px = f;
    else if (l.camera && l.camera->valid()) out.focal_px = l.camera->fx;
    else throw std::invalid_argument("input 'left' has no camera model: set parameter 'focal_px'");
    out.camera = l.camera;
    out.baseline_m = ctx.params().get<double>("baseline");
    out.frame_id = l.frame_id;
    ctx.record("disparity_valid_fraction", st::valid_fraction(out.disparity));
    ctx.emit("disparity", std::move(out));
  }

 private:
  std::unique_ptr<st::DisparityMatcher> matcher_;
};

// ------------------------------------------------------------------ disparity_average
class DisparityAverage : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Mean disparity over the last M frames, unknown pixels left out ([Stereo-RT100] §4.2); for a "
                   "static scene: a moving object leaves a blurred trail for M frames");
    c.input<gf::Disparity>("disparity", "disparity map");
    c.primary_output<gf::Disparity>("disparity", "per-pixel mean of the valid values in the window");
    c.param<std::int64_t>("frames", 4, "M, frames averaged").range(1, 1000);
    c.param<std::int64_t>("min_valid", 1, "frames of the window that must hold a pixel for it to be reported").range(1, 1000);
    return c;
  }
  void start(gf::NodeContext& ctx) override {
    avg_ = std::make_unique<st::DisparityAverager>(ctx.params().get<int>("frames"), ctx.params().get<int>("min_valid"));
  }
  void process(gf::NodeContext& ctx) override {
    const auto& d = checked_disparity(ctx);
    ctx.emit("disparity", with_pixels(d, avg_->add(d.disparity)));
  }

 private:
  std::unique_ptr<st::DisparityAverager> avg_;
};

// ------------------------------------------------------------------ ground_removal
class GroundRemoval : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Removes the table: the ground line d = P1 y + P2 fitted on the v-disparity map (RANSAC, then least "
                   "squares; [Stereo-RT100] eqs. 5–6), or a RANSAC plane on the 3D points (PCL SACSegmentation)");
    c.input<gf::Disparity>("disparity", "disparity map (averaged)");
    c.primary_output<gf::Disparity>("disparity", "the disparity without the ground (NaN there); all NaN when no ground was found");
    c.output<gf::Image>("mask", "mono8: 255 where the ground was removed");
    c.param<std::string>("method", "v_disparity", "v_disparity ([Stereo-RT100]) or plane (PCL RANSAC on the points)")
        .one_of({"v_disparity", "plane"});
    c.param<double>("threshold", 1.5, "v_disparity: px of disparity around the line that are ground").range(0.01, 100);
    c.param<double>("inlier_distance", 1.0, "v_disparity: px for a v-disparity cell to support a line").range(0.01, 100);
    c.param<std::int64_t>("min_cell_count", 3, "v_disparity: pixels a cell needs to be evidence").range(1, 100000);
    c.param<std::int64_t>("iterations", 300, "RANSAC iterations").range(1, 100000);
    c.param<double>("min_support", 0.2, "share of the valid pixels the ground must hold").range(0, 1);
    c.param<bool>("drop_below", true, "also remove what lies beyond the ground (under the table)");
    c.param<double>("distance", 0.008, "plane: m from the plane that is ground").range(1e-5, 10);
    c.param<std::int64_t>("step", 2, "plane: fit on every step-th pixel per axis").range(1, 64);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& d = checked_disparity(ctx);
    const auto& p = ctx.params();
    cv::Mat out;
    std::string why;
    if (p.get<std::string>("method") == "v_disparity") {
      st::GroundLineParams g;
      g.inlier_distance = p.get<double>("inlier_distance");
      g.min_cell_count = p.get<int>("min_cell_count");
      g.iterations = p.get<int>("iterations");
      g.min_support = p.get<double>("min_support");
      g.seed = std::uint64_t(ctx.invocation() + 1);
      const st::GroundLine line = st::fit_ground_line(d.disparity, g);
      if (line.found) {
        ctx.record("ground_p1", line.p1);
        ctx.record("ground_p2", line.p2);
        ctx.record("ground_support", line.support);
        out = st::remove_ground(d.disparity, line, p.get<double>("threshold"), p.get<bool>("drop_below"));
      } else {
        why = line.why;
      }
    } else {
      st::PlaneParams pp;
      pp.distance = p.get<double>("distance");
      pp.max_iterations = p.get<int>("iterations");
      pp.step = p.get<int>("step");
      pp.min_support = p.get<double>("min_support");
      const gf::CameraModel cam = camera_of(d);
      if (!(d.baseline_m > 0))
        throw std::invalid_argument("input 'disparity' has no baseline (method plane needs metric points: Z = f B / d)");
      const st::GroundPlane plane = st::fit_ground_plane(d.disparity, cam, d.baseline_m, pp);
      if (plane.found) {
        ctx.record("ground_support", plane.support);
        out = st::remove_plane(d.disparity, cam, d.baseline_m, plane, pp.distance);
      } else {
        why = plane.why;
      }
    }
    if (out.empty()) {
      ctx.record("ground_not_found", 1);
      ctx.log(gf::LogLevel::Warn, "no ground found (" + why + "): no object this frame");
      out = cv::Mat(d.disparity.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    }
    cv::Mat mask(out.size(), CV_8U);
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x)
        mask.at<std::uint8_t>(y, x) = st::valid_disparity(d.disparity.at<float>(y, x)) && !st::valid_disparity(out.at<float>(y, x)) ? 255 : 0;
    ctx.emit("mask", gf::Image{mask, "mono8", d.frame_id, d.camera});
    ctx.emit("disparity", with_pixels(d, out));
  }
};

// ------------------------------------------------------------------ morph_open
class MorphOpen : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Morphological opening of the valid pixels (OpenCV), removing the small, flat leftovers of the "
                   "ground ([Stereo-RT100] §4.2: an ellipse of axes 3 and 5, wide along the image rows)");
    c.input<gf::Disparity>("disparity", "disparity map");
    c.primary_output<gf::Disparity>("disparity", "the pixels that survive the opening");
    c.param<std::int64_t>("width", 5, "element width, px").range(1, 255);
    c.param<std::int64_t>("height", 3, "element height, px").range(1, 255);
    c.param<std::string>("shape", "ellipse", "structuring element").one_of({"ellipse", "rect", "cross"});
    c.param<std::int64_t>("iterations", 1, "erosions, then as many dilations").range(1, 100);
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& d = checked_disparity(ctx);
    const auto& p = ctx.params();
    const std::string s = p.get<std::string>("shape");
    const int shape = s == "rect" ? cv::MORPH_RECT : s == "cross" ? cv::MORPH_CROSS : cv::MORPH_ELLIPSE;
    ctx.emit("disparity", with_pixels(d, st::open_disparity(d.disparity, p.get<int>("width"), p.get<int>("height"), shape,
                                                            p.get<int>("iterations"))));
  }
};

// ------------------------------------------------------------------ region_growing
class RegionGrowing : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("8-neighbour region growing on the disparity ([Stereo-RT100] §4.2): a neighbour joins when its "
                   "disparity differs by less than the threshold, so touching objects at different depths separate; "
                   "small regions dropped");
    c.input<gf::Disparity>("disparity", "disparity without the ground");
    c.primary_output<gf::Detections>("regions", "one per region, largest first: box, mask, score = mean disparity, label 'region'");
    c.param<double>("threshold", 2.0, "px of disparity between neighbours of one region ([Stereo-RT100]: 2)").range(0.001, 1000);
    c.param<std::int64_t>("min_area", 150, "smallest region kept, px").range(1, 100000000);
    c.param<std::int64_t>("connectivity", 8, "4 or 8 neighbours").range(4, 8).check<std::int64_t>([](std::int64_t v) { return v == 4 || v == 8; }, "must be 4 or 8");
    c.param<bool>("drop_border", true, "drop regions that touch the image border (a cut object gives a wrong box)");
    return c;
  }
  void process(gf::NodeContext& ctx) override {
    const auto& d = checked_disparity(ctx);
    const auto& p = ctx.params();
    st::RegionParams rp;
    rp.threshold = p.get<double>("threshold");
    rp.min_area = p.get<int>("min_area");
    rp.eight_connected = p.get<int>("connectivity") == 8;
    gf::Detections out;
    out.image_size = d.disparity.size();
    out.frame_id = d.frame_id;
    int border = 0;
    for (st::Region& r : st::grow_regions(d.disparity, rp)) {
      if (r.touches_border && p.get<bool>("drop_border")) {
        ++border;
        continue;
      }
      gf::Detection det;
      det.label = "region";
      det.score = r.mean_disparity;
      det.box = cv::Rect2d(r.box);
      std::vector<cv::Point> pts;
      cv::findNonZero(r.mask, pts);
      det.rotated = cv::minAreaRect(pts);
      det.mask = std::move(r.mask);
      out.items.push_back(std::move(det));
    }
    if (border) ctx.log(gf::LogLevel::Debug, std::to_string(border) + " region(s) on the image border dropped");
    ctx.record("regions", double(out.items.size()));
    ctx.emit("regions", std::move(out));
  }
};

// ------------------------------------------------------------------ sift_database_match
class SiftDatabaseMatch : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Names each region by SIFT matching against a database of training images per object "
                   "([Stereo-RT100] §4.3: 6 per object): one view model per object (graspflow train-views), the "
                   "recognition plugin's matching, Hough clustering and verification inside the region only");
    c.input<gf::Image>("image", "the left view the regions were grown in");
    c.input<gf::Detections>("regions", "regions (region_growing)");
    c.primary_output<gf::Detections>("regions", "the regions recognised, label = the model's name, score = inliers");
    c.output<gf::ObjectPoses>("objects", "image-plane poses of the recognised regions (centre, box, inliers)");
    c.required_param<std::vector<std::string>>("models", "one view-model file per object (graspflow train-views), relative to the graph").file();
    c.param<std::int64_t>("min_inliers", 6, "verified matches to name a region").range(3, 100000);
    c.param<double>("ratio", 0.8, "Lowe's ratio test").range(0.1, 1.0);
    c.param<std::int64_t>("margin", 4, "px added around a region's box for the features").range(0, 1000);
    c.param<double>("contrast_threshold", 0.01, "SIFT (same as the models' training)").range(0, 1);
    c.param<std::int64_t>("octave_layers", 5, "SIFT (same as the models' training)").range(1, 20);
    c.param<double>("edge_threshold", 20, "SIFT (same as the models' training)").range(1, 1000);
    c.param<bool>("keep_unknown", false, "also pass regions no model matched (label 'unknown')");
    c.param<bool>("split", true,
                  "a region in which two or more objects are found (touching at nearly one depth) is split: each "
                  "pixel goes to the object with the nearest inlier feature");
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    graspflow::features::SiftParams sp;
    sp.contrast_threshold = p.get<double>("contrast_threshold");
    sp.octave_layers = p.get<int>("octave_layers");
    sp.edge_threshold = p.get<double>("edge_threshold");
    sift_ = std::make_unique<graspflow::features::SiftExtractor>(sp);
    graspflow::recognition::RecognizerParams rp;
    rp.match.ratio = p.get<double>("ratio");
    rp.verify.min_inliers = p.get<int>("min_inliers");
    rp.max_objects = 1;
    for (const std::string& path : p.get<std::vector<std::string>>("models")) {
      try {
        recognizers_.push_back(std::make_unique<graspflow::recognition::Recognizer>(graspflow::recognition::load_model(path), rp));
      } catch (const graspflow::recognition::ModelError& e) {
        throw std::invalid_argument(std::string("parameter 'models': ") + e.what());
      }
    }
    if (recognizers_.empty()) throw std::invalid_argument("parameter 'models' names no model");
    split_ = p.get<bool>("split");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& img = ctx.in<gf::Image>("image");
    const auto& regions = ctx.in<gf::Detections>("regions");
    const cv::Mat grey = graspflow::features::to_grey(img.mat, img.encoding, "input 'image'");
    const int margin = ctx.params().get<int>("margin");
    gf::Detections out;
    out.image_size = regions.image_size;
    out.frame_id = regions.frame_id;
    gf::ObjectPoses objects;
    objects.frame_id = img.frame_id;
    for (const gf::Detection& r : regions.items) {
      cv::Rect roi = cv::Rect(r.box) + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin);
      roi &= cv::Rect(0, 0, grey.cols, grey.rows);
      if (roi.empty()) continue;
      cv::Mat mask;
      if (!r.mask.empty() && r.mask.size() == grey.size()) cv::dilate(r.mask, mask, cv::Mat(), cv::Point(-1, -1), margin);
      const gf::Features f = sift_->detect(grey, roi, mask);
      // Every object of the database found in the region: touching objects at nearly the same
      // depth grow into one region ([Stereo-RT100] §4.2 separates them only by depth).
      std::vector<std::pair<int, graspflow::recognition::Recognition>> found;
      for (std::size_t m = 0; m < recognizers_.size(); ++m) {
        const auto rec = recognizers_[m]->recognize(f);
        if (!rec.empty()) found.emplace_back(int(m), rec.front());
      }
      std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return a.second.hypothesis.inliers.size() > b.second.hypothesis.inliers.size();
      });
      if (found.empty()) {
        if (!ctx.params().get<bool>("keep_unknown")) continue;
        gf::Detection d = r;
        d.label = "unknown";
        d.score = 0;
        out.items.push_back(std::move(d));
        continue;
      }
      // Two or more objects in one region (touching at nearly one depth, which region growing
      // cannot separate): each region pixel goes to the object with the nearest inlier feature,
      // the features being where each object's texture was recognised.
      cv::Mat owner;  // per pixel: the index into `found` of the object with the nearest inlier
      if (found.size() > 1 && !r.mask.empty() && split_) {
        cv::Mat nearest(r.mask.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
        owner = cv::Mat::zeros(r.mask.size(), CV_8U);
        for (std::size_t k = 0; k < found.size(); ++k) {
          cv::Mat seeds(r.mask.size(), CV_8U, cv::Scalar(255)), dist;
          for (const auto& q : found[k].second.inlier_pixels) {
            const cv::Point pt(int(std::lround(q.x)), int(std::lround(q.y)));
            if (pt.inside(cv::Rect(0, 0, seeds.cols, seeds.rows))) seeds.at<std::uint8_t>(pt) = 0;
          }
          cv::distanceTransform(seeds, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
          const cv::Mat closer = dist < nearest;  // ties stay with the better-recognised object
          dist.copyTo(nearest, closer);
          owner.setTo(cv::Scalar(double(k)), closer);
        }
      }
      for (std::size_t k = 0; k < found.size(); ++k) {
        const auto& [m, rec] = found[k];
        gf::Detection d = r;
        d.label = recognizers_[std::size_t(m)]->model().name;
        d.class_id = m;
        d.score = double(rec.hypothesis.inliers.size());
        if (!owner.empty()) {
          const cv::Mat own = (owner == double(k)) & r.mask;  // a new Mat: d.mask shares the received pixels
          if (cv::countNonZero(own) == 0) continue;
          d.mask = own;
          d.box = cv::Rect2d(cv::boundingRect(own));
          ctx.log(gf::LogLevel::Debug, "one region holds " + std::to_string(found.size()) + " objects: split by their features");
        }
        gf::ObjectPose o = graspflow::recognition::image_pose(rec, recognizers_[std::size_t(m)]->model());
        o.box = d.box;  // the region's (after a split: its part)
        objects.objects.push_back(std::move(o));
        out.items.push_back(std::move(d));
      }
    }
    ctx.record("recognised", double(objects.objects.size()));
    ctx.emit("regions", std::move(out));
    ctx.emit("objects", std::move(objects));
  }

 private:
  std::unique_ptr<graspflow::features::SiftExtractor> sift_;
  std::vector<std::unique_ptr<graspflow::recognition::Recognizer>> recognizers_;
  bool split_ = true;
};

// ------------------------------------------------------------------ box_model
class BoxModelNode : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Box model of each region from its 3D points ([Stereo-RT100] §4.4: centroid, orientation from second-"
                   "order central moments, height, width across the minor axis) and a top grasp at the centroid with "
                   "the z' rule (eq. 12), fingers across the minor axis, opened to the width");
    c.input<gf::Disparity>("disparity", "the disparity the regions were grown on (metric depth Z = f B / d)");
    c.input<gf::Detections>("regions", "regions with masks (region_growing or sift_database_match), best first");
    c.primary_output<gf::ObjectPoses>("objects", "metric boxes in target_frame: pose at the centroid (yaw = major axis), size = length, width, height");
    c.output<gf::GraspTargets>("targets", "one top grasp per box the gripper can take, in target_frame");
    c.param<std::string>("target_frame", "base_link", "the robot's base frame (z up); a transform from the camera's frame must exist");
    c.param<double>("surface_z", 0.0, "m: height of the table top in target_frame");
    c.param<std::string>("centroid", "top_extent",
                         "x, y: the middle of the top face's extents along the principal axes, of the whole "
                         "footprint's, the mean of the top face's points, or the mean of all points (the paper's "
                         "eqs. 9–10)").one_of({"top_extent", "extent", "top", "all"});
    c.param<double>("top_band", 0.005, "m below the top that belongs to the top face").range(0.0005, 1);
    c.param<double>("trim", 0.02, "share of the points cut at each end for extents (outliers)").range(0, 0.4);
    c.param<std::int64_t>("min_points", 30, "points a region needs for a box").range(3, 10000000);
    c.param<double>("gripper_length", 0.06, "m the fingers reach below the palm ([Stereo-RT100] eq. 12: 6 cm)").range(0.001, 1);
    c.param<double>("width_margin", 0.01, "m added to the width for the opening").range(0, 1);
    c.param<double>("max_width", 0.1, "m: the gripper's stroke; a wider object gets no target").range(0.001, 2);
    c.param<std::string>("bias", "", "bias model file (graspflow stereo-errors --fit); empty: no correction").file();
    c.param<std::vector<std::string>>("labels", std::vector<std::string>{}, "labels that get grasps (empty: all but 'unknown' and 'region')");
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const std::string b = ctx.params().get<std::string>("bias");
    if (!b.empty()) {
      try {
        bias_ = st::load_bias(b);
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(std::string("parameter 'bias': ") + e.what());
      }
      const std::string tf = ctx.params().get<std::string>("target_frame");
      if (bias_->frame != tf)
        throw std::invalid_argument("parameter 'bias': the model was fitted in frame '" + bias_->frame + "', this node works in '" + tf + "'");
    }
  }

  void process(gf::NodeContext& ctx) override {
    const auto& d = checked_disparity(ctx);
    const auto& regions = ctx.in<gf::Detections>("regions");
    const auto& p = ctx.params();
    const std::string target = p.get<std::string>("target_frame");
    const auto T = ctx.frames().find(target, d.frame_id, ctx.timestamp());
    if (!T) throw std::runtime_error("no transform from the disparity's frame '" + d.frame_id + "' to '" + target + "' in the graph's frames");
    const gf::CameraModel cam = camera_of(d);
    st::BoxParams bp;
    bp.surface_z = p.get<double>("surface_z");
    const std::string from = p.get<std::string>("centroid");
    bp.centroid = from == "top" ? st::BoxParams::CentroidFrom::Top
                  : from == "all" ? st::BoxParams::CentroidFrom::All
                  : from == "extent" ? st::BoxParams::CentroidFrom::Extent : st::BoxParams::CentroidFrom::TopExtent;
    bp.top_band = p.get<double>("top_band");
    bp.trim = p.get<double>("trim");
    bp.min_points = p.get<int>("min_points");
    const auto labels = p.get<std::vector<std::string>>("labels");
    gf::ObjectPoses objects;
    objects.frame_id = target;
    gf::GraspTargets targets;
    targets.frame_id = target;
    graspflow::geometry::GraspParams gp;
    gp.width_margin = p.get<double>("width_margin");
    gp.max_width = p.get<double>("max_width");
    for (const gf::Detection& r : regions.items) {
      if (r.mask.empty()) throw std::invalid_argument("input 'regions': a region without a mask (region_growing gives them)");
      std::string why;
      if (!(d.baseline_m > 0)) throw std::invalid_argument("input 'disparity' has no baseline (metric points need Z = f B / d)");
      const auto box = st::fit_box(st::region_points(d.disparity, r.mask, cam, d.baseline_m, *T), bp, &why);
      if (!box) {
        ctx.log(gf::LogLevel::Debug, "region '" + r.label + "' has no box: " + why);
        continue;
      }
      Eigen::Vector3d c = box->centroid;
      if (bias_) c = bias_->correct(c);
      gf::ObjectPose o;
      o.id = r.label;
      o.metric = true;
      o.pose = Eigen::Translation3d(c) * Eigen::AngleAxisd(box->yaw, Eigen::Vector3d::UnitZ());
      o.size = Eigen::Vector3d(box->length, box->width, box->height);
      o.confidence = r.score;
      o.box = r.box;
      o.pixel = cv::Point2d(r.box.x + r.box.width / 2, r.box.y + r.box.height / 2);
      objects.objects.push_back(o);
      const bool wanted = labels.empty() ? (r.label != "unknown" && r.label != "region")
                                         : std::find(labels.begin(), labels.end(), r.label) != labels.end();
      if (!wanted) continue;
      const double zc = c.z() - bp.surface_z;  // the centroid's height above the table (h / 2, corrected)
      const Eigen::Vector3d at(c.x(), c.y(), bp.surface_z + st::grasp_height(box->height, zc, p.get<double>("gripper_length")));
      if (auto g = graspflow::geometry::top_grasp(r.label, at, box->yaw, o.size, r.score, gp)) targets.targets.push_back(*g);
      else ctx.log(gf::LogLevel::Info, "'" + r.label + "' is " + std::to_string(box->width) + " m wide: more than the gripper's max_width");
    }
    for (const auto& o : objects.objects) {
      ctx.record("box_x", o.pose.translation().x());
      ctx.record("box_y", o.pose.translation().y());
      ctx.record("box_z", o.pose.translation().z());
    }
    if (objects.objects.empty()) ctx.log(gf::LogLevel::Debug, "no object");
    ctx.emit("objects", std::move(objects));
    ctx.emit("targets", std::move(targets));
  }

 private:
  std::optional<st::BiasModel> bias_;
};

}  // namespace

GRASPFLOW_PLUGIN("stereo", "0.1.0", GRASPFLOW_NODE(StereoDisparity, "stereo_disparity"),
                 GRASPFLOW_NODE(DisparityAverage, "disparity_average"), GRASPFLOW_NODE(GroundRemoval, "ground_removal"),
                 GRASPFLOW_NODE(MorphOpen, "morph_open"), GRASPFLOW_NODE(RegionGrowing, "region_growing"),
                 GRASPFLOW_NODE(SiftDatabaseMatch, "sift_database_match"), GRASPFLOW_NODE(BoxModelNode, "box_model"));
