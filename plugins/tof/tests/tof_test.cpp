// The tof library ([ToF-handover] §II.A) on synthetic SR4000 frames with analytic answers: the
// virtual camera's depth and amplitude, its depth edges, the three-frame variance filter and its
// ghosts, and the cells of minimum depth in the lab camera against the occlusion they are for.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lab_projection.hpp"
#include "synthetic_tof.hpp"
#include "variance_filter.hpp"
#include "virtual_camera.hpp"

namespace gf = graspflow;
namespace tof = graspflow::tof;
using tof_test::Plane;

namespace {

tof::VirtualCameraParams virtual_params(int k = 4, tof::Weighting w = tof::Weighting::InverseDistance) {
  tof::VirtualCameraParams p;
  p.camera = tof::virtual_camera_model(176, 144, 260);
  p.k = k;
  p.weighting = w;
  return p;
}

// A plane tilted about both axes through (0, 0, 1) m of the ToF optical frame, striped along x
// (8 cm period: 21 px at 1 m in the 260 px camera).
Plane striped_tilted_plane() {
  Plane p;
  p.n = Eigen::Vector3d(0.2, 0.1, -1).normalized();
  p.d = p.n.dot(Eigen::Vector3d(0, 0, 1.0));
  p.amplitude = [](const Eigen::Vector3d& q) { return 1000.0 + 400.0 * std::sin(2 * M_PI * q.x() / 0.08); };
  return p;
}

// What the virtual camera at the origin (0, 0, 0.02) of the optical frame sees at pixel (x, y).
std::optional<tof_test::Hit> virtual_truth(const Plane& p, const gf::CameraModel& cam, int x, int y) {
  const Eigen::Vector3d o(0, 0, tof_test::kOriginOffset);
  return tof_test::cast({p}, o, Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1));
}

struct Errors {
  double depth_max = 0, amplitude_mean = 0, amplitude_max = 0;
  int compared = 0;
};

Errors compare_with_truth(const tof::VirtualImages& v, const Plane& plane, const gf::CameraModel& cam) {
  Errors e;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const auto t = virtual_truth(plane, cam, x, y);
      const float d = v.depth.at<float>(y, x), a = v.amplitude.at<float>(y, x);
      if (!t || !std::isfinite(d)) continue;
      const double z_virtual = t->point.z() - tof_test::kOriginOffset;
      e.depth_max = std::max(e.depth_max, std::abs(d - z_virtual));
      e.amplitude_mean += std::abs(a - t->amplitude);
      e.amplitude_max = std::max(e.amplitude_max, std::abs(a - t->amplitude));
      ++e.compared;
    }
  if (e.compared) e.amplitude_mean /= e.compared;
  return e;
}

// ------------------------------------------------------------------ virtual camera
TEST(TofVirtualCamera, ATiltedPlaneReprojectsToTheAnalyticDepthAndPattern) {
  const Plane plane = striped_tilted_plane();
  const gf::PointCloud cloud = tof_test::tof_cloud({plane});
  const auto p = virtual_params();
  const tof::VirtualImages v = tof::reproject_to_virtual_camera(cloud.cloud, p);
  ASSERT_EQ(v.depth.size(), cv::Size(176, 144));
  ASSERT_EQ(v.amplitude.type(), CV_32F);
  const Errors e = compare_with_truth(v, plane, p.camera);
  // The 260 px camera sees less than the 231 px SR4000: every pixel has neighbours.
  EXPECT_EQ(e.compared, 176 * 144);
  EXPECT_LT(e.depth_max, 0.0015) << "m; a 2 cm error in the origin would show as 2 cm";
  // The stripes change by up to 120 per px: interpolation over 1.5 px costs some, a projection
  // from the wrong centre (the lens, 2 cm behind) would shift them by up to 2 px at the border.
  EXPECT_LT(e.amplitude_mean, 20);
  EXPECT_LT(e.amplitude_max, 80);
}

TEST(TofVirtualCamera, ProjectingFromTheLensInsteadOfTheOriginWouldBeMeasurablyWrong) {
  // The same comparison against the lens-centred view (the origin ignored) fails the bars above:
  // the test tells the two apart.
  const Plane plane = striped_tilted_plane();
  gf::PointCloud cloud = tof_test::tof_cloud({plane});
  for (auto& pt : cloud.cloud.points) pt.z += float(tof_test::kOriginOffset);  // points in the lens frame
  const auto p = virtual_params();
  const Errors e = compare_with_truth(tof::reproject_to_virtual_camera(cloud.cloud, p), plane, p.camera);
  EXPECT_GT(e.depth_max, 0.015);
  EXPECT_GT(e.amplitude_max, 80);
}

