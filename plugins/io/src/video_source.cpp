// video_source: a video file or a V4L2 camera through cv::VideoCapture.
//
// Example graph:
//   cam:  {type: video_source, params: {source: /dev/video0, width: 1280, height: 720, fps: 30}}
//   film: {type: video_source, params: {source: takes/pick.mp4, count: 100}}
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "graspflow/types/image.hpp"
#include "io_files.hpp"
#include "io_nodes.hpp"

namespace graspflow::io {
namespace {

// "3" -> device 3; "/dev/video3" -> the device file (opened by path); anything else is a file.
bool is_device(const std::string& s) {
  return (!s.empty() && s.find_first_not_of("0123456789") == std::string::npos) || s.rfind("/dev/", 0) == 0;
}

int backend_of(const std::string& name, bool device) {
  if (name == "ffmpeg") return cv::CAP_FFMPEG;
  if (name == "gstreamer") return cv::CAP_GSTREAMER;
  if (name == "v4l2") return cv::CAP_V4L2;
  return device ? cv::CAP_V4L2 : cv::CAP_ANY;
}

class VideoSource : public Node {
 public:
  static Contract describe() {
    Contract c("A video file or a camera (V4L2 device) through cv::VideoCapture");
    c.primary_output<Image>("image", "bgr8 (or mono8, see `mode`), with the calibration's camera");
    c.required_param<std::string>("source", "video file (relative to the graph file), a device index (0) or a device "
                                            "path (/dev/video0)");
    c.param<std::string>("backend", "auto", "VideoCapture API: auto (files: any, devices: v4l2), ffmpeg, gstreamer, v4l2")
        .one_of({"auto", "ffmpeg", "gstreamer", "v4l2"});
    c.param<std::int64_t>("width", 0, "requested frame width (CAP_PROP_FRAME_WIDTH); 0: the device's").range(0, 16384);
    c.param<std::int64_t>("height", 0, "requested frame height; 0: the device's").range(0, 16384);
    c.param<double>("fps", 0.0, "devices: requested frame rate (CAP_PROP_FPS); files: the rate of index timestamps "
                                "when the file has none; 0: the device's / the file's")
        .range(0, 10000);
    c.param<double>("exposure", -1.0, "devices: manual exposure (CAP_PROP_EXPOSURE, the driver's unit; V4L2: 100 us); "
                                      "-1: automatic")
        .at_least(-1);
    c.param<std::int64_t>("count", -1, "frames to produce; -1: all (files) / endless (devices)").at_least(-1);
    c.param<bool>("loop", false, "files: start again at the end (timestamps keep increasing)");
    c.param<std::string>("timestamps", "auto",
                         "auto: files the frame position (CAP_PROP_POS_MSEC, else index / fps), devices the clock at "
                         "grab; index: frame index / fps")
        .one_of({"auto", "index"});
    c.param<std::string>("clock", "steady", "devices: steady (monotonic) or system (Unix epoch) time at grab")
        .one_of({"steady", "system"});
    c.param<std::string>("mode", "bgr8", "bgr8 or mono8").one_of({"bgr8", "mono8"});
    c.param<std::string>("frame_id", "camera", "optical frame of the camera");
    c.param<std::string>("calibration", "", "camera calibration file (OpenCV or ROS camera_info YAML); its image size "
                                            "must be the frames' size")
        .file();
    return c;
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    source_ = p.get<std::string>("source");
    device_ = is_device(source_);
    if (!device_) source_ = ctx.resolve_path(source_);
    backend_ = backend_of(p.get<std::string>("backend"), device_);
    count_ = p.get<std::int64_t>("count");
    loop_ = p.get<bool>("loop") && !device_;
    by_index_ = p.get<std::string>("timestamps") == "index";
    system_clock_ = p.get<std::string>("clock") == "system";
    mono_ = p.get<std::string>("mode") == "mono8";
    frame_id_ = p.get<std::string>("frame_id");
    calibration_ = p.get<std::string>("calibration");
    if (!calibration_.empty()) camera_ = load_camera(calibration_);
    std::error_code ec;
    if (!device_ && !std::filesystem::is_regular_file(source_, ec))
      throw std::runtime_error("video file '" + source_ + "' does not exist");
    open();
    if (device_) apply_settings(ctx);
    const double reported = cap_.get(cv::CAP_PROP_FPS);
    fps_ = p.get<double>("fps") > 0 ? p.get<double>("fps") : reported > 0 ? reported : 30.0;
  }

