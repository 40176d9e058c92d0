// The fake RT100 controller; see fake_rt100.hpp for the documents it follows and its choices.
#include "fake_rt100.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace graspflow::arms::fakes {

namespace {
// [UvA]: the XOR of the four nibbles of the 16-bit value.
std::uint8_t nibble_xor(int value) {
  const unsigned u = static_cast<unsigned>(value) & 0xffffu;
  return static_cast<std::uint8_t>(((u >> 12) ^ (u >> 8) ^ (u >> 4) ^ u) & 0xfu);
}
std::string hexbyte(std::uint8_t b) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02x", b);
  return s;
}
int s16(std::uint8_t lo, std::uint8_t hi) {
  const int v = lo | (hi << 8);
  return v >= 0x8000 ? v - 0x10000 : v;
}
constexpr int kNewPosition = 3;  // [UvA] data code NEW_POSITION
}  // namespace

FakeRt100::FakeRt100(FakeRt100Options options) : opt_(options) {
  epoch_ = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  char name[256] = {};
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw std::runtime_error("fake rt100: openpty failed");
  slave_path_ = name;
  termios t{};
  tcgetattr(slave_, &t);
  cfmakeraw(&t);
  tcsetattr(slave_, TCSANOW, &t);
  for (int ip = 0; ip < 2; ++ip) {
    ip_[ip].restarted = opt_.initially_restarted;
    for (int c = 0; c < 5; ++c) {
      Motor& m = ip_[ip].m[c];
      m.pos = m.from = m.target = m.new_position = ip == 0 ? opt_.ip0_start[c] : opt_.ip1_start[c];
      m.mode = opt_.initial_mode_bits;
    }
  }
  thread_ = std::thread([this] { run(); });
}

FakeRt100::~FakeRt100() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  ::close(master_);
  ::close(slave_);
}

double FakeRt100::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - epoch_;
}

// [UvA]: the 3-byte commands are the mode settings, the immediate write, the deferred read /
// write first frames and the deferred write's second frame, manual directives and interpolation.
int FakeRt100::command_length(std::uint8_t b) {
  if (b >= 0x18 && b <= 0x1d) return 3;
  if ((b & 0xf8) == 0x58 || b == 0x60 || (b & 0xf0) == 0x70 || b == 0x80 || (b & 0xf0) == 0xe0) return 3;
  return 1;
}

void FakeRt100::update(double t) {
  for (int ip = 0; ip < 2; ++ip)
    for (int c = 0; c < 5; ++c) {
      Motor& m = ip_[ip].m[c];
      if (!m.moving) continue;
      const double dir = m.target >= m.from ? 1 : -1;
      double p = m.from + dir * opt_.counts_per_second * (t - m.t0);
      if ((dir > 0 && p >= m.target) || (dir < 0 && p <= m.target)) {
        p = m.target;
        m.moving = false;
      }
      // The gripper closing on an object: it stalls there and keeps trying (busy).
      if (ip == 1 && c == 4 && dir < 0 && m.from > opt_.gripper_object_at && p <= opt_.gripper_object_at) {
        p = opt_.gripper_object_at;
        m.moving = true;
      }
      m.pos = p;
    }
}

