// A fake UMI RT100 controller on a pseudo-terminal pair, written from the protocol documents
// (docs/references.md [RT100-IP]), not from graspflow's encoder (it includes nothing of
// plugins/arms/src): the client opens slave_path() like a real /dev/ttyUSB0.
//
//   [UvA]     the Universiteit van Amsterdam RTX course software: rtxcmds.h ("From: Using
//             intelligent peripheral communications"): command bytes, answer types, error codes;
//             ttyio.c: the start-up (toggle off, identify, GO to a restarted IP, toggle once),
//             one IP at a time on the line, the answer lengths; the command layer: deferred
//             write = (0x70, param, 0) -> 0xe0, (0x78 + ctl, lo, hi) -> 0xf0 | checksum;
//             immediate read (0x48 + ctl) -> (0x80 | checksum, lo, hi); numeric go
//             0xa0 | controller bits -> 0x00; stops 0x24..0x27 -> 0x00; general status 0x17 ->
//             (0x17, status, 0), bit 0 "task in progress"; motor status 0x10 + ctl, bits
//             0x10 relative, 0x20 force.
//   [Shearer] B. Shearer's rt100.py: IP0 has the wrist motors (2, 3), IP1 elbow 0, shoulder 1,
//             zed 2, yaw 3, gripper 4; power is allowed with "free off" 0x27; a deferred write's
//             first frame may carry the controller (0x70 + ctl) and 0xcc.
//   [iLab]    Devices/rt100: motor status bit 0 task in progress, bit 1 task complete.
//
// Model: each IP starts "restarted" (answers 0x0f to everything but GO 0x00; toggles are still
// obeyed) unless initially_restarted is false. Motors are unpowered until 0x27 reaches their
// IP; a numeric go then moves each selected motor from where it is to its NEW_POSITION at
// counts_per_second (re-targeting a moving motor), and its status says busy until it arrives.
// 0x24 / 0x25 / 0x26 stop every motor of the IP where it is. A 3-byte command whose last bytes
// do not come within frame_timeout_s is answered 0x0b (frame timeout). Unknown commands are
// answered 0x09 (command out of range), a controller the IP does not have 0x08 (selection out of
// range); every such case is also recorded in errors(), which a test expects empty.
//
// The fake's own choices, where no document says: the speed model (constant, no ramp); the
// servo error always 0; an IP's frame timeout; the answer to a command to a restarted IP.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace graspflow::arms::fakes {

struct FakeRt100Options {
  bool initially_restarted = true;
  double counts_per_second = 4000;   // motor speed towards a target
  double frame_timeout_s = 0.05;
  std::array<int, 5> ip0_start{};    // counts of IP0's controllers 0..4 at start (2, 3: the wrist)
  std::array<int, 5> ip1_start{};    // IP1: elbow, shoulder, zed, yaw, gripper
  int gripper_object_at = -1000000;  // the gripper (IP1 controller 4) stops here while closing
                                     // (moving down in counts) on an object; far away: none
  int initial_mode_bits = 0;         // motor status bits 0x10 / 0x20 at start (relative / force)
};

struct FakeRt100Frame {
  int ip;                          // the IP that executed it
  std::vector<std::uint8_t> bytes;
};

class FakeRt100 {
 public:
  explicit FakeRt100(FakeRt100Options options = {});
  ~FakeRt100();
  FakeRt100(const FakeRt100&) = delete;
  FakeRt100& operator=(const FakeRt100&) = delete;

  const std::string& slave_path() const { return slave_path_; }

  std::vector<FakeRt100Frame> frames() const;   // every complete command, in order
  std::vector<std::uint8_t> bytes() const;      // every byte received
  std::vector<std::string> errors() const;      // protocol violations seen
  int position(int ip, int ctl) const;          // counts now
  bool powered(int ip) const;
  int stops() const;                            // 0x24..0x26 received
  void clear_log();

  // Fault injection: after `n` more complete commands, answer nothing at all.
  void go_silent_after(int n);
  // The next 3-byte answer loses its last byte.
  void drop_byte_of_next_answer();

 private:
  struct Motor {
    double pos = 0, from = 0, target = 0, new_position = 0;
    double t0 = 0;
    bool moving = false;
    int mode = 0;
    int params[16] = {};
  };
  struct IpState {
    bool restarted = true, powered = false;
    Motor m[5];
    int param_selected = -1;
  };
  void run();
  void handle(const std::vector<std::uint8_t>& cmd, std::vector<std::uint8_t>& answer);
  void update(double now);
  double now() const;
  static int command_length(std::uint8_t b);

  FakeRt100Options opt_;
  int master_ = -1, slave_ = -1;
  std::string slave_path_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  IpState ip_[2];
  int current_ = 0;
  bool toggle_on_ = false;
  std::vector<FakeRt100Frame> frames_;
  std::vector<std::uint8_t> bytes_;
  std::vector<std::string> errors_;
  int stops_ = 0;
  int silent_after_ = -1;
  bool drop_byte_ = false;
  double epoch_;
};

}  // namespace graspflow::arms::fakes
