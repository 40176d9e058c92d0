// Edges between the processes of one graph (`process:` labels, `graspflow run G --process NAME`):
// the loader puts a sender in place of each crossing edge in the producing process and a
// receiver in the consuming one (graph_split in the core); these are the "ros" bridges.
//
// A value travels as its ROS message where it has one (Image and DepthImage as sensor_msgs/Image
// with a sensor_msgs/CameraInfo on TOPIC/camera_info published just before, PointCloud as
// sensor_msgs/PointCloud2) and as a graspflow_msgs/Packet otherwise (packet_codec.hpp). Beside
// the data, each topic has two small ones:
//   TOPIC/eos  std_msgs/UInt64, latched: once its input has ended the sender publishes how many
//              it sent, so the receiver closes (and its part of the graph drains) when it has
//              them all;
//   TOPIC/ack  std_msgs/UInt64: each receiver acknowledges the sequence number it emitted;
//   TOPIC/alive std_msgs/UInt64, every 0.1 s: the sender's heartbeat (messages sent so far). A
//              process that dies stays registered with the master and roscpp keeps retrying its
//              connection, so silence is how a receiver learns that its sender is gone.
// Policy `block` is the edge's bounded queue stretched across processes: the sender has at most
// `queue` messages not yet acknowledged by every receiver and waits otherwise (back-pressure to
// the source, as in one process). Policy `latest` never waits: a receiver keeps the newest
// `queue` and drops the oldest. Drops are seen as gaps in the sequence numbers and recorded as
// the metric `dropped` of the receiver.
// A receiver whose sender disappears before its end of stream logs an error and closes, so its
// part of the graph ends normally (an arm sink then stops the arm safely); a sender whose
// receiver disappears logs it, records `lost_receivers`, and stops waiting for it.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/UInt64.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "connection.hpp"
#include "convert.hpp"
#include "graspflow/plugin.hpp"
#include "graspflow/types/point_cloud.hpp"
#include "image_wire.hpp"
#include "packet_codec.hpp"
#include <graspflow_msgs/Packet.h>

