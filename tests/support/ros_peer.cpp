#include "ros_peer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

namespace graspflow::test_support {

namespace {
std::atomic<int> g_peer_count{0};
}

RosPeer::RosPeer(std::vector<std::string> argv, const std::string& log_dir) {
  if (argv.empty()) throw std::invalid_argument("RosPeer: empty command");
  log_ = log_dir + "/peer_" + std::to_string(g_peer_count++) + ".out";
  for (const auto& a : argv) command_ += (command_.empty() ? "" : " ") + a;
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("RosPeer: fork failed");
  if (pid_ == 0) {
    // Its own process group, so that stop() also reaches what a script starts (rosbag's
    // Python front end runs the C++ player as a child).
    setpgid(0, 0);
    const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  setpgid(pid_, pid_);
  group_ = pid_;
}

bool RosPeer::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return false;
  }
  return true;
}

bool RosPeer::wait_exit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool RosPeer::wait_output(const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (output().find(text) != std::string::npos) return true;
    if (!running()) return output().find(text) != std::string::npos;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string RosPeer::output() const {
  std::ifstream in(log_);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void RosPeer::interrupt() {
  if (group_ > 0) kill(-group_, SIGINT);
}

void RosPeer::kill_now() {
  if (group_ <= 0) return;
  kill(-group_, SIGKILL);
  stop();
}

void RosPeer::stop() {
  if (group_ <= 0) return;
  // SIGINT first: rostopic and rosbag shut down cleanly on it (unregistering from the master).
  for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
    if (!running()) break;
    kill(-group_, sig);
    for (int i = 0; i < 100 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid_ > 0) {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  // What the peer started may still be finishing (rosbag record's recorder closes its bag after
  // the Python front end has gone): a moment for it, then nothing of the group is left.
  for (int i = 0; i < 200 && kill(-group_, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(-group_, SIGKILL);
  group_ = -1;
}

}  // namespace graspflow::test_support
