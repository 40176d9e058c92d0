// letterbox: the training cache of tools/yolo/train.py, made with the very OpenCV calls the C++
// detector runs at inference, so that training and inference see bit-identical input pixels.
//
//   letterbox WxH OUT.u8 IMAGE...        (or S for S x S)
//
// Each image (cv::imread, BGR) is scaled by r = min(W / w, H / h) to (round(w r), round(h r))
// with cv::INTER_AREA (INTER_LINEAR when r > 1) and centred on a W x H canvas of grey 114,
// left = (W - nw) / 2, top = (H - nh) / 2 (integer division: the odd pixel goes right/bottom).
// OUT.u8 gets the canvases back to back (N x H x W x 3 bytes, BGR, row-major: training runs
// on BGR; the exported ONNX file takes RGB, train.py swaps its first conv's inputs); stdout one
// line per image: "path r left top" so the labels can be mapped the same way.
//
// Build (one line, no CMake: it is a training tool, not part of the framework):
//   g++ -O2 -std=c++17 letterbox.cpp -o letterbox $(pkg-config --cflags --libs opencv4)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: letterbox WxH OUT.u8 IMAGE...\n");
    return 2;
  }
  int W = 0, H = 0;
  const int got = std::sscanf(argv[1], "%dx%d", &W, &H);
  if (got == 1) H = W;
  if (got < 1 || W <= 0 || H <= 0) {
    std::fprintf(stderr, "letterbox: size '%s' is not WxH or S\n", argv[1]);
    return 2;
  }
  std::ofstream out(argv[2], std::ios::binary);
  for (int i = 3; i < argc; ++i) {
    const cv::Mat img = cv::imread(argv[i], cv::IMREAD_COLOR);
    if (img.empty()) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      return 1;
    }
    const double r = std::min(double(W) / img.cols, double(H) / img.rows);
    const int nw = int(std::lround(img.cols * r)), nh = int(std::lround(img.rows * r));
    cv::Mat scaled;
    cv::resize(img, scaled, cv::Size(nw, nh), 0, 0, r < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const int left = (W - nw) / 2, top = (H - nh) / 2;
    cv::Mat canvas;
    cv::copyMakeBorder(scaled, canvas, top, H - nh - top, left, W - nw - left, cv::BORDER_CONSTANT,
                       cv::Scalar(114, 114, 114));
    out.write(reinterpret_cast<const char*>(canvas.data), std::streamsize(canvas.total() * canvas.elemSize()));
    std::printf("%s %.9g %d %d\n", argv[i], r, left, top);
  }
  return out ? 0 : 1;
}
