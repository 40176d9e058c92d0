// A loopback fake of a Universal Robots controller (CB3 or e-Series) with one simulated 6-joint
// arm, written from Universal Robots' documents, not from graspflow's client (it includes
// nothing from plugins/arms/src, and its library links nothing of graspflow):
//
//   [RTDE]      "Real-Time Data Exchange (RTDE) Guide", universal-robots.com support article
//               22229 (https://www.universal-robots.com/articles/ur/interface-communication/
//               real-time-data-exchange-rtde-guide/) and the RTDE page of the e-Series manual
//               (https://www.universal-robots.com/manuals/EN/HTML/SW10_10/Content/Prod-RTDE/
//               Real_Time_Data_Exchange_RTDE.htm); field types as listed there (and as
//               UniversalRobots/Universal_Robots_Client_Library, written on UR's behalf, lists
//               them in src/rtde/data_package.cpp); UR's reference client
//               UniversalRobots/RTDE_Python_Client_Library (rtde/rtde.py, rtde/serialize.py).
//   [DASH]      "Dashboard Server CB-Series, port 29999" (support article 15690) and
//               "Dashboard Server e-Series, port 29999" (support article 42728); the answers
//               and the versions that have each command as Universal_Robots_Client_Library
//               src/ur/dashboard_client_implementation_g5.cpp lists them.
//   [URSCRIPT]  "The URScript Programming Language" manual (e-Series / CB3 editions): the
//               language subset listed in fake_urscript.hpp, by the manual's sections; the thread
//               scheduler in fake_urscript_run.hpp ("Thread scheduling"); servoj, stopj, sleep,
//               sync, textmsg, read_input_integer_register, read_input_float_register.
//   [SECONDARY] "Use the Primary, Secondary, and Realtime Interface to send URScript commands"
//               (docs.universal-robots.com/tutorials): a program is sent as "def name(): ...
//               end", or as a single line.
//   [REMOTE]    e-Series manual "Remote Control" and Universal_Robots_ROS2_Driver
//               doc/operation_modes.rst: on PolyScope 5 script code sent over the network is
//               only executed in remote control mode.
//   [PRIMARY]   "Primary and Secondary Interfaces" (docs.universal-robots.com/tutorials/
//               communication-protocol-tutorials/primary-secondary-guide.html), the e-Series
//               manual's "Client Interfaces" pages (Robot Software 5.x message formatting) and
//               the "Client Interface" specification spreadsheet (Client_Interfaces V3.14 and
//               V5.9: message types and sources); the robot messages' fields as
//               Universal_Robots_Client_Library parses them (src/primary/robot_message/*.cpp,
//               primary_parser.h) and as its tests record URSim sending them
//               (tests/test_primary_parser.cpp, tests/test_primary_client.cpp).
//
// Four listeners on 127.0.0.1, ephemeral ports: script_port() (like 30002, the secondary
// interface), rtde_port() (like 30004), dashboard_port() (like 29999), primary_port() (like
// 30001). Every connection is served on its own thread, several at once, and everything each one
// received on the first three is kept.
//
// ## RTDE (protocol version 2)
// Packages are [uint16 size incl. the 3-byte header][uint8 type][payload], big-endian.
//   'V' request protocol version: uint16 version -> uint8 accepted (1/0); only the versions in
//       FakeUrOptions::rtde_protocol_versions are accepted (default {2}: the fake speaks v2 only).
//   'v' get URControl version -> 4 x uint32 major, minor, bugfix, build.
//   'O' setup outputs: double frequency + comma-separated names -> uint8 recipe id +
//       comma-separated types, NOT_FOUND for an unknown name.
//   'I' setup inputs: comma-separated names -> uint8 recipe id + types, NOT_FOUND for an unknown
//       name, IN_USE for an input another connection (or FakeUrOptions::rtde_inputs_in_use) holds.
//   'S' start -> uint8 accepted; 0 without a valid output recipe.   'P' pause -> uint8 accepted.
//   'U' data: streamed to the client at the negotiated frequency, [recipe id][fields in recipe
//       order]; a client's 'U' for one of its input recipes writes the input registers.
//   'M' text message (v2: uint8 length, message, uint8 length, source, uint8 level): sent to the
//       client by send_rtde_text_message(); the client's are recorded.
// Outputs: timestamp DOUBLE, target_q / target_qd / actual_q / actual_qd / actual_TCP_pose
// VECTOR6D, robot_mode / safety_mode / safety_status INT32, runtime_state UINT32,
// speed_scaling / target_speed_fraction DOUBLE, output_int_register_0..47 INT32,
// output_double_register_0..47 DOUBLE, input_int_register_0..47 INT32 and
// input_double_register_0..47 DOUBLE (inputs read back). Inputs: input_int_register_0..47 INT32,
// input_double_register_0..47 DOUBLE.
// A client that stops reading is dropped: once more than rtde_max_backlog_s worth of data
// packages wait in the fake (packages the kernel would not take; the fake pins its socket send
// buffer small so that the backlog shows up there and not in kernel buffers; the client's own
// receive buffer, ~128 KB by default on Linux, still comes on top), the fake closes the
// connection (FIN after what the kernel holds) and counts it in rtde_drops().
//
// ## Dashboard
// On connect "Connected: Universal Robots Dashboard Server\n"; then one answer line per command
// line: robotmode "Robotmode: RUNNING", safetymode "Safetymode: NORMAL", safetystatus
// "Safetystatus: NORMAL" (e-Series), programState "STOPPED <program>" / "PLAYING <program>",
// "is in remote control" "true"/"false" (e-Series), "get robot model" (model), "get serial number"
// (serial), PolyscopeVersion "URSoftware <version> (<date>)", running "Program running: true",
// "get loaded program", stop "Stopped" (stops a running program), "power on" "Powering on",
// "power off" "Powering off", "brake release" "Brake releasing", "unlock protective stop"
// "Protective stop releasing", "close safety popup" "closing safety popup", quit "Disconnected"
// (then closes). Anything else (and the e-Series-only commands on a CB3):
// "could not understand: '<line>'".
//
// ## Script port
// A program is "def name():" ... a line "end" (the controller runs a program once all of it
// arrived); a line outside a def is a one-line program. The fake runs a small, honest subset of
// URScript (fake_urscript.hpp lists it with the manual's sections): assignments (global / local),
// if / elif / else, while, break / continue, threads (thread ... end, run, kill, join), halt,
// return, numbers, True / False, strings, lists, arithmetic, comparisons, and / or / xor / not, and
// the builtins servoj(q, a, v, t, lookahead_time, gain) (moves the joints linearly to q over t
// seconds and blocks for t; default t 0.008 s on CB3, 0.002 s on e-Series), stopj(a) (decelerates
// every joint at a rad/s^2 to rest, from the speed the arm has), sleep(t), sync() (one frame:
// 0.008 s on CB3, 0.002 s on e-Series), textmsg(s1, s2) (recorded, concatenated),
// read_input_integer_register(n) / read_input_float_register(n) (what the RTDE inputs
// input_int_register_n / input_double_register_n wrote by then). The main program and its threads
// run in real time, frame by frame (the scheduler is described in fake_urscript_run.hpp). Any
// other statement (a call of any other function, a def of the program's own) is recorded in
// ProgramRecord::unsupported and skipped; a program that does not parse is refused (refusal says
// why); a runtime error (a type error, an undefined variable, a thread that loops without using
// physical time) stops the program (ProgramRecord::error). `halt` stops it too (halted). While a
// program runs runtime_state is PLAYING (2), else STOPPED (1). A new program replaces the running
// one. A program is refused (not run, nothing sent back) on an e-Series in local control, when
// the robot mode is not RUNNING or the safety mode is neither NORMAL nor REDUCED.
//
// ## Primary interface
// Packages are [int32 size incl. the 5-byte header][uint8 type][payload], big-endian. To every
// client, in this order:
//   on connect, ROBOT_MESSAGE (20) VERSION: uint64 timestamp, int8 source -2 (ROBOTINTERFACE),
//       uint8 3, int8 project name size, "URControl", uint8 major, uint8 minor, int32 bugfix,
//       int32 build (the 'v' answer's numbers), the build date to the end of the package;
//   every 0.1 s ("10 Hz"), ROBOT_STATE (16) with one sub-package, ROBOT_MODE_DATA: uint32 size
//       47, uint8 0, uint64 timestamp, bool isRealRobotConnected, isRealRobotEnabled,
//       isRobotPowerOn (robot mode POWER_ON, IDLE, BACKDRIVE or RUNNING), isEmergencyStopped
//       (safety mode SYSTEM / ROBOT_EMERGENCY_STOP), isProtectiveStopped (PROTECTIVE_STOP),
//       isProgramRunning (runtime_state PLAYING), isProgramPaused, uint8 robotMode (RobotMode),
//       uint8 controlMode 0 (position), double targetSpeedFraction, speedScaling (the options),
//       targetSpeedFractionLimit 1.0, uint8 reserved 0: the layout of CB3 3.5+ and e-Series 5.x
//       (the fake's 3.15 and 5.11 both);
//   ROBOT_MESSAGEs, as they happen, to the clients connected then (from after their VERSION):
//       TEXT (0) for each textmsg a program runs: uint64 timestamp, int8 source -3, uint8 0, the
//       text (s1 and s2 concatenated) to the end;
//       RUNTIME_EXCEPTION (10) when a runtime error stops a program, and when a program is refused
//       for a syntax error (URSim reports compile errors so, URCL's test_primary_client.cpp):
//       uint64 timestamp, int8 source -3 (RTMACHINE), uint8 10, int32 line, int32 column, the
//       text to the end (ProgramRecord::error, or the refusal). The line is 1-based in the
//       program as sent ("def" is line 1); the column is 1-based, where the statement on that
//       line starts (URSim gives column 3 for "  calldoesntexist()"); both are also in
//       ProgramRecord::error_line / error_column; 0 / 0 for an error no statement made.
// What a client sends is read and discarded. A client that stops reading is dropped as on RTDE:
// once more than primary_max_backlog_s of robot states wait in the fake (its socket send buffer
// pinned to primary_send_buffer), the fake closes it and counts it in primary_drops().
// Left out: every other sub-package (JOINT_DATA, CARTESIAN_INFO, MASTERBOARD_DATA, KINEMATICS_INFO,
// CONFIGURATION_DATA, ...) and message (KEY PROGRAM_XXX_STARTED / STOPPED, SAFETY_MODE, ERROR_CODE,
// PROGRAM_STATE_MESSAGE, ...); scripts sent to the primary port are not run (send them to
// script_port()); no read-only port (30011); a program refused for any other reason than a
// syntax error reports nothing.
//
// ## The fake's own choices, where no document says
// - recipe id 0 (no recipe) when a name is NOT_FOUND / IN_USE or the frequency is out of range;
// - the backlog bound: the controller's is not published (a client that stopped reading for
//   ~10 s was dropped: UniversalRobots/RTDE_Python_Client_Library issue #6), hence configurable;
// - "could not understand: '<line>'" for an unknown command; the date in PolyscopeVersion;
// - a refused program gets no answer on the wire; programState says PLAYING <loaded_program>
//   while a script-port program runs;
// - the secondary interface's own robot-state messages are not sent to the script client;
// - primary timestamps: microseconds on the fake's clock (the documents give the type, uint64,
//   not the unit); the VERSION build date "01-01-2024, 00:00:00"; source -3 (RTMACHINE) for a
//   textmsg's TEXT (URCL's URSim test shows the message, not its source); the RUNTIME_EXCEPTION's
//   text is the fake's own wording (URSim's is a code such as "compile_error_name_not_found:x:");
//   isRealRobotConnected / Enabled true (a simulated arm, as URSim reports its own);
// - the primary backlog bound (as RTDE's: the controller's is not published).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace graspflow::arms::fakes {

