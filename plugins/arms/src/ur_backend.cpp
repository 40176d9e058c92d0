#include "ur_backend.hpp"

#include <chrono>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "tcp.hpp"

namespace graspflow::arms {

namespace {
using Clock = std::chrono::steady_clock;
// How long a program that ended early waits for the controller's word on why (primary interface).
constexpr double kMessageWait = 0.25;
Clock::time_point after(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

namespace {
// "ur5e" -> "UR5": what the dashboard's "get robot model" answers; e-Series from the version.
std::string dashboard_model(const std::string& model) {
  std::string m = model;
  if (!m.empty() && m.back() == 'e') m.pop_back();
  for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return m;
}
bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace

UrArm::UrArm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, UrConfig config)
    : ArmBackend(std::move(guard), std::move(ik)), cfg_(std::move(config)) {
  if (cfg_.host.empty()) throw BackendError("ur backend: no controller host given");
  if (model().dof() != 6) throw BackendError("ur backend: the robot model must have 6 joints");
  // One heartbeat per state package: the watchdog must allow a few of them to be late.
  if (cfg_.watchdog_register >= 0 && cfg_.watchdog_timeout < 3.0 / cfg_.rtde_frequency)
    throw BackendError("ur backend: watchdog_timeout " + std::to_string(cfg_.watchdog_timeout) +
                       " s is under three heartbeats at rtde_frequency " + std::to_string(cfg_.rtde_frequency) +
                       " Hz; raise one of them");
  rtde_ = std::make_unique<rtde::Client>(cfg_.host, cfg_.rtde_port, cfg_.rtde_frequency, cfg_.connect_timeout,
                                         cfg_.watchdog_register);
  const rtde::Version& v = rtde_->version();
  if (cfg_.watchdog_register >= 0) {
    // sync() takes one controller cycle: 8 ms on a CB3, 2 ms on an e-Series.
    const double cycle = v.e_series() ? 0.002 : 0.008;
    cfg_.servo.watchdog_register = cfg_.watchdog_register;
    cfg_.servo.watchdog_cycles = std::max(2, static_cast<int>(std::lround(cfg_.watchdog_timeout / cycle)));
  }
  const std::string who = "UR controller at " + cfg_.host + " (software " + v.str() + ")";
  const rtde::State s = rtde_->latest(0, cfg_.connect_timeout);
  if (s.robot_mode != rtde::kRobotModeRunning)
    throw BackendError(who + " is not ready for motion: robot mode " + rtde::robot_mode_name(s.robot_mode) +
                       "; power it on and release the brakes");
  if (!rtde::safety_mode_ok(s.safety_mode))
    throw BackendError(who + " reports safety mode " + rtde::safety_mode_name(s.safety_mode) +
                       "; clear it on the teach pendant first");
  const bool wants_e = !model().name.empty() && model().name.back() == 'e';
  if (cfg_.check_model && wants_e != v.e_series())
    throw BackendError(who + " is " + (v.e_series() ? "an e-Series" : "a CB3") + " controller, but the arm is configured as '" +
                       model().name + "'");
  if (cfg_.primary_port != 0) {
    try {
      primary_ = std::make_unique<primary::Monitor>(cfg_.host, cfg_.primary_port, cfg_.connect_timeout);
    } catch (const BackendError& e) {
      throw BackendError(who + ": no primary interface (" + e.what() +
                         "); it reports the controller's errors: open port " + std::to_string(cfg_.primary_port) +
                         " or set primary_port: 0");
    }
  }
  if (!cfg_.use_dashboard) return;
  dashboard_ = std::make_unique<TcpConnection>(cfg_.host, cfg_.dashboard_port, cfg_.connect_timeout);
  dashboard_->read_line(cfg_.io_timeout);  // "Connected: Universal Robots Dashboard Server"
  if (v.e_series()) {
    // e-Series refuses programs on the secondary interface unless in remote control.
    const std::string remote = dashboard("is in remote control");
    if (remote != "true")
      throw BackendError(who + " is in local control ('" + remote +
                         "'): switch it to remote control on the teach pendant to run programs from this PC");
  }
  const std::string mode = dashboard("robotmode");
  if (mode != "Robotmode: RUNNING")
    throw BackendError(who + " is not ready for motion ('" + mode + "'); power it on and release the brakes");
  const std::string program = dashboard("programState");
  if (!starts_with(program, "STOPPED")) {
    if (!cfg_.take_over)
      throw BackendError(who + " is running a program ('" + program +
                         "'): stop it, or set take_over: true to stop it from here");
    dashboard("stop");
  }
  if (cfg_.check_model) {
    const std::string answer = dashboard("get robot model");
    const std::string want = dashboard_model(model().name);
    // Older CB3 software does not know the command; then the version check above is all there is.
    const bool known = !starts_with(answer, "could not understand");
    if (known && answer != want)
      throw BackendError(who + " is a " + answer + ", but the arm is configured as '" + model().name + "'");
  }
}

UrArm::~UrArm() = default;

std::string UrArm::dashboard(const std::string& command) {
  dashboard_->write_all(command + "\n", cfg_.io_timeout);
  return dashboard_->read_line(cfg_.io_timeout);
}

JointState UrArm::joint_state() {
  const rtde::State s = rtde_->latest(cfg_.state_max_age, cfg_.io_timeout);
  JointState js;
  js.q = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.q.data());
  js.qd = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.qd.data());
  js.moving = s.runtime_state == rtde::kPlaying;
  return js;
}

bool UrArm::can_stop_at_contact() const { return rtde_ && rtde_->streams("actual_TCP_force"); }

void UrArm::send_guarded_trajectory(const JointTrajectory& traj, const ContactStop& contact) {
  const rtde::State s = rtde_->latest(cfg_.state_max_age, cfg_.io_timeout);
  send_trajectory(traj);
  contact_ = contact;
  std::copy(s.tcp_force.begin(), s.tcp_force.begin() + 3, force_zero_.begin());
}

void UrArm::send_trajectory(const JointTrajectory& traj) {
  contact_ = {};
  blocked_ = false;
  const std::string name = "graspflow_motion_" + std::to_string(programs_ + 1);
  const std::string program = motion_program(traj, name, cfg_.servo);
  program_lines_ = static_cast<int>(std::count(program.begin(), program.end(), '\n'));
  script_.reset();
  script_ = std::make_unique<TcpConnection>(cfg_.host, cfg_.script_port, cfg_.connect_timeout);
  std::size_t written = 0;
  sent_at_ = Clock::now();
  ++programs_;  // counted from the first byte on: a failed program is never sent again
  try {
    script_->write_all(program.data(), program.size(), cfg_.io_timeout, &written);
  } catch (const BackendError& e) {
    throw BackendError("connection to the UR controller lost while sending program " + name + " (" +
                       std::to_string(written) + " of " + std::to_string(program.size()) + " bytes written): " +
                       e.what() + "; the arm was stopped and nothing is resent");
  }
  goal_ = traj.q.back();
}

bool UrArm::do_wait_motion(double timeout_s, const Interrupt& interrupt) {
  if (!script_) return true;
  const std::string name = "graspflow_motion_" + std::to_string(programs_);
  // What the controller said since the program was sent (primary interface: the newest three),
  // else its last RTDE text message.
  auto with_messages = [&](std::string why) {
    std::vector<std::string> said;
    if (primary_)
      for (const primary::Message& m : primary_->since(sent_at_)) said.push_back(m.str());
    if (said.size() > 3) said.erase(said.begin(), said.end() - 3);
    const auto rtde_messages = rtde_->messages();
    if (said.empty() && !rtde_messages.empty()) said.push_back(rtde_messages.back());
    for (std::size_t i = 0; i < said.size(); ++i) why += (i == 0 ? " (controller: " : "; ") + said[i];
    return said.empty() ? why : why + ")";
  };
  // Compiling a long program takes the controller longer before it plays.
  const double start_timeout = cfg_.start_timeout + 0.001 * static_cast<double>(program_lines_);
  const auto start = Clock::now(), start_deadline = after(start_timeout);
  bool seen_playing = false;
  // Program time: wall time times the controller's speed scaling, so a speed slider at 10 %
  // gives the motion ten times as long before it times out.
  double program_time = 0;
  ContactWatch watch{contact_};
  auto last = Clock::now();
  for (;;) {
    if (interrupt && interrupt()) return false;  // the caller stops the arm
    if (!script_->drain_alive())
      throw BackendError(with_messages("connection to the UR controller (" + script_->endpoint() + ") dropped during program " +
                                       name + "; the arm was stopped and nothing is resent"));
    rtde::State s;
    try {
      s = rtde_->next(last, cfg_.io_timeout);
    } catch (const BackendError& e) {
      throw BackendError(std::string("lost the UR state stream during program ") + name + ": " + e.what() +
                         "; the arm was stopped");
    }
    if (primary_)
      if (const auto ex = primary_->runtime_exception_since(sent_at_))
        throw BackendError("the UR controller stopped program " + name + ": " + ex->str() + "; the arm was stopped");
    const double dt = std::chrono::duration<double>(s.received - last).count();
    program_time += dt * std::max(0.0, s.speed_scaling);
    last = s.received;
    if (contact_.enabled() && seen_playing) {
      const double f = std::hypot(s.tcp_force[0] - force_zero_[0], s.tcp_force[1] - force_zero_[1], s.tcp_force[2] - force_zero_[2]);
      if (watch.press(f, dt)) {
        stop();  // replaces the program with a stopj; the arm decelerates where it is
        // Until it is at rest (the next motion is planned from where it stands).
        const auto rest_deadline = after(cfg_.io_timeout);
        for (;;) {
          const rtde::State r = rtde_->next(last, cfg_.io_timeout);
          last = r.received;
          const JointVector qd = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(r.qd.data());
          if (r.runtime_state != rtde::kPlaying && qd.cwiseAbs().maxCoeff() < 1e-3) break;
          if (Clock::now() > rest_deadline)
            throw BackendError("program " + name + " was stopped at contact, but the arm did not come to rest within " +
                               std::to_string(cfg_.io_timeout) + " s");
        }
        blocked_ = true;
        return true;
      }
    }
    if (!rtde::safety_mode_ok(s.safety_mode))
      throw BackendError(with_messages("UR controller reports safety mode " + rtde::safety_mode_name(s.safety_mode) +
                                       " during program " + name + " (protective or emergency stop)"));
    const JointVector q = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(s.q.data());
    const bool at_goal = (q - goal_).cwiseAbs().maxCoeff() <= cfg_.goal_tolerance;
    if (s.runtime_state == rtde::kPlaying) seen_playing = true;
    if (s.runtime_state == rtde::kStopped && (seen_playing || at_goal)) {
      if (!at_goal) {
        if (primary_) {
          primary_->wait_since(sent_at_, kMessageWait);
          if (const auto ex = primary_->runtime_exception_since(sent_at_))
            throw BackendError("the UR controller stopped program " + name + ": " + ex->str() + "; the arm was stopped");
        }
        throw BackendError(with_messages("program " + name + " ended " + std::to_string((q - goal_).cwiseAbs().maxCoeff()) +
                                         " rad away from its goal"));
      }
      script_.reset();
      return true;
    }
    if (!seen_playing && Clock::now() > start_deadline)
      throw BackendError(with_messages("the UR controller did not start program " + name + " within " +
                                       std::to_string(start_timeout) + " s"));
    if (program_time > timeout_s)
      throw BackendError(with_messages("program " + name + " still running after " +
                                       std::to_string(std::chrono::duration<double>(Clock::now() - start).count()) +
                                       " s (" + std::to_string(program_time) + " s of program time at the controller's speed scaling)"));
  }
}

void UrArm::stop() noexcept {
  // Each step on its own: one failing link must not keep the others from stopping the arm.
  script_.reset();
  try {
    TcpConnection c(cfg_.host, cfg_.script_port, cfg_.connect_timeout);
    c.write_all(stop_program(cfg_.servo.stop_deceleration), cfg_.io_timeout);
  } catch (...) {
  }
  if (dashboard_) {
    try {
      dashboard("stop");
    } catch (...) {
    }
  }
}

}  // namespace graspflow::arms
