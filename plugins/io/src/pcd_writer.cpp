// pcd_writer: every point cloud it receives as a PCL .pcd file.
//
// Example graph:
//   save: {type: pcd_writer, params: {path: "out/cloud_{frame:6}.pcd"}}
//   edges:
//     - tof.cloud -> save.cloud
#include <pcl/io/pcd_io.h>

#include <filesystem>

#include "graspflow/types/point_cloud.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

class PcdWriter : public Node {
 public:
  static Contract describe() {
    Contract c("Writes every point cloud as a PCL .pcd file (organized clouds keep their layout and NaN points)");
    c.input<PointCloud>("cloud", "the cloud to write");
    c.param<std::string>("path", "cloud_{frame:6}.pcd",
                         "file per frame, relative to the working directory: {frame} (frame counter, {frame:6} "
                         "zero-padded), {timestamp} (ns), {node}; folders are created");
    c.param<std::string>("format", "binary", "binary, ascii or binary_compressed (PCL's LZF)")
        .one_of({"binary", "ascii", "binary_compressed"});
    return c;
  }

  void start(NodeContext& ctx) override {
    path_ = PathPattern(ctx.params().get<std::string>("path"));
    format_ = ctx.params().get<std::string>("format");
    if (!path_.per_frame())
      ctx.log(LogLevel::Warn, "path '" + path_.text() + "' has no {frame} or {timestamp}: each cloud replaces the last");
  }

  void process(NodeContext& ctx) override {
    const auto& in = ctx.in<PointCloud>("cloud");
    const std::string file = path_.format(frame_++, ctx.timestamp(), ctx.node_name());
    if (in.cloud.empty()) {
      // PCL writes no file of zero points; an empty result is not a failed write.
      ctx.log(LogLevel::Warn, "empty cloud: '" + file + "' not written");
      return;
    }
    make_parent_dirs(file);
    // Written next to the target and renamed: a reader never sees half a cloud.
    const std::filesystem::path p(file);
    const std::string tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp")).string();
    int rc = -1;
    std::string why;
    try {
      pcl::PCDWriter w;
      rc = format_ == "ascii" ? w.writeASCII(tmp, in.cloud)
           : format_ == "binary_compressed" ? w.writeBinaryCompressed(tmp, in.cloud)
                                            : w.writeBinary(tmp, in.cloud);
    } catch (const std::exception& e) {
      why = std::string(" (") + e.what() + ")";
    }
    std::error_code ec;
    if (rc == 0) std::filesystem::rename(tmp, file, ec);
    if (rc != 0 || ec) {
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + file + "'" + why);
    }
  }

 private:
  PathPattern path_;
  std::string format_;
  std::int64_t frame_ = 0;
};

}  // namespace

NodeType pcd_writer_type() { return GRASPFLOW_NODE(PcdWriter, "pcd_writer"); }

}  // namespace graspflow::io