namespace net {
class Connection;
class Listener;
}  // namespace net
namespace detail {
struct Program;
struct InputHistory;
}  // namespace detail

using Joints = std::array<double, 6>;

enum class Series { CB3, ESeries };

// [RTDE] robot_mode values; the dashboard prints the names (Robotmode: RUNNING).
enum class RobotMode : std::int32_t {
  NoController = -1,
  Disconnected = 0,
  ConfirmSafety = 1,
  Booting = 2,
  PowerOff = 3,
  PowerOn = 4,
  Idle = 5,
  Backdrive = 6,
  Running = 7,
  UpdatingFirmware = 8,
};

// [RTDE] safety_mode / safety_status values; the dashboard prints the names.
enum class SafetyMode : std::int32_t {
  Normal = 1,
  Reduced = 2,
  ProtectiveStop = 3,
  Recovery = 4,
  SafeguardStop = 5,
  SystemEmergencyStop = 6,
  RobotEmergencyStop = 7,
  Violation = 8,
  Fault = 9,
  ValidateJointId = 10,
  UndefinedSafetyMode = 11,
  AutomaticModeSafeguardStop = 12,
  SystemThreePositionEnablingStop = 13,
};

// [RTDE] runtime_state values.
enum class RuntimeState : std::uint32_t { Stopping = 0, Stopped = 1, Playing = 2, Pausing = 3, Paused = 4, Resuming = 5 };

