// pcd_source: PCL .pcd files as a point-cloud sensor.
//
// Example graph:
//   clouds: {type: pcd_source, params: {path: "scans/*.pcd", frame_id: tof_optical, fps: 10}}
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "file_list.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

bool has_field(const pcl::PCLPointCloud2& c, const std::string& name) {
  return std::any_of(c.fields.begin(), c.fields.end(), [&](const pcl::PCLPointField& f) { return f.name == name; });
}

// PCL maps binary data without checking it against the file's size: a truncated file crashes
// the process. The header is read first and the data's size checked here.
// Returns false for a valid file of zero points (which PCL cannot read either).
bool check_data_size(const std::string& path) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (pcl::PCDReader().readHeader(path, header, origin, orientation, version, data_type, data_idx) < 0)
    throw BadFile("'" + path + "': not a PCD file (no valid header)");
  // PCL's header reader accepts any text, leaving the fields empty.
  if (header.fields.empty() || header.point_step == 0) throw BadFile("'" + path + "': not a PCD file (no FIELDS)");
  if (std::uint64_t(header.width) * header.height == 0) return false;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::uint64_t needed = data_idx;
  if (data_type == 1) {
    needed += std::uint64_t(header.width) * header.height * header.point_step;
  } else if (data_type == 2) {
    // binary_compressed: two uint32 (compressed, uncompressed size), then the compressed data.
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    if (!in.read(reinterpret_cast<char*>(sizes), sizeof sizes)) throw BadFile("'" + path + "': compressed data missing");
    needed += sizeof sizes + sizes[0];
    if (sizes[1] != std::uint64_t(header.width) * header.height * header.point_step)
      throw BadFile("'" + path + "': compressed data size does not match the header's points");
  }
  if (ec || size < needed)
    throw BadFile("'" + path + "': truncated (" + std::to_string(size) + " bytes, the header needs " +
                  std::to_string(needed) + ")");
  return true;
}

// PointXYZI from any PCD with x, y, z; intensity 0 when the file has none (converted through
// PointXYZ, so that PCL does not warn about the missing field on every file).
pcl::PointCloud<pcl::PointXYZI> read_pcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  if (!check_data_size(path)) return {};
  try {
    rc = pcl::PCDReader().read(path, blob, origin, orientation, version);
  } catch (const std::exception& e) {
    throw BadFile("'" + path + "': not a readable PCD file (" + e.what() + ")");
  }
  if (rc < 0) throw BadFile("'" + path + "': not a readable PCD file (corrupt header or data; PCL's message above)");
  if (!has_field(blob, "x") || !has_field(blob, "y") || !has_field(blob, "z")) {
    std::string fields;
    for (const auto& f : blob.fields) fields += (fields.empty() ? "" : " ") + f.name;
    throw BadFile("'" + path + "': a point cloud needs x, y and z fields; this one has: " + fields);
  }
  pcl::PointCloud<pcl::PointXYZI> cloud;
  if (has_field(blob, "intensity")) {
    pcl::fromPCLPointCloud2(blob, cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    cloud.resize(xyz.size());
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      cloud[i].x = xyz[i].x;
      cloud[i].y = xyz[i].y;
      cloud[i].z = xyz[i].z;
      cloud[i].intensity = 0;
    }
    cloud.width = xyz.width;
    cloud.height = xyz.height;
    cloud.is_dense = xyz.is_dense;
  }
  return cloud;
}

class PcdSource : public Node {
 public:
  static Contract describe() {
    Contract c("PCL .pcd files (ASCII, binary or compressed; organized or not) as a point-cloud sensor, one file per "
               "frame in natural order");
    c.primary_output<PointCloud>("cloud", "PointXYZI in metres; intensity 0 when the file has none; organized "
                                          "clouds keep their layout and NaN points");
    declare_file_list_params(c, "point cloud", {"pcd"});
    c.param<std::string>("frame_id", "camera", "frame of the points");
    c.param<bool>("drop_nan", false, "remove points with a NaN coordinate: the output is then unorganized (height 1)");
    return c;
  }

  void start(NodeContext& ctx) override {
    list_ = FileList::from_params(ctx);
    frame_id_ = ctx.params().get<std::string>("frame_id");
    drop_nan_ = ctx.params().get<bool>("drop_nan");
  }

  void process(NodeContext& ctx) override {
    PointCloud out;
    const auto item = list_.next_read(ctx, [&](const FileItem& f) { out.cloud = read_pcd(f.path); });
    if (!item) return ctx.close();
    if (drop_nan_) {
      auto& pts = out.cloud.points;
      pts.erase(std::remove_if(pts.begin(), pts.end(),
                               [](const pcl::PointXYZI& p) {
                                 return !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z);
                               }),
                pts.end());
      out.cloud.width = static_cast<std::uint32_t>(pts.size());
      out.cloud.height = 1;
      out.cloud.is_dense = true;
    }
    out.frame_id = frame_id_;
    ctx.set_timestamp(item->timestamp);
    ctx.emit("cloud", std::move(out));
  }

 private:
  FileList list_;
  std::string frame_id_;
  bool drop_nan_ = false;
};

}  // namespace

NodeType pcd_source_type() { return GRASPFLOW_NODE(PcdSource, "pcd_source"); }

}  // namespace graspflow::io