namespace graspflow::ros_bridge {

// How a type travels. The default: a graspflow_msgs/Packet with the type's bytes.
template <class T>
struct Carriage {
  using Msg = graspflow_msgs::Packet;  // in bags
  using Out = Msg;                     // published by a sender
  using In = Msg;                      // taken by a receiver
  static constexpr bool kCamera = false;
  static void fill(Msg& m, const T& v, Timestamp ts, std::uint64_t seq) { m = to_msg(v, ts, seq); }
  static Msg to_msg(const T& v, Timestamp ts, std::uint64_t seq) {
    Msg m;
    m.header = rosconv::make_header(ts, "");
    m.header.seq = static_cast<std::uint32_t>(seq);
    m.seq = seq;
    m.type = TypeId::of<T>().name();
    m.data = encode(v);
    return m;
  }
  static T from_msg(const Msg& m, const std::optional<CameraModel>&) {
    if (m.type != TypeId::of<T>().name())
      throw CodecError("a packet of " + m.type + " where " + TypeId::of<T>().name() + " was expected");
    return decode<T>(m.data);
  }
  static std::uint64_t seq(const Msg& m) { return m.seq; }
};

// Images and depth: a sensor_msgs/Image, with the camera model on TOPIC/camera_info. Between
// processes they travel as ImageOut / ImageIn (image_wire.hpp: the same bytes without the copies
// through sensor_msgs::Image); bags store sensor_msgs::Image.
inline void to_ros(const Image& v, Timestamp ts, sensor_msgs::Image& m) { rosconv::to_image_msg(v, ts, m); }
inline void to_ros(const DepthImage& v, Timestamp ts, sensor_msgs::Image& m) { rosconv::to_depth_msg(v, ts, m); }
inline void from_ros(const sensor_msgs::Image& m, Image& v) { v = rosconv::image_from_msg(m); }
inline void from_ros(const sensor_msgs::Image& m, DepthImage& v) { v = rosconv::depth_from_msg(m); }
inline void to_ros(const Image& v, Timestamp ts, ImageOut& m) { to_wire(v, ts, m); }
inline void to_ros(const DepthImage& v, Timestamp ts, ImageOut& m) { to_wire(v, ts, m); }
inline void from_ros(const ImageIn& m, Image& v) { v = image_from_wire(m); }
inline void from_ros(const ImageIn& m, DepthImage& v) { v = depth_from_wire(m); }

template <class T>
struct ImageCarriage {
  using Msg = sensor_msgs::Image;
  using Out = ImageOut;
  using In = ImageIn;
  static constexpr bool kCamera = true;
  template <class M>
  static void fill(M& m, const T& v, Timestamp ts, std::uint64_t seq) {
    to_ros(v, ts, m);
    m.header.seq = static_cast<std::uint32_t>(seq);
  }
  static Msg to_msg(const T& v, Timestamp ts, std::uint64_t seq) {
    Msg m;
    fill(m, v, ts, seq);
    return m;
  }
  template <class M>
  static T from_msg(const M& m, const std::optional<CameraModel>& camera) {
    T v;
    from_ros(m, v);
    v.camera = camera;
    return v;
  }
  static std::optional<CameraModel> camera(const T& v) { return v.camera; }
  static const std::string& frame(const T& v) { return v.frame_id; }
  template <class M>
  static std::uint64_t seq(const M& m) { return m.header.seq; }
};
template <>
struct Carriage<Image> : ImageCarriage<Image> {};
template <>
struct Carriage<DepthImage> : ImageCarriage<DepthImage> {};

template <>
struct Carriage<PointCloud> {
  using Msg = sensor_msgs::PointCloud2;
  using Out = Msg;
  using In = Msg;
  static constexpr bool kCamera = false;
  static void fill(Msg& m, const PointCloud& v, Timestamp ts, std::uint64_t seq) { m = to_msg(v, ts, seq); }
  static Msg to_msg(const PointCloud& v, Timestamp ts, std::uint64_t seq) {
    Msg m = rosconv::to_cloud_msg(v, ts);
    m.header.seq = static_cast<std::uint32_t>(seq);
    return m;
  }
  static PointCloud from_msg(const Msg& m, const std::optional<CameraModel>&) { return rosconv::cloud_from_msg(m); }
  static std::uint64_t seq(const Msg& m) { return m.header.seq; }
};

// The parameters both ends declare (the loader sets topic, queue, policy and subscribers).
void declare_common(Contract& c, BridgeRole role);

template <class T>
class Send : public Node {
 public:
  static Contract describe() {
    Contract c("Sends " + TypeId::of<T>().name() +
               " to another process of the graph on a ROS topic (the loader puts it in place of a crossing edge)");
    c.input<T>("in", "the value to send");
    declare_common(c, BridgeRole::Send);
    return c;
  }

  // The ack callback holds `this`: it may not outlive the node, also when start() failed half way.
  ~Send() override {
    stop_heartbeat();
    ack_sub_.shutdown();
  }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    topic_ = p.get<std::string>("topic");
    queue_ = p.get<std::int64_t>("queue");
    block_ = p.get<std::string>("policy") == "block";
    conn_ = rosnode::RosConnection::acquire(p.get<double>("master_timeout_s"));
    auto& nh = conn_->handle();
    pub_ = nh.advertise<typename Carriage<T>::Out>(topic_, static_cast<std::uint32_t>(queue_));
    if constexpr (Carriage<T>::kCamera) info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(topic_ + "/camera_info", static_cast<std::uint32_t>(queue_));
    eos_pub_ = nh.advertise<std_msgs::UInt64>(topic_ + "/eos", 1, /*latch=*/true);
    // Acknowledgements are small and their delay is the edge's: no Nagle (it holds small writes
    // back up to 40 ms on Linux).
    ack_sub_ = nh.subscribe(topic_ + "/ack", 64, &Send::on_ack, this, ros::TransportHints().tcpNoDelay());
    alive_->pub = nh.advertise<std_msgs::UInt64>(topic_ + "/alive", 1);
    // The timer's callback runs on roscpp's spinner threads and can still be running when the
    // timer is stopped: it holds the heartbeat's state, not the node, and publishes only while
    // the state says so (publishing on a topic being unadvertised aborts inside roscpp).
    heartbeat_ = nh.createSteadyTimer(ros::WallDuration(0.1), [alive = alive_](const ros::SteadyTimerEvent&) {
      std::lock_guard<std::mutex> lock(alive->mu);
      if (!alive->on) return;
      std_msgs::UInt64 m;
      m.data = alive->sent.load();
      alive->pub.publish(m);
    });
    // The first messages would be lost if sent before the receivers are connected.
    const std::size_t want = static_cast<std::size_t>(p.get<std::int64_t>("subscribers"));
    const double timeout = p.get<double>("connect_timeout_s");
    const auto t0 = std::chrono::steady_clock::now();
    while (pub_.getNumSubscribers() < want || (Carriage<T>::kCamera && info_pub_.getNumSubscribers() < want) ||
           ack_sub_.getNumPublishers() < (block_ ? want : 0)) {
      if (ctx.stop_requested()) return;
      if (timeout > 0 && seconds_since(t0) > timeout)
        throw std::runtime_error("no receiver subscribed to topic '" + topic_ + "' within " + std::to_string(timeout) +
                                 " s (master " + conn_->master_uri() + "): start the graph's other processes (graspflow run GRAPH --process NAME)");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    subscribers_ = pub_.getNumSubscribers();
  }