  void process(NodeContext& ctx) override {
    if (count_ >= 0 && produced_ >= count_) return ctx.close();
    cv::Mat frame;
    bool ok = read(frame);
    if (!ok && loop_ && frames_this_pass_ > 0) {
      // Reopened rather than seeked: seeking to frame 0 is unreliable for some codecs.
      offset_ns_ = last_ts_ + static_cast<Timestamp>(1e9 / fps_);
      first_pos_ms_.reset();
      frames_this_pass_ = 0;
      open();
      ok = read(frame);
    }
    if (!ok) {
      if (device_) throw std::runtime_error("device '" + source_ + "' delivered no frame");
      if (produced_ == 0) throw std::runtime_error("video file '" + source_ + "' has no frame OpenCV can decode");
      return ctx.close();
    }
    ctx.set_timestamp(timestamp(ctx));
    if (camera_) check_camera_size(*camera_, frame.size(), source_, calibration_);
    Image img;
    if (mono_ && frame.channels() == 3) cv::cvtColor(frame, img.mat, cv::COLOR_BGR2GRAY);
    else if (!mono_ && frame.channels() == 1) cv::cvtColor(frame, img.mat, cv::COLOR_GRAY2BGR);
    else img.mat = frame;
    img.encoding = img.mat.channels() == 3 ? "bgr8" : "mono8";
    img.frame_id = frame_id_;
    img.camera = camera_;
    ctx.emit("image", std::move(img));
    ++produced_;
    ++frames_this_pass_;
  }

  void stop(NodeContext&) override { cap_.release(); }

 private:
  // grab() then retrieve(), so that a device frame is stamped when it was grabbed, before the
  // decoding.
  bool read(cv::Mat& frame) {
    if (!cap_.grab()) return false;
    const auto now = system_clock_ ? std::chrono::system_clock::now().time_since_epoch()
                                   : std::chrono::steady_clock::now().time_since_epoch();
    grab_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
    return cap_.retrieve(frame) && !frame.empty();
  }

  void open() {
    cap_.release();
    const bool ok = device_ && source_.find_first_not_of("0123456789") == std::string::npos
                        ? cap_.open(std::stoi(source_), backend_)
                        : cap_.open(source_, backend_);
    if (!ok || !cap_.isOpened())
      throw std::runtime_error(device_ ? "cannot open video device '" + source_ + "' (missing, busy or not a camera)"
                                       : "cannot open video file '" + source_ + "' (not a video OpenCV can read)");
  }

  // Asks the device for each setting given, then reads back what it took: drivers ignore what
  // they cannot do without an error.
  void apply_settings(NodeContext& ctx) {
    const auto& p = ctx.params();
    auto request = [&](int prop, double value, const char* name) {
      cap_.set(prop, value);
      const double got = cap_.get(prop);
      if (std::abs(got - value) > 1e-3 * std::max(1.0, std::abs(value)))
        ctx.log(LogLevel::Warn, "device '" + source_ + "' did not take " + name + " " + std::to_string(value) +
                                    " (it reports " + std::to_string(got) + ")");
    };
    if (p.get<std::int64_t>("width") > 0) request(cv::CAP_PROP_FRAME_WIDTH, double(p.get<std::int64_t>("width")), "width");
    if (p.get<std::int64_t>("height") > 0)
      request(cv::CAP_PROP_FRAME_HEIGHT, double(p.get<std::int64_t>("height")), "height");
    if (p.get<double>("fps") > 0) request(cv::CAP_PROP_FPS, p.get<double>("fps"), "fps");
    if (p.get<double>("exposure") >= 0) {
      cap_.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2: 1 = manual
      request(cv::CAP_PROP_EXPOSURE, p.get<double>("exposure"), "exposure");
    }
  }

  Timestamp timestamp(NodeContext& ctx) {
    Timestamp ts = 0;
    if (device_ && !by_index_) {
      ts = grab_ns_;
    } else {
      const double pos = by_index_ ? 0.0 : cap_.get(cv::CAP_PROP_POS_MSEC);
      // Relative to the first frame's position: backends differ in where a file starts (FFmpeg
      // reports the first frame of an AVI at one frame period). A position that does not move
      // means the backend has none: index / fps then.
      if (frames_this_pass_ == 0) first_pos_ms_ = pos;
      const double since_first = pos - first_pos_ms_.value_or(0);
      ts = offset_ns_ + (since_first > 0 ? static_cast<Timestamp>(std::llround(since_first * 1e6))
                                         : static_cast<Timestamp>(static_cast<double>(frames_this_pass_) * 1e9 / fps_));
    }
    if (produced_ > 0 && ts <= last_ts_) {
      if (!warned_order_)
        ctx.log(LogLevel::Warn, "'" + source_ + "': frame times do not increase; using 1 ns after the previous one");
      warned_order_ = true;
      ts = last_ts_ + 1;
    }
    last_ts_ = ts;
    return ts;
  }

  cv::VideoCapture cap_;
  std::string source_, frame_id_, calibration_;
  bool device_ = false, loop_ = false, by_index_ = false, system_clock_ = false, mono_ = false, warned_order_ = false;
  int backend_ = cv::CAP_ANY;
  double fps_ = 30;
  std::int64_t count_ = -1, produced_ = 0, frames_this_pass_ = 0;
  Timestamp last_ts_ = 0, offset_ns_ = 0, grab_ns_ = 0;
  std::optional<double> first_pos_ms_;
  std::optional<CameraModel> camera_;
};

}  // namespace

NodeType video_source_type() { return GRASPFLOW_NODE(VideoSource, "video_source"); }

}  // namespace graspflow::io