void FakeRt100::run() {
  std::vector<std::uint8_t> pending;
  double first_at = 0;
  while (!stop_) {
    pollfd p{master_, POLLIN, 0};
    const int r = ::poll(&p, 1, 5);
    if (r > 0 && (p.revents & POLLIN)) {
      std::uint8_t buf[64];
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n > 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (ssize_t i = 0; i < n; ++i) {
          bytes_.push_back(buf[i]);
          if (pending.empty()) first_at = now();
          pending.push_back(buf[i]);
          if (static_cast<int>(pending.size()) < command_length(pending[0])) continue;
          std::vector<std::uint8_t> answer;
          update(now());
          const int executed_by = current_;
          handle(pending, answer);
          frames_.push_back({executed_by, pending});
          pending.clear();
          if (silent_after_ == 0) continue;
          if (silent_after_ > 0) --silent_after_;
          if (drop_byte_ && answer.size() == 3) {
            answer.pop_back();
            drop_byte_ = false;
          }
          if (!answer.empty() && ::write(master_, answer.data(), answer.size()) < 0) errors_.push_back("write failed");
        }
      }
    } else if (r > 0 && (p.revents & (POLLHUP | POLLERR))) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pending.empty() && now() - first_at > opt_.frame_timeout_s) {
      // [UvA] RESP_FRAME_TIMEO: the rest of a 3-byte command never came.
      errors_.push_back("frame timeout: " + std::to_string(pending.size()) + " of 3 bytes of " + hexbyte(pending[0]));
      pending.clear();
      const std::uint8_t a = 0x0b;
      if (silent_after_ != 0 && ::write(master_, &a, 1) < 0) errors_.push_back("write failed");
    }
  }
}

