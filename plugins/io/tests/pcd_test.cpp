// pcd_writer -> pcd_source round trips (organized with NaN holes, unorganized, every format),
// clouds without intensity, and corrupt files.
#include <cmath>
#include <limits>

#include "graspflow/types/point_cloud.hpp"
#include "io_test_support.hpp"

namespace graspflow::io::test {
namespace {

PointCloud organized_cloud() {
  PointCloud c;
  c.frame_id = "tof";
  c.cloud.width = 8;
  c.cloud.height = 5;
  c.cloud.is_dense = false;
  c.cloud.resize(40);
  c.cloud.width = 8;
  c.cloud.height = 5;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t v = 0; v < 5; ++v)
    for (std::uint32_t u = 0; u < 8; ++u) {
      auto& p = c.cloud.at(u, v);
      if ((u + v) % 7 == 3) {
        p.x = p.y = p.z = nan;
      } else {
        p.x = 0.01f * static_cast<float>(u) - 0.04f;
        p.y = 0.01f * static_cast<float>(v) - 0.025f;
        p.z = 0.5f + 0.001f * static_cast<float>(u * v);
      }
      p.intensity = static_cast<float>(100 * v + u);
    }
  return c;
}

bool same_point(const pcl::PointXYZI& a, const pcl::PointXYZI& b) {
  if (std::isnan(a.x) || std::isnan(b.x)) return std::isnan(a.x) && std::isnan(b.x) && std::isnan(a.z) == std::isnan(b.z);
  return a.x == b.x && a.y == b.y && a.z == b.z && a.intensity == b.intensity;
}

std::vector<std::string> write_clouds(const fs::path& dir, const std::string& format, const std::vector<PointCloud>& clouds) {
  auto w = io_node("pcd_writer");
  w.params("{path: " + q(dir / "cloud_{frame:3}.pcd") + ", format: " + format + "}");
  for (std::size_t i = 0; i < clouds.size(); ++i) w.push<PointCloud>("cloud", clouds[i], static_cast<Timestamp>(i + 1));
  const auto res = w.run();
  EXPECT_TRUE(res.ok) << res.error;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "cloud_%03zu.pcd", i);
    files.push_back((dir / name).string());
  }
  return files;
}

TEST(Pcd, OrganizedRoundTripKeepsLayoutAndNaN) {
  for (const std::string format : {"binary", "ascii", "binary_compressed"}) {
    const auto dir = temp_dir() / format;
    const PointCloud in = organized_cloud();
    const auto files = write_clouds(dir, format, {in, in});
    for (const auto& f : files) ASSERT_TRUE(fs::exists(f)) << f;
    auto r = io_node("pcd_source");
    r.params("{path: " + q(dir) + ", frame_id: tof_optical}");
    const auto res = r.run();
    ASSERT_TRUE(res.ok) << format << ": " << res.error;
    ASSERT_EQ(r.outputs("cloud").size(), 2u) << format;
    const PointCloud& out = r.outputs("cloud")[0].get<PointCloud>();
    EXPECT_EQ(out.frame_id, "tof_optical");
    ASSERT_EQ(out.cloud.width, 8u) << format;
    ASSERT_EQ(out.cloud.height, 5u) << format;
    int nans = 0;
    for (std::size_t i = 0; i < in.cloud.size(); ++i) {
      EXPECT_TRUE(same_point(in.cloud[i], out.cloud[i])) << format << " point " << i;
      nans += std::isnan(out.cloud[i].x);
    }
    EXPECT_EQ(nans, 6) << format;  // u + v = 3 or 10
  }
}

TEST(Pcd, DropNanGivesAnUnorganizedCloud) {
  const auto dir = temp_dir();
  write_clouds(dir, "binary", {organized_cloud()});
  auto r = io_node("pcd_source");
  r.params("{path: " + q(dir) + ", drop_nan: true}");
  ASSERT_TRUE(r.run().ok);
  const PointCloud& out = r.outputs("cloud")[0].get<PointCloud>();
  EXPECT_EQ(out.cloud.height, 1u);
  EXPECT_EQ(out.cloud.size(), 34u);
  EXPECT_TRUE(out.cloud.is_dense);
  for (const auto& p : out.cloud) EXPECT_TRUE(std::isfinite(p.x));
}

TEST(Pcd, UnorganizedRoundTripAndNoIntensity) {
  const auto dir = temp_dir();
  PointCloud in;
  for (int i = 0; i < 100; ++i) {
    pcl::PointXYZI p;
    p.x = std::sin(0.1f * static_cast<float>(i));
    p.y = std::cos(0.1f * static_cast<float>(i));
    p.z = 0.01f * static_cast<float>(i);
    p.intensity = static_cast<float>(i);
    in.cloud.push_back(p);
  }
  write_clouds(dir, "binary", {in});
  // A PCD of x y z only, as many tools write it.
  write_text(dir / "cloud_001.pcd",
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  auto r = io_node("pcd_source");
  r.params("{path: " + q(dir / "*.pcd") + "}");
  const auto res = r.run();
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_EQ(r.outputs("cloud").size(), 2u);
  const auto& a = r.outputs("cloud")[0].get<PointCloud>().cloud;
  ASSERT_EQ(a.size(), 100u);
  EXPECT_EQ(a.height, 1u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_point(a[i], in.cloud[i])) << i;
  const auto& b = r.outputs("cloud")[1].get<PointCloud>().cloud;
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].x, 4.0f);
  EXPECT_EQ(b[1].z, 6.0f);
  EXPECT_EQ(b[1].intensity, 0.0f);
}

TEST(Pcd, CorruptFilesAreNamed) {
  const auto dir = temp_dir();
  write_text(dir / "garbage.pcd", "this is not a point cloud\n");
  // A binary cloud cut short: the header promises more points than the file holds.
  write_clouds(dir / "cut", "binary", {organized_cloud()});
  const auto cut = dir / "cut" / "cloud_000.pcd";
  fs::resize_file(cut, fs::file_size(cut) - 200);
  write_text(dir / "nox.pcd",
             "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
  for (const fs::path& f : {dir / "garbage.pcd", cut, dir / "nox.pcd"}) {
    auto r = io_node("pcd_source");
    r.params("{files: [" + q(f) + "]}");
    const std::string err = failure_of(r);
    EXPECT_NE(err.find(f.string()), std::string::npos) << err;
  }
  auto skip = io_node("pcd_source");
  skip.params("{files: [" + q(dir / "garbage.pcd") + ", " + q(dir / "cut" / "cloud_000.pcd") + "], on_bad_file: skip}");
  EXPECT_NE(failure_of(skip).find("unreadable"), std::string::npos);
}

TEST(Pcd, WriteFailureNamesThePath) {
  const auto dir = temp_dir();
  write_text(dir / "blocker", "a file where the folder should be");
  auto w = io_node("pcd_writer");
  w.params("{path: " + q(dir / "blocker" / "c_{frame}.pcd") + "}").push<PointCloud>("cloud", organized_cloud(), 1);
  const std::string err = failure_of(w);
  EXPECT_NE(err.find((dir / "blocker").string()), std::string::npos) << err;
}

}  // namespace
}  // namespace graspflow::io::test