TEST(TofVirtualCamera, UniformWeightsAndOneNeighbourAlsoFollowThePlane) {
  const Plane plane = striped_tilted_plane();
  const gf::PointCloud cloud = tof_test::tof_cloud({plane});
  for (const auto& p : {virtual_params(4, tof::Weighting::Uniform), virtual_params(1)}) {
    const Errors e = compare_with_truth(tof::reproject_to_virtual_camera(cloud.cloud, p), plane, p.camera);
    EXPECT_EQ(e.compared, 176 * 144);
    EXPECT_LT(e.depth_max, 0.004);
    EXPECT_LT(e.amplitude_mean, 40);
  }
}

TEST(TofVirtualCamera, ADepthEdgeHasNoIntermediateDepths) {
  // A plate at 0.6 m in front of a wall at 1.5 m (optical frame): every pixel is the one or the other.
  const std::vector<Plane> scene{tof_test::plate(0.6, -0.08, 0.05, -0.06, 0.04, 3000), tof_test::plate(1.5, -9, 9, -9, 9, 500)};
  const gf::PointCloud cloud = tof_test::tof_cloud(scene);
  auto p = virtual_params();
  const tof::VirtualImages v = tof::reproject_to_virtual_camera(cloud.cloud, p);
  const double near = 0.6 - tof_test::kOriginOffset, far = 1.5 - tof_test::kOriginOffset;
  int n_near = 0, n_far = 0, between = 0, amplitude_between = 0, near_truth = 0;
  for (int y = 0; y < 144; ++y)
    for (int x = 0; x < 176; ++x) {
      const float d = v.depth.at<float>(y, x), a = v.amplitude.at<float>(y, x);
      ASSERT_TRUE(std::isfinite(d));
      if (std::abs(d - near) < 1e-4) ++n_near;
      else if (std::abs(d - far) < 1e-4) ++n_far;
      else ++between;
      amplitude_between += a != 3000.0f && a != 500.0f;
      const auto t = tof_test::cast(scene, Eigen::Vector3d(0, 0, tof_test::kOriginOffset),
                                    Eigen::Vector3d((x - p.camera.cx) / 260.0, (y - p.camera.cy) / 260.0, 1));
      near_truth += t && t->point.z() < 1.0;
    }
  EXPECT_EQ(between, 0);
  EXPECT_EQ(amplitude_between, 0) << "the amplitude is not blended across the edge either";
  EXPECT_GT(n_near, 1000);
  EXPECT_GT(n_far, 10000);
  // The plate's outline where the analytic projection has it, within a pixel along its perimeter
  // (58 x 45 px): the 2 cm between lens and origin let the wall's points next to the edge, which
  // the lens saw, fall up to 0.5 px inside the plate as the origin sees it.
  EXPECT_NEAR(n_near, near_truth, 2 * (58 + 45));

  // Without the edge rule (every neighbour blended) the same edge has intermediate depths.
  p.edge_gap_m = 100;
  const tof::VirtualImages blended = tof::reproject_to_virtual_camera(cloud.cloud, p);
  int blended_between = 0;
  for (int y = 0; y < 144; ++y)
    for (int x = 0; x < 176; ++x) {
      const float d = blended.depth.at<float>(y, x);
      blended_between += std::abs(d - near) > 1e-3 && std::abs(d - far) > 1e-3;
    }
  EXPECT_GT(blended_between, 50);
}

