// The YOLO detector (yolo.hpp): the three output layouts decoded from hand-made outputs, the
// letterbox and its inverse, class-wise NMS, and a real darknet network read by OpenCV DNN (a
// cfg and weights written here, whose output is known from its weights), bad files, the node.
#include "yolo.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspflow/testing.hpp"
#include "graspflow/types/image.hpp"
#include "labels.hpp"

namespace fs = std::filesystem;
namespace gy = graspflow::yolo;
namespace gf = graspflow;
namespace gl = graspflow::labels;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("graspflow_yolo_test_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(d);
  return d;
}

// A darknet network with a known output: a 32x32 input averaged to one cell (maxpool 32), one
// 1x1 convolution with zero weights, so the output is its biases, and a [yolo] layer with one
// anchor of 16 x 8 px. Biases: x, y, w, h 0 (the cell's centre, the anchor's size), objectness
// +10, class 0 +10, class 1 -10: one object of class 0, 16 x 8 px, at the input's centre, or
// moved by `bias_xy` (sigmoid(b) of the cell: ln 3 puts it at 3/4 of the input).
void write_darknet(const fs::path& dir, float bias_xy = 0) {
  std::ofstream(dir / "tiny.cfg") << "[net]\nwidth=32\nheight=32\nchannels=3\n\n"
                                     "[maxpool]\nsize=32\nstride=32\n\n"
                                     "[convolutional]\nfilters=7\nsize=1\nstride=1\npad=0\nactivation=linear\n\n"
                                     "[yolo]\nmask=0\nanchors=16,8\nclasses=2\nnum=1\n";
  std::ofstream w(dir / "tiny.weights", std::ios::binary);
  const std::int32_t version[3] = {0, 2, 0};  // major, minor, revision; from 0.2 on, `seen` is 64 bit
  const std::uint64_t seen = 0;
  w.write(reinterpret_cast<const char*>(version), sizeof version);
  w.write(reinterpret_cast<const char*>(&seen), sizeof seen);
  const float biases[7] = {bias_xy, bias_xy, 0, 0, 10, 10, -10};
  w.write(reinterpret_cast<const char*>(biases), sizeof biases);
  const std::vector<float> weights(7 * 3, 0.0f);  // filters x channels x 1 x 1
  w.write(reinterpret_cast<const char*>(weights.data()), std::streamsize(weights.size() * sizeof(float)));
  std::ofstream(dir / "tiny.names") << "screw\nlighter\n";
}

}  // namespace

TEST(Yolo, LetterboxKeepsTheAspectAndCentres) {
  const auto lb = gy::letterbox_for({640, 480}, {320, 320}, true);
  EXPECT_DOUBLE_EQ(lb.sx, 0.5);
  EXPECT_DOUBLE_EQ(lb.sy, 0.5);
  EXPECT_DOUBLE_EQ(lb.pad.x, 0);
  EXPECT_DOUBLE_EQ(lb.pad.y, 40);
  const auto st = gy::letterbox_for({640, 480}, {320, 320}, false);
  EXPECT_DOUBLE_EQ(st.sy, 320.0 / 480);
  const cv::Mat blob = gy::make_blob(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 255)), {320, 320}, lb);
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[1], 3);
  // Pad grey 114 above, the image below it (red, RGB order: channel 0 is red).
  EXPECT_NEAR(blob.ptr<float>(0, 0)[10 * 320 + 100], 114 / 255.0, 1e-6);
  EXPECT_NEAR(blob.ptr<float>(0, 0)[160 * 320 + 100], 1.0, 1e-6);
  EXPECT_NEAR(blob.ptr<float>(0, 2)[160 * 320 + 100], 0.0, 1e-6);
  // The training recipe's rule (tools/yolo/letterbox.cpp) at the shipped 384 x 288: the camera's
  // 640 x 480 shrunk by 0.6 with INTER_AREA, no padding; and an odd padding's pixel goes right.
  cv::Mat noise(480, 640, CV_8UC3);
  cv::randu(noise, 0, 255);
  const auto lb6 = gy::letterbox_for(noise.size(), {384, 288}, true);
  EXPECT_DOUBLE_EQ(lb6.sx, 0.6);
  EXPECT_DOUBLE_EQ(lb6.pad.x, 0);
  EXPECT_DOUBLE_EQ(lb6.pad.y, 0);
  cv::Mat area, rgb;
  cv::resize(noise, area, {384, 288}, 0, 0, cv::INTER_AREA);
  cv::cvtColor(area, rgb, cv::COLOR_BGR2RGB);
  cv::Mat b6 = gy::make_blob(noise, {384, 288}, lb6);
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(288, 384, CV_32F, b6.ptr<float>(0, c)), want;
    cv::extractChannel(rgb, want, c);
    want.convertTo(want, CV_32F, 1 / 255.0);
    EXPECT_LT(cv::norm(plane, want, cv::NORM_INF), 1e-6) << "channel " << c;
  }
  EXPECT_DOUBLE_EQ(gy::letterbox_for({640, 482}, {320, 320}, true).pad.y, 39);  // 241 rows: 79 px of padding, 39 above
}

