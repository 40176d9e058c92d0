// check_onnx: can OpenCV's DNN (the C++ detector's runtime) import and run an exported model?
//
//   check_onnx [--input WxH] MODEL.onnx [IMAGE [REF.f32]]      (default 384x288, the shipped model's)
//
// Loads MODEL with cv::dnn::readNetFromONNX, runs it on a blank W x H blob and prints the output
// shape (YOLOv5 layout: 1 x N x (5 + C)). With IMAGE it also letterboxes it exactly as
// tools/yolo/letterbox.cpp / train.py document (r = min(W/w, H/h), INTER_AREA, grey 114,
// centred, blob in RGB as YOLOv5: swapRB), runs it and prints the best rows (score = obj * class); with REF.f32 (the raw float
// output train.py --ref writes for the same image) the largest absolute difference to PyTorch.
//
// Build (one line, not in CMake):
//   g++ -O2 -std=c++17 tools/yolo/check_onnx.cpp -o /tmp/check_onnx $(pkg-config --cflags --libs opencv4)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

static cv::Mat letterbox(const cv::Mat& img, cv::Size size) {
  const double r = std::min(double(size.width) / img.cols, double(size.height) / img.rows);
  const int nw = int(std::lround(img.cols * r)), nh = int(std::lround(img.rows * r));
  cv::Mat scaled, canvas;
  cv::resize(img, scaled, cv::Size(nw, nh), 0, 0, r < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const int left = (size.width - nw) / 2, top = (size.height - nh) / 2;
  cv::copyMakeBorder(scaled, canvas, top, size.height - nh - top, left, size.width - nw - left, cv::BORDER_CONSTANT,
                     cv::Scalar(114, 114, 114));
  return canvas;
}

static std::string shape(const cv::Mat& m) {
  std::string s;
  for (int i = 0; i < m.dims; ++i) s += (i ? " x " : "") + std::to_string(m.size[i]);
  return s;
}

int main(int argc, char** argv) {
  cv::Size input(384, 288);
  if (argc > 2 && std::string(argv[1]) == "--input") {
    int w = 0, h = 0;
    const int got = std::sscanf(argv[2], "%dx%d", &w, &h);
    if (got == 1) h = w;
    if (got < 1 || w <= 0 || h <= 0) return std::fprintf(stderr, "--input '%s' is not WxH or S\n", argv[2]), 2;
    input = {w, h};
    argv += 2, argc -= 2;
  }
  if (argc < 2) {
    std::fprintf(stderr, "usage: check_onnx [--input WxH] MODEL.onnx [IMAGE [REF.f32]]\n");
    return 2;
  }
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(argv[1]);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "readNetFromONNX failed: %s\n", e.what());
    return 1;
  }
  std::printf("OpenCV %s read %s\n", CV_VERSION, argv[1]);
  const int blank[] = {1, 3, input.height, input.width};
  net.setInput(cv::Mat(4, blank, CV_32F, cv::Scalar(0)));
  cv::Mat out;
  try {
    out = net.forward();
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "the model does not run on a %dx%d input (was it trained at another --input?): %s\n", input.width,
                 input.height, e.what());
    return 1;
  }
  std::printf("output shape (blank %dx%d blob): %s\n", input.width, input.height, shape(out).c_str());
  if (argc < 3) return 0;
  const cv::Mat img = cv::imread(argv[2], cv::IMREAD_COLOR);
  if (img.empty()) return std::fprintf(stderr, "cannot read %s\n", argv[2]), 1;
  net.setInput(cv::dnn::blobFromImage(letterbox(img, input), 1 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true, false));
  out = net.forward().clone();
  const int n = out.size[1], k = out.size[2];
  const float* p = out.ptr<float>();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto score = [&](int i) { return p[i * k + 4] * *std::max_element(p + i * k + 5, p + i * k + k); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return score(a) > score(b); });
  int above = 0;
  for (int i = 0; i < n; ++i) above += score(i) >= 0.25f;
  std::printf("%s: %d rows with score >= 0.25; best rows (cx cy w h obj classes..., canvas px):\n", argv[2], above);
  for (int j = 0; j < std::min(n, 5); ++j) {
    std::printf("  row %5d:", order[j]);
    for (int c = 0; c < k; ++c) std::printf(" %.3f", p[order[j] * k + c]);
    std::printf("\n");
  }
  if (argc > 3) {
    std::ifstream f(argv[3], std::ios::binary);
    std::vector<float> ref(size_t(n) * k);
    f.read(reinterpret_cast<char*>(ref.data()), std::streamsize(ref.size() * sizeof(float)));
    if (!f) return std::fprintf(stderr, "%s: not %d x %d floats\n", argv[3], n, k), 1;
    double worst = 0;
    for (size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, double(std::fabs(ref[i] - p[i])));
    std::printf("max |OpenCV - PyTorch| over the output: %.6g\n", worst);
  }
  return 0;
}
