#include "rt100_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace graspflow::arms {

namespace {
using Clock = std::chrono::steady_clock;
using rt100::Answer;
using rt100::Frame;
using rt100::Ip;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, s)));
}
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
std::string ip_name(Ip ip) { return ip == Ip::Ip0 ? "IP0" : "IP1"; }
std::string command_name(std::uint8_t c) {
  switch (c) {
    case rt100::kGo: return " (go)";
    case rt100::kIdentify: return " (identify)";
    case rt100::kToggleOff: return " (toggle off)";
    case rt100::kToggleOnce: return " (toggle once)";
    case rt100::kDeadStop: return " (dead stop)";
    case rt100::kFreeOff: return " (motors on)";
    case rt100::kGeneralStatus: return " (general status)";
    default: return "";
  }
}
bool restarted(std::uint8_t b) { return b == 0x0e || b == 0x0f; }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Link

Rt100Link::Rt100Link(Rt100LinkConfig config)
    : cfg_(std::move(config)), who_("RT100 controller on " + cfg_.device), port_(cfg_.device, cfg_.baud) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  port_.flush_input();
  // [UvA] rtx_init_comms: which IP answers is not known at power-on; an IP that was restarted
  // answers 0x0e / 0x0f until it gets GO.
  auto identify = [&]() -> int {
    Answer a = raw(rt100::simple(rt100::kToggleOff), false);
    if (a.len != 1 || (a.b[0] != 0 && !restarted(a.b[0]))) fail("unexpected answer to toggle off during start-up");
    a = raw(rt100::simple(rt100::kIdentify), false);
    if (a.len == 1 && restarted(a.b[0])) {
      a = raw(rt100::simple(rt100::kGo), false);
      if (a.len != 1 || a.b[0] != 0) fail("a restarted IP did not acknowledge GO");
      a = raw(rt100::simple(rt100::kIdentify), false);
    }
    if (a.len != 1 || (a.b[0] != 0x20 && a.b[0] != 0x21)) fail("an IP did not identify itself (0x20 / 0x21)");
    return a.b[0] & 0x07;
  };
  const int first = identify();
  const Answer t = raw(rt100::simple(rt100::kToggleOnce), false);
  if (t.len != 1 || t.b[0] != 0) fail("toggle once was not acknowledged during start-up");
  const int second = identify();
  if (first == second)
    fail("both answers identified IP" + std::to_string(first) + ": the line did not switch to the other IP");
  current_ = second == 0 ? Ip::Ip0 : Ip::Ip1;
}

void Rt100Link::fail(const std::string& why) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const std::string msg = who_ + ": " + why;
  if (broken_.empty()) broken_ = msg;
  throw BackendError(msg);
}

bool Rt100Link::broken() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return !broken_.empty();
}
std::string Rt100Link::broken_reason() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return broken_;
}
std::size_t Rt100Link::frames_sent() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return frames_;
}

Answer Rt100Link::raw(const Frame& f, bool allow_broken) {
  if (!allow_broken && !broken_.empty())
    throw BackendError(who_ + ": the link failed before (" + broken_ + "); nothing more is sent");
  // [UvA] sleepltp8: the IPs need 8 ms from one command to the next.
  const auto ready = last_write_ + seconds(cfg_.command_gap);
  if (Clock::now() < ready) std::this_thread::sleep_until(ready);
  Answer a;
  try {
    port_.write_all(f.b.data(), f.len, cfg_.io_timeout);
    last_write_ = Clock::now();
    ++frames_;
    port_.read_exact(a.b.data(), 1, cfg_.io_timeout);
    a.len = 1;
    const int n = rt100::answer_length(a.b[0]);
    if (n == 0) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", a.b[0]);
      fail("answered " + std::string(buf) + ", which starts no answer of the protocol, to " + f.hex() + command_name(f.b[0]));
    }
    if (n == 3) {
      port_.read_exact(a.b.data() + 1, 2, cfg_.io_timeout);
      a.len = 3;
    }
  } catch (const BackendError& e) {
    if (a.len == 0 && broken_.empty() && std::string(e.what()).find("no answer") != std::string::npos)
      fail("no answer to " + f.hex() + command_name(f.b[0]) + " within " + std::to_string(cfg_.io_timeout) +
           " s: is the controller on and connected?");
    if (broken_.empty()) fail(std::string("after ") + f.hex() + command_name(f.b[0]) + ": " + e.what());
    throw;
  }
  return a;
}