  void process(NodeContext& ctx) override {
    const T& v = ctx.in<T>("in");
    if (block_) wait_for_room(ctx);
    if constexpr (Carriage<T>::kCamera) {
      // The first image always has its camera_info, an empty one (width 0) when it has no
      // camera model: the receiver then knows at once, rather than after a wait, not to expect one.
      if (const auto cam = Carriage<T>::camera(v)) {
        info_pub_.publish(rosconv::to_camera_info(*cam, ctx.timestamp(), Carriage<T>::frame(v)));
      } else if (sent_ == 0) {
        sensor_msgs::CameraInfo none;
        none.header = rosconv::make_header(ctx.timestamp(), Carriage<T>::frame(v));
        info_pub_.publish(none);
      }
    }
    Carriage<T>::fill(msg_, v, ctx.timestamp(), sent_);
    pub_.publish(msg_);  // serialised now: nothing of `v` is used after this
    if constexpr (Carriage<T>::kCamera) msg_.mat.release();
    ++sent_;
    alive_->sent = sent_.load();
    check_receivers(ctx);
  }

  // The end of the stream is told as soon as the input has ended, not when this process's graph
  // ends: two processes that feed each other (camera -> perception -> arm in the camera's
  // process) would otherwise each wait for the other's end.
  void inputs_ended(NodeContext& ctx) override { end_stream(ctx); }

