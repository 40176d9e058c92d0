// What the wam_arm and barrett_hand resources share on the ROS side of Barrett's wam_node
// (barrett-ros-pkg, wam_robot/wam_node/src/wam_node.cpp; README.md "The WAM over ROS"): the
// connection to a chosen master, the newest sensor_msgs/JointState of a topic with its arrival
// time (the watchdog's clock), and service calls that end within a timeout.
//
// roscpp's ServiceClient::call has no timeout of its own: a wam_node that is alive but stuck would
// block the caller for ever. call_service() runs the call on a thread of its own and gives up
// after the timeout (the thread ends when roscpp's socket does).
#pragma once

#include <ros/node_handle.h>
#include <ros/service.h>
#include <sensor_msgs/JointState.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "arm_backend.hpp"
#include "connection.hpp"

namespace graspflow::rosnode::wam {

using Clock = std::chrono::steady_clock;
using arms::BackendError;

// The process's ROS connection on `master_uri` (empty: $ROS_MASTER_URI). roscpp has one master
// per process: BackendError when the process talks to another one already. Any other failure of
// the connection (master unreachable) is a BackendError naming the URI too.
std::shared_ptr<RosConnection> connect(const std::string& master_uri, double master_timeout_s);

// "/wam" + "joint_states" -> "/wam/joint_states"; a namespace without a leading '/' gets one.
std::string join_name(const std::string& ns, const std::string& name);

// Seconds since `t` (steady clock).
double age_s(Clock::time_point t);

// The newest message of a sensor_msgs/JointState topic, kept by roscpp's spinner threads.
class JointStateWatch {
 public:
  struct Sample {
    std::vector<std::string> name;
    std::vector<double> position, velocity;
    Clock::time_point received;
    std::uint64_t count = 0;  // 1 for the first message, +1 for each after it
  };
  JointStateWatch(ros::NodeHandle& nh, const std::string& topic);
  ~JointStateWatch();
  const std::string& topic() const { return topic_; }

  std::optional<Sample> latest() const;
  // Waits up to timeout_s for a message numbered above `after` (0: any); nullopt on timeout.
  std::optional<Sample> wait_after(std::uint64_t after, double timeout_s) const;
  // The message before the newest one (for "has it stopped moving" without velocities).
  std::optional<Sample> previous() const;

 private:
  void on_message(const sensor_msgs::JointState::ConstPtr& msg);
  std::string topic_;
  mutable std::mutex mutex_;
  mutable std::condition_variable arrived_;
  std::optional<Sample> latest_, previous_;
  std::uint64_t count_ = 0;
  ros::Subscriber sub_;  // last: unsubscribed before the state above goes
};

// Index of each of `want` in `names`; empty when one is missing.
std::vector<int> index_of(const std::vector<std::string>& names, const std::vector<std::string>& want);

// Calls `service` (absolute name) and waits up to timeout_s for its answer. BackendError naming the
// service, wam_node and the master when it is not advertised, the call fails (wam_node gone: its
// socket refuses) or no answer comes in time.
template <class Srv>
void call_service(const std::string& service, Srv& srv, double timeout_s, const std::string& master) {
  struct Call {
    std::mutex mutex;
    std::condition_variable done_cv;
    bool done = false, ok = false;
    Srv srv;
  };
  auto call = std::make_shared<Call>();
  call->srv = srv;
  std::thread([call, service] {
    const bool ok = ros::service::call(service, call->srv);
    std::lock_guard<std::mutex> lock(call->mutex);
    call->ok = ok;
    call->done = true;
    call->done_cv.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(call->mutex);
  if (!call->done_cv.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return call->done; }))
    throw BackendError("wam_node did not answer the service " + service + " within " + std::to_string(timeout_s).substr(0, 4) +
                       " s (ROS master " + master + ")");
  if (!call->ok)
    throw BackendError("the service " + service + " of wam_node failed: not advertised, or wam_node is gone (ROS master " +
                       master + ")");
  srv = call->srv;
}

// True when `service` is advertised and its server accepts a connection.
bool service_up(const std::string& service);

}  // namespace graspflow::rosnode::wam
