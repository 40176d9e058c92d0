// ros_pose_publisher, ros_detections, ros_image_publisher: graph results as ROS topics, stamped
// with the packet's timestamp.
//
// Example graph ([UR5-Kinect]: the located cube goes to the arm's planner on /objection_position_pose):
//   nodes:
//     to_ros: {type: ros_pose_publisher, params: {array_topic: /graspflow/objects}}
//     boxes:  {type: ros_detections}
//     view:   {type: ros_image_publisher, params: {topic: /graspflow/annotated, latch: true}}
//   edges:
//     - locate.objects -> to_ros.poses
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <graspflow_msgs/Detections.h>
#include <image_transport/camera_common.h>
#include <image_transport/image_transport.h>
#include <sensor_msgs/CameraInfo.h>

#include <thread>

#include "ros_nodes.hpp"
#include "topic_stream.hpp"

namespace graspflow::rosnode {
namespace {

void declare_publisher_params(Contract& c, const std::string& default_topic) {
  c.param<std::string>("topic", default_topic, "the topic to publish on");
  c.param<bool>("latch", false, "latched: a subscriber that comes later still gets the last message (rostopic echo, rviz)");
  c.param<double>("wait_subscribers_s", 0.0,
                  "s: at start, wait this long for a first subscriber, so that the first frames are not sent to "
                  "nobody; 0: do not wait")
      .at_least(0);
  c.param<std::int64_t>("queue_size", 4, "roscpp's outgoing queue per subscriber").range(1, 10000);
  c.param<double>("linger_s", 0.3,
                  "s the publisher stays after the last message at the end of a run, so that it reaches the "
                  "subscribers before the connection closes")
      .range(0, 10);
  declare_master_timeout(c);
}

// Publisher setup the three sinks share.
class Publishing {
 public:
  void open(NodeContext& ctx, const std::string& type) {
    const auto& p = ctx.params();
    conn_ = RosConnection::acquire(p.get<double>("master_timeout_s"));
    topic_ = p.get<std::string>("topic");
    latch_ = p.get<bool>("latch");
    queue_ = static_cast<std::uint32_t>(p.get<std::int64_t>("queue_size"));
    wait_s_ = p.get<double>("wait_subscribers_s");
    linger_s_ = p.get<double>("linger_s");
    who_ = "node '" + ctx.node_name() + "' (" + type + ")";
  }
  template <class Msg>
  ros::Publisher advertise(const std::string& topic) {
    conn_->check_type(topic, ros::message_traits::DataType<Msg>::value(), who_);
    return conn_->handle().advertise<Msg>(topic, queue_, latch_);
  }
  template <class Pub>
  void wait_for_subscribers(NodeContext& ctx, const Pub& pub) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s_);
    while (pub.getNumSubscribers() == 0 && std::chrono::steady_clock::now() < deadline && !ctx.stop_requested())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // After each publish(): roscpp writes to subscribers from its own threads, later.
  void sent() { last_sent_ = std::chrono::steady_clock::now(); }
  // Before the publishers shut down: what was sent just now is still in roscpp's queues.
  void linger() {
    if (last_sent_ == std::chrono::steady_clock::time_point{}) return;
    const auto until = last_sent_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(linger_s_));
    std::this_thread::sleep_until(until);
  }
  void close() { conn_.reset(); }

  std::shared_ptr<RosConnection> conn_;
  std::string topic_, who_;
  bool latch_ = false;
  std::uint32_t queue_ = 4;
  double wait_s_ = 0, linger_s_ = 0.3;
  std::chrono::steady_clock::time_point last_sent_{};
};

