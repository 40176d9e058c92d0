// recognition: find a view-clustered model ([ToF-handover] §II.B) in a frame's SIFT features.
//
// Example graph (with the ROI back edge of [ToF-handover] §II.C):
//   sift: {type: sift_features}
//   find: {type: view_cluster_recognizer, params: {model: models/cube.yml.gz}}
//   edges:
//     - camera.image -> sift.image
//     - sift.features -> find.features
//     - {from: find.detections, to: sift.roi, back_edge: true}
#include <cmath>

#include "graspflow/plugin.hpp"
#include "graspflow/types/detections.hpp"
#include "graspflow/types/features.hpp"
#include "graspflow/types/object_poses.hpp"
#include "recognizer.hpp"

namespace gf = graspflow;
namespace rec = graspflow::recognition;

namespace {

class ViewClusterRecognizer : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("Recognises a view-clustered SIFT model (graspflow train-views): per-view FLANN matching with "
                   "Lowe's ratio test, Hough voting, least-squares similarity verification");
    c.input<gf::Features>("features", "SIFT features of the frame (sift_features, same SIFT parameters as training)");
    c.primary_output<gf::ObjectPoses>("objects",
                              "image-plane poses: pixel = object centre proposed by the matched features, scale, "
                              "angle_deg, box, inliers, confidence = score; empty when not found");
    c.output<gf::Detections>("detections", "the same as boxes (feed sift_features.roi through a back edge)");
    c.required_param<std::string>("model", "model file written by graspflow train-views (relative to the graph)").file();
    c.param<double>("ratio", 0.8, "Lowe's ratio test: nearest / second-nearest distance below this").range(0.1, 1.0);
    c.param<std::int64_t>("min_inliers", 10, "verified matches needed to report the object").range(3, 100000);
    c.param<double>("max_error_fraction", 0.05,
                    "accept when e <= this x the training-image dimension x the scale (the clustering "
                    "threshold T of [ToF-handover] §II.B)")
        .range(0.001, 10);
    c.param<std::int64_t>("max_objects", 1, "instances reported per frame").range(1, 1000);
    c.param<double>("orientation_bin_deg", 30.0, "Hough orientation bin ([ToF-handover] §II.B: 30)")
        .range(1, 180);
    c.param<double>("scale_bin_factor", 2.0, "Hough scale bin factor ([ToF-handover] §II.B: 2)")
        .range(1.1, 16);
    c.param<double>("location_bin_fraction", 0.25,
                    "Hough location bin / maximum model dimension ([ToF-handover] §II.B: 0.25)")
        .range(0.01, 10);
    c.param<double>("outlier_fraction", 0.125, "residual beyond this x model dimension x scale is an outlier")
        .range(0.001, 10);
    c.param<std::string>("refine", "affine",
                         "affine: each verified similarity refined to an affine fit of its inliers before the centre "
                         "and box are reported (Lowe 2004 §7.4; follows a surface turned out of the image plane); "
                         "similarity: the similarity's ([ToF-handover] §II.B)")
        .one_of({"affine", "similarity"});
    c.param<std::int64_t>("flann_checks", 64, "kd-tree leaves visited per query (more: slower, more exact)")
        .range(1, 100000);
    c.default_on_error(gf::OnError::Stop);
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    for (const char* name : {"ratio", "max_error_fraction", "orientation_bin_deg", "scale_bin_factor",
                             "location_bin_fraction", "outlier_fraction"})
      if (!std::isfinite(p.get<double>(name)))
        throw std::invalid_argument(std::string("parameter '") + name + "' must be a finite number");
    rec::RecognizerParams rp;
    rp.match.ratio = p.get<double>("ratio");
    rp.match.checks = p.get<int>("flann_checks");
    rp.verify.min_inliers = p.get<int>("min_inliers");
    rp.verify.outlier_fraction = p.get<double>("outlier_fraction");
    rp.max_error_fraction = p.get<double>("max_error_fraction");
    rp.max_objects = p.get<int>("max_objects");
    rp.refine_affine = p.get<std::string>("refine") == "affine";
    rp.hough.orientation_bin_deg = p.get<double>("orientation_bin_deg");
    rp.hough.scale_bin_factor = p.get<double>("scale_bin_factor");
    rp.hough.location_bin_fraction = p.get<double>("location_bin_fraction");
    const std::string path = p.get<std::string>("model");  // resolved by the loader (.file())
    try {
      recognizer_ = std::make_unique<rec::Recognizer>(rec::load_model(path), rp);
    } catch (const rec::ModelError& e) {
      throw std::invalid_argument(std::string("parameter 'model': ") + e.what());
    }
    ctx.log(gf::LogLevel::Info, "model '" + recognizer_->model().name + "': " +
                                    std::to_string(recognizer_->model().views.size()) + " views, " +
                                    std::to_string(recognizer_->model().feature_count()) + " features");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& f = ctx.in<gf::Features>("features");
    if (!f.keypoints.empty()) {
      const int cols = recognizer_->model().views.front().descriptors.cols;
      if (f.descriptors.rows != static_cast<int>(f.keypoints.size()) || f.descriptors.type() != CV_32F ||
          f.descriptors.cols != cols)
        throw std::invalid_argument("input 'features': expected one CV_32F descriptor of " + std::to_string(cols) +
                                    " values per keypoint (SIFT), got " + std::to_string(f.descriptors.rows) + " x " +
                                    std::to_string(f.descriptors.cols) + " " + cv::typeToString(f.descriptors.type()) +
                                    " for " + std::to_string(f.keypoints.size()) + " keypoints");
      for (const auto& k : f.keypoints)
        if (!std::isfinite(k.pt.x) || !std::isfinite(k.pt.y) || !(k.size > 0) || !std::isfinite(k.angle))
          throw std::invalid_argument("input 'features': a keypoint has a non-finite location, size or angle");
    }
    const auto& model = recognizer_->model();
    gf::ObjectPoses objects;
    objects.frame_id = f.frame_id;
    gf::Detections dets;
    dets.frame_id = f.frame_id;
    dets.image_size = f.image_size;
    for (const auto& r : recognizer_->recognize(f)) {
      objects.objects.push_back(rec::image_pose(r, model));
      gf::Detection d;
      d.class_id = 0;
      d.label = model.name;
      d.score = r.score;
      d.box = r.bounds;
      d.rotated = r.box;
      dets.items.push_back(d);
    }
    const bool found = !objects.objects.empty();
    ctx.record("recognized", found ? 1.0 : 0.0);
    if (found) ctx.record("recognition_inliers", objects.objects.front().inliers);
    if (found != was_found_)
      ctx.log(gf::LogLevel::Info, found ? "'" + model.name + "' found" : "'" + model.name + "' lost");
    was_found_ = found;
    ctx.emit("objects", std::move(objects));
    ctx.emit("detections", std::move(dets));
  }

 private:
  std::unique_ptr<rec::Recognizer> recognizer_;
  bool was_found_ = false;
};

}  // namespace

GRASPFLOW_PLUGIN("recognition", "0.1.0", GRASPFLOW_NODE(ViewClusterRecognizer, "view_cluster_recognizer"))