  void stop(NodeContext& ctx) override {
    if (!conn_) return;
    end_stream(ctx);
    // roscpp has no flush: give the receivers a moment to take what is queued (with `block`,
    // until each acknowledged the last message), so that ending this process loses nothing.
    const auto t0 = std::chrono::steady_clock::now();
    while (pub_.getNumSubscribers() > 0 && seconds_since(t0) < 2.0 && !(block_ && all_acked(sent_)))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!block_ && pub_.getNumSubscribers() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    // Receivers leaving after the end of stream is the normal end, not a loss.
    stop_heartbeat();
    ack_sub_.shutdown();
    pub_.shutdown();
    info_pub_.shutdown();
    eos_pub_.shutdown();
    conn_.reset();
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void stop_heartbeat() {
    {
      std::lock_guard<std::mutex> lock(alive_->mu);
      alive_->on = false;
      alive_->pub.shutdown();
    }
    heartbeat_.stop();
  }
  void end_stream(NodeContext& ctx) {
    if (eos_sent_ || !conn_) return;
    check_receivers(ctx);  // one that left before the end of the stream was lost
    std_msgs::UInt64 eos;
    eos.data = sent_;
    eos_pub_.publish(eos);
    eos_sent_ = true;
  }
  void on_ack(const ros::MessageEvent<const std_msgs::UInt64>& e) {
    std::lock_guard<std::mutex> lock(mu_);
    auto& a = acked_[e.getPublisherName()];
    a = std::max(a, e.getMessage()->data + 1);
  }
  // True when every receiver acknowledged the first `n` messages.
  bool all_acked(std::uint64_t n) {
    std::lock_guard<std::mutex> lock(mu_);
    if (acked_.size() < pub_.getNumSubscribers()) return n == 0;
    for (const auto& [who, count] : acked_)
      if (count < n) return false;
    return true;
  }
  void wait_for_room(NodeContext& ctx) {
    while (!ctx.stop_requested() && pub_.getNumSubscribers() > 0) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        // A receiver that went away leaves its old count: forget the most behind ones.
        while (acked_.size() > pub_.getNumSubscribers()) {
          auto slowest = std::min_element(acked_.begin(), acked_.end(), [](auto& a, auto& b) { return a.second < b.second; });
          acked_.erase(slowest);
        }
      }
      if (sent_ < static_cast<std::uint64_t>(queue_) || all_acked(sent_ - static_cast<std::uint64_t>(queue_) + 1)) return;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  void check_receivers(NodeContext& ctx) {
    const std::size_t now = pub_.getNumSubscribers();
    if (now < subscribers_) {
      ctx.log(LogLevel::Warn, "receiver of topic '" + topic_ + "' lost (" + std::to_string(subscribers_) + " -> " +
                                  std::to_string(now) + " subscribers) after " + std::to_string(sent_) + " messages");
      ctx.record("lost_receivers", static_cast<double>(subscribers_ - now));
    }
    subscribers_ = now;
  }

  std::shared_ptr<rosnode::RosConnection> conn_;
  typename Carriage<T>::Out msg_;  // reused: its buffers are allocated once for a stream of equal frames
  ros::Publisher pub_, info_pub_, eos_pub_;
  struct Heartbeat {
    std::mutex mu;
    bool on = true;
    ros::Publisher pub;  // TOPIC/alive
    std::atomic<std::uint64_t> sent{0};
  };
  std::shared_ptr<Heartbeat> alive_ = std::make_shared<Heartbeat>();
  ros::Subscriber ack_sub_;
  ros::SteadyTimer heartbeat_;
  std::string topic_;
  std::int64_t queue_ = 4;
  bool block_ = true;
  std::atomic<std::uint64_t> sent_{0};
  bool eos_sent_ = false;
  std::size_t subscribers_ = 0;
  std::mutex mu_;
  std::map<std::string, std::uint64_t> acked_;  // receiver -> messages it acknowledged
};

// A receiver's subscriptions deliver to a callback queue of its own, which process() serves on
// the node's worker: a message is deserialised and emitted by the thread that waits for it, as
// in a plain roscpp subscriber's ros::spin(), rather than handed over from roscpp's spinner
// threads (one thread wake-up less per message). Nothing else runs its callbacks, so its state
// needs no lock.
template <class T>
class Receive : public Node {
  using Msg = typename Carriage<T>::In;

 public:
  static Contract describe() {
    Contract c("Receives " + TypeId::of<T>().name() +
               " from another process of the graph on a ROS topic (the loader puts it in place of a crossing edge)");
    c.output<T>("out", "the value, with the sender's timestamp");
    declare_common(c, BridgeRole::Receive);
    c.waits_for_data();
    return c;
  }

  ~Receive() override { shutdown(); }

  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    topic_ = p.get<std::string>("topic");
    queue_ = static_cast<std::size_t>(p.get<std::int64_t>("queue"));
    block_ = p.get<std::string>("policy") == "block";
    conn_ = rosnode::RosConnection::acquire(p.get<double>("master_timeout_s"));
    auto& nh = conn_->handle();
    // With `block` the sender never has more than `queue` unacknowledged: ROS's queue never drops.
    // With `latest` ROS's queue keeps the newest `queue` while this node is not taking them.
    const auto ros_queue = static_cast<std::uint32_t>(block_ ? queue_ + 16 : queue_);
    sub_ = subscribe<Msg>(nh, topic_, ros_queue, &Receive::on_msg);
    if constexpr (Carriage<T>::kCamera)
      info_sub_ = subscribe<sensor_msgs::CameraInfo>(nh, topic_ + "/camera_info", ros_queue + 4, &Receive::on_info);
    eos_sub_ = subscribe<std_msgs::UInt64>(nh, topic_ + "/eos", 1, &Receive::on_eos);
    alive_sub_ = subscribe<std_msgs::UInt64>(nh, topic_ + "/alive", 1, &Receive::on_alive);
    if (block_) ack_pub_ = nh.advertise<std_msgs::UInt64>(topic_ + "/ack", 64);
    started_ = std::chrono::steady_clock::now();
  }

