// The byte protocol of the UMI RTX / RT100 controller: two "intelligent peripherals" (IPs)
// behind one RS-232 line, 9600 baud 8N1. Sources, cited by title in docs/references.md
// ([RT100-IP]) and plugins/arms/README.md:
//
//   [UvA]      the RTX robot course software of the Universiteit van Amsterdam (A. Visser,
//              J. van Dam, C. Dik, 1991-2022): rtxcmds.h "Definition of commands and responses
//              of RTX (From: Using intelligent peripheral communications.)", the command layer
//              (rtx_read, rtx_write, rtx_go, rtx_stop, the checksum) and ttyio.c (the line
//              settings, the IP switching, the start-up sequence, 8 ms between commands, an
//              answer within 100 ms).
//   [Shearer]  B. Shearer, "UMI RT100 Robot Arm Controller" (rt100.py, 2013-2014): the motor
//              numbers, count ranges, start-up and the numeric move as run on an RT100.
//   [Wilson]   A. Wilson, "UMI-RTX-RT100" Python and Java library (2020), after [Shearer].
//   [iLab]     the iLab Neuromorphic Vision Toolkit's Devices/rt100 (L. Elazary, USC, 2007):
//              motor status bits, the wrist's differential (pitch/roll) drive.
//   [Sim]      "UMI-RT100-Simulator" README (GitHub user Rhyslan; year not stated): encoder
//              counts per mm and per degree.
//
// The line talks to one IP at a time. IP0 drives the two wrist motors (controllers 2, 3), IP1
// the elbow (0), shoulder (1), zed (2), yaw (3) and gripper (4). 0x29 ("toggle once") switches
// to the other IP for the following commands; 0x28 ("toggle off") stops the automatic
// alternation; 0x01 ("identify") is answered 0x20 + the IP number.
//
// A command is 1 or 3 bytes; an answer 1 or 3 bytes, its length given by the first byte's type
// (high nibble): 0x0_ an acknowledge (0x00) or an error (0x01..0x0F), 0x1_ a status (3 bytes:
// code, status, second byte), 0x2_ identify (1), 0x8_ an immediate read (3: 0x80 | checksum,
// value low, value high), 0xA_ an immediate write (0xA0 | checksum of the value written), 0xC0 /
// 0xE0 the first frame of a deferred read / write, 0xD_ the second frame of a deferred read (3),
// 0xF_ of a deferred write (0xF0 | checksum). Values are signed 16-bit, low byte first; the
// checksum is the XOR of their four nibbles.
//
// Where the documents disagree (noted again where it matters):
//   - the first frame of a deferred write: [UvA] sends 0x70, param, 0x00; [Shearer] and
//     [Wilson] send 0x70 + controller, param, 0xCC. Both are answered 0xE0 on their robots;
//     this encoder follows [UvA], whose table is from the IP manual.
//   - 0x18..0x1B: [UvA] sets position / force / absolute / relative mode; [Shearer] uses 0x18
//     and 0x19 as toggles ("doesn't seem to be working"). The backend reads the mode from the
//     motor status (bits 0x10 relative, 0x20 force: [UvA] and [iLab] agree) and only sends a
//     mode command when a motor is not in absolute position mode, then reads it back.
//   - flow control: [UvA], [Shearer], [Wilson] use none; [iLab] configures hardware flow
//     control. None here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "robot_model.hpp"

