#include "rtde.hpp"

#include <cstring>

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

State decode_state(const std::string& payload, std::uint8_t recipe_id) {
  Reader r(payload);
  if (r.u8() != recipe_id) throw BackendError("RTDE data package for another recipe");
  State s;
  s.timestamp = r.f64();
  for (double& v : s.q) v = r.f64();
  for (double& v : s.qd) v = r.f64();
  s.runtime_state = r.u32();
  s.safety_mode = r.i32();
  return s;
}

std::string encode_state(const State& s, std::uint8_t recipe_id) {
  std::string out;
  put_u8(out, recipe_id);
  put_double(out, s.timestamp);
  for (double v : s.q) put_double(out, v);
  for (double v : s.qd) put_double(out, v);
  put_u32(out, s.runtime_state);
  put_i32(out, s.safety_mode);
  return out;
}

Client::Client(const std::string& host, std::uint16_t port, double frequency, double timeout_s)
    : conn_(std::make_unique<TcpConnection>(host, port, timeout_s)), timeout_s_(timeout_s) {
  std::string v;
  put_u16(v, 2);
  Package p = request(kRequestProtocolVersion, v, timeout_s);
  if (p.payload.size() != 1 || p.payload[0] != 1)
    throw BackendError("RTDE " + endpoint() + ": the controller refused protocol version 2");
  std::string setup;
  put_double(setup, frequency);
  setup += kOutputs;
  p = request(kSetupOutputs, setup, timeout_s);
  Reader r(p.payload);
  recipe_ = r.u8();
  const std::string types = r.rest();
  if (types != kOutputTypes)
    throw BackendError("RTDE " + endpoint() + ": output setup answered '" + types + "', expected '" + kOutputTypes + "'");
  p = request(kStart, "", timeout_s);
  if (p.payload.size() != 1 || p.payload[0] != 1) throw BackendError("RTDE " + endpoint() + ": start refused");
}

Client::~Client() = default;
const std::string& Client::endpoint() const { return conn_->endpoint(); }

// Sends a request and returns the reply of the same type, skipping text messages (bounded).
Package Client::request(std::uint8_t type, const std::string& payload, double timeout_s) {
  conn_->write_all(encode(type, payload), timeout_s);
  for (int i = 0; i < 32; ++i) {
    Package p = read_package(*conn_, timeout_s);
    if (p.type == type) return p;
    if (p.type != kTextMessage && p.type != kDataPackage)
      throw BackendError("RTDE " + endpoint() + ": unexpected package type " + std::to_string(p.type));
  }
  throw BackendError("RTDE " + endpoint() + ": no reply to request " + std::to_string(type));
}

State Client::latest(double timeout_s) {
  State s;
  bool have = false;
  // Bounded drain: at most 4096 packages already buffered, then one blocking read if none.
  for (int i = 0; i < 4096 && (!have || conn_->available() >= 3); ++i) {
    Package p = read_package(*conn_, have ? timeout_s_ : timeout_s);
    if (p.type == kDataPackage) {
      s = decode_state(p.payload, recipe_);
      have = true;
    } else if (p.type != kTextMessage) {
      throw BackendError("RTDE " + endpoint() + ": unexpected package type " + std::to_string(p.type));
    }
  }
  if (!have) throw BackendError("RTDE " + endpoint() + ": no data");
  return s;
}

}  // namespace graspflow::arms::rtde