void Rt100Link::select(Ip ip) {
  if (ip == current_) return;
  const Frame t = rt100::simple(rt100::kToggleOnce);
  const Answer a = raw(t, false);
  try {
    rt100::expect_ack(who_, current_, t, a);
  } catch (const BackendError& e) {
    fail(std::string("switching to ") + ip_name(ip) + ": " + e.what());
  }
  current_ = ip;
}

Answer Rt100Link::transact(Ip ip, const Frame& f) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  select(ip);
  return raw(f, false);
}

// The answer checks break the link too: after an unexpected answer the line's state is unknown.
void Rt100Link::ack(Ip ip, const Frame& f) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const Answer a = transact(ip, f);
  try {
    rt100::expect_ack(who_, ip, f, a);
  } catch (const BackendError& e) {
    fail(std::string(e.what()).substr(who_.size() + 2));
  }
}
std::int16_t Rt100Link::read_value(Ip ip, const Frame& f) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const Answer a = transact(ip, f);
  try {
    return rt100::expect_value(who_, ip, f, a);
  } catch (const BackendError& e) {
    fail(std::string(e.what()).substr(who_.size() + 2));
  }
}
std::uint8_t Rt100Link::status(Ip ip, const Frame& f) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const Answer a = transact(ip, f);
  try {
    return rt100::expect_status(who_, ip, f, a);
  } catch (const BackendError& e) {
    fail(std::string(e.what()).substr(who_.size() + 2));
  }
}

void Rt100Link::write_param(const rt100::Motor& m, rt100::Param p, std::int16_t value) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const Frame f1 = rt100::deferred_write1(p), f2 = rt100::deferred_write2(m.ctl, value);
  try {
    rt100::expect_deferred1(who_, m.ip, f1, transact(m.ip, f1));
    rt100::expect_deferred2(who_, m.ip, f2, transact(m.ip, f2));
  } catch (const BackendError& e) {
    if (broken_.empty()) fail(std::string("writing the ") + m.name + " motor: " + std::string(e.what()).substr(who_.size() + 2));
    throw;
  }
}

std::int32_t Rt100Link::actual_position(const rt100::Motor& m) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const std::int32_t cp = read_value(m.ip, rt100::read_position(m.ctl));
  const std::int32_t err = read_value(m.ip, rt100::read_error(m.ctl));
  return cp - err;
}

bool Rt100Link::busy(Ip ip) { return status(ip, rt100::simple(rt100::kGeneralStatus)) & rt100::kStatusBusy; }

void Rt100Link::stop_all() noexcept {
  try {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    // A frame cut short by a lost byte would swallow the stop: wait for the IP to drop it, and
    // for late answers, then flush them.
    std::this_thread::sleep_for(seconds(std::max(0.02, 3 * cfg_.command_gap)));
    port_.flush_input();
    bool answered = true;
    for (std::uint8_t b : {rt100::kDeadStop, rt100::kToggleOnce, rt100::kDeadStop}) {
      Answer a;
      try {
        a = raw(rt100::simple(b), true);
      } catch (const BackendError&) {
        answered = false;
        continue;
      }
      if (a.len != 1 || a.b[0] != 0) answered = false;
    }
    if (answered) {
      current_ = current_ == Ip::Ip0 ? Ip::Ip1 : Ip::Ip0;
    } else if (broken_.empty()) {
      broken_ = who_ + ": the stop was not acknowledged by both IPs";
    }
  } catch (...) {
  }
}

// ---------------------------------------------------------------------------------------------
// Arm

