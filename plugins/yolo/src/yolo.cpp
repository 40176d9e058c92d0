#include "yolo.hpp"

#include "labels.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace graspflow::yolo {

namespace {

std::string shape_of(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? ", " : "") + std::to_string(m.size[i]);
  return s + "]";
}

// The [net] section's width and height of a darknet cfg (0 where missing).
cv::Size cfg_input(const std::string& cfg) {
  std::ifstream in(cfg);
  std::string line, section;
  cv::Size s;
  while (std::getline(in, line)) {
    line.erase(std::remove_if(line.begin(), line.end(), ::isspace), line.end());
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line[0] == '[') {
      if (!section.empty()) break;  // only the first section, [net]
      section = line;
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "width") s.width = std::atoi(value.c_str());
    if (key == "height") s.height = std::atoi(value.c_str());
  }
  return s;
}

void require_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (path.empty()) throw std::runtime_error(std::string("no ") + what + " file given");
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(std::string(what) + " file '" + path + "' does not exist");
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && std::equal(e.rbegin(), e.rend(), s.rbegin(), [](char a, char b) { return std::tolower(a) == b; });
}

// A protobuf message's fields, as much of the wire format as reading an ONNX file's input needs
// (https://protobuf.dev/programming-guides/encoding/): varints and length-delimited fields are
// read, fixed 32/64-bit ones skipped.
struct ProtoField {
  std::uint64_t number = 0, varint = 0;
  int wire = 0;
  const char* data = nullptr;  // length-delimited: the payload
  std::size_t size = 0;
};

bool read_varint(const char*& p, const char* end, std::uint64_t& v) {
  v = 0;
  for (int shift = 0; p < end && shift < 64; shift += 7) {
    const auto byte = static_cast<unsigned char>(*p++);
    v |= std::uint64_t(byte & 0x7f) << shift;
    if (!(byte & 0x80)) return true;
  }
  return false;
}

// The fields of one message; false on a malformed one.
bool proto_fields(const char* p, const char* end, std::vector<ProtoField>& out) {
  while (p < end) {
    std::uint64_t tag = 0;
    if (!read_varint(p, end, tag)) return false;
    ProtoField f;
    f.number = tag >> 3;
    f.wire = static_cast<int>(tag & 7);
    if (f.wire == 0) {
      if (!read_varint(p, end, f.varint)) return false;
    } else if (f.wire == 2) {
      std::uint64_t n = 0;
      if (!read_varint(p, end, n) || n > std::uint64_t(end - p)) return false;
      f.data = p, f.size = static_cast<std::size_t>(n);
      p += n;
    } else if (f.wire == 1 || f.wire == 5) {
      const std::ptrdiff_t n = f.wire == 1 ? 8 : 4;
      if (end - p < n) return false;
      p += n;
    } else {
      return false;  // groups (3, 4) are not in ONNX's schema
    }
    out.push_back(f);
  }
  return true;
}

std::vector<ProtoField> fields_of(const ProtoField& f) {
  std::vector<ProtoField> out;
  if (f.wire != 2 || !proto_fields(f.data, f.data + f.size, out)) out.clear();
  return out;
}

// Rows of candidates: [N, K] whatever layout the output came in.
cv::Mat rows_of(const cv::Mat& out) {
  if (out.dims == 2) return out;
  if (out.dims == 3 && out.size[0] == 1) return cv::Mat(out.size[1], out.size[2], CV_32F, const_cast<uchar*>(out.ptr()));
  throw std::runtime_error("a network output of shape " + shape_of(out) + " is no YOLO output");
}

}  // namespace

Head head_from_string(const std::string& s) {
  if (s == "auto") return Head::Auto;
  if (s == "darknet") return Head::Darknet;
  if (s == "yolov5") return Head::YoloV5;
  if (s == "yolov8") return Head::YoloV8;
  throw std::invalid_argument("head '" + s + "' is not auto, darknet, yolov5 or yolov8");
}