  void process(NodeContext& ctx) override {
    const auto& p = ctx.params();
    boost::shared_ptr<const Msg> msg;
    // A message not newer than the last one emitted (roscpp delivers one twice when it briefly
    // holds two links to one publisher) is skipped: a source's timestamps must increase.
    send_ack();
    for (;;) {
      auto last_data = std::chrono::steady_clock::now();
      callbacks_.callAvailable(ros::WallDuration(0));
      while (queue_in_.empty()) {
        if (ctx.stop_requested()) return ctx.close();
        if (eos_ && (received_ + dropped_ >= *eos_ || seconds_since(last_data) > 1.0)) return ctx.close();
        if (last_alive_ && !eos_ && seconds_since(*last_alive_) > p.get<double>("lost_after_s")) {
          ctx.log(LogLevel::Error, "sender of topic '" + topic_ + "' lost before the end of its stream (after " +
                                       std::to_string(received_) + " messages): this part of the graph ends");
          ctx.record("lost_senders", 1);
          return ctx.close();
        }
        const double timeout = p.get<double>("timeout_s");
        if (!last_alive_ && timeout > 0 && seconds_since(started_) > timeout)
          throw std::runtime_error("nothing published on topic '" + topic_ + "' within " + std::to_string(timeout) +
                                   " s (master " + conn_->master_uri() + "): start the process that sends it (graspflow run GRAPH --process NAME)");
        callbacks_.callAvailable(ros::WallDuration(0.02));
      }
      msg = queue_in_.front();
      queue_in_.pop_front();
      if (!emitted_ || rosconv::from_ros_time(msg->header.stamp) > last_ts_) break;
      ctx.record("out_of_order", 1);
    }
    // Sequence numbers start at 0 with the stream (the sender waits for its receivers before
    // the first one): a gap, also before the first message taken, is that many dropped.
    const std::uint64_t seq = Carriage<T>::seq(*msg);
    const std::uint64_t expected = received_ + dropped_ > 0 ? last_seq_ + 1 : 0;
    if (seq > expected) {
      dropped_ += seq - expected;
      ctx.record("dropped", static_cast<double>(seq - expected));
    }
    last_seq_ = seq;
    ++received_;
    const Timestamp ts = rosconv::from_ros_time(msg->header.stamp);
    std::optional<CameraModel> camera;
    if constexpr (Carriage<T>::kCamera) {
      // The camera model is published just before its image, on another connection: wait a
      // moment for it when it is not there yet — on the first image (the sender gives the first
      // one a camera_info always, an empty one when it has no model), and on every image of a
      // sender that has sent camera models at all (images without one cost no wait).
      // The wait is bounded (kInfoWait) by the clock: callAvailable returns at once while other
      // messages come in.
      const bool expect = !info_seen_ || !infos_.empty() || cameras_so_far_ > 0;
      const auto deadline = std::chrono::steady_clock::now() + kInfoWait;
      while (expect && !infos_.count(ts) && std::chrono::steady_clock::now() < deadline)
        callbacks_.callAvailable(ros::WallDuration(0.002));
      info_seen_ = true;
      if (auto it = infos_.find(ts); it != infos_.end() && it->second) {
        camera = it->second;
        ++cameras_so_far_;
      }
      infos_.erase(infos_.begin(), infos_.upper_bound(ts));
    }
    emitted_ = true;
    last_ts_ = ts;
    ctx.set_timestamp(ts);
    ctx.emit("out", Carriage<T>::from_msg(*msg, camera));
    // Acknowledged when this node is next called, which is right after the nodes it feeds have
    // taken the value (with `block`, at once otherwise): publishing costs tens of microseconds,
    // which would be the edge's latency here.
    if (block_) ack_ = seq;
  }