void FakeRt100::handle(const std::vector<std::uint8_t>& c, std::vector<std::uint8_t>& a) {
  IpState& s = ip_[current_];
  const std::uint8_t b = c[0];
  const int ip = current_;
  auto ack = [&] { a = {0x00}; };
  auto err = [&](std::uint8_t code, const std::string& why) {
    a = {code};
    errors_.push_back("IP" + std::to_string(ip) + " " + hexbyte(b) + ": " + why);
  };
  bool switch_after = toggle_on_;
  if (s.restarted && b != 0x00) {
    // A restarted IP waits for GO; the line's toggles still work ([UvA] accepts 0x0e / 0x0f to them).
    if (b == 0x28) toggle_on_ = false, switch_after = false;
    if (b == 0x29) switch_after = true;
    if (b == 0x2a) toggle_on_ = true;
    a = {0x0f};
    if (switch_after) current_ = 1 - current_;
    return;
  }
  const int ctl = b & 0x07;
  auto motor_ok = [&](int k) {
    if (k > 4) {
      err(0x08, "no controller " + std::to_string(k));
      return false;
    }
    return true;
  };
  if (b == 0x00) {
    s.restarted = false;
    ack();
  } else if (b == 0x01) {
    a = {static_cast<std::uint8_t>(0x20 + ip)};
  } else if (b >= 0x10 && b <= 0x14) {
    const Motor& m = s.m[b - 0x10];
    std::uint8_t st = static_cast<std::uint8_t>(m.mode & 0x30);
    st |= m.moving ? 0x01 : 0x02;
    a = {b, st, 0};
  } else if (b == 0x17) {
    bool busy = false;
    for (const Motor& m : s.m) busy = busy || m.moving;
    a = {0x17, static_cast<std::uint8_t>(busy ? 0x01 : 0x00), 0};
  } else if (b >= 0x18 && b <= 0x1d) {
    if (!motor_ok(c[1])) return;
    Motor& m = s.m[c[1]];
    if (b == 0x18) m.mode &= ~0x20;
    if (b == 0x19) m.mode |= 0x20;
    if (b == 0x1a) m.mode &= ~0x10;
    if (b == 0x1b) m.mode |= 0x10;
    ack();
  } else if (b == 0x20) {
    s.restarted = true;
    ack();
  } else if (b == 0x21) {
    for (Motor& m : s.m) m.pos = m.from = m.target = m.new_position = 0, m.moving = false;
    ack();
  } else if (b == 0x22) {
    ack();
  } else if (b >= 0x24 && b <= 0x27) {
    if (b == 0x27) {
      s.powered = true;
    } else {
      ++stops_;
      for (Motor& m : s.m) m.target = m.from = m.pos, m.moving = false;
      if (b == 0x26) s.powered = false;
    }
    ack();
  } else if (b == 0x28) {
    toggle_on_ = false;
    switch_after = false;
    ack();
  } else if (b == 0x29) {
    switch_after = true;
    ack();
  } else if (b == 0x2a) {
    toggle_on_ = true;
    ack();
  } else if (b == 0x38) {
    a = {static_cast<std::uint8_t>(0x20 + ip), 1, 0};
  } else if ((b & 0xf8) == 0x40 || (b & 0xf8) == 0x48) {
    if (!motor_ok(ctl)) return;
    const int v = (b & 0xf8) == 0x40 ? 0 : static_cast<int>(std::lround(s.m[ctl].pos));
    a = {static_cast<std::uint8_t>(0x80 | nibble_xor(v)), static_cast<std::uint8_t>(v & 0xff),
         static_cast<std::uint8_t>((v >> 8) & 0xff)};
  } else if ((b & 0xf8) == 0x58) {
    if (!motor_ok(ctl)) return;
    const int v = s16(c[1], c[2]);
    s.m[ctl].pos = s.m[ctl].from = s.m[ctl].target = v;
    a = {static_cast<std::uint8_t>(0xa0 | nibble_xor(v))};
  } else if (b == 0x60) {
    s.param_selected = c[1];
    a = {0xc0};
  } else if ((b & 0xf8) == 0x68) {
    if (!motor_ok(ctl)) return;
    const int v = s.param_selected >= 0 && s.param_selected < 16 ? s.m[ctl].params[s.param_selected] : 0;
    s.param_selected = -1;
    a = {static_cast<std::uint8_t>(0xd0 | nibble_xor(v)), static_cast<std::uint8_t>(v & 0xff),
         static_cast<std::uint8_t>((v >> 8) & 0xff)};
  } else if ((b & 0xf8) == 0x70) {
    // [UvA] (0x70, param, 0); [Shearer] (0x70 + ctl, param, 0xcc): both answered 0xe0.
    if (c[1] > 15) return err(0x05, "parameter " + std::to_string(c[1]) + " out of range");
    s.param_selected = c[1];
    a = {0xe0};
  } else if ((b & 0xf8) == 0x78) {
    if (!motor_ok(ctl)) return;
    if (s.param_selected < 0) return err(0x09, "second frame of a deferred write without its first");
    const int v = s16(c[1], c[2]);
    s.m[ctl].params[s.param_selected] = v;
    if (s.param_selected == kNewPosition) s.m[ctl].new_position = v;
    s.param_selected = -1;
    a = {static_cast<std::uint8_t>(0xf0 | nibble_xor(v))};
  } else if (b == 0x80) {
    ack();
  } else if ((b & 0xe0) == 0xa0) {
    if (!s.powered) {
      err(0x00, "numeric go while the motors are unpowered (no 0x27): nothing moves");
      return;
    }
    for (int k = 0; k < 5; ++k) {
      if (!(b & (1 << k))) continue;
      Motor& m = s.m[k];
      m.from = m.pos;
      m.target = m.new_position;
      m.t0 = now();
      m.moving = m.target != m.pos;
    }
    ack();
  } else if ((b & 0xf0) == 0xe0) {
    ack();
  } else {
    err(0x09, "unknown command");
  }
  if (switch_after) current_ = 1 - current_;
}

std::vector<FakeRt100Frame> FakeRt100::frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}
std::vector<std::uint8_t> FakeRt100::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}
std::vector<std::string> FakeRt100::errors() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return errors_;
}
int FakeRt100::position(int ip, int ctl) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const_cast<FakeRt100*>(this)->update(now());
  return static_cast<int>(std::lround(ip_[ip].m[ctl].pos));
}
bool FakeRt100::powered(int ip) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ip_[ip].powered;
}
int FakeRt100::stops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stops_;
}
void FakeRt100::clear_log() {
  std::lock_guard<std::mutex> lock(mutex_);
  frames_.clear();
  bytes_.clear();
}
void FakeRt100::go_silent_after(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  silent_after_ = n;
}
void FakeRt100::drop_byte_of_next_answer() {
  std::lock_guard<std::mutex> lock(mutex_);
  drop_byte_ = true;
}

}  // namespace graspflow::arms::fakes
