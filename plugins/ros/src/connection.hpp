// The process's one connection to a ROS 1 master, shared by every ros node and resource of every
// graph running in the process.
//
// roscpp keeps its state in process globals (one node name, one master, one set of threads), so
// there can be only one: the first acquire() starts it (ros::init with NoSigintHandler and an
// anonymous name, ros::start, an AsyncSpinner), later ones share it, and when the last holder
// lets go — at the end of a run — the spinner stops and ros::shutdown() runs. The next run
// starts it again, reading ROS_MASTER_URI anew, so two runs in one process can talk to
// different masters (tests do). If the embedding program runs roscpp itself (ros::isStarted()
// before the first acquire), its connection is used as it is and never shut down here.
//
// Every master call is bounded: the master is probed (TCP connect) with `master_timeout_s`
// before roscpp sees it, and roscpp's retry timeout is set to the same value, so an unreachable
// master is an error naming its URI, never a hang.
#pragma once

#include <ros/node_handle.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace ros {
class AsyncSpinner;
}

namespace graspflow::rosnode {

class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RosConnection {
 public:
  // The shared connection, started on first use. Node name: $GRASPFLOW_ROS_NODE_NAME (default
  // "graspflow", made unique with a suffix); master: $ROS_MASTER_URI (ROS's default
  // http://localhost:11311 when unset). RosError naming the URI when the master does not answer
  // within master_timeout_s.
  static std::shared_ptr<RosConnection> acquire(double master_timeout_s);

  RosConnection(const RosConnection&) = delete;
  RosConnection& operator=(const RosConnection&) = delete;
  ~RosConnection();

  ros::NodeHandle& handle() { return *nh_; }
  const std::string& master_uri() const { return uri_; }

  // The type a topic is published with according to the master now (nullopt: nobody publishes
  // it). `topic` is resolved against the node's namespace first.
  std::optional<std::string> published_type(const std::string& topic) const;
  // RosError "topic 'T' is published as 'A', <who> expects 'B'" when someone publishes it with
  // another type (the subscription would silently never get a message).
  void check_type(const std::string& topic, const std::string& expected, const std::string& who) const;

 private:
  RosConnection() = default;
  std::string uri_;
  bool owns_ = false;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::unique_ptr<ros::NodeHandle> nh_;
};

// "host", port from "http://host:port/" (RosError when it is no such URI).
std::pair<std::string, int> parse_master_uri(const std::string& uri);

}  // namespace graspflow::rosnode