Rt100Arm::Rt100Arm(MotionGuard guard, std::shared_ptr<const IkSolver> ik, std::shared_ptr<Rt100Link> link,
                   Rt100ArmConfig config)
    : ArmBackend(std::move(guard), std::move(ik)), link_(std::move(link)), cfg_(config) {
  if (!link_) throw std::invalid_argument("rt100 arm: no link");
  if (model().dof() != 6) throw BackendError("rt100 backend: the robot model must have the RT100's 6 joints");
  const std::string& who = link_->who();
  // Targets are absolute positions: every motor must be in absolute position mode. Set only
  // when it is not, and read back (the documents disagree on what 0x18..0x1b do).
  for (const rt100::Motor& m : rt100::kArmMotors) {
    auto mode = [&] { return link_->status(m.ip, rt100::motor_status(m.ctl)); };
    std::uint8_t st = mode();
    if (st & rt100::kStatusRelative) link_->ack(m.ip, rt100::mode_set(rt100::kModeAbsolute, m.ctl));
    if (st & rt100::kStatusForce) link_->ack(m.ip, rt100::mode_set(rt100::kModePosition, m.ctl));
    if (st & (rt100::kStatusRelative | rt100::kStatusForce)) {
      st = mode();
      if (st & (rt100::kStatusRelative | rt100::kStatusForce))
        throw BackendError(who + ": the " + m.name + " motor stays in " +
                           ((st & rt100::kStatusRelative) ? "relative" : "force") +
                           " mode after the mode command; reset the controller");
    }
    if (cfg_.motor_speed > 0) link_->write_param(m, rt100::Param::Speed, static_cast<std::int16_t>(cfg_.motor_speed));
  }
  if (cfg_.power_on) {
    link_->ack(Ip::Ip1, rt100::simple(rt100::kFreeOff));
    link_->ack(Ip::Ip0, rt100::simple(rt100::kFreeOff));
  }
}

JointState Rt100Arm::joint_state() {
  rt100::ArmCounts c{};
  for (std::size_t i = 0; i < rt100::kArmMotors.size(); ++i) c[i] = link_->actual_position(rt100::kArmMotors[i]);
  JointState s;
  s.q = rt100::from_counts(cfg_.scale, c);
  s.qd = JointVector::Zero(6);
  s.moving = link_->busy(Ip::Ip1) || link_->busy(Ip::Ip0);
  return s;
}

void Rt100Arm::send_trajectory(const JointTrajectory& traj) {
  // The setpoints: one per stream_period, and the last sample.
  JointTrajectory sent;
  sent.t.push_back(traj.t.front());
  sent.q.push_back(traj.q.front());
  for (std::size_t i = 1; i < traj.q.size(); ++i) {
    const bool last = i + 1 == traj.q.size();
    if (last || traj.t[i] - sent.t.back() >= cfg_.stream_period - 1e-9) {
      sent.t.push_back(traj.t[i]);
      sent.q.push_back(traj.q[i]);
    }
  }
  // What is really sent, checked again (GuardError: nothing was written): its samples are
  // further apart than the guard's default, so that check runs with this spacing.
  SafetyLimits l = guard().limits();
  l.max_sample_interval = cfg_.stream_period + l.max_sample_interval;  // a period and one step of the original
  MotionGuard(model(), l).check_trajectory(sent, traj.q.front());
  std::vector<rt100::ArmCounts> plan;
  for (std::size_t k = 1; k < sent.q.size(); ++k) {
    const rt100::ArmCounts c = rt100::to_counts(cfg_.scale, sent.q[k]);
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c[i] < std::numeric_limits<std::int16_t>::min() || c[i] > std::numeric_limits<std::int16_t>::max())
        throw GuardError("setpoint " + std::to_string(k) + " needs " + std::to_string(c[i]) + " counts on the " +
                         rt100::kArmMotors[i].name + " motor, outside the controller's 16-bit range (check counts_per_unit "
                         "and zero_counts)");
    plan.push_back(c);
  }
  plan_ = std::move(plan);
  plan_t_.assign(sent.t.begin() + 1, sent.t.end());
  goal_ = traj.q.back();
  last_sent_ = rt100::to_counts(cfg_.scale, traj.q.front());
  have_last_ = true;
  started_ = Clock::now();
  next_ = 0;
  send_setpoint(plan_[next_++]);
}