  void stop(NodeContext&) override {
    send_ack();
    shutdown();
    conn_.reset();
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  template <class M>
  ros::Subscriber subscribe(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue,
                            void (Receive::*fn)(const boost::shared_ptr<const M>&)) {
    auto o = ros::SubscribeOptions::create<M>(topic, queue, boost::bind(fn, this, boost::placeholders::_1), ros::VoidPtr(),
                                              &callbacks_);
    o.transport_hints = ros::TransportHints().tcpNoDelay();
    return nh.subscribe(o);
  }
  void send_ack() {
    if (!ack_) return;
    std_msgs::UInt64 ack;
    ack.data = *ack_;
    ack_pub_.publish(ack);
    ack_.reset();
  }
  void shutdown() {
    sub_.shutdown();
    info_sub_.shutdown();
    eos_sub_.shutdown();
    alive_sub_.shutdown();
    ack_pub_.shutdown();
    callbacks_.disable();
    callbacks_.clear();
  }
  void on_msg(const boost::shared_ptr<const Msg>& m) {
    queue_in_.push_back(m);
    // `latest`: the newest `queue` stay (ROS's own queue already drops beyond it).
    while (!block_ && queue_in_.size() > queue_) queue_in_.pop_front();
  }
  void on_info(const sensor_msgs::CameraInfoConstPtr& m) {
    auto& camera = infos_[rosconv::from_ros_time(m->header.stamp)];
    try {
      if (m->width > 0) camera = rosconv::camera_from_info(*m);  // width 0: the image has no camera model
    } catch (const std::exception&) {
      // A camera model this build cannot represent: the image travels without one.
    }
    while (infos_.size() > 64) infos_.erase(infos_.begin());
  }
  void on_alive(const std_msgs::UInt64ConstPtr&) { last_alive_ = std::chrono::steady_clock::now(); }
  void on_eos(const std_msgs::UInt64ConstPtr& m) { eos_ = m->data; }

  // How long an image waits for its camera_info (sent just before it, on another connection).
  static constexpr auto kInfoWait = std::chrono::milliseconds(100);
  std::shared_ptr<rosnode::RosConnection> conn_;
  ros::CallbackQueue callbacks_;  // before the subscriptions: they go first
  ros::Subscriber sub_, info_sub_, eos_sub_, alive_sub_;
  ros::Publisher ack_pub_;
  std::string topic_;
  std::size_t queue_ = 4;
  bool block_ = true;
  std::chrono::steady_clock::time_point started_;
  std::deque<boost::shared_ptr<const Msg>> queue_in_;
  std::map<Timestamp, std::optional<CameraModel>> infos_;  // by image stamp; nullopt: that image has none
  std::optional<std::uint64_t> eos_;
  std::optional<std::uint64_t> ack_;  // the sequence number to acknowledge next
  std::optional<std::chrono::steady_clock::time_point> last_alive_;  // the sender's last heartbeat
  bool emitted_ = false;
  Timestamp last_ts_ = 0;
  bool info_seen_ = false;  // the first image has been handled
  std::uint64_t cameras_so_far_ = 0;
  std::uint64_t received_ = 0, dropped_ = 0, last_seq_ = 0;
};

// Calls fn(Kind<T>{}, "name") for every type that travels between processes and into bags; the
// node types are named after `name` (ros_send_image, ros_record_grasp_targets, ...).
template <class T>
struct Kind {
  using type = T;
};
template <class Fn>
void for_each_travelling_type(Fn&& fn) {
  fn(Kind<Image>{}, "image");
  fn(Kind<DepthImage>{}, "depth");
  fn(Kind<PointCloud>{}, "cloud");
  fn(Kind<ObjectPoses>{}, "object_poses");
  fn(Kind<GraspTargets>{}, "grasp_targets");
  fn(Kind<GroundTruth>{}, "ground_truth");
  fn(Kind<Detections>{}, "detections");
  fn(Kind<ArmState>{}, "arm_state");
  fn(Kind<Features>{}, "features");
  fn(Kind<Contours>{}, "contours");
  fn(Kind<Disparity>{}, "disparity");
}

// The bridge node types of every type that travels (plugin.cpp registers them).
std::vector<NodeType> bridge_types();

}  // namespace graspflow::ros_bridge