TEST(TofVirtualCamera, PixelsFartherThanMaxDistanceFromAnyPointStayEmpty) {
  // Invalid returns (a black square of a board) leave a hole; the hole stays empty, not smeared.
  const Plane plane = striped_tilted_plane();
  gf::PointCloud cloud = tof_test::tof_cloud({plane});
  for (int v = 60; v < 80; ++v)
    for (int u = 80; u < 100; ++u) cloud.cloud.points[std::size_t(v) * 176 + u].z = std::numeric_limits<float>::quiet_NaN();
  const auto p = virtual_params();
  const tof::VirtualImages v = tof::reproject_to_virtual_camera(cloud.cloud, p);
  EXPECT_EQ(v.points_used, tof::reproject_to_virtual_camera(tof_test::tof_cloud({plane}).cloud, p).points_used - 400);
  // The hole's centre is ~10 native px = ~11 virtual px from the nearest valid point.
  const gf::CameraModel native = tof_test::native_tof();
  const int xc = int(std::lround((89.5 - native.cx) * 260 / native.fx + p.camera.cx));
  const int yc = int(std::lround((69.5 - native.cy) * 260 / native.fy + p.camera.cy));
  for (int y = yc - 4; y <= yc + 4; ++y)
    for (int x = xc - 4; x <= xc + 4; ++x) {
      EXPECT_TRUE(std::isnan(v.depth.at<float>(y, x))) << x << "," << y;
      EXPECT_TRUE(std::isnan(v.amplitude.at<float>(y, x))) << x << "," << y;
    }
  const cv::Mat ir = tof::amplitude_to_mono8(v.amplitude);
  EXPECT_EQ(ir.at<std::uint8_t>(yc, xc), 0);
  EXPECT_GT(ir.at<std::uint8_t>(10, 10), 0);
}

TEST(TofVirtualCamera, EmptyAndAllInvalidCloudsGiveEmptyImages) {
  const auto p = virtual_params();
  pcl::PointCloud<pcl::PointXYZI> empty;
  tof::VirtualImages v = tof::reproject_to_virtual_camera(empty, p);
  EXPECT_EQ(v.points_used, 0);
  EXPECT_EQ(cv::countNonZero(v.depth == v.depth), 0) << "all NaN";
  gf::PointCloud nan = tof_test::tof_cloud({});  // nothing hit: every point NaN
  v = tof::reproject_to_virtual_camera(nan.cloud, p);
  EXPECT_EQ(v.points_used, 0);
  EXPECT_EQ(cv::countNonZero(v.amplitude == v.amplitude), 0);
  EXPECT_EQ(cv::countNonZero(tof::amplitude_to_mono8(v.amplitude)), 0);
  auto bad = p;
  bad.k = 0;
  EXPECT_THROW(tof::reproject_to_virtual_camera(empty, bad), std::invalid_argument);
}

TEST(TofVirtualCamera, Mono8ScalesThePercentileToFullScale) {
  cv::Mat a(10, 10, CV_32F);
  for (int i = 0; i < 100; ++i) a.at<float>(i / 10, i % 10) = float(i + 1);  // 1..100
  a.at<float>(9, 9) = 1e6f;                                                  // one bright outlier
  const cv::Mat m = tof::amplitude_to_mono8(a, 99);
  EXPECT_EQ(m.type(), CV_8U);
  EXPECT_EQ(m.at<std::uint8_t>(9, 9), 255);
  EXPECT_EQ(m.at<std::uint8_t>(9, 8), 255);                    // 99 = the 99th percentile
  EXPECT_NEAR(m.at<std::uint8_t>(4, 9), 50.0 * 255 / 99, 1.0);  // 50, not crushed by the outlier
}

// ------------------------------------------------------------------ variance filter
double max_abs(const pcl::PointCloud<pcl::PointXYZI>& c, std::size_t i, double z) { return std::abs(c.points[i].z - z); }

TEST(TofVarianceFilter, AveragingThreeFramesReducesTheNoiseOfAStaticScene) {
  std::mt19937_64 rng(3);
  tof::VarianceFilter f({3, 0.01, true});
  const std::vector<Plane> wall{tof_test::plate(1.0, -9, 9, -9, 9)};
  gf::PointCloud out;
  for (int i = 0; i < 3; ++i) out = f.add(tof_test::tof_cloud(wall, 0.003, &rng));
  double sq = 0;
  int n = 0, dropped = 0;
  for (const auto& p : out.cloud.points) {
    if (!std::isfinite(p.z)) {
      ++dropped;
      continue;
    }
    // z of the wall's points in the origin frame: 0.98 m (a ray's noise is nearly along z here).
    sq += (p.z - 0.98) * (p.z - 0.98);
    ++n;
  }
  const double sigma = std::sqrt(sq / n);
  EXPECT_NEAR(sigma, 0.003 / std::sqrt(3.0), 0.0004);
  // P(population sigma over 3 frames > 10 mm | 3 mm noise) = exp(-3 x 100 / (2 x 9)): none.
  EXPECT_LT(dropped, 5);
  EXPECT_EQ(out.frame_id, "tof_optical_origin");
  EXPECT_EQ(out.cloud.width, 176u);
  EXPECT_EQ(out.cloud.height, 144u);
}

