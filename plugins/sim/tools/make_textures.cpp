// Regenerates the procedural textures of the sim scenes (plugins/sim/scenes/textures/*.png).
// Deterministic: a fixed seed, so the committed PNGs are reproducible.
//   graspflow_sim_make_textures plugins/sim/scenes/textures
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

namespace {

// Value noise: smooth random field by upsampling a coarse random grid (bicubic).
cv::Mat value_noise(int size, int cells, std::mt19937& rng) {
  cv::Mat coarse(cells, cells, CV_32F);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int y = 0; y < cells; ++y)
    for (int x = 0; x < cells; ++x) coarse.at<float>(y, x) = u(rng);
  cv::Mat fine;
  cv::resize(coarse, fine, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
  return fine;
}

// Wood: growth rings around an off-image pith, distorted by smooth noise, with a few knots and a
// fine grain. Rich in blob-like structure at several scales, so SIFT finds many stable keypoints on
// the cube (the UR5-Kinect thesis chose a wood surface for exactly that reason, [UR5-Kinect] §3.3).
cv::Mat wood(int size, std::mt19937& rng) {
  const cv::Mat warp = value_noise(size, 6, rng), grain = value_noise(size, 64, rng);
  const cv::Vec3f light(135, 184, 222), dark(43, 90, 139);  // BGR burlywood / saddle brown
  std::uniform_real_distribution<float> u(0.f, 1.f);
  struct Knot { float x, y, r; };
  Knot knots[3];
  for (auto& k : knots) k = {u(rng) * size, u(rng) * size, 6 + 10 * u(rng)};
  cv::Mat img(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      float r = std::hypot(x + 0.6f * size, y - 0.3f * size) / size;  // pith outside the image
      r += 0.08f * warp.at<float>(y, x);
      for (const auto& k : knots) {
        const float d = std::hypot(x - k.x, y - k.y);
        r += 0.5f * k.r / size * std::exp(-d * d / (2 * k.r * k.r)) * 4;
      }
      float t = 0.5f + 0.5f * std::sin(2 * float(M_PI) * 14 * r);
      t = std::pow(t, 3.f) * 0.8f + 0.2f * (0.5f + 0.5f * grain.at<float>(y, x));
      const cv::Vec3f c = light * (1 - t) + dark * t;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                                          cv::saturate_cast<uchar>(c[2]));
    }
  return img;
}

// Speckle: random grey blobs of several sizes, a texture stereo matching and SIFT can lock onto.
cv::Mat speckle(int size, std::mt19937& rng) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(200, 200, 200));
  std::uniform_int_distribution<int> pos(0, size - 1), radius(2, 9), grey(20, 235);
  for (int i = 0; i < size * size / 60; ++i) {
    const int g = grey(rng);
    cv::circle(img, {pos(rng), pos(rng)}, radius(rng), cv::Scalar(g, g * 0.9, g * 0.8), cv::FILLED, cv::LINE_AA);
  }
  return img;
}

// Calibration board: [UR10e-binpick] §3.2's chessboard of 9x6 squares (8x5 inner corners) with a
// one-square white margin, `px` pixels per square. The square at the first inner corner's
// top-left is dark, the convention calibration's find_board orders corners by.
cv::Mat chessboard(int squares_x, int squares_y, int px) {
  cv::Mat img((squares_y + 2) * px, (squares_x + 2) * px, CV_8UC3, cv::Scalar(235, 235, 235));
  for (int y = 0; y < squares_y; ++y)
    for (int x = 0; x < squares_x; ++x)
      if ((x + y) % 2 == 0) img(cv::Rect((x + 1) * px, (y + 1) * px, px, px)).setTo(cv::Scalar(20, 20, 20));
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  std::mt19937 rng(20240601u);
  const bool ok = cv::imwrite(dir + "/wood.png", wood(256, rng)) && cv::imwrite(dir + "/speckle.png", speckle(256, rng)) &&
                  cv::imwrite(dir + "/calibration_board.png", chessboard(9, 6, 64));
  if (!ok) {
    std::fprintf(stderr, "cannot write the textures into '%s'\n", dir.c_str());
    return 1;
  }
  std::printf("wrote wood.png, speckle.png and calibration_board.png into %s\n", dir.c_str());
  return 0;
}
