// What every ros source does with its topic: a bounded queue filled by roscpp's callback threads
// and drained by the graph, a bounded wait for the next message, and the stream's rules.
//
// Policy when the graph is slower than the topic: the queue keeps the newest `queue_size`
// messages and drops the oldest (a robot wants the current view, not a backlog); every drop is
// counted and recorded as the metric `<node>.dropped` (one value per frame, its sum is the
// total). roscpp's own subscriber queue is larger (max(64, 4 x queue_size)) and emptied by a
// callback that only moves a pointer, so it is ours that decides what is dropped.
//
// Timestamps: header.stamp in ns (a zero stamp: the time the message arrived). A message not
// newer than the last one emitted is skipped (counted as `<node>.out_of_order`): a graph's source
// timestamps must increase, and `rosbag play --loop` starts over.
#pragma once

#include <boost/shared_ptr.hpp>
#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <algorithm>
#include <deque>
#include <mutex>
#include <string>

#include "connection.hpp"
#include "convert.hpp"
#include "graspflow/node.hpp"

namespace graspflow::rosnode {

// A bounded queue of messages: push() from ROS threads drops the oldest when full.
template <class Msg>
class MessageQueue {
 public:
  struct Item {
    boost::shared_ptr<const Msg> msg;
    Timestamp received_ns = 0;  // ros::Time::now() when it arrived (wall clock unless /use_sim_time)
  };
  explicit MessageQueue(std::size_t capacity = 1) : capacity_(capacity < 1 ? 1 : capacity) {}
  void set_capacity(std::size_t capacity) {
    std::lock_guard<std::mutex> lk(mu_);
    capacity_ = capacity < 1 ? 1 : capacity;
  }

  void push(const boost::shared_ptr<const Msg>& msg, Timestamp received_ns) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      while (items_.size() >= capacity_) {
        items_.pop_front();
        ++dropped_;
      }
      items_.push_back({msg, received_ns});
      ++received_;
    }
    cv_.notify_all();
  }
  // The oldest queued message, waiting up to `wait`; an empty Item on timeout.
  Item pop_for(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lk(mu_);
    if (!cv_.wait_for(lk, wait, [&] { return !items_.empty(); })) return {};
    Item it = std::move(items_.front());
    items_.pop_front();
    return it;
  }
  // Drops counted since the last call.
  std::size_t take_dropped() {
    std::lock_guard<std::mutex> lk(mu_);
    const std::size_t d = dropped_ - reported_;
    reported_ = dropped_;
    return d;
  }
  std::size_t received() const {
    std::lock_guard<std::mutex> lk(mu_);
    return received_;
  }

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> items_;
  std::size_t capacity_;
  std::size_t dropped_ = 0, reported_ = 0, received_ = 0;
};

// The parameters every source shares.
struct SourceParams {
  std::string topic;
  std::size_t queue_size = 2;
  double timeout_s = 10, end_after_s = 0, master_timeout_s = 3;
};
void declare_source_params(Contract& c, const std::string& default_topic);
SourceParams read_source_params(const Params& p);
void declare_master_timeout(Contract& c);

// The wait for a source's next message (next()), with the rules above.
template <class Msg>
class TopicStream {
 public:
  using Item = typename MessageQueue<Msg>::Item;

  // check_type false: the topic is not what the subscription reads (image_transport's other
  // transports read <topic>/<transport>).
  void configure(std::shared_ptr<RosConnection> conn, const SourceParams& p, std::string who, bool check_type = true) {
    conn_ = std::move(conn);
    check_ = check_type;
    params_ = p;
    who_ = std::move(who);
    queue_.set_capacity(p.queue_size);
    datatype_ = ros::message_traits::DataType<Msg>::value();
    if (check_) conn_->check_type(p.topic, datatype_, who_);
    last_activity_ = last_check_ = std::chrono::steady_clock::now();
  }
  // The callback to hand to a subscriber.
  void on_message(const boost::shared_ptr<const Msg>& msg) { queue_.push(msg, rosconv::from_ros_time(ros::Time::now())); }
  // ros::Subscriber for the plain case; image_transport users subscribe themselves.
  ros::Subscriber subscribe() {
    return conn_->handle().subscribe<Msg>(params_.topic, ros_queue_size(),
                                          &TopicStream::on_message, this, ros::TransportHints().tcpNoDelay());
  }

