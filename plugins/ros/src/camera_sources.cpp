// ros_image and ros_depth: sensor_msgs/Image through image_transport, with the camera model from
// the camera's sensor_msgs/CameraInfo topic.
//
// Example graph:
//   nodes:
//     kinect: {type: ros_image, params: {topic: /kinect2/qhd/image_color_rect}}   # + /kinect2/qhd/camera_info
//     depth:  {type: ros_depth, params: {topic: /kinect2/qhd/image_depth_rect}}
//
// The camera model is the newest CameraInfo received when the image is emitted (drivers publish
// both with the same stamp, and the calibration does not change while a graph runs).
#include <condition_variable>
#include <map>
#include <mutex>

#include <image_transport/camera_common.h>
#include <image_transport/image_transport.h>
#include <sensor_msgs/CameraInfo.h>

#include "ros_nodes.hpp"
#include "topic_stream.hpp"

namespace graspflow::rosnode {
namespace {

void declare_camera_params(Contract& c) {
  declare_source_params(c, "");
  c.param<std::string>("camera_info", "",
                       "CameraInfo topic for the camera model; \"\": <namespace of topic>/camera_info (image_transport's "
                       "rule); \"none\": no camera model");
  c.param<bool>("require_camera_info", true,
                "hold images back until a CameraInfo arrived (timeout_s applies to it too); false: emit without a "
                "camera model until one comes");
  c.param<std::string>("transport", "raw", "image_transport transport (raw; others if their plugins are installed)");
}

// What ros_image and ros_depth share: the image stream and the camera_info side topic.
template <class Derived>
class CameraSource : public Node {
 public:
  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    params_ = read_source_params(p);
    who_ = "node '" + ctx.node_name() + "' (" + Derived::kType + ")";
    conn_ = RosConnection::acquire(params_.master_timeout_s);
    const std::string transport = p.get<std::string>("transport");
    stream_.configure(conn_, params_, who_, transport == "raw");
    it_ = std::make_unique<image_transport::ImageTransport>(conn_->handle());
    try {
      sub_ = it_->subscribe(params_.topic, stream_.ros_queue_size(),
                            boost::function<void(const sensor_msgs::ImageConstPtr&)>(
                                [this](const sensor_msgs::ImageConstPtr& m) { stream_.on_message(m); }),
                            ros::VoidPtr(), image_transport::TransportHints(transport));
    } catch (const std::exception& e) {
      throw RosError(who_ + ": cannot subscribe to '" + params_.topic + "' with transport '" + transport + "': " + e.what());
    }
    info_topic_ = p.get<std::string>("camera_info");
    if (info_topic_.empty()) info_topic_ = image_transport::getCameraInfoTopic(ros::names::resolve(params_.topic));
    require_info_ = info_topic_ != "none" && p.get<bool>("require_camera_info");
    if (info_topic_ != "none") {
      conn_->check_type(info_topic_, ros::message_traits::DataType<sensor_msgs::CameraInfo>::value(), who_);
      info_sub_ = conn_->handle().subscribe<sensor_msgs::CameraInfo>(info_topic_, 2, &Latest<sensor_msgs::CameraInfo>::on_message, &info_);
    }
    frame_timeout_ = params_.timeout_s;
  }

  void process(NodeContext& ctx) override {
    Timestamp ts = 0;
    const auto it = stream_.next(ctx, ts);
    if (!it.msg) return ctx.close();
    std::optional<CameraModel> camera;
    if (info_topic_ != "none") {
      auto info = require_info_ ? wait_info(ctx) : info_.get();
      if (!info) {
        if (require_info_) return ctx.close();  // stop requested while waiting
        if (!warned_missing_) ctx.log(LogLevel::Warn, "no CameraInfo on '" + info_topic_ + "' yet: images go without a camera model");
        warned_missing_ = true;
      } else {
        camera = camera_model(ctx, info);
      }
    }
    ctx.set_timestamp(ts);
    stream_.record_drops(ctx);
    static_cast<Derived*>(this)->emit(ctx, *it.msg, std::move(camera));
  }

  void stop(NodeContext&) override {
    sub_.shutdown();
    info_sub_.shutdown();
    it_.reset();
    conn_.reset();
  }

 private:
  boost::shared_ptr<const sensor_msgs::CameraInfo> wait_info(NodeContext& ctx) {
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
      if (auto info = info_.wait_for(std::chrono::milliseconds(50))) return info;
      if (ctx.stop_requested()) return nullptr;
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      conn_->check_type(info_topic_, ros::message_traits::DataType<sensor_msgs::CameraInfo>::value(), who_);
      if (frame_timeout_ > 0 && waited > frame_timeout_)
        throw RosError(who_ + ": images on '" + ros::names::resolve(params_.topic) + "' but no sensor_msgs/CameraInfo on '" +
                       ros::names::resolve(info_topic_) + "' within timeout_s; set camera_info (\"none\": no camera model) "
                       "or require_camera_info: false");
    }
  }

  std::optional<CameraModel> camera_model(NodeContext& ctx, const boost::shared_ptr<const sensor_msgs::CameraInfo>& info) {
    // The same message again (a latched or slow camera_info): the model is already known.
    if (info == last_info_) return model_;
    last_info_ = info;
    try {
      model_ = rosconv::camera_from_info(*info);
    } catch (const rosconv::ConvertError& e) {
      if (!warned_info_) ctx.log(LogLevel::Warn, "CameraInfo on '" + info_topic_ + "' ignored: " + e.what());
      warned_info_ = true;
      model_.reset();
    }
    return model_;
  }