void Rt100Arm::send_setpoint(const rt100::ArmCounts& c) {
  // IP1 (zed, shoulder, elbow, yaw) first, then IP0 (the wrist): one switch of the line each.
  for (Ip ip : {Ip::Ip1, Ip::Ip0}) {
    std::uint8_t mask = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const rt100::Motor& m = rt100::kArmMotors[i];
      if (m.ip != ip || (have_last_ && c[i] == last_sent_[i])) continue;
      link_->write_param(m, rt100::Param::NewPosition, static_cast<std::int16_t>(c[i]));
      mask = static_cast<std::uint8_t>(mask | (1u << m.ctl));
    }
    if (mask) link_->ack(ip, rt100::numeric_go(mask));
  }
  last_sent_ = c;
  have_last_ = true;
  ++setpoints_;
}

bool Rt100Arm::do_wait_motion(double timeout_s, const Interrupt& interrupt) {
  if (plan_.empty()) return true;
  const double duration = plan_t_.back();
  const auto deadline = started_ + seconds(duration + timeout_s);
  auto check_deadline = [&](const char* what) {
    if (Clock::now() > deadline)
      throw BackendError(link_->who() + ": the motion is " + what + " after " + std::to_string(since(started_)) + " s (" +
                         std::to_string(duration) + " s planned + " + std::to_string(timeout_s) + " s); the arm was stopped");
  };
  // Each setpoint is sent when the trajectory reaches the one before it.
  while (next_ < plan_.size()) {
    if (interrupt && interrupt()) return false;
    const auto due = started_ + seconds(plan_t_[next_ - 1]);
    if (Clock::now() >= due) {
      send_setpoint(plan_[next_++]);
      continue;
    }
    check_deadline("still being sent");
    std::this_thread::sleep_until(std::min(due, Clock::now() + seconds(cfg_.poll_interval)));
  }
  // The motors may report idle before the last go takes effect: poll from the planned end on.
  const auto end = started_ + seconds(duration);
  while (Clock::now() < end) {
    if (interrupt && interrupt()) return false;
    std::this_thread::sleep_until(std::min(end, Clock::now() + seconds(cfg_.poll_interval)));
  }
  while (link_->busy(Ip::Ip1) || link_->busy(Ip::Ip0)) {
    if (interrupt && interrupt()) return false;
    check_deadline("still running");
    std::this_thread::sleep_for(seconds(cfg_.poll_interval));
  }
  const JointVector q = joint_state().q;
  int worst = 0;
  const double err = (q - goal_).cwiseAbs().maxCoeff(&worst);
  plan_.clear();
  if (err > cfg_.goal_tolerance)
    throw BackendError(link_->who() + ": the motion ended " + std::to_string(err) + " from its goal at the " +
                       model().joints[worst].name + " joint (tolerance " + std::to_string(cfg_.goal_tolerance) + ")");
  return true;
}

void Rt100Arm::stop() noexcept {
  plan_.clear();
  link_->stop_all();
}

// ---------------------------------------------------------------------------------------------
// Gripper

Rt100Gripper::Rt100Gripper(GripperLimits limits, std::shared_ptr<Rt100Link> link, Rt100GripperConfig config)
    : GripperBackend(limits), link_(std::move(link)), cfg_(config) {
  if (!link_) throw std::invalid_argument("rt100 gripper: no link");
  if (cfg_.open_counts == cfg_.closed_counts) throw std::invalid_argument("rt100 gripper: open_counts equals closed_counts");
  const std::uint8_t st = link_->status(rt100::kGripper.ip, rt100::motor_status(rt100::kGripper.ctl));
  if (st & (rt100::kStatusRelative | rt100::kStatusForce))
    throw BackendError(link_->who() + ": the gripper motor is in " + ((st & rt100::kStatusRelative) ? "relative" : "force") +
                       " mode; the rt100_arm sets the arm's motors, reset the controller for the gripper");
  target_ = link_->actual_position(rt100::kGripper);
}