TEST(Yolo, DecodesTheThreeHeads) {
  // YOLOv5: [1, 2, 5 + 2]: score = objectness x class score.
  const int v5_size[3] = {1, 2, 7};
  cv::Mat v5(3, v5_size, CV_32F);
  const float v5_rows[14] = {100, 50, 20, 10, 0.9f, 0.1f, 0.8f, 10, 10, 4, 4, 0.1f, 0.9f, 0.1f};
  std::copy(v5_rows, v5_rows + 14, v5.ptr<float>());
  auto c = gy::decode({v5}, gy::Head::Auto, 2, {320, 320}, 0.25);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].cls, 1);
  EXPECT_NEAR(c[0].score, 0.72, 1e-6);
  EXPECT_DOUBLE_EQ(c[0].box.x, 90);
  EXPECT_DOUBLE_EQ(c[0].box.height, 10);
  // YOLOv8: [1, 4 + 2, 3] (one column per candidate), no objectness.
  const int v8_size[3] = {1, 6, 3};
  cv::Mat v8(3, v8_size, CV_32F, cv::Scalar(0));
  auto at = [&](int row, int col) -> float& { return v8.ptr<float>(0, row)[col]; };
  at(0, 2) = 200, at(1, 2) = 100, at(2, 2) = 30, at(3, 2) = 20, at(4, 2) = 0.6f;
  c = gy::decode({v8}, gy::Head::Auto, 2, {320, 320}, 0.25);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].cls, 0);
  EXPECT_DOUBLE_EQ(c[0].box.x, 185);
  // Darknet: [N, 5 + C], normalised to the input; class scores already times the objectness.
  cv::Mat dn = (cv::Mat_<float>(1, 7) << 0.5f, 0.25f, 0.1f, 0.2f, 0.9f, 0.0f, 0.7f);
  c = gy::decode({dn}, gy::Head::Darknet, 2, {320, 320}, 0.25);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].score, 0.7, 1e-6);
  EXPECT_NEAR(c[0].box.x, 160 - 16, 1e-4);
  // An output that fits no head for the class count says so.
  EXPECT_THROW(gy::decode({v5}, gy::Head::Auto, 3, {320, 320}, 0.25), std::runtime_error);
  EXPECT_THROW(gy::decode({v5}, gy::Head::YoloV8, 2, {320, 320}, 0.25), std::runtime_error);
}

TEST(Yolo, NmsIsPerClass) {
  const std::vector<gy::Candidate> c{{0, 0.9f, {0, 0, 10, 10}}, {0, 0.8f, {1, 0, 10, 10}}, {1, 0.7f, {1, 0, 10, 10}},
                                     {0, 0.6f, {50, 50, 10, 10}}};
  const auto kept = gy::nms_per_class(c, 0.45);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_EQ(kept[1].cls, 1);
  EXPECT_FLOAT_EQ(kept[2].score, 0.6f);
}

TEST(Yolo, ADarknetNetworkReadByOpenCvFindsWhatItsWeightsSay) {
  const fs::path d = temp_dir("darknet");
  write_darknet(d);
  gy::DetectorOptions o;
  o.model = (d / "tiny.cfg").string();
  o.weights = (d / "tiny.weights").string();
  o.names = (d / "tiny.names").string();
  o.letterbox = false;  // stretched: a 64 x 64 image is the input at scale 2
  gy::Detector det(o);
  EXPECT_EQ(det.input(), cv::Size(32, 32));  // from the cfg
  EXPECT_EQ(det.classes(), 2);
  EXPECT_EQ(det.head(), gy::Head::Darknet);
  const auto found = det.detect(cv::Mat(64, 64, CV_8UC3, cv::Scalar::all(100)));
  ASSERT_EQ(found.items.size(), 1u);
  const auto& x = found.items[0];
  EXPECT_EQ(x.class_id, 0);
  EXPECT_EQ(x.label, "screw");
  EXPECT_GT(x.score, 0.99);
  EXPECT_NEAR(x.box.x + x.box.width / 2, 32, 1e-3);
  EXPECT_NEAR(x.box.y + x.box.height / 2, 32, 1e-3);
  EXPECT_NEAR(x.box.width, 32, 1e-3);
  EXPECT_NEAR(x.box.height, 16, 1e-3);
  // Letterboxed into the 32 x 32 input, a 128 x 64 image is scaled by 1/4 and padded 8 px above
  // and below: the centre stays, the size is 4x the anchor.
  o.letterbox = true;
  gy::Detector lb(o);
  const auto wide = lb.detect(cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(100)));
  ASSERT_EQ(wide.items.size(), 1u);
  EXPECT_NEAR(wide.items[0].box.x + wide.items[0].box.width / 2, 64, 1e-3);
  EXPECT_NEAR(wide.items[0].box.width, 64, 1e-3);
  fs::remove_all(d);
}