cv::Size onnx_input_size(const std::string& path) {
  // onnx.proto: ModelProto.graph = 7; GraphProto.input = 11 (ValueInfoProto), .initializer = 5
  // (TensorProto, name = 8: older exports list weights among the inputs too); ValueInfoProto.name = 1,
  // .type = 2; TypeProto.tensor_type = 1; TypeProto.Tensor.shape = 2; TensorShapeProto.dim = 1;
  // Dimension.dim_value = 1.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<ProtoField> model;
  if (bytes.empty() || !proto_fields(bytes.data(), bytes.data() + bytes.size(), model)) return {};
  // A copy of the first length-delimited field `number` (its payload points into `bytes`).
  auto first = [](const std::vector<ProtoField>& fs, std::uint64_t number) -> std::optional<ProtoField> {
    for (const auto& f : fs)
      if (f.number == number && f.wire == 2) return f;
    return std::nullopt;
  };
  const auto graph = first(model, 7);
  if (!graph) return {};
  const auto g = fields_of(*graph);
  std::vector<std::string> weights;
  for (const auto& f : g)
    if (f.number == 5)
      if (const auto name = first(fields_of(f), 8)) weights.emplace_back(name->data, name->size);
  for (const auto& f : g) {
    if (f.number != 11) continue;
    const auto value = fields_of(f);
    const auto name = first(value, 1);
    if (name && std::find(weights.begin(), weights.end(), std::string(name->data, name->size)) != weights.end()) continue;
    const auto type = first(value, 2);
    const auto tensor = type ? first(fields_of(*type), 1) : std::nullopt;
    const auto shape = tensor ? first(fields_of(*tensor), 2) : std::nullopt;
    if (!shape) return {};
    std::vector<std::int64_t> dims;
    for (const auto& d : fields_of(*shape)) {
      if (d.number != 1) continue;
      std::int64_t v = 0;  // a symbolic dimension (dim_param) stays 0
      for (const auto& x : fields_of(d))
        if (x.number == 1 && x.wire == 0) v = static_cast<std::int64_t>(x.varint);
      dims.push_back(v);
    }
    if (dims.size() != 4 || dims[2] <= 0 || dims[3] <= 0 || dims[2] > 16384 || dims[3] > 16384) return {};
    return {static_cast<int>(dims[3]), static_cast<int>(dims[2])};
  }
  return {};
}

Letterbox letterbox_for(cv::Size image, cv::Size input, bool keep_aspect) {
  Letterbox lb;
  lb.sx = double(input.width) / image.width;
  lb.sy = double(input.height) / image.height;
  if (keep_aspect) {
    lb.sx = lb.sy = std::min(lb.sx, lb.sy);
    // As the training recipe's letterbox (tools/yolo/letterbox.cpp): the scaled size rounded, the
    // padding split by integer division (an odd pixel goes right / bottom).
    const int nw = static_cast<int>(std::lround(image.width * lb.sx)), nh = static_cast<int>(std::lround(image.height * lb.sy));
    lb.pad = {double((input.width - nw) / 2), double((input.height - nh) / 2)};
  }
  return lb;
}

