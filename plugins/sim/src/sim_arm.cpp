#include "sim_arm.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <sstream>
#include <stdexcept>
#include "graspflow/math.hpp"

namespace graspflow::sim {

using arms::BackendError;

namespace {


int id_of(const mjModel* m, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::invalid_argument(std::string("the scene has no ") + what + " '" + name + "'");
  return id;
}

// A parallel-jaw gripper whose servo drives one jaw's closing travel (the other follows through an
// equality, which gives a little under load): width = stroke - both jaws' travel.
SimGripperConfig parallel_jaws(const std::string& model, const std::string& actuator, std::vector<std::string> bodies,
                               std::vector<std::string> joints, double stroke) {
  SimGripperConfig g;
  g.model = model;
  g.actuators = {actuator};
  g.finger_bodies = std::move(bodies);
  g.width_joints = std::move(joints);
  g.width_to_ctrl = [stroke](double w) { return std::clamp((stroke - w) / 2, 0.0, stroke / 2); };
  g.width_of = [stroke](const std::vector<double>& q) { return stroke - q.at(0) - q.at(1); };
  return g;
}

// BarrettHand finger (make_models.py): hinge 25 mm off the palm axis, proximal link 70 mm, distal
// 56 mm bent 40 deg inwards. Opening = 2 x the fingertip's distance from the palm axis.
double barrett_width(double theta) {
  return 2 * (0.025 - 0.07 * std::sin(theta) - 0.056 * std::sin(theta + 40 * kPi / 180));
}

}  // namespace

SimArmConfig sim_arm_config(const std::string& robot) {
  SimArmConfig c;
  c.robot = robot;
  const std::vector<std::string> ur = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                       "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  if (robot == "ur5") {
    c.joints = ur;
    c.flange_body = "flange";
    c.tcp_site = "tcp";
    c.gripper = "robotiq_2f85";
  } else if (robot == "ur10e") {
    for (const auto& j : ur) c.joints.push_back("ur10e_" + j);
    c.flange_body = "tool0";
    c.tcp_site = "ur10e_tcp";
    c.gripper = "onrobot_rg6";
  } else if (robot == "wam") {
    for (int i = 1; i <= 7; ++i) c.joints.push_back("wam_j" + std::to_string(i));
    c.flange_body = "wam_flange";
    c.tcp_site = "wam_tcp";
    c.gripper = "barrett_hand";
  } else if (robot == "rt100") {
    for (const char* j : {"zed", "shoulder", "elbow", "yaw", "pitch", "roll"}) c.joints.push_back(std::string("rt100_") + j);
    c.flange_body = "rt100_flange";
    c.tcp_site = "rt100_tcp";
    c.gripper = "rt100_gripper";
  } else {
    throw std::invalid_argument("no simulated arm '" + robot + "' (known: ur5, ur10e, wam, rt100)");
  }
  return c;
}

