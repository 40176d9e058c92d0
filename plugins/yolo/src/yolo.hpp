// YOLO detection through OpenCV DNN ([UR10e-binpick] §3.4: YOLO run with OpenCV's DNN module):
// darknet cfg + weights (YOLOv3/v4-tiny "yolo" layers) and ONNX models with YOLOv5's output
// ([1, N, 5 + C]: cx, cy, w, h in input pixels, objectness, class scores) or YOLOv8's
// ([1, 4 + C, N], no objectness); letterboxed input, confidence threshold, class-wise NMS.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "graspflow/types/detections.hpp"

namespace graspflow::yolo {

enum class Head { Auto, Darknet, YoloV5, YoloV8 };
Head head_from_string(const std::string& s);  // auto, darknet, yolov5, yolov8

struct DetectorOptions {
  std::string model;    // .onnx, or a darknet .cfg (then `weights`)
  std::string weights;  // darknet .weights
  std::string names;    // class names, one per line; "" = classes named by number
  cv::Size input{0, 0};  // network input; 0 x 0: the cfg's [net] width/height (darknet), the ONNX file's input shape, or 320 x 320
  bool letterbox = true;  // keep the aspect ratio, pad with grey 114 (as YOLOv5); false: stretch
  double confidence = 0.25, nms_iou = 0.45;
  // Test-time flips: the network also sees the letterboxed input mirrored left-right ("lr") or
  // mirrored left-right, up-down and both ("lrud"), in one batch; the boxes are mirrored back and
  // merged with the plain pass's. "none": one pass.
  std::string flips = "none";
  // Box voting (YOLOv5's merge NMS): each box NMS keeps becomes the score-weighted mean of the boxes
  // of its class overlapping it by more than `nms_iou`; false: the kept box as it is.
  bool box_vote = false;
  Head head = Head::Auto;
  std::string backend = "opencv", target = "cpu";  // cv::dnn backend / target
};

// Input pixel = image pixel * scale + pad.
struct Letterbox {
  double sx = 1, sy = 1;
  cv::Point2d pad;
};
Letterbox letterbox_for(cv::Size image, cv::Size input, bool keep_aspect);
// The network's input blob (1 x 3 x H x W, RGB, 0..1) of a bgr8 or mono8 image.
cv::Mat make_blob(const cv::Mat& image, cv::Size input, const Letterbox& lb);

struct Candidate {
  int cls = 0;
  float score = 0;
  cv::Rect2d box;  // input pixels
};
// Candidates scoring >= `confidence` from the network's outputs (as cv::dnn::Net::forward gives
// them). std::runtime_error when their shape does not fit `classes` and `head`.
std::vector<Candidate> decode(const std::vector<cv::Mat>& outputs, Head head, int classes, cv::Size input, double confidence);
// Non-maximum suppression within each class; with `vote`, each kept box is the score-weighted
// mean of the candidates of its class overlapping it by more than `iou` (itself included).
std::vector<Candidate> nms_per_class(const std::vector<Candidate>& candidates, double iou, bool vote = false);
// The flips of `DetectorOptions::flips` as cv::flip codes (-2: none, 1: left-right, 0: up-down,
// -1: both); std::invalid_argument for another name.
std::vector<int> flip_codes(const std::string& flips);

// The first graph input's height and width of an ONNX file (NCHW, as YOLOv5's exports and
// tools/yolo/train.py's), read from the file's protobuf; {0, 0} when the file is no ONNX model or
// the input has no fixed 4-d shape.
cv::Size onnx_input_size(const std::string& path);

class Detector {
 public:
  // Loads the network and runs it once on a blank image: a file that is no network, or whose
  // outputs do not fit the names' class count, is a std::runtime_error naming the file.
  explicit Detector(const DetectorOptions& options);
  Detections detect(const cv::Mat& image);
  int classes() const { return classes_; }
  const std::vector<std::string>& names() const { return names_; }
  cv::Size input() const { return input_; }
  Head head() const { return head_; }

 private:
  std::vector<cv::Mat> forward(const cv::Mat& blob);
  DetectorOptions o_;
  std::vector<int> flips_;
  cv::dnn::Net net_;
  std::vector<std::string> names_, out_names_;
  cv::Size input_;
  Head head_ = Head::Auto;
  int classes_ = 0;
};

}  // namespace graspflow::yolo
