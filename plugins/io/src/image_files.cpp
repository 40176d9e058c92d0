// image_files: a folder, glob or list of images as a camera, optionally with a registered depth
// file per image.
//
// Example graph:
//   shots: {type: image_files, params: {path: shots/rgb, depth_path: shots/depth, fps: 15,
//                                       calibration: kinect_rgb.yaml}}
//   edges:
//     - shots.image -> blur.image

#include "file_list.hpp"
#include "graspflow/types/image.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

class ImageFiles : public Node {
 public:
  static Contract describe() {
    Contract c("Image files (PNG, JPEG, TIFF, BMP, ...) as a camera: one file per frame, in natural order, with an "
               "optional registered depth file per image");
    c.primary_output<Image>("image", "bgr8, mono8 or mono16 as stored (see `mode`), with the calibration's camera");
    c.output<DepthImage>("depth", "metres (CV_32F, NaN = unknown) of the image's depth partner; needs depth_path or "
                                  "depth_files");
    declare_file_list_params(c, "image", {"png", "jpg", "jpeg", "bmp", "tif", "tiff", "pgm", "ppm", "pnm", "webp"});
    c.param<std::string>("mode", "as_read", "as_read: the stored type; bgr8 / mono8: converted to it")
        .one_of({"as_read", "bgr8", "mono8"});
    c.param<std::string>("frame_id", "camera", "optical frame of the images (and depth)");
    c.param<std::string>("calibration", "",
                         "camera calibration file (OpenCV FileStorage or ROS camera_info YAML) attached to every "
                         "image; its image size must be the images' size")
        .file();
    c.param<std::string>("depth_path", "", "folder or glob pattern of the depth partners (16-bit mm PNG/TIFF, float "
                                           "metres TIFF/EXR), registered to the images (same size)");
    c.param<std::vector<std::string>>("depth_files", {}, "the depth partners as a list (instead of depth_path)");
    c.param<std::string>("pair_by", "number",
                         "how an image finds its depth file: number (the same number_regex number, so rgb_0007.png "
                         "pairs with depth_7.png), stem (the same name without extension, after replacing "
                         "stem_replace[0] with stem_replace[1]), order (the i-th with the i-th)")
        .one_of({"number", "stem", "order"});
    c.param<std::vector<std::string>>("stem_replace", {}, "pair_by stem: [from, to] in the image's stem, e.g. "
                                                          "[rgb, depth]; empty: the same stem")
        .check<std::vector<std::string>>([](const std::vector<std::string>& v) { return v.empty() || v.size() == 2; },
                                         "must be empty or [from, to]");
    c.param<std::string>("depth_units", "auto", "auto: 16-bit files in mm, float files in m; or force mm / m")
        .one_of({"auto", "mm", "m"});
    c.param<double>("depth_scale", 1.0, "multiplies the depth in metres").range(1e-9, 1e9);
    return c;
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    list_ = FileList::from_params(ctx);
    mode_ = p.get<std::string>("mode");
    frame_id_ = p.get<std::string>("frame_id");
    calibration_ = p.get<std::string>("calibration");
    if (!calibration_.empty()) camera_ = load_camera(calibration_);
    const auto depth_path = p.get<std::string>("depth_path");
    const auto depth_list = p.get<std::vector<std::string>>("depth_files");
    if (!depth_path.empty() || !depth_list.empty()) {
      std::string described;
      const auto depth = collect_files(ctx, depth_path, depth_list, {"png", "tif", "tiff", "exr"}, described);
      depth_ = list_.pair(depth, p.get<std::string>("pair_by"), p.get<std::vector<std::string>>("stem_replace"),
                          described);
    }
    depth_units_ = p.get<std::string>("depth_units");
    depth_scale_ = p.get<double>("depth_scale");
  }

  void process(NodeContext& ctx) override {
    Image img;
    DepthImage depth;
    const auto item = list_.next_read(ctx, [&](const FileItem& f) {
      img.mat = read_image(f.path, mode_, img.encoding);
      if (depth_.empty()) return;
      const std::string& dfile = depth_[f.index];
      depth.depth = read_depth_metres(dfile, depth_units_, depth_scale_);
      if (depth.depth.size() != img.mat.size())
        throw BadFile("depth '" + dfile + "' is " + std::to_string(depth.depth.cols) + "x" +
                      std::to_string(depth.depth.rows) + " but its image '" + f.path + "' is " +
                      std::to_string(img.mat.cols) + "x" + std::to_string(img.mat.rows) +
                      " (depth must be registered to the image)");
    });
    if (!item) return ctx.close();
    // A wrong calibration is a setup error, not a bad file: never skipped.
    if (camera_) check_camera_size(*camera_, img.mat.size(), item->path, calibration_);
    ctx.set_timestamp(item->timestamp);
    img.frame_id = frame_id_;
    img.camera = camera_;
    if (!depth_.empty()) {
      depth.frame_id = frame_id_;
      depth.camera = camera_;
      ctx.emit("depth", std::move(depth));
    }
    ctx.emit("image", std::move(img));
  }

 private:
  FileList list_;
  std::vector<std::string> depth_;  // the partner of each file of list_; empty: no depth
  std::string mode_, frame_id_, calibration_, depth_units_;
  double depth_scale_ = 1;
  std::optional<CameraModel> camera_;
};

}  // namespace

NodeType image_files_type() { return GRASPFLOW_NODE(ImageFiles, "image_files"); }

}  // namespace graspflow::io