SimGripperConfig sim_gripper_config(const std::string& gripper) {
  if (gripper == "robotiq_2f85")
    return parallel_jaws(gripper, "gripper", {"left_finger", "right_finger"}, {"finger_left", "finger_right"}, 0.085);
  if (gripper == "onrobot_rg6")
    return parallel_jaws(gripper, "rg6", {"rg6_left", "rg6_right"}, {"rg6_left_joint", "rg6_right_joint"}, 0.16);
  if (gripper == "rt100_gripper")
    return parallel_jaws(gripper, "rt100_gripper", {"rt100_left", "rt100_right"}, {"rt100_left_joint", "rt100_right_joint"}, 0.1);
  if (gripper == "barrett_hand") {
    SimGripperConfig g;
    g.model = gripper;
    g.actuators = {"bh_f1", "bh_f2", "bh_f3"};
    g.finger_bodies = {"bh_f1", "bh_f2", "bh_f3"};
    // barrett_width falls monotonically over [-60, 45] deg: invert by bisection.
    g.width_to_ctrl = [](double w) {
      double lo = -60 * kPi / 180, hi = 45 * kPi / 180;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (barrett_width(mid) > w ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    };
    g.width_joints = {"bh_f1_joint", "bh_f2_joint", "bh_f3_joint"};
    // The thumb (F3) against the mean of F1 and F2.
    g.width_of = [](const std::vector<double>& q) {
      return 0.5 * (barrett_width(q.at(2)) + 0.5 * (barrett_width(q.at(0)) + barrett_width(q.at(1))));
    };
    g.force_scale = 0.1 / 3;  // N of grip -> Nm per finger: a third each, 0.1 m lever
    return g;
  }
  throw std::invalid_argument("no simulated gripper '" + gripper + "' (known: robotiq_2f85, onrobot_rg6, barrett_hand, rt100_gripper)");
}

// ------------------------------------------------------------------ arm
SimArm::SimArm(arms::MotionGuard guard, std::shared_ptr<const arms::IkSolver> ik, std::shared_ptr<World> world,
               SimArmConfig config)
    : ArmBackend(std::move(guard), std::move(ik)), world_(std::move(world)), cfg_(std::move(config)) {
  if (!world_) throw std::invalid_argument("sim arm: no world");
  if (int(cfg_.joints.size()) != model().dof())
    throw std::invalid_argument("sim arm: " + std::to_string(cfg_.joints.size()) + " MJCF joints for the " +
                                std::to_string(model().dof()) + "-joint model '" + model().name + "'");
  const mjModel* m = world_->model();
  auto actuator_of = [&](int joint) {
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == joint) return a;
    throw std::invalid_argument(std::string("sim arm: joint '") + mj_id2name(m, mjOBJ_JOINT, joint) + "' has no actuator");
  };
  for (const auto& name : cfg_.joints) {
    const int j = id_of(m, mjOBJ_JOINT, name, "joint");
    const int a = actuator_of(j);
    arm_root_ = m->body_rootid[m->jnt_bodyid[j]];
    qadr_.push_back(m->jnt_qposadr[j]);
    dadr_.push_back(m->jnt_dofadr[j]);
    act_.push_back(a);
    const double kp = m->actuator_gainprm[a * mjNGAIN];
    feed_forward_.push_back(kp > 0 ? m->dof_damping[m->jnt_dofadr[j]] / kp : 0.0);
  }
  controller_ = world_->add_controller([this](const mjModel*, mjData* d, double t) { control(d, t); });
}

SimArm::~SimArm() {
  if (controller_ >= 0) world_->remove_controller(controller_);
}

void SimArm::control(mjData* d, double t) {
  if (!have_traj_) return;
  const double s = t - traj_t0_;
  const auto& ts = traj_.t;
  // The segment [k-1, k] that holds s; past the end, hold the last sample.
  std::size_t k = std::size_t(std::upper_bound(ts.begin(), ts.end(), s) - ts.begin());
  for (std::size_t i = 0; i < act_.size(); ++i) {
    double q = traj_.q.back()[Eigen::Index(i)], qd = 0;
    if (k == 0) {
      q = traj_.q.front()[Eigen::Index(i)];
    } else if (k < ts.size()) {
      const double dt = ts[k] - ts[k - 1];
      const double a = dt > 0 ? (s - ts[k - 1]) / dt : 1.0;
      const double q0 = traj_.q[k - 1][Eigen::Index(i)], q1 = traj_.q[k][Eigen::Index(i)];
      q = q0 + a * (q1 - q0);
      qd = dt > 0 ? (q1 - q0) / dt : 0.0;
    }
    d->ctrl[act_[i]] = q + feed_forward_[i] * qd;
  }
}

JointState SimArm::joint_state() {
  JointState s;
  s.q.resize(Eigen::Index(qadr_.size()));
  s.qd.resize(Eigen::Index(qadr_.size()));
  world_->with_data([&](mjModel*, mjData* d) {
    for (std::size_t i = 0; i < qadr_.size(); ++i) {
      s.q[Eigen::Index(i)] = d->qpos[qadr_[i]];
      s.qd[Eigen::Index(i)] = d->qvel[dadr_[i]];
    }
    s.moving = (have_traj_ && d->time < traj_t0_ + traj_.duration()) || s.qd.cwiseAbs().maxCoeff() > cfg_.velocity_tolerance;
  });
  return s;
}