const char* name(RobotMode m);   // "RUNNING", "POWER_OFF", ...
const char* name(SafetyMode m);  // "NORMAL", "PROTECTIVE_STOP", ...

struct FakeUrOptions {
  // --- the robot
  Series series = Series::ESeries;
  // "get robot model" answers this; with the series it picks UR's DH table for actual_TCP_pose
  // ("UR3", "UR5", "UR10", "UR16"; the e-Series tables for an e-Series).
  std::string model = "UR5";
  std::string serial = "20185500001";
  // 'v' answer and PolyscopeVersion; zeros: 5.11.1.108318 (e-Series) or 3.15.7.106331 (CB3).
  std::array<std::uint32_t, 4> urcontrol_version{};
  bool remote_control = true;  // e-Series: local control (false) refuses programs
  RobotMode robot_mode = RobotMode::Running;
  SafetyMode safety_mode = SafetyMode::Normal;
  std::string loaded_program = "<unnamed>";  // programState / "get loaded program"
  Joints initial_q{};
  std::array<double, 3> tcp_offset{};  // m, flange -> TCP in the flange frame (actual_TCP_pose)
  double speed_scaling = 1.0, target_speed_fraction = 1.0;
  // actual_TCP_force ([RTDE]: "generalized forces in the TCP", N and Nm): the sensor's offset
  // (a payload not configured, drift) plus, with a surface set, its push on a tool pressed into
  // it: a horizontal surface at base z = contact_surface_z pushing up with contact_stiffness N/m
  // times the TCP's depth below it. The arm is not held back (the fake has no physics); a
  // client sees the force grow as the tool goes deeper.
  std::array<double, 6> tcp_force_offset{};
  double contact_surface_z = -1e9;  // m; below the workspace: no surface
  double contact_stiffness = 20000;  // N/m