  std::shared_ptr<RosConnection> conn_;  // first: outlives the subscriptions

 protected:
  RosConnection& conn() { return *conn_; }

 private:
  SourceParams params_;
  std::string who_, info_topic_;
  bool require_info_ = true, warned_missing_ = false, warned_info_ = false;
  double frame_timeout_ = 0;
  TopicStream<sensor_msgs::Image> stream_;
  Latest<sensor_msgs::CameraInfo> info_;
  boost::shared_ptr<const sensor_msgs::CameraInfo> last_info_;
  std::optional<CameraModel> model_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber sub_;
  ros::Subscriber info_sub_;
};

// With `depth_topic`, also the depth registered to the image (an RGB-D driver such as
// iai_kinect2's kinect2_bridge publishes image_color_rect and image_depth_rect with the same
// stamp): one node emits both at the image's timestamp, as the simulated RGB-D camera does.
class ImageSource : public CameraSource<ImageSource> {
 public:
  static constexpr const char* kType = "ros_image";
  static Contract describe() {
    Contract c("sensor_msgs/Image -> Image (bgr8, rgb8, mono8, mono16 as they are; other colour encodings as bgr8) with "
               "the camera model of its CameraInfo topic; timestamp = header.stamp; optionally the depth registered to it");
    c.primary_output<Image>("image", "the image, frame_id = header.frame_id, camera from CameraInfo (K, D, size)");
    c.output<DepthImage>("depth", "with depth_topic: the depth image of the same stamp (metres; the image's camera model)");
    declare_camera_params(c);
    c.param<std::string>("depth_topic", "", "registered depth (32FC1 m or 16UC1 mm) paired with each image by stamp; \"\": none");
    c.param<double>("pair_wait_s", 0.2, "how long an image waits for its depth; none by then: the image goes alone").range(0, 10);
    return c;
  }
  void start(NodeContext& ctx) override {
    CameraSource<ImageSource>::start(ctx);
    depth_topic_ = ctx.params().get<std::string>("depth_topic");
    pair_wait_ = ctx.params().get<double>("pair_wait_s");
    if (depth_topic_.empty()) return;
    conn().check_type(depth_topic_, ros::message_traits::DataType<sensor_msgs::Image>::value(),
                      "node '" + ctx.node_name() + "' (ros_image, depth_topic)");
    depth_sub_ = conn().handle().subscribe<sensor_msgs::Image>(
        depth_topic_, 8, [this](const sensor_msgs::ImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(depth_mu_);
          depths_[rosconv::from_ros_time(m->header.stamp)] = m;
          while (depths_.size() > 30) depths_.erase(depths_.begin());
          depth_cv_.notify_all();
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  void stop(NodeContext& ctx) override {
    depth_sub_.shutdown();
    CameraSource<ImageSource>::stop(ctx);
  }
  void emit(NodeContext& ctx, const sensor_msgs::Image& msg, std::optional<CameraModel> camera) {
    Image img = rosconv::image_from_msg(msg);
    img.camera = camera;
    ctx.emit("image", std::move(img));
    if (depth_topic_.empty()) return;
    const Timestamp ts = rosconv::from_ros_time(msg.header.stamp);
    sensor_msgs::ImageConstPtr depth;
    {
      std::unique_lock<std::mutex> lock(depth_mu_);
      depth_cv_.wait_for(lock, std::chrono::duration<double>(pair_wait_), [&] { return depths_.count(ts) > 0; });
      if (auto it = depths_.find(ts); it != depths_.end()) depth = it->second;
      depths_.erase(depths_.begin(), depths_.upper_bound(ts));
    }
    if (!depth) {
      ctx.record("unpaired_images", 1);
      return;
    }
    DepthImage d = rosconv::depth_from_msg(*depth);
    d.camera = std::move(camera);
    ctx.emit("depth", std::move(d));
  }

 private:
  std::string depth_topic_;
  double pair_wait_ = 0.2;
  ros::Subscriber depth_sub_;
  std::mutex depth_mu_;
  std::condition_variable depth_cv_;
  std::map<Timestamp, sensor_msgs::ImageConstPtr> depths_;
};

class DepthSource : public CameraSource<DepthSource> {
 public:
  static constexpr const char* kType = "ros_depth";
  static Contract describe() {
    Contract c("sensor_msgs/Image depth -> DepthImage in metres: 32FC1 (metres) as it is, 16UC1 (millimetres) scaled "
               "with 0 -> NaN; camera model from its CameraInfo topic; timestamp = header.stamp");
    c.primary_output<DepthImage>("depth", "metric depth, frame_id = header.frame_id");
    declare_camera_params(c);
    return c;
  }
  void emit(NodeContext& ctx, const sensor_msgs::Image& msg, std::optional<CameraModel> camera) {
    DepthImage d = rosconv::depth_from_msg(msg);
    d.camera = std::move(camera);
    ctx.emit("depth", std::move(d));
  }
};

}  // namespace

NodeType image_source_type() { return GRASPFLOW_NODE(ImageSource, "ros_image"); }
NodeType depth_source_type() { return GRASPFLOW_NODE(DepthSource, "ros_depth"); }

}  // namespace graspflow::rosnode
