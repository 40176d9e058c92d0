#include "rtde.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "arm_backend.hpp"
#include "tcp.hpp"

namespace graspflow::arms::rtde {

void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void put_u16(std::string& out, std::uint16_t v) {
  put_u8(out, static_cast<std::uint8_t>(v >> 8));
  put_u8(out, static_cast<std::uint8_t>(v));
}
void put_u32(std::string& out, std::uint32_t v) {
  put_u16(out, static_cast<std::uint16_t>(v >> 16));
  put_u16(out, static_cast<std::uint16_t>(v));
}
void put_i32(std::string& out, std::int32_t v) { put_u32(out, static_cast<std::uint32_t>(v)); }
void put_double(std::string& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u32(out, static_cast<std::uint32_t>(bits >> 32));
  put_u32(out, static_cast<std::uint32_t>(bits));
}

std::uint8_t Reader::u8() {
  if (pos_ >= s_.size()) throw BackendError("RTDE package too short");
  return static_cast<std::uint8_t>(s_[pos_++]);
}
std::uint16_t Reader::u16() {
  const std::uint16_t hi = u8();
  return static_cast<std::uint16_t>((hi << 8) | u8());
}
std::uint32_t Reader::u32() {
  const std::uint32_t hi = u16();
  return (hi << 16) | u16();
}
std::int32_t Reader::i32() { return static_cast<std::int32_t>(u32()); }
std::uint64_t Reader::u64() {
  const std::uint64_t hi = u32();
  return (hi << 32) | u32();
}
std::string Reader::bytes(std::size_t n) {
  if (n > left()) throw BackendError("RTDE package too short");
  std::string r = s_.substr(pos_, n);
  pos_ += n;
  return r;
}
double Reader::f64() {
  const std::uint64_t hi = u32();
  const std::uint64_t bits = (hi << 32) | u32();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
std::string Reader::rest() {
  std::string r = s_.substr(pos_);
  pos_ = s_.size();
  return r;
}

std::string encode(std::uint8_t type, const std::string& payload) {
  if (payload.size() > 65535 - 3) throw BackendError("RTDE payload too large");
  std::string out;
  put_u16(out, static_cast<std::uint16_t>(payload.size() + 3));
  put_u8(out, type);
  return out + payload;
}

Package read_package(TcpConnection& c, double timeout_s) {
  unsigned char header[3];
  c.read_exact(header, 3, timeout_s);
  const std::size_t size = (static_cast<std::size_t>(header[0]) << 8) | header[1];
  if (size < 3) throw BackendError("RTDE from " + c.endpoint() + ": malformed package size " + std::to_string(size));
  Package p;
  p.type = header[2];
  p.payload.resize(size - 3);
  if (!p.payload.empty()) c.read_exact(&p.payload[0], p.payload.size(), timeout_s);
  return p;
}

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

// Values of one variable of the given RTDE type, widened to doubles (RTDE Guide, data types).
std::vector<double> read_typed(Reader& r, const std::string& type) {
  auto many = [&](int n, auto read) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(static_cast<double>(read()));
    return v;
  };
  if (type == "DOUBLE") return {r.f64()};
  if (type == "VECTOR6D") return many(6, [&] { return r.f64(); });
  if (type == "VECTOR3D") return many(3, [&] { return r.f64(); });
  if (type == "INT32") return {static_cast<double>(r.i32())};
  if (type == "UINT32") return {static_cast<double>(r.u32())};
  if (type == "UINT64") return {static_cast<double>(r.u64())};
  if (type == "UINT8" || type == "BOOL") return {static_cast<double>(r.u8())};
  if (type == "VECTOR6INT32") return many(6, [&] { return r.i32(); });
  if (type == "VECTOR6UINT32") return many(6, [&] { return r.u32(); });
  throw BackendError("RTDE variable of unknown type '" + type + "'");
}

}  // namespace

std::map<std::string, std::vector<double>> decode_values(const std::string& payload, std::uint8_t recipe_id,
                                                         const std::vector<std::string>& names,
                                                         const std::vector<std::string>& types) {
  Reader r(payload);
  if (r.u8() != recipe_id) throw BackendError("RTDE data package for another recipe");
  std::map<std::string, std::vector<double>> out;
  for (std::size_t i = 0; i < names.size() && i < types.size(); ++i) out[names[i]] = read_typed(r, types[i]);
  return out;
}

std::string Version::str() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix) + "." + std::to_string(build);
}