  // --- RTDE
  std::vector<std::uint16_t> rtde_protocol_versions = {2};
  double rtde_max_backlog_s = 0.5;  // drop a client with more unsent data packages than this
  int rtde_send_buffer = 4096;      // SO_SNDBUF of the fake's RTDE sockets (see above)
  std::vector<std::string> rtde_inputs_in_use;  // held elsewhere (a fieldbus, a URCap): IN_USE
  bool drop_rtde_while_playing = false;         // RST every RTDE connection while a program plays

  // --- script port
  long drop_script_after_bytes = -1;  // RST a script connection once it delivered this many bytes
  // Entered while a program plays, safety_event_after_s after it started; anything but NORMAL /
  // REDUCED stops the program and the arm where it is (e.g. ProtectiveStop).
  SafetyMode safety_mode_while_playing = SafetyMode::Normal;
  double safety_event_after_s = 0.1;

  // --- primary interface
  double primary_max_backlog_s = 0.5;  // drop a client with more unsent robot states than this
  int primary_send_buffer = 4096;      // SO_SNDBUF of the fake's primary sockets (as RTDE's)
  // A thread that runs more statements than this without using physical time (sync(), sleep, a
  // motion) is a runtime error: [URSCRIPT] "Thread scheduling" warns of such a loop.
  long script_statements_per_frame = 20000;
};