class PosePublisher : public Node {
 public:
  static Contract describe() {
    Contract c("ObjectPoses (the first metric pose) or GraspTargets (the best grasp) -> geometry_msgs/PoseStamped, "
               "optionally every pose as geometry_msgs/PoseArray; header.frame_id = the input's frame");
    c.input<AnyType>("poses", "ObjectPoses or GraspTargets (any other type is an error)");
    declare_publisher_params(c, "/objection_position_pose");
    c.param<std::string>("array_topic", "", "geometry_msgs/PoseArray of every metric pose / grasp; \"\": none");
    c.param<std::string>("object", "", "ObjectPoses: only the pose of this id; \"\": the first metric one");
    c.param<std::string>("frame_id", "", "header.frame_id to send instead of the input's (\"\": the input's)");
    return c;
  }
  void start(NodeContext& ctx) override {
    pub_.open(ctx, "ros_pose_publisher");
    object_ = ctx.params().get<std::string>("object");
    frame_id_ = ctx.params().get<std::string>("frame_id");
    pose_ = pub_.advertise<geometry_msgs::PoseStamped>(pub_.topic_);
    const std::string array_topic = ctx.params().get<std::string>("array_topic");
    if (!array_topic.empty()) array_ = pub_.advertise<geometry_msgs::PoseArray>(array_topic);
    pub_.wait_for_subscribers(ctx, pose_);
  }
  void process(NodeContext& ctx) override {
    const Packet& in = ctx.input("poses");
    const Timestamp ts = ctx.timestamp();
    std::optional<geometry_msgs::PoseStamped> pose;
    geometry_msgs::PoseArray all;
    if (in.holds<ObjectPoses>()) {
      pose = rosconv::first_pose_msg(in.get<ObjectPoses>(), ts, object_);
      if (array_) all = rosconv::to_pose_array(in.get<ObjectPoses>(), ts);
    } else if (in.holds<GraspTargets>()) {
      pose = rosconv::best_pose_msg(in.get<GraspTargets>(), ts);
      if (array_) all = rosconv::to_pose_array(in.get<GraspTargets>(), ts);
    } else {
      throw std::invalid_argument("input 'poses' carries " + in.type().name() + "; ros_pose_publisher takes ObjectPoses or GraspTargets");
    }
    if (!frame_id_.empty()) {
      if (pose) pose->header.frame_id = frame_id_;
      all.header.frame_id = frame_id_;
    }
    if (pose) pose_.publish(*pose);
    if (array_) array_.publish(all);
    if (pose || array_) pub_.sent();
    ctx.record(ctx.node_name() + ".published", pose ? 1.0 : 0.0);
  }
  void stop(NodeContext&) override {
    pub_.linger();
    pose_.shutdown();
    array_.shutdown();
    pub_.close();
  }

 private:
  Publishing pub_;
  ros::Publisher pose_, array_;
  std::string object_, frame_id_;
};

class DetectionsPublisher : public Node {
 public:
  static Contract describe() {
    Contract c("Detections -> graspflow_msgs/Detections (plugins/ros/msg: class_id, label, score, box, rotated box and "
               "the image size; no masks), header.stamp = the packet's timestamp, frame_id = the detections'");
    c.input<Detections>("detections", "what a detector found");
    declare_publisher_params(c, "/graspflow/detections");
    return c;
  }
  void start(NodeContext& ctx) override {
    pub_.open(ctx, "ros_detections");
    out_ = pub_.advertise<graspflow_msgs::Detections>(pub_.topic_);
    pub_.wait_for_subscribers(ctx, out_);
  }
  void process(NodeContext& ctx) override {
    out_.publish(rosconv::to_detections_msg(ctx.in<Detections>("detections"), ctx.timestamp()));
    pub_.sent();
  }
  void stop(NodeContext&) override {
    pub_.linger();
    out_.shutdown();
    pub_.close();
  }

 private:
  Publishing pub_;
  ros::Publisher out_;
};

class ImagePublisher : public Node {
 public:
  static Contract describe() {
    Contract c("Image -> sensor_msgs/Image through image_transport (rviz, rqt_image_view), and its camera model as "
               "sensor_msgs/CameraInfo on <namespace>/camera_info");
    c.input<Image>("image", "bgr8, rgb8, mono8 or mono16");
    declare_publisher_params(c, "/graspflow/image");
    c.param<bool>("camera_info", true, "also publish the image's CameraModel (when it has one) on <namespace of topic>/camera_info");
    return c;
  }
  void start(NodeContext& ctx) override {
    pub_.open(ctx, "ros_image_publisher");
    pub_.conn_->check_type(pub_.topic_, ros::message_traits::DataType<sensor_msgs::Image>::value(), pub_.who_);
    it_ = std::make_unique<image_transport::ImageTransport>(pub_.conn_->handle());
    image_ = it_->advertise(pub_.topic_, pub_.queue_, pub_.latch_);
    if (ctx.params().get<bool>("camera_info"))
      info_ = pub_.advertise<sensor_msgs::CameraInfo>(image_transport::getCameraInfoTopic(ros::names::resolve(pub_.topic_)));
    pub_.wait_for_subscribers(ctx, image_);
    if (info_) pub_.wait_for_subscribers(ctx, info_);
  }
  void process(NodeContext& ctx) override {
    const Image& img = ctx.in<Image>("image");
    image_.publish(rosconv::to_image_msg(img, ctx.timestamp()));
    if (info_ && img.camera && img.camera->valid()) info_.publish(rosconv::to_camera_info(*img.camera, ctx.timestamp(), img.frame_id));
    pub_.sent();
  }
  void stop(NodeContext&) override {
    pub_.linger();
    image_.shutdown();
    info_.shutdown();
    it_.reset();
    pub_.close();
  }

 private:
  Publishing pub_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Publisher image_;
  ros::Publisher info_;
};

}  // namespace

NodeType pose_publisher_type() { return GRASPFLOW_NODE(PosePublisher, "ros_pose_publisher"); }
NodeType detections_publisher_type() { return GRASPFLOW_NODE(DetectionsPublisher, "ros_detections"); }
NodeType image_publisher_type() { return GRASPFLOW_NODE(ImagePublisher, "ros_image_publisher"); }

}  // namespace graspflow::rosnode
