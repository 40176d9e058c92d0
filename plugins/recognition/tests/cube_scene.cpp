#include "cube_scene.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "textures.hpp"

namespace graspflow::testdata {

namespace {
constexpr int kTex = 256;
double rad(double deg) { return deg * CV_PI / 180.0; }
}  // namespace

TexturedCube::TexturedCube(std::uint64_t seed, const CubeCamera& camera) : cam_(camera) {
  for (int f = 0; f < 5; ++f) faces_.push_back(procedural_texture(kTex, kTex, seed * 16 + static_cast<std::uint64_t>(f)));
}

// Faces 0-3 of the cube (x right, y down, z away from the camera at yaw 0) are its sides, with
// outward normals at 90 f degrees about y; (a, b) run along them horizontally and downwards.
// Face 4 is the top (normal -y).
cv::Vec3d TexturedCube::normal(int face) const {
  if (face == 4) return {0, -1, 0};
  const double th = rad(90.0 * face);
  return {std::sin(th), 0, -std::cos(th)};
}

cv::Vec3d TexturedCube::face_point(int face, double a, double b) const {
  const double h = cam_.side / 2;
  if (face == 4) return cv::Vec3d((a - 0.5) * cam_.side, -h, (0.5 - b) * cam_.side);
  const double th = rad(90.0 * face);
  const cv::Vec3d along(std::cos(th), 0, std::sin(th));
  return normal(face) * h + along * ((a - 0.5) * cam_.side) + cv::Vec3d(0, (b - 0.5) * cam_.side, 0);
}

// Object -> camera: yaw about the cube's vertical axis, then the camera's elevation (a rotation
// about the camera x axis), then the distance along the optical axis.
cv::Vec3d TexturedCube::to_camera(const cv::Vec3d& p, const CubePose& pose) const {
  const double y = rad(cam_.yaw0_deg + pose.yaw_deg), c = std::cos(y), s = std::sin(y);
  const cv::Vec3d q(c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2]);
  const double e = rad(cam_.elevation_deg), ce = std::cos(e), se = std::sin(e);
  return {q[0], ce * q[1] - se * q[2], se * q[1] + ce * q[2] + cam_.distance};
}

cv::Point2d TexturedCube::project(const cv::Vec3d& p, const CubePose& pose) const {
  const cv::Vec3d q = to_camera(p, pose);
  cv::Point2d u(cam_.focal * q[0] / q[2], cam_.focal * q[1] / q[2]);  // relative to the principal point
  const double r = rad(pose.roll_deg), cr = std::cos(r) * pose.scale, sr = std::sin(r) * pose.scale;
  return {cr * u.x - sr * u.y + cam_.width / 2.0 + pose.shift.x, sr * u.x + cr * u.y + cam_.height / 2.0 + pose.shift.y};
}

bool TexturedCube::face_visible(int face, const CubePose& pose) const {
  const cv::Vec3d c = to_camera(face_point(face, 0.5, 0.5), pose);
  const cv::Vec3d n = to_camera(face_point(face, 0.5, 0.5) + normal(face), pose) - c;
  return n.dot(-c) > 1e-9;  // faces the camera
}

cv::Mat TexturedCube::render(const CubePose& pose, const cv::Mat& background, cv::Mat* mask) const {
  cv::Mat img = background.empty() ? cv::Mat(cam_.height, cam_.width, CV_8UC3, cv::Scalar::all(255)) : background.clone();
  cv::Mat m(img.size(), CV_8UC1, cv::Scalar(0));
  for (int f = 0; f < 5; ++f) {
    if (!face_visible(f, pose)) continue;
    const std::vector<cv::Point2f> src{{0, 0}, {kTex, 0}, {kTex, kTex}, {0, kTex}};
    std::vector<cv::Point2f> dst;
    for (const auto& ab : {cv::Point2d(0, 0), cv::Point2d(1, 0), cv::Point2d(1, 1), cv::Point2d(0, 1)})
      dst.push_back(cv::Point2f(project(face_point(f, ab.x, ab.y), pose)));
    const cv::Mat H = cv::getPerspectiveTransform(src, dst);
    // Lambertian shading with the light at the camera: faces turned away get darker.
    const cv::Vec3d c = to_camera(face_point(f, 0.5, 0.5), pose);
    const cv::Vec3d n = to_camera(face_point(f, 0.5, 0.5) + normal(f), pose) - c;
    const double shade = 0.55 + 0.45 * n.dot(-c) / (cv::norm(n) * cv::norm(c));
    cv::Mat tex;
    faces_[static_cast<std::size_t>(f)].convertTo(tex, -1, shade);
    cv::warpPerspective(tex, img, H, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    cv::Mat face_mask;
    cv::warpPerspective(cv::Mat(kTex, kTex, CV_8UC1, cv::Scalar(255)), face_mask, H, img.size(), cv::INTER_NEAREST);
    m |= face_mask;
  }
  if (mask) *mask = m;
  return img;
}

cv::Point2d TexturedCube::centre(const CubePose& pose) const { return project(cv::Vec3d(0, 0, 0), pose); }

std::vector<std::pair<int, cv::Point2d>> TexturedCube::visible_grid(const CubePose& pose, int n) const {
  std::vector<std::pair<int, cv::Point2d>> out;
  for (int f = 0; f < 5; ++f) {
    if (!face_visible(f, pose)) continue;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        out.push_back({(f * n + i) * n + j, project(face_point(f, (i + 0.5) / n, (j + 0.5) / n), pose)});
  }
  return out;
}

}  // namespace graspflow::testdata