// One program the script port received, complete ("def ... end" or one line).
struct ProgramRecord {
  enum class Outcome { Queued, Running, Completed, Replaced, Stopped, Refused };
  std::string name;  // the def's name; "" for a one-line program
  std::string text;  // as received
  Outcome outcome = Outcome::Queued;
  std::string refusal;                   // why it was refused (a syntax error says its line)
  std::vector<std::string> textmsgs;     // each textmsg run: its arguments' text, concatenated
  std::vector<std::string> unsupported;  // statements the fake does not execute (first line, trimmed)
  int servoj_count = 0;                  // servoj calls run
  std::string error;                     // the runtime error that stopped it ("" if none)
  // Where that runtime error, or the syntax error a refusal names, is: the 1-based line in text
  // and the 1-based column where the statement on that line starts; 0 / 0 for none, and for an
  // error that is no statement's (every thread waits in join). The primary interface sends them.
  int error_line = 0, error_column = 0;
  bool halted = false;                   // a `halt` ended it (outcome Stopped)
  // Motion commands that cut into another thread's motion while that thread still waited for
  // it (the arm follows the newest command; see fake_urscript_run.hpp).
  int motion_takeovers = 0;
  // When it ended (stopped, replaced, halted, completed), on the fake's clock (time()); -1 while
  // queued or running, and for a refused program.
  double ended_at = -1;
};

struct RtdeTextMessage {
  std::string message, source;
  std::uint8_t level = 0;
};

class FakeUrController {
 public:
  explicit FakeUrController(FakeUrOptions options = {});
  ~FakeUrController();
  FakeUrController(const FakeUrController&) = delete;
  FakeUrController& operator=(const FakeUrController&) = delete;

  std::uint16_t script_port() const;
  std::uint16_t rtde_port() const;
  std::uint16_t dashboard_port() const;
  std::uint16_t primary_port() const;

  // --- the simulated arm (now)
  double time() const;      // the fake's clock, s since construction (RTDE's timestamp)
  Joints q() const;         // actual_q
  Joints qd() const;        // actual_qd
  Joints target_q() const;  // target_q
  RuntimeState runtime_state() const;
  RobotMode robot_mode() const;
  SafetyMode safety_mode() const;
  bool remote_control() const;
  std::array<double, 6> tcp_pose() const;  // actual_TCP_pose: x, y, z, rx, ry, rz (rotation vector)

  // --- changing the controller from the test (thread-safe)
  void set_robot_mode(RobotMode m);
  void set_safety_mode(SafetyMode m);  // anything but NORMAL/REDUCED stops a running program
  void set_remote_control(bool on);
  void set_output_int_register(int n, std::int32_t v);
  void set_output_double_register(int n, double v);
  void send_rtde_text_message(const std::string& message, const std::string& source = "fake", std::uint8_t level = 3);

