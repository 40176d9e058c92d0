// graspflow yolo-detect: the detector over a folder of images, its boxes written beside each as
// label files with a score (NAME.txt: class cx cy w h score, normalised; docs/web.md "Label
// files"), for graspflow eval-detections.
//   graspflow yolo-detect --model M.onnx --names N --images DIR --out DIR [--confidence 0.25]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "file_list.hpp"
#include "labels.hpp"
#include "yolo.hpp"

namespace fs = std::filesystem;
namespace gy = graspflow::yolo;

int main(int argc, char** argv) {
  CLI::App app{"graspflow yolo-detect: run a YOLO network (OpenCV DNN) over a folder of images and write its boxes as "
               "label files with scores"};
  gy::DetectorOptions o;
  std::string images, out, head = "auto";
  app.add_option("--model", o.model, "Network: .onnx, or a darknet .cfg with --weights")->required();
  app.add_option("--weights", o.weights, "Darknet .weights");
  app.add_option("--names", o.names, "Class names, one per line");
  app.add_option("--images", images, "Folder of images")->required();
  app.add_option("--out", out, "Folder for NAME.txt (class cx cy w h score)")->required();
  app.add_option("--width", o.input.width, "Network input width (0: the model's / 320)");
  app.add_option("--height", o.input.height, "Network input height (0: the model's / 320)");
  app.add_option("--confidence", o.confidence, "Lowest score kept")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--nms", o.nms_iou, "NMS IoU")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--head", head, "Output layout")->capture_default_str()->check(CLI::IsMember({"auto", "darknet", "yolov5", "yolov8"}));
  bool stretch = false;
  app.add_option("--flips", o.flips, "Test-time flips merged with the plain pass: none, lr, lrud")
      ->capture_default_str()->check(CLI::IsMember({"none", "lr", "lrud"}));
  app.add_flag("--box-vote", o.box_vote, "Each kept box the score-weighted mean of the boxes NMS merged into it");
  app.add_flag("--stretch", stretch, "Stretch the image to the input instead of letterboxing it");
  CLI11_PARSE(app, argc, argv);
  try {
    o.head = gy::head_from_string(head);
    o.letterbox = !stretch;
    gy::Detector detector(o);
    const auto files = graspflow::io::expand_pattern(images, {"png", "jpg", "jpeg", "bmp", "tif", "tiff"});
    if (files.empty()) throw std::runtime_error("no images in " + images);
    fs::create_directories(out);
    double seconds = 0;
    std::size_t found = 0;
    for (const auto& f : files) {
      const cv::Mat image = cv::imread(f, cv::IMREAD_COLOR);
      if (image.empty()) throw std::runtime_error(f + ": does not decode as an image");
      const auto t0 = std::chrono::steady_clock::now();
      const auto d = detector.detect(image);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::vector<graspflow::labels::Box> boxes;
      for (const auto& x : d.items)
        boxes.push_back({x.class_id, x.box.x + x.box.width / 2, x.box.y + x.box.height / 2, x.box.width, x.box.height, 0, x.score});
      found += boxes.size();
      graspflow::labels::write_detections((fs::path(out) / fs::path(f).filename()).string(), image.size(), boxes);
    }
    std::printf("%zu images, %zu detections, %.1f ms per image (detection only; input %dx%d)\n", files.size(), found,
                1e3 * seconds / double(files.size()), detector.input().width, detector.input().height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspflow yolo-detect: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