void SimArm::stop() noexcept {
  try {
    world_->with_data([&](mjModel*, mjData* d) {
      // Hold where the arm is now.
      traj_ = JointTrajectory{};
      traj_.t = {0.0};
      JointVector q(Eigen::Index(qadr_.size()));
      for (std::size_t i = 0; i < qadr_.size(); ++i) q[Eigen::Index(i)] = d->qpos[qadr_[i]];
      traj_.q = {q};
      traj_t0_ = d->time;
      have_traj_ = true;
    });
  } catch (...) {
  }
}

void SimArm::send_trajectory(const JointTrajectory& traj) {
  world_->with_data([&](mjModel*, mjData* d) {
    traj_ = traj;
    traj_t0_ = d->time;
    have_traj_ = true;
    stop_ = {};
    blocked_ = false;
  });
}

void SimArm::send_guarded_trajectory(const JointTrajectory& traj, const arms::ContactStop& contact) {
  send_trajectory(traj);
  world_->with_data([&](mjModel*, mjData*) { stop_ = contact; });
}

// Visits every contact between the arm's tree and anything else with its normal force and the
// force on the arm's side in the world frame: per contact the force on geom2 is the contact-frame
// force (normal first: repulsive, along the normal from geom1 to geom2) turned into the world;
// geom1 gets its opposite.
template <class F>
void SimArm::arm_contacts(const mjModel* m, const mjData* d, F&& visit) const {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool a1 = m->body_rootid[m->geom_bodyid[c.geom1]] == arm_root_, a2 = m->body_rootid[m->geom_bodyid[c.geom2]] == arm_root_;
    if (a1 == a2) continue;  // the arm's own parts, or two others
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    Eigen::Vector3d on2 = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) on2 += f[k] * Eigen::Vector3d(c.frame[3 * k], c.frame[3 * k + 1], c.frame[3 * k + 2]);
    visit(c, std::abs(f[0]), a2 ? on2 : Eigen::Vector3d(-on2));
  }
}

double SimArm::contact_force(const mjModel* m, const mjData* d) const {
  // The net force of the contacts on the arm, as a wrist force sensor reads it (UR's TCP force
  // is one): a held part's grip, the jaws pressing on it from both sides, cancels out and leaves
  // its weight; what the part or a jaw meets outside does not.
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  arm_contacts(m, d, [&](const mjContact&, double, const Eigen::Vector3d& on_arm) { net += on_arm; });
  return net.norm();
}

double SimArm::contact_force() {
  double f = 0;
  world_->with_data([&](mjModel* m, mjData* d) { f = contact_force(m, d); });
  return f;
}

bool SimArm::motion_done(const mjData* d) const {
  if (!have_traj_ || d->time < traj_t0_ + traj_.duration()) return false;
  const JointVector& goal = traj_.q.back();
  for (std::size_t i = 0; i < qadr_.size(); ++i)
    if (std::abs(d->qpos[qadr_[i]] - goal[Eigen::Index(i)]) > cfg_.position_tolerance ||
        std::abs(d->qvel[dadr_[i]]) > cfg_.velocity_tolerance)
      return false;
  return true;
}

bool SimArm::do_wait_motion(double timeout_s, const arms::Interrupt& interrupt) {
  double remaining = 0;
  arms::ContactWatch watch;
  world_->with_data([&](mjModel*, mjData* d) {
    remaining = traj_t0_ + traj_.duration() - d->time;
    watch.stop = stop_;
  });
  bool interrupted = false, blocked = false;
  const bool done = world_->advance_until(
      [&](const mjModel* m, const mjData* d) {
        // Asked every 50 ms of simulation time: cheap, and prompt enough.
        if (interrupt && std::fmod(d->time, 0.05) < world_->timestep() && interrupt()) interrupted = true;
        if (watch.stop.enabled() && watch.press(contact_force(m, d), world_->timestep())) blocked = true;
        return interrupted || blocked || motion_done(d);
      },
      std::max(0.0, remaining) + timeout_s);
  if (watch.stop.enabled()) last_contact_ = watch;
  if (interrupted) return false;
  if (blocked) {
    // Hold where the arm met something and let it come to rest there (at most 0.5 s).
    stop();
    world_->with_data([&](mjModel*, mjData*) { blocked_ = true; });
    world_->advance_until(
        [&](const mjModel*, const mjData* d) {
          for (std::size_t i = 0; i < dadr_.size(); ++i)
            if (std::abs(d->qvel[dadr_[i]]) > cfg_.velocity_tolerance) return false;
          return true;
        },
        0.5);
    stop();  // the hold at the rest pose
    return true;
  }
  if (!done) {
    const JointState s = joint_state();
    std::ostringstream why;
    why << "sim arm did not reach the end of its trajectory within " << timeout_s
        << " s of simulation time (largest joint error " << (s.q - traj_.q.back()).cwiseAbs().maxCoeff() << ")";
    // What holds it: the contacts of the arm's bodies (a collision is the usual reason).
    world_->with_data([&](mjModel* m, mjData* d) {
      std::string touching;
      auto name = [&](int geom) {
        const char* g = mj_id2name(m, mjOBJ_GEOM, geom);
        const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[geom]);
        return std::string(g ? g : b ? b : "?");
      };
      arm_contacts(m, d, [&](const mjContact& c, double f, const Eigen::Vector3d&) {
        if (touching.size() >= 300) return;
        char force[32];
        std::snprintf(force, sizeof force, " (%.0f N)", f);
        touching += (touching.empty() ? "" : ", ") + name(c.geom1) + " - " + name(c.geom2) + force;
      });
      if (!touching.empty()) why << "; in contact: " << touching;
    });
    throw BackendError(why.str());
  }
  return true;
}

