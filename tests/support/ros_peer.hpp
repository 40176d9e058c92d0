// A peer process of a ROS test: `rostopic pub`, `rostopic echo`, `rosbag play`, a test's own
// roscpp helper. Started with the environment of the test process (so with the master that
// RosMaster::start set), its stdout and stderr captured to a file, and stopped (SIGINT, then
// SIGTERM, then SIGKILL, with its whole process group) in the destructor: a failed assertion
// never leaves a publisher running.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace graspflow::test_support {

class RosPeer {
 public:
  // `argv[0]` is looked up in PATH. Output goes to `log_dir`/peer_N.out.
  RosPeer(std::vector<std::string> argv, const std::string& log_dir);
  RosPeer(const RosPeer&) = delete;
  RosPeer& operator=(const RosPeer&) = delete;
  ~RosPeer() { stop(); }

  // Waits until the process exits by itself; false on timeout (it keeps running).
  bool wait_exit(std::chrono::milliseconds timeout);
  // Waits until its output contains `text`; false on timeout or when it exited without it.
  bool wait_output(const std::string& text, std::chrono::milliseconds timeout);
  void stop();
  // SIGINT only, as Ctrl-C: the caller waits for the exit (wait_exit).
  void interrupt();
  // SIGKILL at once: the process dies as in a crash or a power cut, with no clean shutdown.
  void kill_now();

  bool running();
  int exit_code() const { return exit_code_; }  // -1 while running or when killed
  std::string output() const;                    // stdout + stderr so far
  const std::string& command() const { return command_; }

 private:
  pid_t pid_ = -1, group_ = -1;
  int exit_code_ = -1;
  std::string log_, command_;
};

}  // namespace graspflow::test_support
