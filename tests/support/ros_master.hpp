// A private ROS 1 master for tests and benchmarks: `rosmaster --core` on a free loopback port,
// started by the test (or benchmark) and stopped with it, so nothing needs a running ROS system
// and parallel test processes never share a master.
//
// start() points this process at it (ROS_MASTER_URI=http://127.0.0.1:PORT/, ROS_IP=127.0.0.1,
// ROS_HOME and ROS_LOG_DIR in a temporary folder); processes started afterwards (RosPeer,
// ros_peer.hpp) inherit that.
#pragma once

#include <sys/types.h>

#include <string>

namespace graspflow::test_support {

class RosMaster {
 public:
  RosMaster() = default;
  RosMaster(const RosMaster&) = delete;
  RosMaster& operator=(const RosMaster&) = delete;
  ~RosMaster() { stop(); }

  // Starts the master and waits until it accepts connections; false with the reason in `why`.
  bool start(std::string& why);
  // Stops the master (SIGTERM, then SIGKILL) and removes its temporary folder. Safe to call twice.
  void stop();
  bool running() const { return pid_ > 0; }
  const std::string& uri() const { return uri_; }
  int port() const { return port_; }
  // The temporary folder (ROS_HOME): a place for a test's bags and peer output.
  const std::string& home() const { return home_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string uri_, home_;
};

// A loopback TCP port nobody listens on right now (for an "unreachable master" URI, or a master).
int free_loopback_port();

}  // namespace graspflow::test_support

// The benchmark's nodelet baseline predates the shared location and names it from its own namespace.
namespace graspflow::bench {
using test_support::RosMaster;
}
