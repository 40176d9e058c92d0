// RTDE (Real-Time Data Exchange, UR controller port 30004), protocol version 2, as described in
// Universal Robots' "Real-Time Data Exchange (RTDE) Guide": every package is
//   uint16 size (big-endian, header included) | uint8 type | payload,
// all numbers big-endian. The client requests protocol version 2 ('V'), sets up an output recipe
// ('O': double frequency + comma-separated variable names; the answer is a recipe id + the
// variable types), starts the stream ('S') and then reads data packages ('U': recipe id + values).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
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
// safety_mode values that allow motion (1 NORMAL, 2 REDUCED); anything else stops the robot.
inline bool safety_mode_ok(std::int32_t m) { return m == 1 || m == 2; }

// The recipe this client asks for, and the types the controller must answer with.
inline const char* kOutputs = "timestamp,actual_q,actual_qd,runtime_state,safety_mode";
inline const char* kOutputTypes = "DOUBLE,VECTOR6D,VECTOR6D,UINT32,INT32";

struct Package {
  std::uint8_t type = 0;
  std::string payload;
};

// Big-endian encoding helpers (shared with the loopback fake of the tests).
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
  double f64();
  std::string rest();
  std::size_t left() const { return s_.size() - pos_; }

 private:
  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string encode(std::uint8_t type, const std::string& payload);
// Reads one package; throws BackendError on a malformed size (< 3) or a timeout.
Package read_package(TcpConnection& c, double timeout_s);

struct State {
  double timestamp = 0;  // controller time, s
  std::array<double, 6> q{}, qd{};
  std::uint32_t runtime_state = kStopped;
  std::int32_t safety_mode = 1;
};
State decode_state(const std::string& data_payload, std::uint8_t recipe_id);
std::string encode_state(const State& s, std::uint8_t recipe_id);  // payload of a 'U' package

class Client {
 public:
  // Connects, negotiates version 2, sets up kOutputs at `frequency` Hz and starts; throws
  // BackendError naming the step that failed.
  Client(const std::string& host, std::uint16_t port, double frequency, double timeout_s);
  ~Client();
  // The newest state: consumes every package already received, waiting for one if none is.
  State latest(double timeout_s);
  const std::string& endpoint() const;

 private:
  Package request(std::uint8_t type, const std::string& payload, double timeout_s);
  std::unique_ptr<TcpConnection> conn_;
  std::uint8_t recipe_ = 0;
  double timeout_s_;
};

}  // namespace rtde
}  // namespace graspflow::arms
