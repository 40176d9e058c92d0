// yolo: YOLO detection through OpenCV DNN ([UR10e-binpick] §3.4).
//
// Example graph (the bin-picking cell's detector, trained by tools/yolo):
//   detect: {type: yolo_detector, params: {model: ../plugins/yolo/models/binpick_yolo.onnx,
//                                          names: ../plugins/yolo/models/binpick.names}}
//   edges:
//     - camera.image -> detect.image
//     - detect.detections -> orient.detections
#include <opencv2/imgproc.hpp>

#include "graspflow/plugin.hpp"
#include "graspflow/types/image.hpp"
#include "yolo.hpp"

namespace gf = graspflow;

namespace {

class YoloDetector : public gf::Node {
 public:
  static gf::Contract describe() {
    gf::Contract c("YOLO through OpenCV DNN: darknet cfg + weights or ONNX (YOLOv5 [1, N, 5+C] or YOLOv8 [1, 4+C, N] "
                   "outputs), letterboxed input, confidence threshold, class-wise NMS; boxes in the image's pixels");
    c.input<gf::Image>("image", "bgr8, rgb8 or mono8");
    c.primary_output<gf::Detections>("detections", "per object: class_id, label (from the names file), score, box; best first");
    c.required_param<std::string>("model", "network: a .onnx file or a darknet .cfg (with `weights`)").file();
    c.param<std::string>("weights", "", "darknet .weights (with a .cfg model)").file();
    c.param<std::string>("names", "", "class names, one per line, in the network's class order; empty: classes by number")
        .file();
    c.param<std::int64_t>("input_width", 0, "network input width, px; 0: the cfg's [net] width, the ONNX file's input, or 320").range(0, 4096);
    c.param<std::int64_t>("input_height", 0, "network input height, px; 0: the cfg's [net] height, the ONNX file's input, or 320").range(0, 4096);
    c.param<bool>("letterbox", true, "keep the image's aspect ratio and pad with grey (as the network was trained); false: stretch");
    c.param<double>("confidence", 0.25, "lowest score kept (darknet's default threshold)").range(0, 1);
    c.param<double>("nms_iou", 0.45, "non-maximum suppression: boxes of one class overlapping more than this are one").range(0, 1);
    c.param<std::string>("flips", "none", "test-time flips merged with the plain pass: none, lr (left-right: 2 passes), lrud (4 passes)")
        .one_of({"none", "lr", "lrud"});
    c.param<bool>("box_vote", false, "each kept box the score-weighted mean of the boxes NMS merged into it (YOLOv5's merge)");
    c.param<std::string>("head", "auto", "output layout").one_of({"auto", "darknet", "yolov5", "yolov8"});
    c.param<std::string>("backend", "opencv", "cv::dnn backend").one_of({"opencv", "cuda"});
    c.param<std::string>("target", "cpu", "cv::dnn target").one_of({"cpu", "opencl", "cuda"});
    return c;
  }

  void start(gf::NodeContext& ctx) override {
    const auto& p = ctx.params();
    gf::yolo::DetectorOptions o;
    o.model = p.get<std::string>("model");
    o.weights = p.get<std::string>("weights");
    o.names = p.get<std::string>("names");
    o.input = {p.get<int>("input_width"), p.get<int>("input_height")};
    o.letterbox = p.get<bool>("letterbox");
    o.confidence = p.get<double>("confidence");
    o.nms_iou = p.get<double>("nms_iou");
    o.flips = p.get<std::string>("flips");
    o.box_vote = p.get<bool>("box_vote");
    o.head = gf::yolo::head_from_string(p.get<std::string>("head"));
    o.backend = p.get<std::string>("backend");
    o.target = p.get<std::string>("target");
    detector_ = std::make_unique<gf::yolo::Detector>(o);
  }

  void process(gf::NodeContext& ctx) override {
    const auto& img = ctx.in<gf::Image>("image");
    if (img.mat.empty()) throw std::invalid_argument("input 'image' is empty");
    if (img.mat.depth() != CV_8U || (img.mat.channels() != 1 && img.mat.channels() != 3))
      throw std::invalid_argument("input 'image': needs an 8-bit colour or grey image, got " + cv::typeToString(img.mat.type()));
    cv::Mat bgr = img.mat;
    if (img.encoding == "rgb8") cv::cvtColor(img.mat, bgr, cv::COLOR_RGB2BGR);
    gf::Detections d = detector_->detect(bgr);
    d.frame_id = img.frame_id;
    ctx.record("yolo_detections", static_cast<double>(d.items.size()));
    ctx.emit("detections", std::move(d));
  }

 private:
  std::unique_ptr<gf::yolo::Detector> detector_;
};

}  // namespace

GRASPFLOW_PLUGIN("yolo", "0.1.0", GRASPFLOW_NODE(YoloDetector, "yolo_detector"))