TEST(TofVarianceFilter, AnObjectThatMovesAwayLeavesNoGhostAtAnIntermediateDepth) {
  // A plate at 0.8 m slides sideways by 3 cm a frame across a wall at 1.6 m; 2 mm noise.
  std::mt19937_64 rng(11);
  const int N = 3;
  tof::VarianceFilter f({N, 0.01, true});
  const double plate_z = 0.8 - tof_test::kOriginOffset, wall_z = 1.6 - tof_test::kOriginOffset;
  std::vector<int> frames_since_plate(176 * 144, 1000);
  int checked = 0, dropped_ghosts = 0, background_again = 0;
  for (int t = 0; t < 10; ++t) {
    const double x0 = -0.25 + 0.03 * t;
    const gf::PointCloud in = tof_test::tof_cloud(
        {tof_test::plate(0.8, x0, x0 + 0.12, -0.08, 0.08), tof_test::plate(1.6, -9, 9, -9, 9)}, 0.002, &rng);
    const gf::PointCloud out = f.add(in);
    for (std::size_t i = 0; i < in.cloud.size(); ++i) {
      frames_since_plate[i] = in.cloud.points[i].z < 1.0 ? 0 : frames_since_plate[i] + 1;
      const float z = out.cloud.points[i].z;
      if (t < N - 1) continue;
      // Never between the two surfaces (7 sigma of the 2 mm / sqrt(3) mean either side).
      if (std::isfinite(z)) {
        EXPECT_TRUE(max_abs(out.cloud, i, plate_z) < 0.008 || max_abs(out.cloud, i, wall_z) < 0.008) << "ghost at " << z;
        ++checked;
      }
      // Where the plate was within the window but is no longer: dropped (it was there).
      if (frames_since_plate[i] >= 1 && frames_since_plate[i] < N) {
        EXPECT_FALSE(std::isfinite(z)) << "pixel " << i << " " << frames_since_plate[i] << " frames after the plate left";
        ++dropped_ghosts;
      }
      // N frames after it left: the wall again, at the wall's depth.
      if (frames_since_plate[i] >= N && frames_since_plate[i] < 1000) {
        ASSERT_TRUE(std::isfinite(z));
        EXPECT_LT(max_abs(out.cloud, i, wall_z), 0.008);
        ++background_again;
      }
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_GT(dropped_ghosts, 1000);
  EXPECT_GT(background_again, 1000);
}

TEST(TofVarianceFilter, APointInvalidInAnyFrameOfTheWindowIsDropped) {
  tof::VarianceFilter f({3, 0.01, true});
  const std::vector<Plane> wall{tof_test::plate(1.0, -9, 9, -9, 9)};
  gf::PointCloud a = tof_test::tof_cloud(wall), b = a;
  b.cloud.points[100].z = std::numeric_limits<float>::quiet_NaN();
  f.add(a);
  f.add(b);
  gf::PointCloud out = f.add(a);
  EXPECT_FALSE(std::isfinite(out.cloud.points[100].z));
  EXPECT_TRUE(std::isfinite(out.cloud.points[101].z));
  f.add(a);
  out = f.add(a);  // the invalid frame has left the window
  EXPECT_TRUE(std::isfinite(out.cloud.points[100].z));
}

TEST(TofVarianceFilter, WarmupAveragesTheFramesSoFarOrDrops) {
  const std::vector<Plane> wall{tof_test::plate(1.0, -9, 9, -9, 9)};
  const gf::PointCloud a = tof_test::tof_cloud(wall);
  gf::PointCloud far = tof_test::tof_cloud({tof_test::plate(1.5, -9, 9, -9, 9)});
  {
    tof::VarianceFilter f({3, 0.01, true});
    EXPECT_TRUE(std::isfinite(f.add(a).cloud.points[500].z)) << "the first frame passes";
    EXPECT_FALSE(std::isfinite(f.add(far).cloud.points[500].z)) << "two frames: the variance already counts";
    EXPECT_EQ(f.window_size(), 2);
  }
  {
    tof::VarianceFilter f({3, 0.01, false});
    EXPECT_FALSE(std::isfinite(f.add(a).cloud.points[500].z));
    EXPECT_FALSE(std::isfinite(f.add(a).cloud.points[500].z));
    EXPECT_TRUE(std::isfinite(f.add(a).cloud.points[500].z));
  }
}

TEST(TofVarianceFilter, AnUnorganizedCloudIsRefusedAndASizeChangeRestarts) {
  tof::VarianceFilter f({3, 0.01, true});
  gf::PointCloud flat = tof_test::tof_cloud({tof_test::plate(1.0, -9, 9, -9, 9)});
  flat.cloud.width = std::uint32_t(flat.cloud.size());
  flat.cloud.height = 1;
  try {
    f.add(flat);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("organized"), std::string::npos) << e.what();
  }
  const gf::PointCloud a = tof_test::tof_cloud({tof_test::plate(1.0, -9, 9, -9, 9)});
  f.add(a);
  f.add(a);
  gf::PointCloud small;
  small.cloud.width = 4, small.cloud.height = 2;
  small.cloud.points.resize(8);
  f.add(small);
  EXPECT_TRUE(f.restarted());
  EXPECT_EQ(f.window_size(), 1);
}

// ------------------------------------------------------------------ lab camera cells
gf::CameraModel lab_camera() {
  gf::CameraModel c;
  c.width = 640, c.height = 480;
  c.fx = c.fy = 240.0 / std::tan(20.0 * M_PI / 180.0);  // fovy 40 deg (handover.xml)
  c.cx = 319.5, c.cy = 239.5;
  return c;
}

// The rig: ToF optical centre 6 cm along the lab camera's x, axes parallel; the cloud origin 2 cm
// in front of the ToF lens.
Eigen::Isometry3d lab_T_origin() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.06, 0, tof_test::kOriginOffset);
  return T;
}

