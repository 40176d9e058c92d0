// Board pictures rendered with a known camera: every pixel's ray (cv::undistortPoints of the
// pixel, so the lens distortion is exactly the model's) meets the board plane at its pose; 3x3
// samples per pixel give sub-pixel edges. White paper round the squares, grey background. A
// chessboard is shaded analytically (the square with corners 0, 1, W, W+1 dark); a ChArUco board
// is draw_charuco's picture (CharucoBoard::draw) mapped onto the plane.
#pragma once

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "board.hpp"

namespace graspflow::calibration::testing {

// One camera; its sample rays are computed once (the costly part), then any number of poses.
class RenderCamera {
 public:
  RenderCamera(const cv::Matx33d& K, const cv::Mat& dist, cv::Size size) : K_(K), dist_(dist.clone()), size_(size) {
    // cv::undistortPoints at every pixel centre (and a border of one pixel round the image);
    // each of a pixel's 3x3 samples then steps from its centre along the central differences.
    // The map is smooth: the step's error is ~1e-4 px, and a ninth of the points cost a ninth.
    const int w = size.width + 2, h = size.height + 2;
    std::vector<cv::Point2f> px, centres;
    px.reserve(static_cast<std::size_t>(w * h));
    for (int v = -1; v <= size.height; ++v)
      for (int u = -1; u <= size.width; ++u) px.emplace_back(static_cast<float>(u), static_cast<float>(v));
    cv::undistortPoints(px, centres, K, dist, cv::noArray(), cv::noArray(),
                        {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-10});
    auto at = [&](int u, int v) { return centres[static_cast<std::size_t>((v + 1) * w + (u + 1))]; };
    rays_.reserve(static_cast<std::size_t>(size.area() * kSub * kSub));
    for (int v = 0; v < size.height; ++v)
      for (int u = 0; u < size.width; ++u) {
        const cv::Point2f c = at(u, v), du = (at(u + 1, v) - at(u - 1, v)) * 0.5f,
                          dv = (at(u, v + 1) - at(u, v - 1)) * 0.5f;
        for (int sy = 0; sy < kSub; ++sy)
          for (int sx = 0; sx < kSub; ++sx) {
            const float ox = static_cast<float>((sx + 0.5) / kSub - 0.5),
                        oy = static_cast<float>((sy + 0.5) / kSub - 0.5);
            rays_.push_back(c + ox * du + oy * dv);
          }
      }
  }

  const cv::Matx33d& K() const { return K_; }
  const cv::Mat& dist() const { return dist_; }
  cv::Size size() const { return size_; }

  cv::Mat render(const Board& b, const cv::Vec3d& rvec, const cv::Vec3d& tvec) const {
    cv::Mat texture;
    double texels_per_m = 0;
    if (b.pattern == Board::Pattern::Charuco) {
      // 120 texels a square: a marker bit (1/8 of a square for the default marker) is 15
      // texels, far finer than a rendered pixel's 3x3 samples.
      constexpr int kTexels = 120;
      texture = draw_charuco(b, kTexels);
      texels_per_m = kTexels / b.square;
    }
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    const cv::Vec3d n(R(0, 2), R(1, 2), R(2, 2));
    const double nt = n.dot(tvec), sq = b.square;
    cv::Mat img(size_, CV_8U);
    std::size_t k = 0;
    for (int v = 0; v < size_.height; ++v)
      for (int u = 0; u < size_.width; ++u) {
        double sum = 0;
        for (int s = 0; s < kSub * kSub; ++s, ++k) {
          const cv::Vec3d ray(rays_[k].x, rays_[k].y, 1.0);
          const double t = nt / n.dot(ray);
          const cv::Vec3d local = R.t() * (t * ray - tvec);  // board frame
          sum += t > 0 ? (texture.empty() ? chessboard(b, local[0] / sq, local[1] / sq)
                                          : charuco(b, texture, texels_per_m, local))
                       : 90.0;
        }
        img.at<unsigned char>(v, u) = static_cast<unsigned char>(std::lround(sum / (kSub * kSub)));
      }
    return img;
  }

