// image_writer: images (and depth) as image files per frame, or images as one video file.
//
// Example graph:
//   save:  {type: image_writer, params: {path: "out/{node}_{frame:6}.png"}}
//   movie: {type: image_writer, params: {path: out/run.mp4, fps: 30}}
//   edges:
//     - blur.image -> save.image
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "graspflow/types/image.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

bool is_video(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".avi" || e == ".mp4" || e == ".mkv";
}

class ImageWriter : public Node {
 public:
  static Contract describe() {
    Contract c("Writes images as PNG/JPEG/TIFF files per frame, or as one video file when `path` ends in .avi, .mp4 "
               "or .mkv; depth as 16-bit millimetre PNG per frame");
    c.optional_input<Image>("image", "bgr8, rgb8 (written as colour), mono8 or mono16 (16-bit PNG/TIFF, lossless)");
    c.optional_input<DepthImage>("depth", "metres, written as 16-bit PNG in mm (0 = unknown, also beyond 65.535 m)");
    c.param<std::string>("path", "frame_{frame:6}.png",
                         "image file per frame, relative to the working directory: {frame} (the writer's frame "
                         "counter; {frame:6} zero-padded to 6 digits), {timestamp} (ns, {timestamp:19}), {node} (this "
                         "node's name); the extension picks the format. .avi/.mp4/.mkv: one video file");
    c.param<std::string>("depth_path", "depth_{frame:6}.png", "depth file per frame (placeholders as path), 16-bit PNG");
    c.param<std::int64_t>("jpeg_quality", 95, "JPEG quality").range(0, 100);
    c.param<std::string>("fourcc", "", "video codec (four characters, e.g. MJPG, mp4v, XVID); empty: MJPG for .avi "
                                       "and .mkv, mp4v for .mp4")
        .check<std::string>([](const std::string& s) { return s.empty() || s.size() == 4; }, "must be 4 characters");
    c.param<double>("fps", 30.0, "frame rate stored in a video file").range(0.01, 1000);
    return c;
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    path_ = PathPattern(p.get<std::string>("path"));
    depth_path_ = PathPattern(p.get<std::string>("depth_path"));
    video_ = is_video(path_.text());
    if (!video_ && !path_.per_frame())
      ctx.log(LogLevel::Warn, "path '" + path_.text() + "' has no {frame} or {timestamp}: each image replaces the last");
    if (lower_extension(depth_path_.text()) != ".png")
      throw std::invalid_argument("depth_path '" + depth_path_.text() + "': depth is written as 16-bit PNG (.png)");
    jpeg_quality_ = p.get<int>("jpeg_quality");
    fourcc_ = p.get<std::string>("fourcc");
    if (fourcc_.empty()) fourcc_ = lower_extension(path_.text()) == ".mp4" ? "mp4v" : "MJPG";
    fps_ = p.get<double>("fps");
  }

  void process(NodeContext& ctx) override {
    const std::int64_t frame = frame_++;
    if (ctx.has("image")) write_image(ctx, ctx.in<Image>("image"), frame);
    if (ctx.has("depth")) {
      const auto& d = ctx.in<DepthImage>("depth");
      if (d.depth.empty() || d.depth.type() != CV_32FC1)
        throw std::invalid_argument("input 'depth': needs CV_32F metres, got " +
                                    (d.depth.empty() ? std::string("an empty image") : cv::typeToString(d.depth.type())));
      encode_and_write(depth_path_.format(frame, ctx.timestamp(), ctx.node_name()), depth_to_millimetres(d.depth));
    }
  }

  void stop(NodeContext&) override { video_out_.release(); }

 private:
  void write_image(NodeContext& ctx, const Image& img, std::int64_t frame) {
    if (img.mat.empty()) throw std::invalid_argument("input 'image' is empty");
    cv::Mat m = img.mat;
    if (img.encoding == "rgb8" && m.type() == CV_8UC3) cv::cvtColor(m, m, cv::COLOR_RGB2BGR);
    const bool ok_type = m.type() == CV_8UC1 || m.type() == CV_8UC3 || m.type() == CV_16UC1;
    if (!ok_type)
      throw std::invalid_argument("input 'image': cannot write " + cv::typeToString(m.type()) + " (" + img.encoding +
                                  "); 8-bit grey/colour or 16-bit grey only");
    if (video_) return write_frame(m);
    const std::string file = path_.format(frame, ctx.timestamp(), ctx.node_name());
    const std::string ext = lower_extension(file);
    if (m.depth() == CV_16U && ext != ".png" && ext != ".tif" && ext != ".tiff")
      throw std::invalid_argument("'" + file + "': a mono16 image is written losslessly only as .png or .tif");
    encode_and_write(file, m);
  }

  void encode_and_write(const std::string& file, const cv::Mat& m) {
    std::vector<unsigned char> bytes;
    std::vector<int> opts;
    const std::string ext = lower_extension(file);
    if (ext == ".jpg" || ext == ".jpeg") opts = {cv::IMWRITE_JPEG_QUALITY, jpeg_quality_};
    bool ok = false;
    std::string why;
    try {
      ok = cv::imencode(ext, m, bytes, opts);
    } catch (const cv::Exception& e) {
      why = " (" + e.msg + ")";
    }
    if (!ok) throw std::runtime_error("cannot encode '" + file + "' as " + ext + why);
    make_parent_dirs(file);
    write_file_atomically(file, bytes);
  }

  void write_frame(cv::Mat m) {
    const std::string file = path_.text();
    if (m.depth() == CV_16U) throw std::invalid_argument("'" + file + "': a mono16 image cannot go into a video; write PNG");
    if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
    if (!video_out_.isOpened()) {
      make_parent_dirs(file);
      const int fourcc = cv::VideoWriter::fourcc(fourcc_[0], fourcc_[1], fourcc_[2], fourcc_[3]);
      if (!video_out_.open(file, fourcc, fps_, m.size(), true))
        throw std::runtime_error("cannot open the video file '" + file + "' for writing (fourcc " + fourcc_ +
                                 ": is the codec available for this container?)");
      size_ = m.size();
    }
    if (m.size() != size_)
      throw std::invalid_argument("'" + file + "': frame of " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                  " in a video of " + std::to_string(size_.width) + "x" + std::to_string(size_.height));
    video_out_.write(m);
  }

  PathPattern path_, depth_path_;
  bool video_ = false;
  int jpeg_quality_ = 95;
  std::string fourcc_;
  double fps_ = 30;
  cv::VideoWriter video_out_;
  cv::Size size_;
  std::int64_t frame_ = 0;
};

}  // namespace

NodeType image_writer_type() { return GRASPFLOW_NODE(ImageWriter, "image_writer"); }

}  // namespace graspflow::io
