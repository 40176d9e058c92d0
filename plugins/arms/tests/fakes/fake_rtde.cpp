// The fake controller's RTDE server ([RTDE] "Real-Time Data Exchange (RTDE) Guide"); see
// fake_controller.hpp for the behaviour.
#include <poll.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "fake_net.hpp"
#include "fake_ur_internal.hpp"

namespace graspflow::arms::fakes {

using detail::join;
using detail::split;

namespace {

// [RTDE] "Header": uint16 package size (header included), uint8 package type.
constexpr std::uint8_t kRequestProtocolVersion = 'V';  // 86
constexpr std::uint8_t kGetUrcontrolVersion = 'v';     // 118
constexpr std::uint8_t kTextMessage = 'M';             // 77
constexpr std::uint8_t kDataPackage = 'U';             // 85
constexpr std::uint8_t kSetupOutputs = 'O';            // 79
constexpr std::uint8_t kSetupInputs = 'I';             // 73
constexpr std::uint8_t kStart = 'S';                   // 83
constexpr std::uint8_t kPause = 'P';                   // 80

std::string rtde_package(std::uint8_t type, const std::string& payload) {
  std::string out;
  net::put_u16(out, static_cast<std::uint16_t>(3 + payload.size()));
  net::put_u8(out, type);
  return out + payload;
}

// "input_int_register_12" with prefix "input_int_register_" -> 12; -1 if not 0..47.
// [RTDE] general purpose registers: 48 integer and 48 double input and output registers.
int register_index(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.size() > 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
  const int n = std::stoi(digits);
  return n < 48 ? n : -1;
}

// [RTDE] "Field names and associated types", the inputs the fake accepts.
std::string input_type(const std::string& name) {
  if (register_index(name, "input_int_register_") >= 0) return "INT32";
  if (register_index(name, "input_double_register_") >= 0) return "DOUBLE";
  return "";
}

// [RTDE] "Field names and associated types", the outputs the fake streams.
std::string output_type(const std::string& name) {
  static const std::map<std::string, std::string> fixed = {
      {"timestamp", "DOUBLE"},      {"target_q", "VECTOR6D"},     {"target_qd", "VECTOR6D"},
      {"actual_q", "VECTOR6D"},     {"actual_qd", "VECTOR6D"},    {"actual_TCP_pose", "VECTOR6D"},
      {"robot_mode", "INT32"},      {"safety_mode", "INT32"},     {"safety_status", "INT32"},
      {"runtime_state", "UINT32"},  {"speed_scaling", "DOUBLE"},  {"target_speed_fraction", "DOUBLE"},
      {"actual_TCP_force", "VECTOR6D"},
  };
  const auto it = fixed.find(name);
  if (it != fixed.end()) return it->second;
  if (register_index(name, "output_int_register_") >= 0) return "INT32";
  if (register_index(name, "output_double_register_") >= 0) return "DOUBLE";
  return input_type(name);  // the input registers can be read back as outputs
}

std::size_t type_size(const std::string& type) {
  if (type == "BOOL" || type == "UINT8") return 1;
  if (type == "UINT32" || type == "INT32") return 4;
  if (type == "UINT64" || type == "DOUBLE") return 8;
  if (type == "VECTOR3D") return 24;
  if (type == "VECTOR6D") return 48;
  if (type == "VECTOR6INT32" || type == "VECTOR6UINT32") return 24;
  return 0;
}

}  // namespace

struct FakeUrController::RtdeSession {
  int index = 0;  // into rtde_bytes_
  std::uint8_t next_recipe = 1;
  int output_recipe = 0;  // 0: none
  std::vector<std::string> output_names, output_types;
  double frequency = 0;
  std::map<std::uint8_t, std::pair<std::vector<std::string>, std::vector<std::string>>> inputs;
  bool started = false;
  double first_tick = 0, next_tick = 0, first_timestamp = 0;
  std::uint64_t tick = 0;
  net::SendQueue out;  // packages the kernel has not taken yet; the data packages are counted
  std::size_t text_sent = 0;
};

void FakeUrController::serve_rtde(net::Connection& c, const std::atomic<bool>& stopping) {
  RtdeSession s;
  {
    std::lock_guard<std::mutex> l(mutex_);
    s.index = static_cast<int>(rtde_bytes_.size());
    rtde_bytes_.emplace_back();
    s.text_sent = outgoing_text_.size();  // messages sent before it connected are not its own
  }
  struct Release {  // inputs a connection held are free again once it is gone
    FakeUrController* self;
    int index;
    ~Release() {
      std::lock_guard<std::mutex> l(self->mutex_);
      for (auto it = self->input_owner_.begin(); it != self->input_owner_.end();)
        it = it->second == index ? self->input_owner_.erase(it) : std::next(it);
    }
  } release{this, s.index};
  c.set_send_buffer(opt_.rtde_send_buffer);
  const double max_frequency = e_series() ? 500.0 : 125.0;  // [RTDE] "Key features"
  const double cycle = 1.0 / max_frequency;
  std::string in;
  char chunk[4096];
  auto reply = [&](std::uint8_t type, const std::string& payload) { s.out.push(rtde_package(type, payload), false); };

  auto handle = [&](std::uint8_t type, const std::string& p) {
    switch (type) {
      case kRequestProtocolVersion: {  // [RTDE] uint16 protocol version -> uint8 accepted
        bool accepted = false;
        if (p.size() >= 2) {
          const std::uint16_t v = net::get_u16(p.data());
          accepted = std::find(opt_.rtde_protocol_versions.begin(), opt_.rtde_protocol_versions.end(), v) != opt_.rtde_protocol_versions.end();
        }
        std::string r;
        net::put_u8(r, accepted ? 1 : 0);
        return reply(type, r);
      }
      case kGetUrcontrolVersion: {  // [RTDE] uint32 major, minor, bugfix, build
        std::string r;
        for (std::uint32_t v : opt_.urcontrol_version) net::put_u32(r, v);
        return reply(type, r);
      }
      case kSetupOutputs: {  // [RTDE] v2: double frequency, string names -> uint8 id, string types
        std::vector<std::string> types;
        bool ok = p.size() > 8;
        double frequency = 0;
        if (p.size() >= 8) {
          frequency = net::get_f64(p.data());
          {
            std::lock_guard<std::mutex> l(mutex_);
            rtde_output_setups_.push_back(p);
          }
          const auto names = split(p.substr(8), ',');
          for (const auto& n : names) {
            const std::string t = output_type(n);
            types.push_back(t.empty() ? "NOT_FOUND" : t);
            ok = ok && !t.empty();
          }
          // The guide bounds the frequency by the controller's (125 Hz CB3, 500 Hz e-Series);
          // what it answers to one out of range is not documented: the fake makes no recipe.
          ok = ok && frequency > 0 && frequency <= max_frequency;
          if (ok) {
            s.output_recipe = s.next_recipe++;
            s.output_names = names;
            s.output_types = types;
            s.frequency = frequency;
          }
        }
        std::string r;
        // With a name NOT_FOUND no recipe is made (id 0 in the fake; the guide documents the
        // NOT_FOUND type, not the id that comes with it).
        net::put_u8(r, ok ? static_cast<std::uint8_t>(s.output_recipe) : 0);
        return reply(type, r + join(types, ','));
      }
      case kSetupInputs: {  // [RTDE] string names -> uint8 id, string types (NOT_FOUND, IN_USE)
        const auto names = split(p, ',');
        std::vector<std::string> types;
        bool ok = !p.empty();
        {
          std::lock_guard<std::mutex> l(mutex_);
          for (const auto& n : names) {
            std::string t = input_type(n);
            if (t.empty()) {
              t = "NOT_FOUND";
            } else {
              const auto owner = input_owner_.find(n);
              const bool elsewhere = std::find(opt_.rtde_inputs_in_use.begin(), opt_.rtde_inputs_in_use.end(), n) != opt_.rtde_inputs_in_use.end();
              if (elsewhere || (owner != input_owner_.end() && owner->second != s.index)) t = "IN_USE";
            }
            ok = ok && t != "NOT_FOUND" && t != "IN_USE";
            types.push_back(t);
          }
          if (ok)
            for (const auto& n : names) input_owner_[n] = s.index;
        }
        std::uint8_t id = 0;
        if (ok) {
          id = s.next_recipe++;
          s.inputs[id] = {names, types};
        }
        std::string r;
        net::put_u8(r, id);
        return reply(type, r + join(types, ','));
      }
      case kStart: {  // [RTDE] -> uint8 accepted; nothing to stream without an output recipe
        // (UniversalRobots/RTDE_Python_Client_Library issue #13: the controller needs an
        // output before synchronization starts).
        const bool ok = s.output_recipe != 0;
        if (ok && !s.started) {
          s.started = true;
          const double n = now();
          s.first_tick = s.next_tick = n;
          s.first_timestamp = std::ceil(n / cycle) * cycle;  // timestamps fall on control cycles
          s.tick = 0;
        }
        std::string r;
        net::put_u8(r, ok ? 1 : 0);
        return reply(type, r);
      }
      case kPause: {  // [RTDE] -> uint8 accepted
        s.started = false;
        std::string r;
        net::put_u8(r, 1);
        return reply(type, r);
      }
      case kDataPackage: {  // [RTDE] uint8 recipe id, then the recipe's fields
        const auto it = p.empty() ? s.inputs.end() : s.inputs.find(static_cast<std::uint8_t>(p[0]));
        std::lock_guard<std::mutex> l(mutex_);
        if (it == s.inputs.end()) {
          ++rtde_ignored_inputs_;
          return;
        }
        std::size_t off = 1;
        const auto& [names, types] = it->second;
        for (std::size_t i = 0; i < names.size(); ++i) {
          const std::size_t n = type_size(types[i]);
          if (off + n > p.size()) {
            ++rtde_ignored_inputs_;
            return;
          }
          // Kept by fake time too: read_input_*_register reads them as of its thread's clock.
          int r;
          if ((r = register_index(names[i], "input_int_register_")) >= 0) {
            in_int_[r] = static_cast<std::int32_t>(net::get_u32(p.data() + off));
            input_history_->ints[static_cast<std::size_t>(r)].write(now(), in_int_[r]);
          }
          if ((r = register_index(names[i], "input_double_register_")) >= 0) {
            in_double_[r] = net::get_f64(p.data() + off);
            input_history_->doubles[static_cast<std::size_t>(r)].write(now(), in_double_[r]);
          }
          off += n;
        }
        return;
      }
      case kTextMessage: {  // [RTDE] v2: uint8 length, message, uint8 length, source, uint8 level
        RtdeTextMessage m;
        std::size_t off = 0;
        auto str = [&](std::string& out) {
          if (off >= p.size()) return false;
          const std::size_t n = static_cast<unsigned char>(p[off++]);
          if (off + n > p.size()) return false;
          out = p.substr(off, n);
          off += n;
          return true;
        };
        if (str(m.message) && str(m.source) && off < p.size()) m.level = static_cast<std::uint8_t>(p[off]);
        std::lock_guard<std::mutex> l(mutex_);
        rtde_client_messages_.push_back(m);
        return;
      }
      default:
        return;  // recorded in rtde_requests(); not answered
    }
  };

  // One data package from the state at fake time `t`, stamped with the tick's timestamp.
  auto data_package = [&](double t, double timestamp) {
    std::string r;
    net::put_u8(r, static_cast<std::uint8_t>(s.output_recipe));
    std::lock_guard<std::mutex> l(mutex_);
    Joints q, qd, target;
    sample_locked(t, q, qd, target);
    for (const std::string& n : s.output_names) {
      int reg;
      if (n == "timestamp") net::put_f64(r, timestamp);
      else if (n == "actual_q") for (double v : q) net::put_f64(r, v);
      else if (n == "actual_qd" || n == "target_qd") for (double v : qd) net::put_f64(r, v);
      else if (n == "target_q") for (double v : target) net::put_f64(r, v);
      else if (n == "actual_TCP_pose") for (double v : detail::tcp_pose_of(q, detail::dh_table(opt_.model, e_series()), opt_.tcp_offset)) net::put_f64(r, v);
      else if (n == "actual_TCP_force") {
        const double z = detail::tcp_pose_of(q, detail::dh_table(opt_.model, e_series()), opt_.tcp_offset)[2];
        std::array<double, 6> f = opt_.tcp_force_offset;
        f[2] += opt_.contact_stiffness * std::max(0.0, opt_.contact_surface_z - z);
        for (double v : f) net::put_f64(r, v);
      }
      else if (n == "robot_mode") net::put_i32(r, static_cast<std::int32_t>(robot_mode_));
      else if (n == "safety_mode" || n == "safety_status") net::put_i32(r, static_cast<std::int32_t>(safety_mode_));
      else if (n == "runtime_state") net::put_u32(r, static_cast<std::uint32_t>(runtime_));
      else if (n == "speed_scaling") net::put_f64(r, opt_.speed_scaling);
      else if (n == "target_speed_fraction") net::put_f64(r, opt_.target_speed_fraction);
      else if ((reg = register_index(n, "output_int_register_")) >= 0) net::put_i32(r, out_int_[reg]);
      else if ((reg = register_index(n, "output_double_register_")) >= 0) net::put_f64(r, out_double_[reg]);
      else if ((reg = register_index(n, "input_int_register_")) >= 0) net::put_i32(r, in_int_[reg]);
      else if ((reg = register_index(n, "input_double_register_")) >= 0) net::put_f64(r, in_double_[reg]);
    }
    return rtde_package(kDataPackage, r);
  };

  while (!stopping) {
    if (c.reset_requested()) return c.reset();
    {
      std::lock_guard<std::mutex> l(mutex_);
      if (opt_.drop_rtde_while_playing && runtime_ == RuntimeState::Playing) return c.reset();
    }
    double wait_s = 0.01;
    if (s.started) wait_s = std::max(0.0, std::min(wait_s, s.next_tick - now()));
    const short ev = c.wait(std::chrono::milliseconds(static_cast<int>(wait_s * 1000)), !s.out.empty());
    if (ev & (POLLIN | POLLHUP | POLLERR)) {
      for (;;) {
        const long n = c.read_some(chunk, sizeof chunk);
        if (n == -2) break;
        if (n <= 0) return;  // the client left
        in.append(chunk, static_cast<std::size_t>(n));
        std::lock_guard<std::mutex> l(mutex_);
        rtde_bytes_[static_cast<std::size_t>(s.index)].append(chunk, static_cast<std::size_t>(n));
      }
      while (in.size() >= 3) {
        const std::size_t size = net::get_u16(in.data());
        if (size < 3) return c.reset();  // not RTDE: the size counts the header
        if (in.size() < size) break;
        const auto type = static_cast<std::uint8_t>(in[2]);
        const std::string payload = in.substr(3, size - 3);
        in.erase(0, size);
        {
          std::lock_guard<std::mutex> l(mutex_);
          rtde_requests_.push_back(type);
        }
        handle(type, payload);
      }
    }
    // [RTDE] "Key features": a controller short of time skips output packages and sends the
    // most recent data; the fake likewise sends one package for the ticks it overslept.
    const double n = now();
    if (s.started && n >= s.next_tick) {
      const double period = 1.0 / s.frequency;
      const auto due = static_cast<std::uint64_t>((n - s.first_tick) / period);
      s.tick = std::max(s.tick, due);
      s.out.push(data_package(n, s.first_timestamp + static_cast<double>(s.tick) * period), true);
      ++s.tick;
      s.next_tick = s.first_tick + static_cast<double>(s.tick) * period;
    }
    {
      std::lock_guard<std::mutex> l(mutex_);
      for (; s.text_sent < outgoing_text_.size(); ++s.text_sent) {
        const RtdeTextMessage& m = outgoing_text_[s.text_sent];
        std::string r;
        net::put_u8(r, static_cast<std::uint8_t>(std::min<std::size_t>(m.message.size(), 255)));
        r += m.message.substr(0, 255);
        net::put_u8(r, static_cast<std::uint8_t>(std::min<std::size_t>(m.source.size(), 255)));
        r += m.source.substr(0, 255);
        net::put_u8(r, m.level);
        s.out.push(rtde_package(kTextMessage, r), false);
      }
    }
    if (!s.out.flush(c)) return;  // the client is gone
    // A client that does not keep up is dropped, as the controller drops one (the reference
    // client's issue #6: after not reading for a while it gets "received 0 bytes").
    if (s.started && s.out.periodic_waiting() > std::max(1, static_cast<int>(std::ceil(opt_.rtde_max_backlog_s * s.frequency)))) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        ++rtde_drops_;
      }
      return c.close();
    }
  }
}

}  // namespace graspflow::arms::fakes
