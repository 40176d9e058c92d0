// Loopback fakes of a UR controller (secondary interface, RTDE, dashboard) and of the Robotiq
// URCap gripper socket, for the protocol tests. They listen on 127.0.0.1 only, on ports the OS
// picks, speak the wire formats, record everything they receive and "execute" programs by
// setting the joints to the last servoj target after a short playing phase.
#pragma once

#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace graspflow::arms::fakes {

// A listener on 127.0.0.1:<ephemeral> that serves one connection at a time on its own thread.
class Listener {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  explicit Listener(std::function<void(Socket&)> serve);
  ~Listener();
  std::uint16_t port() const { return port_; }
  int connections() const { return connections_; }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::function<void(Socket&)> serve_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> connections_{0};
  std::uint16_t port_ = 0;
};

struct FakeUrOptions {
  std::array<double, 6> initial_q{};
  double play_time = 0.03;       // s a complete program stays "playing" before it is done
  long drop_after_bytes = -1;    // script port: reset the connection after this many bytes of a program
  bool drop_rtde_while_playing = false;
  std::string robot_mode = "RUNNING";
  std::int32_t safety_mode_while_playing = 1;  // e.g. 3: protective stop during the program
};

class FakeUrController {
 public:
  explicit FakeUrController(FakeUrOptions options = {});
  ~FakeUrController();
  std::uint16_t script_port() const { return script_->port(); }
  std::uint16_t rtde_port() const { return rtde_->port(); }
  std::uint16_t dashboard_port() const { return dashboard_->port(); }

  // What arrived: one entry per script connection (its bytes), RTDE request types in order,
  // dashboard command lines.
  std::vector<std::string> script_connections() const;
  std::vector<std::uint8_t> rtde_requests() const;
  std::string rtde_setup_payload() const;
  std::vector<std::string> dashboard_commands() const;
  std::array<double, 6> q() const;
  int script_connection_count() const { return script_->connections(); }

 private:
  void serve_script(Listener::Socket& s);
  void serve_rtde(Listener::Socket& s);
  void serve_dashboard(Listener::Socket& s);
  void run_program(const std::string& program);

  FakeUrOptions opt_;
  mutable std::mutex mutex_;
  std::array<double, 6> q_{};
  std::uint32_t runtime_state_ = 1;  // stopped
  std::int32_t safety_mode_ = 1;
  bool playing_ = false;
  std::vector<std::string> scripts_;
  std::vector<std::uint8_t> rtde_requests_;
  std::string rtde_setup_;
  std::vector<std::string> dashboard_lines_;
  std::thread program_thread_;
  std::atomic<bool> stopping_{false};
  std::unique_ptr<Listener> script_, rtde_, dashboard_;
};

struct FakeRobotiqOptions {
  double object_pos = -1;  // POS at which the fingers meet an object while closing (-1: none)
  bool never_activates = false;
};

class FakeRobotiq {
 public:
  explicit FakeRobotiq(FakeRobotiqOptions options = {});
  std::uint16_t port() const { return listener_->port(); }
  std::vector<std::string> lines() const;  // every command line received, in order

 private:
  void serve(Listener::Socket& s);
  std::string handle(const std::string& line);
  FakeRobotiqOptions opt_;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  int act_ = 0, gto_ = 0, pos_ = 0, pre_ = 0, spe_ = 0, for_ = 0, sta_ = 0, obj_ = 3;
  int polls_since_move_ = 0;
  std::unique_ptr<Listener> listener_;
};

}  // namespace graspflow::arms::fakes