std::string safety_mode_name(std::int32_t m) {
  static const char* names[] = {"?", "NORMAL", "REDUCED", "PROTECTIVE_STOP", "RECOVERY", "SAFEGUARD_STOP",
                                "SYSTEM_EMERGENCY_STOP", "ROBOT_EMERGENCY_STOP", "VIOLATION", "FAULT",
                                "VALIDATE_JOINT_ID", "UNDEFINED_SAFETY_MODE", "AUTOMATIC_MODE_SAFEGUARD_STOP",
                                "SYSTEM_THREE_POSITION_ENABLING_STOP"};
  return m >= 1 && m <= 13 ? std::string(names[m]) + " (" + std::to_string(m) + ")" : "safety mode " + std::to_string(m);
}

std::string robot_mode_name(std::int32_t m) {
  static const char* names[] = {"NO_CONTROLLER", "DISCONNECTED", "CONFIRM_SAFETY", "BOOTING", "POWER_OFF",
                                "POWER_ON",      "IDLE",         "BACKDRIVE",      "RUNNING", "UPDATING_FIRMWARE"};
  return m >= -1 && m <= 8 ? std::string(names[m + 1]) + " (" + std::to_string(m) + ")" : "robot mode " + std::to_string(m);
}

Client::Client(const std::string& host, std::uint16_t port, double frequency, double timeout_s, int heartbeat_register)
    : conn_(std::make_unique<TcpConnection>(host, port, timeout_s)), timeout_s_(timeout_s), period_s_(1.0 / frequency) {
  endpoint_ = conn_->endpoint();
  std::string v;
  put_u16(v, 2);
  Package p = request(kRequestProtocolVersion, v, timeout_s);
  if (p.payload.size() != 1 || p.payload[0] != 1)
    throw BackendError("RTDE " + endpoint_ + ": the controller refused protocol version 2");
  p = request(kGetUrControlVersion, "", timeout_s);
  {
    Reader r(p.payload);
    version_.major = r.u32();
    version_.minor = r.u32();
    version_.bugfix = r.u32();
    version_.build = r.u32();
  }
  // Outputs: the required ones, and those optional ones the controller knows.
  names_ = kRequiredOutputs;
  names_.insert(names_.end(), kOptionalOutputs.begin(), kOptionalOutputs.end());
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::string setup;
    put_double(setup, frequency);
    setup += join(names_);
    p = request(kSetupOutputs, setup, timeout_s);
    Reader r(p.payload);
    recipe_ = r.u8();
    types_ = split(r.rest());
    if (types_.size() != names_.size())
      throw BackendError("RTDE " + endpoint_ + ": output setup answered " + std::to_string(types_.size()) + " types for " +
                         std::to_string(names_.size()) + " variables");
    std::vector<std::string> missing, kept;
    for (std::size_t i = 0; i < names_.size(); ++i) {
      const bool optional = std::find(kOptionalOutputs.begin(), kOptionalOutputs.end(), names_[i]) != kOptionalOutputs.end();
      if (types_[i] == "NOT_FOUND") missing.push_back(names_[i]);
      if (types_[i] != "NOT_FOUND" || !optional) kept.push_back(names_[i]);
      if (types_[i] == "NOT_FOUND" && !optional)
        throw BackendError("RTDE " + endpoint_ + ": the controller (" + version_.str() + ") does not know the output '" +
                           names_[i] + "'");
    }
    if (missing.empty()) break;
    names_ = kept;  // set up again without what this controller lacks
  }
  if (heartbeat_register >= 0) {
    const std::string name = "input_int_register_" + std::to_string(heartbeat_register);
    // IN_USE may be a client that has just left (ours, reconnecting) and that the controller has
    // not yet noticed is gone: asked again until timeout_s before it is an error.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string type;
    for (;;) {
      p = request(kSetupInputs, name, timeout_s);
      Reader r(p.payload);
      input_recipe_ = r.u8();
      type = r.rest();
      if (type != "IN_USE" || std::chrono::steady_clock::now() > give_up) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (type == "IN_USE")
      throw BackendError("RTDE " + endpoint_ + ": " + name + " is in use by another client or a fieldbus; choose a free "
                         "register for the watchdog's heartbeat (watchdog_register)");
    if (type != "INT32" || input_recipe_ == 0)
      throw BackendError("RTDE " + endpoint_ + ": input setup of " + name + " answered '" + type + "'");
  }
  p = request(kStart, "", timeout_s);
  if (p.payload.size() != 1 || p.payload[0] != 1) throw BackendError("RTDE " + endpoint_ + ": start refused");
  reader_ = std::thread([this] { read_loop(); });
}

Client::~Client() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  if (reader_.joinable()) reader_.join();
  // The stream is paused before the socket closes, as the guide asks of a client that leaves.
  try {
    conn_->write_all(encode(kPause, ""), 0.2);
  } catch (...) {
  }
}