// ------------------------------------------------------------------ gripper
SimGripper::SimGripper(arms::GripperLimits limits, std::shared_ptr<World> world, SimGripperConfig config)
    : GripperBackend(limits), world_(std::move(world)), cfg_(std::move(config)) {
  if (!world_) throw std::invalid_argument("sim gripper: no world");
  const mjModel* m = world_->model();
  for (const auto& name : cfg_.actuators) {
    const int a = id_of(m, mjOBJ_ACTUATOR, name, "gripper actuator");
    if (m->actuator_trntype[a] != mjTRN_JOINT) throw std::invalid_argument("sim gripper: actuator '" + name + "' drives no joint");
    finger_act_.push_back(a);
    const int j = m->actuator_trnid[2 * a];
    finger_qadr_.push_back(m->jnt_qposadr[j]);
    finger_dadr_.push_back(m->jnt_dofadr[j]);
  }
  if (finger_act_.empty() || !cfg_.width_to_ctrl || !cfg_.width_of)
    throw std::invalid_argument("sim gripper: the gripper needs actuators and width maps");
  for (const auto& name : cfg_.width_joints) width_qadr_.push_back(m->jnt_qposadr[id_of(m, mjOBJ_JOINT, name, "finger joint")]);
  finger_geom_.assign(std::size_t(m->ngeom), 0);
  for (const auto& name : cfg_.finger_bodies) {
    const int b = id_of(m, mjOBJ_BODY, name, "finger body");
    for (int g = 0; g < m->ngeom; ++g)
      for (int owner = m->geom_bodyid[g]; owner > 0; owner = m->body_parentid[owner])
        if (owner == b) finger_geom_[std::size_t(g)] = 1;
  }
  world_->with_data([&](mjModel*, mjData* d) {
    grip_from_ = grip_to_ = d->ctrl[finger_act_.front()];
    grip_t0_ = d->time;
  });
  controller_ = world_->add_controller([this](const mjModel*, mjData* d, double t) { control(d, t); });
}

SimGripper::~SimGripper() {
  if (controller_ >= 0) world_->remove_controller(controller_);
}

void SimGripper::control(mjData* d, double t) {
  const double span = std::abs(grip_to_ - grip_from_);
  const double done = grip_rate_ > 0 ? std::min(span, (t - grip_t0_) * grip_rate_) : span;
  const double c = grip_from_ + (grip_to_ >= grip_from_ ? done : -done);
  for (int a : finger_act_) d->ctrl[a] = c;
}

std::vector<std::string> SimGripper::touching(const mjData* d) const {
  std::set<std::string> ids;
  const auto& owner = world_->geom_object();
  for (int i = 0; i < d->ncon; ++i) {
    const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    for (auto [f, o] : {std::pair{g1, g2}, std::pair{g2, g1}})
      if (finger_geom_[std::size_t(f)] && owner[std::size_t(o)] >= 0) ids.insert(world_->objects()[std::size_t(owner[std::size_t(o)])].id);
  }
  return {ids.begin(), ids.end()};
}