// Linear between closed_counts (width 0) and open_counts (the gripper's max width).
int Rt100Gripper::width_to_counts(double width) const {
  const double w = std::clamp(width, 0.0, limits().max_width) / limits().max_width;
  return static_cast<int>(std::lround(cfg_.closed_counts + w * (cfg_.open_counts - cfg_.closed_counts)));
}
double Rt100Gripper::counts_to_width(int counts) const {
  const double f = static_cast<double>(counts - cfg_.closed_counts) / (cfg_.open_counts - cfg_.closed_counts);
  return std::clamp(f, 0.0, 1.0) * limits().max_width;
}

void Rt100Gripper::send(const GripperCommand& cmd) {
  // Speed and force were checked against the limits; the IP's SPEED and MAX_FORCE units are in
  // none of the documents, so they are not sent.
  const int now = link_->actual_position(rt100::kGripper);
  target_ = width_to_counts(cmd.width);
  closing_ = std::abs(target_ - cfg_.closed_counts) < std::abs(now - cfg_.closed_counts);
  contact_ = GripperContact::None;
  link_->write_param(rt100::kGripper, rt100::Param::NewPosition, static_cast<std::int16_t>(target_));
  link_->ack(rt100::kGripper.ip, rt100::numeric_go(static_cast<std::uint8_t>(1u << rt100::kGripper.ctl)));
}

void Rt100Gripper::do_wait(double timeout_s) {
  const auto start = Clock::now(), deadline = start + seconds(timeout_s);
  int last = link_->actual_position(rt100::kGripper);
  auto still_since = Clock::now();
  for (;;) {
    const std::uint8_t st = link_->status(rt100::kGripper.ip, rt100::motor_status(rt100::kGripper.ctl));
    const int pos = link_->actual_position(rt100::kGripper);
    const bool short_of_target = std::abs(pos - target_) > cfg_.stall_counts;
    if (!(st & rt100::kStatusBusy)) {
      if (closing_ && short_of_target) contact_ = GripperContact::Inner;
      return;
    }
    if (std::abs(pos - last) > cfg_.stall_counts) {
      last = pos;
      still_since = Clock::now();
    } else if (closing_ && short_of_target && since(still_since) >= cfg_.stall_time) {
      // Stalled on something between the fingers: the motor keeps pressing, which holds it.
      contact_ = GripperContact::Inner;
      return;
    }
    if (Clock::now() > deadline)
      throw BackendError(link_->who() + ": the gripper did not stop within " + std::to_string(timeout_s) + " s");
    std::this_thread::sleep_for(seconds(cfg_.poll_interval));
  }
}

GripperStatus Rt100Gripper::status() {
  GripperStatus s;
  s.active = !link_->broken();
  if (faulted()) {
    s.fault = fault();
    return s;
  }
  if (link_->broken()) {
    s.fault = link_->broken_reason();
    return s;
  }
  const std::uint8_t st = link_->status(rt100::kGripper.ip, rt100::motor_status(rt100::kGripper.ctl));
  s.width = counts_to_width(link_->actual_position(rt100::kGripper));
  s.moving = st & rt100::kStatusBusy;
  s.contact = contact_;
  return s;
}

void Rt100Gripper::stop() noexcept {
  try {
    const int pos = link_->actual_position(rt100::kGripper);
    link_->write_param(rt100::kGripper, rt100::Param::NewPosition, static_cast<std::int16_t>(pos));
    link_->ack(rt100::kGripper.ip, rt100::numeric_go(static_cast<std::uint8_t>(1u << rt100::kGripper.ctl)));
    target_ = pos;
  } catch (...) {
    link_->stop_all();
  }
}

}  // namespace graspflow::arms