 private:
  static constexpr int kSub = 3;

  // (bx, by) in squares from the first inner corner.
  static double chessboard(const Board& b, double bx, double by) {
    if (!(bx > -2 && by > -2 && bx < b.grid.width + 1 && by < b.grid.height + 1)) return 90;  // background
    if (!(bx > -1 && by > -1 && bx < b.grid.width && by < b.grid.height)) return 235;         // paper
    return (static_cast<int>(std::floor(bx) + std::floor(by)) % 2 == 0) ? 20 : 235;
  }

  // The drawn board covers [0, squares x square] in x and y (board frame, m); a square of paper
  // round it.
  static double charuco(const Board& b, const cv::Mat& texture, double texels_per_m, const cv::Vec3d& local) {
    const double w = b.grid.width * b.square, h = b.grid.height * b.square;
    if (!(local[0] > -b.square && local[1] > -b.square && local[0] < w + b.square && local[1] < h + b.square))
      return 90;
    const int tx = static_cast<int>(std::floor(local[0] * texels_per_m)),
              ty = static_cast<int>(std::floor(local[1] * texels_per_m));
    if (tx < 0 || ty < 0 || tx >= texture.cols || ty >= texture.rows) return 235;
    // The texture is black and white; the same 20 / 235 as the chessboard's squares.
    return texture.at<unsigned char>(ty, tx) < 128 ? 20 : 235;
  }

  cv::Matx33d K_;
  cv::Mat dist_;
  cv::Size size_;
  std::vector<cv::Point2f> rays_;
};

inline cv::Mat render_board(const Board& b, const cv::Matx33d& K, const cv::Mat& dist, cv::Size size,
                            const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  return RenderCamera(K, dist, size).render(b, rvec, tvec);
}

// A board pose (in camera A) seen from camera B, where x_B = R x_A + T.
inline std::pair<cv::Vec3d, cv::Vec3d> pose_in(const cv::Matx33d& R, const cv::Vec3d& T, const cv::Vec3d& rvec,
                                               const cv::Vec3d& tvec) {
  cv::Matx33d Rb;
  cv::Rodrigues(rvec, Rb);
  cv::Vec3d r;
  cv::Rodrigues(R * Rb, r);
  return {r, R * tvec + T};
}

// Board poses (rvec, tvec in the camera's frame) with the board's centre on a 3x3 grid round
// `centre`, `spread` apart in x and y, and 0.02 m further away for every other pose; each position
// twice, tilted `tilt` rad one way and the other (both axes, with some roll), so that the views
// constrain focal length and distortion.
inline std::vector<std::pair<cv::Vec3d, cv::Vec3d>> board_poses(const Board& b, const cv::Vec3d& centre,
                                                                const cv::Vec2d& spread, double tilt) {
  const cv::Size g = b.corner_grid();
  const cv::Point3f first = b.object_points().front();
  const cv::Vec3d mid(first.x + (g.width - 1) * b.square / 2, first.y + (g.height - 1) * b.square / 2, 0);
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> p;
  for (int gy = -1; gy <= 1; ++gy)
    for (int gx = -1; gx <= 1; ++gx)
      for (int side = 0; side < 2; ++side) {
        const double s = side ? 1 : -1;
        const cv::Vec3d r(s * tilt * (gy == 0 ? 1 : -gy), s * tilt * (gx == 0 ? -1 : gx), 0.1 * gx);
        cv::Matx33d R;
        cv::Rodrigues(r, R);
        const cv::Vec3d c = centre + cv::Vec3d(spread[0] * gx, spread[1] * gy, 0.02 * side);
        p.emplace_back(r, c - R * mid);
      }
  return p;
}

}  // namespace graspflow::calibration::testing