TEST(TofToCamera, SinglePointsLandInTheirPixelsCellsAndAtTheirDepth) {
  pcl::PointCloud<pcl::PointXYZI> c;
  auto add = [&](double x, double y, double z) {
    pcl::PointXYZI p;
    p.x = float(x), p.y = float(y), p.z = float(z), p.intensity = 1;
    c.push_back(p);
  };
  const gf::CameraModel cam = lab_camera();
  add(0, 0, 1.0);                                  // the principal point (319.5 rounds to 320)
  add((100.2 - cam.cx) / cam.fx * 2.0, (50.0 - cam.cy) / cam.fy * 2.0, 2.0);  // pixel (100, 50)
  add(0, 0, -1.0);                                 // behind the camera
  const auto one = tof::project_min_depth_cells(c, Eigen::Isometry3d::Identity(), cam, 1);
  EXPECT_EQ(one.points_in_view, 2);
  EXPECT_FLOAT_EQ(one.depth.at<float>(240, 320), 1.0f);
  EXPECT_FLOAT_EQ(one.depth.at<float>(50, 100), 2.0f);
  EXPECT_EQ(cv::countNonZero(one.depth == one.depth), 2);
  const auto ten = tof::project_min_depth_cells(c, Eigen::Isometry3d::Identity(), cam, 10);
  EXPECT_EQ(ten.cells_filled, 2);
  EXPECT_EQ(cv::countNonZero(ten.depth == ten.depth), 200);
  EXPECT_FLOAT_EQ(ten.depth.at<float>(59, 109), 2.0f);  // the cell [100, 110) x [50, 60)
  EXPECT_TRUE(std::isnan(ten.depth.at<float>(60, 100)));
}

TEST(TofToCamera, DistortionIsAppliedAsOpenCvModelsIt) {
  // A point at normalised (0.3, 0.2) with k1 = -0.2: (u, v) = f (x, y) (1 + k1 r^2) + c.
  gf::CameraModel cam = lab_camera();
  cam.distortion = {-0.2, 0, 0, 0, 0};
  pcl::PointCloud<pcl::PointXYZI> c;
  pcl::PointXYZI p;
  p.x = 0.3f, p.y = 0.2f, p.z = 1.0f;
  c.push_back(p);
  p.x = 5.0f, p.y = 0.0f;  // far outside the view: the polynomial would fold it back in
  c.push_back(p);
  const double r2 = 0.3 * 0.3 + 0.2 * 0.2, s = 1 - 0.2 * r2;
  const int u = int(std::floor(cam.fx * 0.3 * s + cam.cx + 0.5)), v = int(std::floor(cam.fy * 0.2 * s + cam.cy + 0.5));
  const auto out = tof::project_min_depth_cells(c, Eigen::Isometry3d::Identity(), cam, 1);
  EXPECT_EQ(out.points_in_view, 1);
  EXPECT_FLOAT_EQ(out.depth.at<float>(v, u), 1.0f);
}