// Sends a request and returns the reply of the same type, skipping text messages and data (bounded).
Package Client::request(std::uint8_t type, const std::string& payload, double timeout_s) {
  conn_->write_all(encode(type, payload), timeout_s);
  for (int i = 0; i < 32; ++i) {
    Package p = read_package(*conn_, timeout_s);
    if (p.type == type) return p;
    if (p.type != kTextMessage && p.type != kDataPackage)
      throw BackendError("RTDE " + endpoint_ + ": unexpected package type " + std::to_string(p.type));
  }
  throw BackendError("RTDE " + endpoint_ + ": no reply to request " + std::to_string(type));
}

void Client::fail(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = why;
  cv_.notify_all();
}

// Reads every package as it comes, so the controller never sees a client that stopped reading.
void Client::read_loop() {
  auto silent_since = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    try {
      if (!conn_->wait_readable(0.05)) {
        const double silent = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_since).count();
        if (silent > timeout_s_) return fail("no RTDE data from " + endpoint_ + " for " + std::to_string(silent) + " s");
        continue;
      }
      const Package p = read_package(*conn_, timeout_s_);
      silent_since = std::chrono::steady_clock::now();
      if (p.type == kDataPackage && input_recipe_ != 0) {
        // One heartbeat per state received: it ticks as long as this thread lives and reads.
        std::string beat;
        put_u8(beat, input_recipe_);
        put_i32(beat, ++heartbeat_);
        conn_->write_all(encode(kDataPackage, beat), timeout_s_);
      }
      if (p.type == kDataPackage) {
        const auto v = decode_values(p.payload, recipe_, names_, types_);
        State s;
        auto get = [&](const char* name, double fallback) {
          auto it = v.find(name);
          return it == v.end() || it->second.empty() ? fallback : it->second[0];
        };
        auto get6 = [&](const char* name, std::array<double, 6>& out) {
          auto it = v.find(name);
          if (it != v.end() && it->second.size() == 6) std::copy(it->second.begin(), it->second.end(), out.begin());
        };
        s.timestamp = get("timestamp", 0);
        get6("actual_q", s.q);
        get6("actual_qd", s.qd);
        get6("target_q", s.target_q);
        get6("actual_TCP_force", s.tcp_force);
        s.runtime_state = static_cast<std::uint32_t>(get("runtime_state", kStopped));
        s.robot_mode = static_cast<std::int32_t>(get("robot_mode", kRobotModeRunning));
        s.safety_mode = static_cast<std::int32_t>(get("safety_mode", 1));
        s.speed_scaling = get("speed_scaling", 1);
        s.target_speed_fraction = get("target_speed_fraction", 1);
        s.received = std::chrono::steady_clock::now();
        std::lock_guard<std::mutex> lock(mutex_);
        state_ = s;
        have_state_ = true;
        cv_.notify_all();
      } else if (p.type == kTextMessage) {
        // v2: uint8 length + message, uint8 length + source, uint8 warning level.
        Reader r(p.payload);
        std::string text;
        try {
          const std::string message = r.bytes(r.u8());
          const std::string source = r.bytes(r.u8());
          text = source + ": " + message;
        } catch (const BackendError&) {
          text = p.payload;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        messages_.push_back(text);
        if (messages_.size() > 16) messages_.erase(messages_.begin());
      } else if (p.type != kPause && p.type != kStart) {
        return fail("RTDE " + endpoint_ + ": unexpected package type " + std::to_string(p.type));
      }
    } catch (const std::exception& e) {
      return fail(std::string("RTDE stream from ") + endpoint_ + " lost: " + e.what());
    }
  }
}

State Client::latest(double max_age_s, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return have_state_ || !error_.empty(); });
  if (!error_.empty()) throw BackendError(error_);
  if (!have_state_) throw BackendError("RTDE " + endpoint_ + ": no data within " + std::to_string(timeout_s) + " s");
  const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - state_.received).count();
  if (max_age_s > 0 && age > max_age_s)
    throw BackendError("RTDE " + endpoint_ + ": the newest state is " + std::to_string(int(age * 1000)) +
                       " ms old (at most " + std::to_string(int(max_age_s * 1000)) + " ms): the stream stalled");
  return state_;
}

State Client::next(std::chrono::steady_clock::time_point after, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
               [&] { return (have_state_ && state_.received > after) || !error_.empty(); });
  if (!error_.empty()) throw BackendError(error_);
  if (!have_state_ || state_.received <= after)
    throw BackendError("RTDE " + endpoint_ + ": no new state within " + std::to_string(timeout_s) + " s");
  return state_;
}

bool Client::streams(const std::string& name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

std::vector<std::string> Client::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

}  // namespace graspflow::arms::rtde