  // roscpp's queue: a burst arrives faster than the callback threads run; ours drops and counts.
  std::uint32_t ros_queue_size() const { return static_cast<std::uint32_t>(std::max<std::size_t>(64, 4 * params_.queue_size)); }

  // The next message with a timestamp newer than the last one returned; an empty Item when the
  // run stops or the stream ended (end_after_s); RosError on timeout or a wrongly typed topic.
  // `ts` receives the message's timestamp.
  Item next(NodeContext& ctx, Timestamp& ts) {
    using clock = std::chrono::steady_clock;
    for (;;) {
      if (ctx.stop_requested()) return {};
      Item it = queue_.pop_for(std::chrono::milliseconds(50));
      const auto now = clock::now();
      if (it.msg) {
        last_activity_ = now;
        got_any_ = true;
        const ros::Time& stamp = it.msg->header.stamp;
        ts = stamp.isZero() ? it.received_ns : rosconv::from_ros_time(stamp);
        if (ts <= last_ts_) {
          ctx.record(ctx.node_name() + ".out_of_order", 1);
          if (!warned_order_)
            ctx.log(LogLevel::Warn, "skipping messages on '" + params_.topic + "' not newer than the last one (" +
                                        std::to_string(last_ts_) + " ns): timestamps must increase");
          warned_order_ = true;
          continue;
        }
        last_ts_ = ts;
        return it;
      }
      // A publisher of another type makes roscpp drop the connection without a word: look.
      if (check_ && now - last_check_ > std::chrono::milliseconds(500)) {
        last_check_ = now;
        conn_->check_type(params_.topic, datatype_, who_);
      }
      const double idle = std::chrono::duration<double>(now - last_activity_).count();
      if (got_any_ && params_.end_after_s > 0) {
        if (idle > params_.end_after_s) return {};
      } else if (params_.timeout_s > 0 && idle > params_.timeout_s) {
        throw RosError(who_ + ": no message on topic '" + ros::names::resolve(params_.topic) + "' (" + datatype_ + ") " +
                       (got_any_ ? "since the last one " : "") + "for " + seconds(params_.timeout_s) +
                       " (timeout_s); is it published? `rostopic info " + ros::names::resolve(params_.topic) + "`");
      }
    }
  }
  // Records the drops since the last frame (call once per emitted frame).
  void record_drops(NodeContext& ctx) { ctx.record(ctx.node_name() + ".dropped", static_cast<double>(queue_.take_dropped())); }
  MessageQueue<Msg>& queue() { return queue_; }
  const std::string& datatype() const { return datatype_; }

 private:
  static std::string seconds(double s) {
    std::string t = std::to_string(s);
    t.erase(t.find_last_not_of('0') + 1);
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t + " s";
  }
  std::shared_ptr<RosConnection> conn_;
  SourceParams params_;
  std::string who_, datatype_;
  MessageQueue<Msg> queue_;
  std::chrono::steady_clock::time_point last_activity_, last_check_;
  bool got_any_ = false, warned_order_ = false, check_ = true;
  Timestamp last_ts_ = -1;
};

// The latest message of a side topic (camera_info): no queue, the newest wins.
template <class Msg>
class Latest {
 public:
  void on_message(const boost::shared_ptr<const Msg>& msg) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      latest_ = msg;
    }
    cv_.notify_all();
  }
  boost::shared_ptr<const Msg> get() const {
    std::lock_guard<std::mutex> lk(mu_);
    return latest_;
  }
  boost::shared_ptr<const Msg> wait_for(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lk(mu_);
    cv_.wait_for(lk, wait, [&] { return latest_ != nullptr; });
    return latest_;
  }

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  boost::shared_ptr<const Msg> latest_;
};

}  // namespace graspflow::rosnode