// Box voting: the kept box becomes the score-weighted mean of the boxes merged into it.
TEST(Yolo, BoxVotingAveragesTheMergedBoxes) {
  const std::vector<gy::Candidate> c{{0, 0.9f, {0, 0, 10, 10}}, {0, 0.3f, {2, 0, 10, 10}}, {0, 0.5f, {40, 0, 10, 10}}};
  const auto plain = gy::nms_per_class(c, 0.45);
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_DOUBLE_EQ(plain[0].box.x, 0);
  const auto voted = gy::nms_per_class(c, 0.45, true);
  ASSERT_EQ(voted.size(), 2u);
  EXPECT_NEAR(voted[0].box.x, (0.9 * 0 + 0.3 * 2) / 1.2, 1e-6);
  EXPECT_NEAR(voted[0].box.width, 10, 1e-6);
  EXPECT_FLOAT_EQ(voted[0].score, 0.9f);
  EXPECT_DOUBLE_EQ(voted[1].box.x, 40);  // alone: as it was
}

// Test-time flips: a network whose output ignores its input puts the box at 3/4 of the input in
// every pass, so each flipped pass, mirrored back, adds the box mirrored: 2 boxes with "lr", 4 with
// "lrud", where the plain pass finds 1.
TEST(Yolo, FlippedPassesAreMirroredBack) {
  const fs::path d = temp_dir("flips");
  write_darknet(d, std::log(3.0f));
  gy::DetectorOptions o;
  o.model = (d / "tiny.cfg").string();
  o.weights = (d / "tiny.weights").string();
  o.letterbox = false;
  const cv::Mat image(64, 64, CV_8UC3, cv::Scalar::all(100));
  auto centres = [&](const std::string& flips) {
    o.flips = flips;
    std::vector<std::pair<int, int>> out;
    for (const auto& x : gy::Detector(o).detect(image).items) {
      EXPECT_NEAR(x.box.width, 32, 1e-3);
      EXPECT_NEAR(x.box.height, 16, 1e-3);
      out.emplace_back(static_cast<int>(std::lround(x.box.x + x.box.width / 2)), static_cast<int>(std::lround(x.box.y + x.box.height / 2)));
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  using C = std::vector<std::pair<int, int>>;
  EXPECT_EQ(centres("none"), (C{{48, 48}}));
  EXPECT_EQ(centres("lr"), (C{{16, 48}, {48, 48}}));
  EXPECT_EQ(centres("lrud"), (C{{16, 16}, {16, 48}, {48, 16}, {48, 48}}));
  EXPECT_THROW(centres("sideways"), std::invalid_argument);
  fs::remove_all(d);
}

TEST(Yolo, BadFilesAreClearErrors) {
  const fs::path d = temp_dir("bad");
  write_darknet(d);
  gy::DetectorOptions o;
  o.model = (d / "missing.onnx").string();
  try {
    gy::Detector x(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  std::ofstream(d / "garbage.onnx") << "this is not a network";
  o.model = (d / "garbage.onnx").string();
  try {
    gy::Detector x(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a network"), std::string::npos) << e.what();
  }
  // Three names for a two-class network.
  std::ofstream(d / "three.names") << "a\nb\nc\n";
  o.model = (d / "tiny.cfg").string();
  o.weights = (d / "tiny.weights").string();
  o.names = (d / "three.names").string();
  try {
    gy::Detector x(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3 classes"), std::string::npos) << e.what();
  }
  o.names = (d / "none.names").string();
  EXPECT_THROW(gy::Detector{o}, std::runtime_error);
  o.names.clear();
  o.weights.clear();
  EXPECT_THROW(gy::Detector{o}, std::runtime_error);  // a cfg without weights
  fs::remove_all(d);
}

// The input size is read from an ONNX file's own graph (the shipped model, written by PyTorch's
// exporter); a file that is no ONNX model, or is cut short, gives none; a size the network does not
// run at is a clear error.
TEST(Yolo, TheOnnxInputSizeComesFromTheFile) {
  const fs::path model = fs::path(YOLO_MODELS_DIR) / "binpick_yolo.onnx";
  if (!fs::exists(model)) GTEST_SKIP() << model << " is not shipped in this tree";
  EXPECT_EQ(gy::onnx_input_size(model.string()), cv::Size(384, 288));
  gy::DetectorOptions o;
  o.model = model.string();
  EXPECT_EQ(gy::Detector(o).input(), cv::Size(384, 288));
  const fs::path d = temp_dir("onnx_input");
  std::ifstream in(model, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(d / "cut.onnx", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  std::ofstream(d / "text.onnx") << "this is not a network";
  EXPECT_EQ(gy::onnx_input_size((d / "cut.onnx").string()), cv::Size());
  EXPECT_EQ(gy::onnx_input_size((d / "text.onnx").string()), cv::Size());
  EXPECT_EQ(gy::onnx_input_size((d / "missing.onnx").string()), cv::Size());
  o.input = {320, 320};
  try {
    gy::Detector x(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not run on a 320x320 input"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(Yolo, TheNodeDetectsAndRejectsEmptyImages) {
  const fs::path d = temp_dir("node");
  write_darknet(d);
  gf::testing::NodeRunner runner("yolo_detector", {GRASPFLOW_PLUGIN_DIR});
  runner.params("{model: '" + (d / "tiny.cfg").string() + "', weights: '" + (d / "tiny.weights").string() + "', names: '" +
                (d / "tiny.names").string() + "', letterbox: false}");
  gf::Image img;
  img.mat = cv::Mat(64, 64, CV_8UC3, cv::Scalar::all(100));
  runner.push("image", img, 0);
  runner.push("image", gf::Image{}, 1);
  const auto r = runner.run();
  ASSERT_EQ(runner.outputs("detections").size(), 1u) << r.error;
  EXPECT_EQ(runner.outputs("detections")[0].get<gf::Detections>().items.size(), 1u);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("empty"), std::string::npos) << r.error;
  fs::remove_all(d);
}

#ifdef YOLO_SIM_DATASET_TOOL
// The shipped bin-picking detector (models/, trained by tools/yolo) on three frames of the cell's
// wrist camera at the cell's bin shot pose, rendered here with seeds outside its training and test
// sets (tools/yolo/make_dataset.sh: up to 7000020): it finds the labelled parts (IoU >= 0.5) with
// their classes.
TEST(Yolo, TheShippedBinPickingModelFindsTheRenderedParts) {
  const fs::path model = fs::path(YOLO_MODELS_DIR) / "binpick_yolo.onnx";
  if (!fs::exists(model)) GTEST_SKIP() << model << " is not shipped in this tree";
  const fs::path d = temp_dir("shipped");
  // Without LeakSanitizer's exit-time check in sanitizer builds: the dataset tool's tracer crash
  // at exit (setup.sh sanitize) is not this test's subject.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " + std::string(YOLO_SIM_DATASET_TOOL) + " --scene '" GRASPFLOW_SOURCE_DIR "/plugins/sim/scenes/binpick_ur10e.xml'" +
                          " --node sim_mono_camera --camera eye_in_hand --encoding bgr8 --count 3 --seed 9000001 --yaw-jitter 180"
                          " --arm ur10e --tcp-offset 0.225 --shot-tcp 0.525 -0.25 0.635 0"
                          " --pose-jitter 0.03 --settle 0.3 --plugin-path '" GRASPFLOW_PLUGIN_DIR "' --out '" + d.string() +
                          "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  gy::DetectorOptions o;
  o.model = model.string();
  o.names = (fs::path(YOLO_MODELS_DIR) / "binpick.names").string();
  gy::Detector det(o);
  EXPECT_EQ(det.head(), gy::Head::YoloV5);
  EXPECT_EQ(det.names(), (std::vector<std::string>{"screw", "lighter", "marker"}));
  int truths = 0, found = 0;
  for (const char* stem : {"000000", "000001", "000002"}) {
    const cv::Mat image = cv::imread((d / (std::string(stem) + ".png")).string());
    ASSERT_FALSE(image.empty());
    const auto labels = gl::read_yolo((d / (std::string(stem) + ".txt")).string(), image.size());
    const auto dets = det.detect(image);
    for (const auto& t : labels) {
      ++truths;
      const cv::Rect2d tb = gl::enclosing_box(t);
      for (const auto& x : dets.items) {
        const double inter = (tb & x.box).area();
        if (x.class_id == t.cls && inter / (tb.area() + x.box.area() - inter) >= 0.5) {
          ++found;
          break;
        }
      }
    }
  }
  EXPECT_GE(truths, 15);
  EXPECT_GE(found, truths * 9 / 10) << found << " of " << truths;
  fs::remove_all(d);
}
#endif
