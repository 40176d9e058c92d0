// depth_files: depth images on disk (a depth camera's recording) as a depth camera.
//
// Example graph:
//   depth: {type: depth_files, params: {path: "rec/depth_*.png", calibration: depth_info.yaml, fps: 30}}
#include "file_list.hpp"
#include "graspflow/types/image.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

class DepthFiles : public Node {
 public:
  static Contract describe() {
    Contract c("Depth image files as a depth camera: 16-bit PNG/TIFF in millimetres (0 = unknown) or 32-bit float "
               "TIFF/EXR in metres, one file per frame in natural order");
    c.primary_output<DepthImage>("depth", "metres (CV_32F, NaN where unknown), with the calibration's camera");
    declare_file_list_params(c, "depth image", {"png", "tif", "tiff", "exr"});
    c.param<std::string>("units", "auto", "auto: 16-bit files in mm, float files in m; or force mm / m")
        .one_of({"auto", "mm", "m"});
    c.param<double>("scale", 1.0, "multiplies the depth in metres (e.g. 0.125 for a camera storing 1/8 mm)")
        .range(1e-9, 1e9);
    c.param<std::string>("frame_id", "depth_camera", "optical frame of the depth camera");
    c.param<std::string>("calibration", "",
                         "camera calibration file (OpenCV FileStorage or ROS camera_info YAML); its image size must "
                         "be the depth images' size")
        .file();
    return c;
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    list_ = FileList::from_params(ctx);
    units_ = p.get<std::string>("units");
    scale_ = p.get<double>("scale");
    frame_id_ = p.get<std::string>("frame_id");
    calibration_ = p.get<std::string>("calibration");
    if (!calibration_.empty()) camera_ = load_camera(calibration_);
  }

  void process(NodeContext& ctx) override {
    DepthImage d;
    const auto item =
        list_.next_read(ctx, [&](const FileItem& f) { d.depth = read_depth_metres(f.path, units_, scale_); });
    if (!item) return ctx.close();
    if (camera_) check_camera_size(*camera_, d.depth.size(), item->path, calibration_);
    ctx.set_timestamp(item->timestamp);
    d.frame_id = frame_id_;
    d.camera = camera_;
    ctx.emit("depth", std::move(d));
  }

 private:
  FileList list_;
  std::string units_, frame_id_, calibration_;
  double scale_ = 1;
  std::optional<CameraModel> camera_;
};

}  // namespace

NodeType depth_files_type() { return GRASPFLOW_NODE(DepthFiles, "depth_files"); }

}  // namespace graspflow::io
