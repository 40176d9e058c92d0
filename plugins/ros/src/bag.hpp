// Recording a run into a rosbag and replaying it (`graspflow run G --record FILE.bag`,
// `graspflow replay FILE.bag G`; the loader inserts these nodes, graph_record in the core).
// Values are stored as they travel between processes (bridge.hpp's Carriage: sensor_msgs for
// images, depth and clouds, with TOPIC/camera_info beside images; graspflow_msgs/Packet for the
// rest), on the topic /graspflow/GRAPH/NODE/PORT, with the packet timestamp as the bag time and
// as header.stamp: `rosbag info`, `rosbag play` and rqt_bag read the file.
//
// The bag is written to FILE.active and renamed to FILE when the run ends (as `rosbag record`
// does), so a FILE that exists is complete; after a crash, `rosbag reindex FILE.active` saves
// what was written.
#pragma once

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <mutex>

#include "bridge.hpp"

namespace graspflow::ros_bridge {

// One bag being written, shared by the run's recorders (a resource).
class BagWriter {
 public:
  BagWriter(std::string path, const std::string& compression);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  template <class M>
  void write(const std::string& topic, Timestamp ts, const M& msg) {
    std::lock_guard<std::mutex> lock(mu_);
    bag_.write(topic, bag_time(ts), msg);
  }
  const std::string& path() const { return path_; }

 private:
  // rosbag refuses times before ros::TIME_MIN (1 ns): a graph whose clock starts at 0 is stored from 1 ns.
  static ros::Time bag_time(Timestamp ts);
  std::string path_;
  std::mutex mu_;
  rosbag::Bag bag_;
};

struct BagWriterResource {
  static Contract describe();
  static std::shared_ptr<BagWriter> create(ResourceContext& ctx);
};

template <class T>
class Record : public Node {
 public:
  static Contract describe() {
    Contract c("Records " + TypeId::of<T>().name() + " into a rosbag (the loader adds it for `run --record`)");
    c.input<T>("in", "the value to record");
    c.bridge(BridgeRole::Record, "ros");
    c.param<std::string>("topic", "", "the bag topic (the loader names it /graspflow/GRAPH/NODE/PORT)");
    c.resource<BagWriter>("bag", "", "the bag writer (the loader adds it)");
    return c;
  }
  void process(NodeContext& ctx) override {
    auto& bag = ctx.resource<BagWriter>("bag");
    const std::string& topic = ctx.params().get<std::string>("topic");
    const T& v = ctx.in<T>("in");
    if constexpr (Carriage<T>::kCamera) {
      if (const auto cam = Carriage<T>::camera(v))
        bag.write(topic + "/camera_info", ctx.timestamp(), rosconv::to_camera_info(*cam, ctx.timestamp(), Carriage<T>::frame(v)));
    }
    bag.write(topic, ctx.timestamp(), Carriage<T>::to_msg(v, ctx.timestamp(), seq_++));
  }

 private:
  std::uint64_t seq_ = 0;
};

// The messages of one topic of a bag, in time order.
class BagTopic {
 public:
  // std::runtime_error naming the file and the topic (with the topics the bag has) when it has
  // none of them, or when they are of another type than `datatype`.
  BagTopic(const std::string& path, const std::string& topic, const std::string& datatype);
  // The next message as M, or null at the end.
  template <class M>
  boost::shared_ptr<M> next() {
    if (it_ == view_->end()) return nullptr;
    auto m = it_->instantiate<M>();
    ++it_;
    return m;
  }
  std::size_t size() const { return view_->size(); }

 private:
  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
};

template <class T>
class Replay : public Node {
  using Msg = typename Carriage<T>::Msg;

 public:
  static Contract describe() {
    Contract c("Replays " + TypeId::of<T>().name() + " recorded in a rosbag with its timestamps (the loader puts it in place of a source for `graspflow replay`)");
    c.output<T>("out", "the recorded value");
    c.bridge(BridgeRole::Replay, "ros");
    c.param<std::string>("topic", "", "the bag topic");
    c.param<std::string>("bag", "", "the bag file");
    c.param<double>("rate", 0.0, "1: as fast as recorded (timestamps), 2: twice as fast; 0: as fast as the graph takes it").at_least(0);
    return c;
  }
  void start(NodeContext& ctx) override {
    const auto& p = ctx.params();
    data_ = std::make_unique<BagTopic>(p.get<std::string>("bag"), p.get<std::string>("topic"),
                                       ros::message_traits::datatype<Msg>());
    if constexpr (Carriage<T>::kCamera) {
      try {
        BagTopic infos(p.get<std::string>("bag"), p.get<std::string>("topic") + "/camera_info",
                       ros::message_traits::datatype<sensor_msgs::CameraInfo>());
        while (auto m = infos.template next<sensor_msgs::CameraInfo>())
          cameras_[rosconv::from_ros_time(m->header.stamp)] = rosconv::camera_from_info(*m);
      } catch (const std::runtime_error&) {
        // Recorded without camera models.
      }
    }
  }
  void process(NodeContext& ctx) override {
    const auto m = data_->next<Msg>();
    if (!m) return ctx.close();
    const Timestamp ts = rosconv::from_ros_time(m->header.stamp);
    pace(ctx, ts);
    std::optional<CameraModel> camera;
    if (auto it = cameras_.find(ts); it != cameras_.end()) camera = it->second;
    ctx.set_timestamp(ts);
    ctx.emit("out", Carriage<T>::from_msg(*m, camera));
  }

 private:
  void pace(NodeContext& ctx, Timestamp ts) {
    const double rate = ctx.params().get<double>("rate");
    if (rate <= 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (!first_) {
      first_ = std::make_pair(ts, now);
      return;
    }
    const auto due = first_->second + std::chrono::nanoseconds(static_cast<std::int64_t>((ts - first_->first) / rate));
    while (!ctx.stop_requested() && std::chrono::steady_clock::now() < due) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::unique_ptr<BagTopic> data_;
  std::map<Timestamp, CameraModel> cameras_;
  std::optional<std::pair<Timestamp, std::chrono::steady_clock::time_point>> first_;
};

// The Record and Replay node types of every type that travels (plugin.cpp registers them).
std::vector<NodeType> bag_types();

}  // namespace graspflow::ros_bridge
