// RTDE (Real-Time Data Exchange, UR controller port 30004), protocol version 2, as described in
// Universal Robots' "Real-Time Data Exchange (RTDE) Guide": every package is
//   uint16 size (big-endian, header included) | uint8 type | payload,
// all numbers big-endian. The client requests protocol version 2 ('V'), asks for the controller
// version ('v'), sets up an output recipe ('O': double frequency + comma-separated variable names;
// the answer is a recipe id + the variable types, NOT_FOUND for unknown names), starts the stream
// ('S'), reads data packages ('U': recipe id + values) and pauses ('P') before it disconnects.
//
// The controller drops a client that does not keep reading its stream, so the Client reads on a
// thread of its own from the start and keeps the newest state with the time it arrived: callers
// get the latest state and its age instead of reading the socket themselves.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace graspflow::arms {

class TcpConnection;

namespace rtde {

enum PackageType : std::uint8_t {
  kRequestProtocolVersion = 86,  // 'V'
  kGetUrControlVersion = 118,    // 'v'
  kTextMessage = 77,             // 'M'
  kDataPackage = 85,             // 'U'
  kSetupOutputs = 79,            // 'O'
  kSetupInputs = 73,             // 'I'
  kStart = 83,                   // 'S'
  kPause = 80,                   // 'P'
};

// Program state as RTDE's runtime_state reports it.
enum RuntimeState : std::uint32_t { kStopping = 0, kStopped = 1, kPlaying = 2, kPausing = 3, kPaused = 4, kResuming = 5 };
// robot_mode 7 is RUNNING (power on, brakes released) on CB3 and e-Series alike.
constexpr std::int32_t kRobotModeRunning = 7;
// safety_mode values that allow motion (1 NORMAL, 2 REDUCED); anything else stops the robot.
inline bool safety_mode_ok(std::int32_t m) { return m == 1 || m == 2; }
std::string safety_mode_name(std::int32_t m);
std::string robot_mode_name(std::int32_t m);

// The recipe this client asks for. The optional variables are dropped when the controller
// answers NOT_FOUND for them (older software).
inline const std::vector<std::string> kRequiredOutputs = {"timestamp", "actual_q", "actual_qd", "target_q", "runtime_state",
                                                          "robot_mode", "safety_mode", "speed_scaling"};
// actual_TCP_force: "generalized forces in the TCP" (Fx, Fy, Fz in N, then torques), what a
// guarded motion watches (UrArm's contact stop); a controller without it cannot stop at contact.
inline const std::vector<std::string> kOptionalOutputs = {"target_speed_fraction", "safety_status", "actual_TCP_force"};

struct Package {
  std::uint8_t type = 0;
  std::string payload;
};

// Big-endian encoding helpers.
void put_u8(std::string& out, std::uint8_t v);
void put_u16(std::string& out, std::uint16_t v);
void put_u32(std::string& out, std::uint32_t v);
void put_i32(std::string& out, std::int32_t v);
void put_double(std::string& out, double v);
class Reader {  // bounds-checked big-endian reads; throws BackendError past the end
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::int32_t i32();
  std::uint64_t u64();
  double f64();
  std::string bytes(std::size_t n);
  std::string rest();
  std::size_t left() const { return s_.size() - pos_; }

 private:
  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string encode(std::uint8_t type, const std::string& payload);
// Reads one package; throws BackendError on a malformed size (< 3) or a timeout.
Package read_package(TcpConnection& c, double timeout_s);

// The values of one data package by variable name, each as doubles (a VECTOR6D has 6, an INT32
// one). `types` are the recipe's types as the controller answered them.
std::map<std::string, std::vector<double>> decode_values(const std::string& data_payload, std::uint8_t recipe_id,
                                                         const std::vector<std::string>& names,
                                                         const std::vector<std::string>& types);

struct Version {
  std::uint32_t major = 0, minor = 0, bugfix = 0, build = 0;
  bool e_series() const { return major >= 5; }  // CB3: 3.x, e-Series: 5.x
  std::string str() const;
};

struct State {
  double timestamp = 0;  // controller time, s
  std::array<double, 6> q{}, qd{}, target_q{};
  std::uint32_t runtime_state = kStopped;
  std::int32_t robot_mode = kRobotModeRunning;
  std::int32_t safety_mode = 1;
  double speed_scaling = 1;           // the speed slider times the controller's own scaling
  double target_speed_fraction = 1;   // the speed slider (1 when the controller does not say)
  std::array<double, 6> tcp_force{};  // actual_TCP_force (zeros when not streamed)
  std::chrono::steady_clock::time_point received;  // when it arrived here
};

class Client {
 public:
  // Connects, negotiates version 2, reads the controller version, sets up the outputs at
  // `frequency` Hz, starts the stream and its reader thread; throws BackendError naming the step.
  // With heartbeat_register >= 0 the thread also writes a counter to input_int_register_N once
  // per output package: the heartbeat a controller-side watchdog checks (ur_script.hpp). It stops
  // when this process does, or when the client is destroyed.
  Client(const std::string& host, std::uint16_t port, double frequency, double timeout_s, int heartbeat_register = -1);
  // Pauses the stream ('P') and disconnects.
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // The newest state. Waits up to timeout_s for a first one; throws BackendError when the stream
  // failed, or when the newest state is older than max_age_s (the link or the controller stalled).
  State latest(double max_age_s, double timeout_s);
  // Waits until a state newer than `after` arrives (or throws as latest()).
  State next(std::chrono::steady_clock::time_point after, double timeout_s);
  const Version& version() const { return version_; }
  const std::string& endpoint() const { return endpoint_; }
  // Text messages the controller sent ('M'), newest last (at most 16 kept).
  std::vector<std::string> messages() const;
  // Whether the stream carries this output (an optional one the controller lacks is dropped).
  bool streams(const std::string& name) const;

 private:
  Package request(std::uint8_t type, const std::string& payload, double timeout_s);
  void read_loop();
  void fail(const std::string& why);

  std::unique_ptr<TcpConnection> conn_;
  std::string endpoint_;
  std::uint8_t recipe_ = 0, input_recipe_ = 0;
  std::int32_t heartbeat_ = 0;
  std::vector<std::string> names_, types_;
  Version version_;
  double timeout_s_;
  double period_s_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  State state_;
  bool have_state_ = false;
  std::string error_;  // why the stream ended
  std::vector<std::string> messages_;
  bool stop_ = false;
  std::thread reader_;
};

}  // namespace rtde
}  // namespace graspflow::arms