namespace {

// The image resized into the input canvas, padded with grey 114 (as YOLOv5), BGR.
cv::Mat letterboxed(const cv::Mat& image, cv::Size input, const Letterbox& lb) {
  cv::Mat bgr;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else bgr = image;
  cv::Mat canvas(input, CV_8UC3, cv::Scalar::all(114));
  const cv::Size scaled(static_cast<int>(std::lround(image.cols * lb.sx)), static_cast<int>(std::lround(image.rows * lb.sy)));
  const cv::Rect roi(static_cast<int>(std::lround(lb.pad.x)), static_cast<int>(std::lround(lb.pad.y)),
                     std::min(scaled.width, input.width), std::min(scaled.height, input.height));
  // INTER_AREA when shrinking, as the training recipe's letterbox: at 640 -> 384 (x 0.6)
  // INTER_LINEAR would sample instead of average, and the net would see other pixels than it was
  // trained on (at an exact 2:1 the two are the same).
  cv::Mat resized;
  cv::resize(bgr, resized, scaled, 0, 0, std::min(lb.sx, lb.sy) < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  resized(cv::Rect(0, 0, roi.width, roi.height)).copyTo(canvas(roi));
  return canvas;
}

cv::Mat blob_of(const cv::Mat& canvas) {
  return cv::dnn::blobFromImage(canvas, 1.0 / 255, canvas.size(), cv::Scalar(), /*swapRB=*/true, /*crop=*/false);
}

}  // namespace

cv::Mat make_blob(const cv::Mat& image, cv::Size input, const Letterbox& lb) { return blob_of(letterboxed(image, input, lb)); }

std::vector<Candidate> decode(const std::vector<cv::Mat>& outputs, Head head, int classes, cv::Size input, double confidence) {
  std::vector<Candidate> out;
  for (const cv::Mat& o : outputs) {
    Head h = head;
    cv::Mat rows;
    if (h == Head::Auto) {
      if (o.dims == 2 && o.cols == 5 + classes) h = Head::Darknet;
      else if (o.dims == 3 && o.size[2] == 5 + classes) h = Head::YoloV5;
      else if (o.dims == 3 && o.size[1] == 4 + classes) h = Head::YoloV8;
      else
        throw std::runtime_error("the network's output " + shape_of(o) + " fits none of the YOLO heads for " +
                                 std::to_string(classes) + " classes (darknet [N, " + std::to_string(5 + classes) +
                                 "], YOLOv5 [1, N, " + std::to_string(5 + classes) + "], YOLOv8 [1, " +
                                 std::to_string(4 + classes) + ", N]): does the names file fit the model?");
    }
    if (h == Head::YoloV8) {
      if (o.dims != 3 || o.size[1] != 4 + classes)
        throw std::runtime_error("a YOLOv8 output needs [1, " + std::to_string(4 + classes) + ", N], not " + shape_of(o));
      cv::transpose(cv::Mat(o.size[1], o.size[2], CV_32F, const_cast<uchar*>(o.ptr())), rows);
    } else {
      rows = rows_of(o);
      if (rows.cols != 5 + classes)
        throw std::runtime_error("a " + std::string(h == Head::Darknet ? "darknet" : "YOLOv5") + " output needs " +
                                 std::to_string(5 + classes) + " values per row (" + std::to_string(classes) +
                                 " classes), not " + shape_of(o));
    }
    const int first_class = h == Head::YoloV8 ? 4 : 5;
    for (int r = 0; r < rows.rows; ++r) {
      const float* d = rows.ptr<float>(r);
      cv::Point best;
      double best_score = 0;
      cv::minMaxLoc(cv::Mat(1, classes, CV_32F, const_cast<float*>(d + first_class)), nullptr, &best_score, nullptr, &best);
      // Darknet's class scores are already objectness x class probability (OpenCV's region layer);
      // YOLOv5's are not; YOLOv8 has no objectness.
      const double score = h == Head::YoloV5 ? best_score * d[4] : best_score;
      if (score < confidence || !std::isfinite(score)) continue;
      double cx = d[0], cy = d[1], w = d[2], hh = d[3];
      if (h == Head::Darknet) cx *= input.width, cy *= input.height, w *= input.width, hh *= input.height;  // normalised there
      out.push_back({best.x, static_cast<float>(score), cv::Rect2d(cx - w / 2, cy - hh / 2, w, hh)});
    }
  }
  return out;
}

std::vector<Candidate> nms_per_class(const std::vector<Candidate>& candidates, double iou, bool vote) {
  std::vector<Candidate> kept;
  std::vector<int> classes;
  for (const auto& c : candidates)
    if (std::find(classes.begin(), classes.end(), c.cls) == classes.end()) classes.push_back(c.cls);
  std::sort(classes.begin(), classes.end());
  for (int cls : classes) {
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    for (const auto& c : candidates)
      if (c.cls == cls) boxes.push_back(c.box), scores.push_back(c.score);
    std::vector<int> keep;
    cv::dnn::NMSBoxes(boxes, scores, 0.0f, static_cast<float>(iou), keep);
    for (int k : keep) {
      Candidate c{cls, scores[static_cast<std::size_t>(k)], boxes[static_cast<std::size_t>(k)]};
      if (vote) {
        double w = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        for (std::size_t i = 0; i < boxes.size(); ++i) {
          const cv::Rect2d& b = boxes[i];
          const double inter = (b & c.box).area(), uni = b.area() + c.box.area() - inter;
          if (uni <= 0 || inter / uni <= iou) continue;
          w += scores[i], x0 += scores[i] * b.x, y0 += scores[i] * b.y, x1 += scores[i] * b.br().x, y1 += scores[i] * b.br().y;
        }
        if (w > 0) c.box = cv::Rect2d(cv::Point2d(x0 / w, y0 / w), cv::Point2d(x1 / w, y1 / w));
      }
      kept.push_back(c);
    }
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return kept;
}

std::vector<int> flip_codes(const std::string& flips) {
  if (flips == "none") return {-2};
  if (flips == "lr") return {-2, 1};
  if (flips == "lrud") return {-2, 1, 0, -1};
  throw std::invalid_argument("flips '" + flips + "' is not none, lr or lrud");
}

Detector::Detector(const DetectorOptions& options) : o_(options), flips_(flip_codes(options.flips)) {
  require_file(o_.model, "model");
  const bool darknet = ends_with(o_.model, ".cfg");
  if (darknet) require_file(o_.weights, "weights");
  if (!o_.names.empty()) names_ = labels::read_names(o_.names);
  try {
    net_ = darknet ? cv::dnn::readNetFromDarknet(o_.model, o_.weights) : cv::dnn::readNet(o_.model);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("'" + o_.model + "'" + (darknet ? " with '" + o_.weights + "'" : "") +
                             " is not a network OpenCV can read: " + e.err);
  }
  if (net_.empty()) throw std::runtime_error("'" + o_.model + "' is not a network OpenCV can read");
  input_ = o_.input;
  if (input_.area() <= 0) input_ = darknet ? cfg_input(o_.model) : onnx_input_size(o_.model);
  if (input_.area() <= 0) input_ = {320, 320};
  head_ = o_.head == Head::Auto && darknet ? Head::Darknet : o_.head;
  const std::string b = o_.backend, t = o_.target;
  net_.setPreferableBackend(b == "cuda" ? cv::dnn::DNN_BACKEND_CUDA : cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(t == "cuda" ? cv::dnn::DNN_TARGET_CUDA : t == "opencl" ? cv::dnn::DNN_TARGET_OPENCL : cv::dnn::DNN_TARGET_CPU);
  out_names_ = net_.getUnconnectedOutLayersNames();
  // One run on a blank image: the outputs' shape gives the class count, checked against the names.
  std::vector<cv::Mat> outs;
  try {
    outs = forward(make_blob(cv::Mat(input_, CV_8UC3, cv::Scalar::all(114)), input_, Letterbox{}));
  } catch (const cv::Exception& e) {
    throw std::runtime_error("'" + o_.model + "' does not run on a " + std::to_string(input_.width) + "x" +
                             std::to_string(input_.height) + " input (input_width / input_height: the size it was trained at?): " + e.err);
  }
  if (outs.empty()) throw std::runtime_error("'" + o_.model + "' gives no output");
  const cv::Mat& o = outs.front();
  if (head_ == Head::Auto)  // YOLOv5 [1, N, 5 + C] or YOLOv8 [1, 4 + C, N]: N, the cells, is the larger
    head_ = o.dims == 2 ? Head::Darknet : o.dims == 3 && o.size[1] > o.size[2] ? Head::YoloV5 : Head::YoloV8;
  int from_shape = 0;  // a shape that fits no head leaves it 0: decode() below says what is wrong
  if (head_ == Head::Darknet && o.dims == 2) from_shape = o.cols - 5;
  else if (head_ == Head::YoloV5 && o.dims == 3) from_shape = o.size[2] - 5;
  else if (head_ == Head::YoloV8 && o.dims == 3) from_shape = o.size[1] - 4;
  classes_ = names_.empty() ? from_shape : static_cast<int>(names_.size());
  try {
    decode(outs, head_, classes_, input_, 2.0);  // shape check only (no score reaches 2)
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("'" + o_.model + "'" + (names_.empty() ? "" : " with the " + std::to_string(names_.size()) +
                                                                               " classes of '" + o_.names + "'") +
                             ": " + e.what());
  }
}

std::vector<cv::Mat> Detector::forward(const cv::Mat& blob) {
  net_.setInput(blob);
  std::vector<cv::Mat> outs;
  net_.forward(outs, out_names_);
  return outs;
}

Detections Detector::detect(const cv::Mat& image) {
  Detections d;
  d.image_size = image.size();
  if (image.empty()) return d;
  const Letterbox lb = letterbox_for(image.size(), input_, o_.letterbox);
  const cv::Mat canvas = letterboxed(image, input_, lb);
  std::vector<Candidate> all;
  for (int code : flips_) {
    cv::Mat seen;
    if (code == -2) seen = canvas;
    else cv::flip(canvas, seen, code);
    auto found = decode(forward(blob_of(seen)), head_, classes_, input_, o_.confidence);
    for (auto& c : found) {  // back into the unflipped input
      if (code == 1 || code == -1) c.box.x = input_.width - c.box.x - c.box.width;
      if (code == 0 || code == -1) c.box.y = input_.height - c.box.y - c.box.height;
    }
    all.insert(all.end(), found.begin(), found.end());
  }
  const auto candidates = nms_per_class(all, o_.nms_iou, o_.box_vote);
  const cv::Rect2d frame(0, 0, image.cols, image.rows);
  for (const auto& c : candidates) {
    // Back from the letterboxed input to the image, clipped to it.
    const cv::Rect2d box = cv::Rect2d((c.box.x - lb.pad.x) / lb.sx, (c.box.y - lb.pad.y) / lb.sy, c.box.width / lb.sx,
                                      c.box.height / lb.sy) &
                           frame;
    if (box.area() <= 0) continue;
    Detection det;
    det.class_id = c.cls;
    det.label = c.cls < static_cast<int>(names_.size()) ? names_[static_cast<std::size_t>(c.cls)] : std::to_string(c.cls);
    det.score = c.score;
    det.box = box;
    d.items.push_back(std::move(det));
  }
  return d;
}

}  // namespace graspflow::yolo