double SimGripper::width(const mjData* d) const {
  std::vector<double> q;
  for (int a : width_qadr_) q.push_back(d->qpos[a]);
  return cfg_.width_of(q);
}

double SimGripper::finger_speed(const mjData* d) const {
  double v = 0;
  for (int dof : finger_dadr_) v = std::max(v, std::abs(d->qvel[dof]));
  return v;
}

bool SimGripper::ramping(const mjData* d) const {
  return grip_rate_ > 0 && (d->time - grip_t0_) * grip_rate_ < std::abs(grip_to_ - grip_from_);
}

GripperStatus SimGripper::status() {
  GripperStatus g;
  world_->with_data([&](mjModel*, mjData* d) {
    g.active = true;
    g.width = width(d);
    g.moving = ramping(d) || finger_speed(d) > 0.01;
    g.touching = touching(d);
    // Stopped short of the commanded width on an object: the Robotiq "object detected" states.
    const bool blocked = !g.moving && !g.touching.empty() &&
                         (grip_closing_ ? g.width > grip_width_cmd_ + 0.002 : g.width < grip_width_cmd_ - 0.002);
    if (blocked) g.contact = grip_closing_ ? arms::GripperContact::Inner : arms::GripperContact::Outer;
  });
  if (faulted()) g.fault = fault();
  return g;
}

void SimGripper::stop() noexcept {
  try {
    world_->with_data([&](mjModel*, mjData* d) {
      grip_from_ = grip_to_ = d->ctrl[finger_act_.front()];
      grip_rate_ = 0;
    });
  } catch (...) {
  }
}

void SimGripper::send(const GripperCommand& cmd) {
  world_->with_data([&](mjModel* m, mjData* d) {
    const double now_width = width(d);
    grip_from_ = d->ctrl[finger_act_.front()];
    grip_to_ = cfg_.width_to_ctrl(cmd.width);
    grip_t0_ = d->time;
    // Control units per second from the width speed (m/s).
    const double travel = std::abs(cmd.width - now_width);
    grip_rate_ = travel > 1e-9 && cmd.speed > 0 ? std::abs(grip_to_ - grip_from_) / (travel / cmd.speed) : 0.0;
    grip_width_cmd_ = cmd.width;
    grip_closing_ = cmd.width < now_width;
    const double f = cmd.force * cfg_.force_scale;
    for (int a : finger_act_) {
      m->actuator_forcelimited[a] = 1;
      m->actuator_forcerange[2 * a] = -f;
      m->actuator_forcerange[2 * a + 1] = f;
    }
  });
}

void SimGripper::do_wait(double timeout_s) {
  // Done when the ramp has run out and the opening stayed within 0.5 mm for 40 ms: stalled on an
  // object or at the commanded width. A window, not the finger speed, because fingers squeezing a
  // light part chatter by a few hundredths of a millimetre at speeds a speed threshold would
  // call moving, as a real gripper's "stopped" flag would not.
  const std::size_t window = std::size_t(std::ceil(0.04 / world_->timestep()));
  std::deque<double> widths;
  const bool done = world_->advance_until(
      [&](const mjModel*, const mjData* d) {
        if (ramping(d)) {
          widths.clear();
          return false;
        }
        widths.push_back(width(d));
        if (widths.size() > window) widths.pop_front();
        const auto [lo, hi] = std::minmax_element(widths.begin(), widths.end());
        return widths.size() == window && *hi - *lo < 5e-4;
      },
      timeout_s);
  if (!done) throw BackendError("sim gripper still moving after " + std::to_string(timeout_s) + " s of simulation time");
  if (!cfg_.release_welds || !grip_closing_) return;
  world_->with_data([&](mjModel* m, mjData* d) {
    const auto held = touching(d);
    for (int e = 0; e < m->neq; ++e) {
      if (m->eq_type[e] != mjEQ_WELD || !m->eq_active[e]) continue;
      for (const auto& id : held) {
        const int body = world_->body_id("obj_" + id);
        if (m->eq_obj1id[e] == body || m->eq_obj2id[e] == body) m->eq_active[e] = 0;
      }
    }
  });
}

}  // namespace graspflow::sim