  // --- what arrived
  std::int32_t input_int_register(int n) const;
  double input_double_register(int n) const;
  std::vector<std::string> script_connections() const;  // bytes received, one entry per connection
  int script_connection_count() const;
  std::vector<ProgramRecord> programs() const;          // complete programs, in arrival order
  std::vector<std::string> rtde_connections() const;    // bytes received, one entry per connection
  std::vector<std::uint8_t> rtde_requests() const;      // package types received, all connections
  std::vector<std::string> rtde_output_setups() const;  // 'O' payloads (frequency + names)
  std::vector<RtdeTextMessage> rtde_client_messages() const;
  int rtde_connection_count() const;
  int rtde_drops() const;          // connections dropped for not reading
  int rtde_ignored_inputs() const;  // 'U' packages from a client with an unknown recipe id
  std::vector<std::string> dashboard_commands() const;     // lines, without the newline
  std::vector<std::string> dashboard_connections() const;  // bytes received per connection
  int primary_connection_count() const;
  int primary_drops() const;  // primary clients dropped for not reading

 private:
  struct Segment;
  struct RtdeSession;

  void serve_script(net::Connection& c, const std::atomic<bool>& stopping);
  void serve_rtde(net::Connection& c, const std::atomic<bool>& stopping);
  void serve_dashboard(net::Connection& c, const std::atomic<bool>& stopping);
  void serve_primary(net::Connection& c, const std::atomic<bool>& stopping);
  // The primary interface's packages (fake_primary.cpp); called with mutex_ held.
  std::string primary_version_locked() const;
  std::string primary_state_locked(double t) const;
  void primary_message_locked(std::int8_t source, std::uint8_t type, const std::string& body);
  void primary_text_locked(const std::string& text);
  void primary_runtime_exception_locked(int line, int column, const std::string& text);
  std::string dashboard_answer(const std::string& line, bool& quit);
  void submit_program(const std::string& name, const std::string& text);
  void executor_loop();
  void run_program(std::unique_lock<std::mutex>& l, std::size_t index, std::uint64_t generation);
  bool wait_until_locked(std::unique_lock<std::mutex>& l, double t, std::uint64_t generation);
  void hold_here_locked(double now);
  void stop_program_locked(ProgramRecord::Outcome why);
  void sample_locked(double t, Joints& q, Joints& qd, Joints& target) const;
  double now() const;
  bool e_series() const { return opt_.series == Series::ESeries; }

  FakeUrOptions opt_;
  const double t0_;  // steady-clock seconds at construction: RTDE timestamp 0
  mutable std::mutex mutex_;
  std::condition_variable cv_;

  // the arm: one motion segment at a time (hold, linear servoj, stopj deceleration)
  std::unique_ptr<Segment> segment_;
  RuntimeState runtime_ = RuntimeState::Stopped;
  RobotMode robot_mode_;
  SafetyMode safety_mode_;
  bool remote_control_;
  std::array<std::int32_t, 48> in_int_{}, out_int_{};
  std::array<double, 48> in_double_{}, out_double_{};
  std::unique_ptr<detail::InputHistory> input_history_;  // the input registers by fake time

  // programs
  std::vector<ProgramRecord> programs_;
  std::vector<std::shared_ptr<const detail::Program>> parsed_;  // same index as programs_ (null: refused)
  std::deque<std::size_t> pending_;               // submitted, not started (only the newest runs)
  long current_ = -1;                              // index of the running program
  std::uint64_t generation_ = 0;                   // bumped when the running program is ended early
  double program_start_ = 0;
  bool stopping_ = false;
  std::thread executor_;

  // records
  std::vector<std::string> script_bytes_, rtde_bytes_, dashboard_bytes_;
  std::vector<std::uint8_t> rtde_requests_;
  std::vector<std::string> rtde_output_setups_;
  std::vector<RtdeTextMessage> rtde_client_messages_;
  std::vector<std::string> dashboard_lines_;
  std::map<std::string, int> input_owner_;    // input name -> RTDE connection holding it
  std::vector<RtdeTextMessage> outgoing_text_;  // send_rtde_text_message(), in order
  int rtde_drops_ = 0, rtde_ignored_inputs_ = 0;
  std::vector<std::string> primary_messages_;  // ROBOT_MESSAGE packages, encoded, in order
  int primary_clients_ = 0, primary_drops_ = 0;

  std::unique_ptr<net::Listener> script_, rtde_, dashboard_, primary_;
};

}  // namespace graspflow::arms::fakes