struct OcclusionScene {
  gf::PointCloud cloud;
  cv::Rect silhouette;  // the plate's pixels in the lab image (analytic projection)
};

// A plate 20 x 16 cm at 0.8 m in front of the lab camera, a wall at 1.4 m, seen by the ToF. (At
// 1.5 m the parallax, 23 px, is nearly 8 whole ToF point spacings of 2.85 px: the wall's points
// would land on the plate's pixels by coincidence.)
OcclusionScene occlusion_scene() {
  const gf::CameraModel cam = lab_camera();
  const double z = 0.8, x0 = -0.1, x1 = 0.1, y0 = -0.08, y1 = 0.08, bx = 0.06;
  OcclusionScene s;
  // In the ToF optical frame the plate is 6 cm further to -x.
  s.cloud = tof_test::tof_cloud({tof_test::plate(z, x0 - bx, x1 - bx, y0, y1), tof_test::plate(1.4, -9, 9, -9, 9)});
  const int u0 = int(std::ceil(cam.fx * x0 / z + cam.cx)), u1 = int(std::floor(cam.fx * x1 / z + cam.cx));
  const int v0 = int(std::ceil(cam.fy * y0 / z + cam.cy)), v1 = int(std::floor(cam.fy * y1 / z + cam.cy));
  s.silhouette = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  return s;
}

// Pixels inside the plate's silhouette that hold the wall's depth: background seen through it.
int leaks(const cv::Mat& depth, cv::Rect r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) n += depth.at<float>(y, x) > 1.0f;
  return n;
}

TEST(TofToCamera, TenPixelCellsGiveTheOccluderItsDepthWhereAZBufferLeaksTheWall) {
  const OcclusionScene s = occlusion_scene();
  const gf::CameraModel cam = lab_camera();
  const auto cells = tof::project_min_depth_cells(s.cloud.cloud, lab_T_origin(), cam, 10);
  const auto zbuf = tof::project_min_depth_cells(s.cloud.cloud, lab_T_origin(), cam, 1);
  // Every cell wholly inside the silhouette has the plate's depth, as the analytic projection says.
  int inside = 0;
  for (int r = 0; r < 48; ++r)
    for (int c = 0; c < 64; ++c) {
      const cv::Rect block(c * 10, r * 10, 10, 10);
      if ((block & s.silhouette) != block) continue;
      ++inside;
      EXPECT_NEAR(cells.depth.at<float>(block.y + 5, block.x + 5), 0.8, 1e-4) << "cell " << c << "," << r;
    }
  EXPECT_GT(inside, 150);
  EXPECT_EQ(leaks(cells.depth, s.silhouette), 0);
  // The ToF, 6 cm to the right, sees a band of wall behind the plate's right edge that the lab
  // camera cannot see (f b (1/0.8 - 1/1.4) = 21 px wide, ~340 of the ToF's points); the ToF's
  // points are ~2.85 lab px apart, so per pixel most of the wall's points show through the plate.
  const int zbuffer_leaks = leaks(zbuf.depth, s.silhouette);
  EXPECT_GT(zbuffer_leaks, 200);
  std::printf("wall pixels inside the plate's silhouette: cell 10: %d, cell 1: %d\n", leaks(cells.depth, s.silhouette), zbuffer_leaks);
  // Away from the plate (lab (0.37, 0.28, 1.4) m, in the ToF's view) the wall has the wall's depth.
  EXPECT_NEAR(cells.depth.at<float>(371, 495), 1.4, 1e-4);
}

TEST(TofToCamera, EmptyCloudsGiveAllNaNAndBadArgumentsAreRefused) {
  const gf::CameraModel cam = lab_camera();
  pcl::PointCloud<pcl::PointXYZI> empty;
  const auto out = tof::project_min_depth_cells(empty, lab_T_origin(), cam, 10);
  EXPECT_EQ(out.depth.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::countNonZero(out.depth == out.depth), 0);
  const gf::PointCloud nan = tof_test::tof_cloud({});
  EXPECT_EQ(tof::project_min_depth_cells(nan.cloud, lab_T_origin(), cam, 10).points_in_view, 0);
  EXPECT_THROW(tof::project_min_depth_cells(empty, lab_T_origin(), cam, 0), std::invalid_argument);
  EXPECT_THROW(tof::project_min_depth_cells(empty, lab_T_origin(), gf::CameraModel{}, 10), std::invalid_argument);
}

}  // namespace
