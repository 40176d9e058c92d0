// draw_detections: the camera image with what the graph found drawn on it, written as PNG.
//
// Example graph:
//   draw: {type: draw_detections, params: {path: ur5_kinect_sift.png}}
//   edges:
//     - kinect.image -> draw.image
//     - find.objects -> draw.objects
//     - locate.objects -> draw.located
//     - kinect.ground_truth -> draw.ground_truth
#include <cctype>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval_nodes.hpp"
#include "graspflow/types/image.hpp"
#include "pose_error.hpp"

namespace graspflow::eval {
namespace {

const cv::Scalar kFound(0, 215, 255), kCentre(0, 0, 255), kTruth(60, 200, 60), kText(255, 255, 255);

void label(cv::Mat& img, const std::string& text, cv::Point at) {
  // Dark outline under the text, readable on any background.
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, kText, 1, cv::LINE_AA);
}

class DrawDetections : public Node {
 public:
  static Contract describe() {
    Contract c("Draws image-plane detections (box, centre, in-plane angle), their metric positions and the ground "
               "truth's projected centre and error on the camera image, and writes it as an image file");
    c.input<Image>("image", "bgr8, rgb8 or mono8, with its CameraModel for the ground truth's projection");
    c.optional_input<ObjectPoses>("objects", "image-plane poses (recogniser, hsv_segmentation)");
    c.optional_input<ObjectPoses>("located", "metric poses (pixel_to_world): their positions are written beside");
    c.optional_input<GroundTruth>("ground_truth", "from the sim sensor: true centres and the error of `located`");
    c.output<Image>("image", "the annotated image (bgr8)");
    c.param<std::string>("path", "detections.png",
                         "file to write, relative to the working directory; a printf %d in it takes the frame index");
    c.param<std::int64_t>("every", 0,
                          "write every Nth frame; 0: only at stop, one frame chosen by `keep`")
        .range(0, 1000000);
    c.param<std::string>("keep", "first",
                         "every = 0: the first frame where something was found (the scene before the arm moved) or "
                         "the last; the last frame when nothing was found")
        .one_of({"first", "last"});
    return c;
  }

  void start(NodeContext& ctx) override {
    path_ = ctx.params().get<std::string>("path");
    if (path_.empty()) throw std::invalid_argument("parameter 'path' must not be empty");
    // The path becomes a printf format: allow exactly one %d (with optional zero-padded width).
    const auto pct = path_.find('%');
    if (pct != std::string::npos) {
      std::size_t i = pct + 1;
      while (i < path_.size() && std::isdigit(static_cast<unsigned char>(path_[i]))) ++i;
      if (i >= path_.size() || path_[i] != 'd' || path_.find('%', i) != std::string::npos)
        throw std::invalid_argument("parameter 'path': the only % allowed is one %d (e.g. out_%04d.png), got '" +
                                    path_ + "'");
    }
    every_ = ctx.params().get<std::int64_t>("every");
    keep_last_ = ctx.params().get<std::string>("keep") == "last";
  }

  void process(NodeContext& ctx) override {
    const auto& img = ctx.in<Image>("image");
    if (img.mat.empty()) throw std::invalid_argument("input 'image' is empty");
    cv::Mat out;
    if (img.mat.type() == CV_8UC1) cv::cvtColor(img.mat, out, cv::COLOR_GRAY2BGR);
    else if (img.mat.type() == CV_8UC3 && img.encoding == "rgb8") cv::cvtColor(img.mat, out, cv::COLOR_RGB2BGR);
    else if (img.mat.type() == CV_8UC3) out = img.mat.clone();
    else throw std::invalid_argument("input 'image': needs an 8-bit mono or colour image, got " + cv::typeToString(img.mat.type()));

    bool found = false;
    if (ctx.has("objects"))
      for (const auto& o : ctx.in<ObjectPoses>("objects").objects) {
        if (!std::isfinite(o.pixel.x) || !std::isfinite(o.pixel.y)) continue;
        found = true;
        if (o.box.area() > 0) cv::rectangle(out, cv::Rect(o.box), kFound, 1, cv::LINE_AA);
        const cv::Point2d c = o.pixel;
        cv::drawMarker(out, c, kCentre, cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
        const double a = o.angle_deg * M_PI / 180.0;
        cv::line(out, c, c + 30.0 * cv::Point2d(std::cos(a), std::sin(a)), kCentre, 1, cv::LINE_AA);
        label(out, o.id, cv::Point(int(o.box.x), int(std::max(12.0, o.box.y - 4))));
      }
    const GroundTruth* gt = ctx.has("ground_truth") ? &ctx.in<GroundTruth>("ground_truth") : nullptr;
    if (gt && img.camera)
      for (const auto& g : gt->objects)
        if (auto p = img.camera->project(g.pose_sensor.translation()))
          cv::circle(out, cv::Point2d(p->x(), p->y()), 5, kTruth, 1, cv::LINE_AA);
    int line = 0;
    if (ctx.has("located")) {
      const auto& located = ctx.in<ObjectPoses>("located");
      std::optional<Eigen::Isometry3d> T;
      if (gt && !located.frame_id.empty()) {
        try {
          T = frame_T_world(ctx.frames(), located.frame_id, *gt);
        } catch (const FrameError&) {
          // No way to the ground truth: positions only.
        }
      }
      for (const auto& o : located.objects) {
        char b[200];
        const Eigen::Vector3d p = o.pose.translation();
        int n = std::snprintf(b, sizeof b, "%s at (%.3f, %.3f, %.3f) m in %s", o.id.c_str(), p.x(), p.y(), p.z(),
                              located.frame_id.c_str());
        if (T)
          for (const auto& e : position_errors(ObjectPoses{{o}, located.frame_id}, *gt, *T))
            std::snprintf(b + n, sizeof b - std::size_t(n), ", error %.1f mm", e.norm() * 1000);
        label(out, b, cv::Point(8, 18 + 18 * line++));
      }
    }
    if (gt) label(out, "o ground truth   + found", cv::Point(8, out.rows - 10));
    if (every_ > 0 && ctx.invocation() % every_ == 0) write(ctx, out, ctx.invocation());
    if ((found && (keep_last_ || !kept_found_)) || !kept_found_) {
      kept_ = out;
      kept_index_ = ctx.invocation();
      kept_found_ = found;
    }
    Image a;
    a.mat = out;
    a.encoding = "bgr8";
    a.frame_id = img.frame_id;
    a.camera = img.camera;
    ctx.emit("image", std::move(a));
  }

  void stop(NodeContext& ctx) override {
    if (every_ == 0 && !kept_.empty()) write(ctx, kept_, kept_index_);
  }

 private:
  void write(NodeContext& ctx, const cv::Mat& m, std::int64_t index) {
    std::string file = path_;
    if (path_.find('%') != std::string::npos) {
      char b[1024];
      std::snprintf(b, sizeof b, path_.c_str(), static_cast<int>(index));
      file = b;
    }
    bool ok = false;
    try {
      ok = cv::imwrite(file, m);
    } catch (const cv::Exception&) {
    }
    // A picture that cannot be written is worth a warning, not the run.
    if (!ok) ctx.log(LogLevel::Warn, "cannot write '" + file + "'");
    else if (every_ == 0) ctx.log(LogLevel::Info, "wrote " + file);
  }
  std::string path_;
  std::int64_t every_ = 0, kept_index_ = 0;
  bool keep_last_ = false, kept_found_ = false;
  cv::Mat kept_;
};

}  // namespace

NodeType draw_detections_type() { return GRASPFLOW_NODE(DrawDetections, "draw_detections"); }

}  // namespace graspflow::eval
