// color: HSV segmentation and image-moment centroids ([UR5-Kinect] §3.3, the "OpenCV method").
//
// Example graph (the wood range of [UR5-Kinect] §3.3):
//   hsv: {type: hsv_segmentation, params: {lower: [10, 43, 46], upper: [18, 255, 255]}}
//   edges:
//     - camera.image -> hsv.image
//     - hsv.objects -> locate.objects
#include <opencv2/imgproc.hpp>

#include "graspflow/plugin.hpp"
#include "graspflow/types/image.hpp"
#include "graspflow/types/object_poses.hpp"
#include "hsv.hpp"

namespace gf = graspflow;

namespace {

class HsvSegmentation : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("cv::inRange in HSV, morphology, connected components, centroid from image moments "
                   "(m10/m00, m01/m00); no pixels in range means no object, never a default position");
    c.input<gf::Image>("image", "bgr8 or rgb8");
    c.primary_output<gf::ObjectPoses>("objects",
                              "image-plane poses, largest first: pixel = centroid, box, angle_deg from the "
                              "second-order moments, confidence = share of the in-range pixels; empty: no object");
    c.output<gf::Image>("mask", "mono8, 255 on the kept components");
    c.param<std::vector<std::int64_t>>("lower", std::vector<std::int64_t>{10, 43, 46},
                                       "lower HSV bound [H 0..179, S, V] ([UR5-Kinect] wood: [10, 43, 46])")
        .range(0, 255)
        .size(3)
        .check<std::vector<std::int64_t>>([](const std::vector<std::int64_t>& v) { return v[0] <= 179; },
                                          "hue must be 0..179 (OpenCV's H = degrees / 2)");
    c.param<std::vector<std::int64_t>>("upper", std::vector<std::int64_t>{18, 255, 255},
                                       "upper HSV bound; a lower hue above the upper hue wraps through red")
        .range(0, 255)
        .size(3)
        .check<std::vector<std::int64_t>>([](const std::vector<std::int64_t>& v) { return v[0] <= 179; },
                                          "hue must be 0..179 (OpenCV's H = degrees / 2)");
    c.param<std::int64_t>("open_kernel", 3, "opening kernel size, px (removes specks); 0: off").range(0, 255);
    c.param<std::int64_t>("close_kernel", 5, "closing kernel size, px (fills holes); 0: off").range(0, 255);
    c.param<std::string>("kernel_shape", "ellipse", "structuring element").one_of({"rect", "cross", "ellipse"});
    c.param<std::string>("keep", "largest", "components reported").one_of({"largest", "all"});
    c.param<double>("min_area", 50.0, "smallest component kept, pixels").range(0, 1e9);
    c.param<std::string>("id", "object", "ObjectPose::id of the results");
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    params_.range = gf::color::make_range(p.get<std::vector<std::int64_t>>("lower"), p.get<std::vector<std::int64_t>>("upper"));
    params_.open_kernel = p.get<int>("open_kernel");
    params_.close_kernel = p.get<int>("close_kernel");
    const std::string shape = p.get<std::string>("kernel_shape");
    params_.kernel_shape = shape == "rect" ? cv::MORPH_RECT : shape == "cross" ? cv::MORPH_CROSS : cv::MORPH_ELLIPSE;
    params_.keep_all = p.get<std::string>("keep") == "all";
    params_.min_area = p.get<double>("min_area");
    if (!std::isfinite(params_.min_area)) throw std::invalid_argument("parameter 'min_area' must be a finite number");
  }

  void process(gf::NodeContext& ctx) override {
    const auto& img = ctx.in<gf::Image>("image");
    if (img.mat.empty()) throw std::invalid_argument("input 'image' is empty");
    if ((img.encoding != "bgr8" && img.encoding != "rgb8") || img.mat.type() != CV_8UC3)
      throw std::invalid_argument("input 'image': needs a bgr8 or rgb8 CV_8UC3 image, got encoding '" + img.encoding +
                                  "' with a " + cv::typeToString(img.mat.type()) + " matrix");
    cv::Mat bgr = img.mat;
    if (img.encoding == "rgb8") cv::cvtColor(img.mat, bgr, cv::COLOR_RGB2BGR);
    cv::Mat mask;
    const auto blobs = gf::color::segment(bgr, params_, mask);
    gf::ObjectPoses out;
    out.frame_id = img.frame_id;
    double total = 0;
    for (const auto& b : blobs) total += b.area;
    for (const auto& b : blobs) {
      gf::ObjectPose o;
      o.id = ctx.params().get<std::string>("id");
      o.pixel = b.centroid;
      o.angle_deg = b.angle_deg;
      o.box = cv::Rect2d(b.box);
      o.confidence = b.area / total;
      out.objects.push_back(o);
    }
    const bool found = !blobs.empty();
    ctx.record("hsv_found", found ? 1.0 : 0.0);
    if (found) ctx.record("hsv_area_px", blobs.front().area);
    // Said once per change, not every frame: an empty mask is "no object", not the image centre.
    if (!found && (was_found_ || ctx.invocation() == 0))
      ctx.log(gf::LogLevel::Info, "no object: no pixels in the HSV range survive (empty ObjectPoses)");
    was_found_ = found;
    gf::Image m;
    m.mat = mask;
    m.encoding = "mono8";
    m.frame_id = img.frame_id;
    m.camera = img.camera;
    ctx.emit("objects", std::move(out));
    ctx.emit("mask", std::move(m));
  }

 private:
  gf::color::SegmentParams params_;
  bool was_found_ = true;
};

}  // namespace

GRASPFLOW_PLUGIN("color", "0.1.0", GRASPFLOW_NODE(HsvSegmentation, "hsv_segmentation"))