namespace graspflow::arms::rt100 {

enum class Ip : std::uint8_t { Ip0 = 0, Ip1 = 1 };

struct Motor {
  const char* name;
  Ip ip;
  std::uint8_t ctl;  // the controller number on its IP
};
// [UvA] motor2ip / motor2ctl, [Shearer] CTRLS.
inline constexpr Motor kElbow{"elbow", Ip::Ip1, 0};
inline constexpr Motor kShoulder{"shoulder", Ip::Ip1, 1};
inline constexpr Motor kZed{"zed", Ip::Ip1, 2};
inline constexpr Motor kYaw{"yaw", Ip::Ip1, 3};
inline constexpr Motor kGripper{"gripper", Ip::Ip1, 4};
inline constexpr Motor kWrist1{"wrist1", Ip::Ip0, 2};
inline constexpr Motor kWrist2{"wrist2", Ip::Ip0, 3};
// The six motors of the arm, in the order of ArmCounts.
inline constexpr std::array<Motor, 6> kArmMotors{kZed, kShoulder, kElbow, kYaw, kWrist1, kWrist2};

// Command bytes ([UvA] rtxcmds.h).
inline constexpr std::uint8_t kGo = 0x00;            // leave the restarted state
inline constexpr std::uint8_t kIdentify = 0x01;      // answered 0x20 + IP
inline constexpr std::uint8_t kMotorStatus = 0x10;   // + ctl; answered 0x10 + ctl, status, byte
inline constexpr std::uint8_t kGeneralStatus = 0x17; // answered 0x17, status, byte
inline constexpr std::uint8_t kModeSet = 0x18;       // + mode, ctl, 0 (3 bytes)
inline constexpr std::uint8_t kModePosition = 0, kModeForce = 1, kModeAbsolute = 2, kModeRelative = 3;
inline constexpr std::uint8_t kDeadStop = 0x24;      // stop now, motors held
inline constexpr std::uint8_t kRampStop = 0x25;
inline constexpr std::uint8_t kFreeStop = 0x26;      // motors unpowered
inline constexpr std::uint8_t kFreeOff = 0x27;       // motors powered again
inline constexpr std::uint8_t kToggleOff = 0x28;
inline constexpr std::uint8_t kToggleOnce = 0x29;
inline constexpr std::uint8_t kReadError = 0x40;     // + ctl: servo error (CP - actual)
inline constexpr std::uint8_t kReadPosition = 0x48;  // + ctl: current position
inline constexpr std::uint8_t kWritePosition = 0x58; // + ctl, lo, hi: redefine the current position
inline constexpr std::uint8_t kDeferredRead1 = 0x60, kDeferredRead2 = 0x68;
inline constexpr std::uint8_t kDeferredWrite1 = 0x70, kDeferredWrite2 = 0x78;
inline constexpr std::uint8_t kManual = 0x80;        // lo, hi: 2 bits per controller
inline constexpr std::uint8_t kNumeric = 0xA0;       // | (1 << ctl): go to NEW_POSITION

// Controller parameters of the deferred reads and writes ([UvA] data codes, [Shearer]).
enum class Param : std::uint8_t {
  CpError = 0, CurrentPosition = 1, ErrorLimit = 2, NewPosition = 3, Speed = 4, Kp = 5, Ki = 6, Kd = 7,
  DeadBand = 8, Offset = 9, MaxForce = 10, CurrentForce = 11, AccelerationTime = 12, UserRam = 13, UserIo = 14,
  ActualPosition = 15
};

// Bits of the status byte ([UvA] RESP_MASK_*, [iLab] MOTOR_STATUS).
inline constexpr std::uint8_t kStatusBusy = 0x01;       // a task (motion) in progress
inline constexpr std::uint8_t kStatusComplete = 0x02;   // motor: task complete ([iLab])
inline constexpr std::uint8_t kStatusErrorLimit = 0x04; // motor: error limit exceeded
inline constexpr std::uint8_t kStatusNoMotion = 0x08;   // motor: no movement lately ([iLab]; homing)
inline constexpr std::uint8_t kStatusRelative = 0x10;   // motor: relative mode
inline constexpr std::uint8_t kStatusForce = 0x20;      // motor: force mode

// One command frame.
struct Frame {
  std::array<std::uint8_t, 3> b{};
  std::uint8_t len = 1;
  std::string hex() const;  // "0x7a 0x70 0xfe"
};
Frame simple(std::uint8_t cmd);
Frame motor_status(std::uint8_t ctl);
Frame mode_set(std::uint8_t mode, std::uint8_t ctl);
Frame read_position(std::uint8_t ctl);
Frame read_error(std::uint8_t ctl);
Frame deferred_write1(Param p);
Frame deferred_write2(std::uint8_t ctl, std::int16_t value);
Frame numeric_go(std::uint8_t ctl_mask);  // bit i: controller i

// XOR of the four nibbles of a 16-bit value (low byte first on the wire).
std::uint8_t checksum(std::int16_t value);

// Length of the answer whose first byte is `first`: 1 or 3; 0 for a byte no answer starts with.
int answer_length(std::uint8_t first);
// "parameter out of range" for 0x05 etc.; empty for 0x00 and bytes that are no error.
std::string error_name(std::uint8_t code);

// Checks an answer and returns its value (reads) or 0. Throws BackendError naming the device
// `who`, the IP, the command and what came instead: an error code, another answer type, a bad
// checksum.
struct Answer {
  std::array<std::uint8_t, 3> b{};
  std::uint8_t len = 0;
};
void expect_ack(const std::string& who, Ip ip, const Frame& cmd, const Answer& a);
std::int16_t expect_value(const std::string& who, Ip ip, const Frame& cmd, const Answer& a);  // 0x80 / 0xD0
std::uint8_t expect_status(const std::string& who, Ip ip, const Frame& cmd, const Answer& a); // 0x1_: the status byte
void expect_deferred1(const std::string& who, Ip ip, const Frame& cmd, const Answer& a);      // 0xE0
void expect_deferred2(const std::string& who, Ip ip, const Frame& cmd, const Answer& a);      // 0xF0 | cksum

// Joints (m, rad) <-> encoder counts. counts = zero + scale * value per motor, except the wrist,
// whose two motors drive pitch and roll differentially ([iLab] setJointPosition, [Sim]):
// wrist1 = zero + pitch * s_pitch + roll * s_roll, wrist2 = zero + pitch * s_pitch - roll * s_roll.
struct Scale {
  // counts per m (zed) / per rad (shoulder, elbow, yaw, pitch, roll), in the model's joint order.
  std::array<double, 6> counts_per_unit{};
  // counts at joint value 0, per motor: zed, shoulder, elbow, yaw, wrist1, wrist2.
  std::array<double, 6> zero_counts{};
  // The documents' values: zed 0.2667 mm, shoulder 0.03422 deg, elbow 0.06844 deg, yaw
  // 0.10267 deg per count ([Sim]); pitch and roll 0.07415 deg per count of (w1 + w2) / 2 and
  // (w1 - w2) / 2 ([Sim]); zed 0 at the top of a 0.9 m column (the model's travel) counting
  // down to -3375 ([Shearer]'s range is -3554 .. 0). Signs and zeros are unverified.
  static Scale documented();
};
using ArmCounts = std::array<std::int32_t, 6>;  // zed, shoulder, elbow, yaw, wrist1, wrist2
ArmCounts to_counts(const Scale& s, const JointVector& q);
JointVector from_counts(const Scale& s, const ArmCounts& c);

}  // namespace graspflow::arms::rt100
