#include "ik.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "kdl_ik.hpp"
#include "rt100_ik.hpp"
#include "graspflow/math.hpp"

namespace graspflow::arms {

namespace {
// Arguments of acos/asin that round-off pushed just past +-1 are clamped; beyond this they mean
// "unreachable".
constexpr double kClampTol = 1e-9;
// |sin q5| below this is the wrist singularity (joints 2, 3, 4 and 6 parallel): q6 is free.
constexpr double kWristSingular = 1e-10;

double wrap(double a) { return wrap_angle(a); }
bool clamp_unit(double& v) {
  if (v > 1 + kClampTol || v < -1 - kClampTol || !std::isfinite(v)) return false;
  v = std::max(-1.0, std::min(1.0, v));
  return true;
}
}  // namespace

std::string ik_number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

double wrap_angle(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a <= 0) a += kTwoPi;
  return a - kPi;
}


Eigen::Isometry3d tool_pose(const Eigen::Vector3d& p, const Eigen::Vector3d& z, const Eigen::Vector3d& x) {
  const Eigen::Vector3d zn = z.normalized();
  const Eigen::Vector3d xn = (x - x.dot(zn) * zn).normalized();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = xn;
  t.linear().col(1) = zn.cross(xn);
  t.linear().col(2) = zn;
  t.translation() = p;
  return t;
}

Eigen::Isometry3d downward_tool_pose(const std::vector<double>& xyz_yaw_deg) {
  if (xyz_yaw_deg.size() != 4)
    throw std::invalid_argument("a downward tool pose needs 4 values [x, y, z, yaw_deg], has " +
                                std::to_string(xyz_yaw_deg.size()));
  const double yaw = xyz_yaw_deg[3] * M_PI / 180;
  return tool_pose({xyz_yaw_deg[0], xyz_yaw_deg[1], xyz_yaw_deg[2]}, -Eigen::Vector3d::UnitZ(),
                   {std::cos(yaw), std::sin(yaw), 0});
}

double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

bool unwrap_near(const RobotModel& model, const JointVector& reference, JointVector& q) {
  for (int j = 0; j < model.dof(); ++j) {
    const DhJoint& jt = model.joints[j];
    if (jt.type != JointType::Revolute) {
      if (q[j] < jt.lower || q[j] > jt.upper) return false;
      continue;
    }
    // The 2 pi multiple nearest the reference, then the neighbours if that one is out of limits.
    const double k0 = std::round((reference[j] - q[j]) / kTwoPi);
    double best = std::numeric_limits<double>::quiet_NaN(), best_d = std::numeric_limits<double>::infinity();
    for (int dk = -2; dk <= 2; ++dk) {
      const double c = q[j] + (k0 + dk) * kTwoPi;
      if (c < jt.lower - 1e-12 || c > jt.upper + 1e-12) continue;
      const double d = std::abs(c - reference[j]);
      if (d < best_d) best_d = d, best = c;
    }
    if (!std::isfinite(best)) return false;
    q[j] = best;
  }
  return true;
}

IkResult IkSolver::nearest(const Eigen::Isometry3d& tcp, const JointVector& reference, double position_tol,
                           double rotation_tol) const {
  IkResult r;
  if (reference.size() != model_.dof()) {
    r.error = "reference has " + std::to_string(reference.size()) + " joints, the " + model_.name + " has " +
              std::to_string(model_.dof());
    return r;
  }
  if (!tcp.matrix().allFinite()) {
    r.error = "target pose is not finite";
    return r;
  }
  std::string why;
  const auto sols = solve_all(tcp, reference, &why);
  if (sols.empty()) {
    r.error = "pose unreachable for the " + model_.name + ": " + why;
    return r;
  }
  double best = std::numeric_limits<double>::infinity();
  int inside = 0;
  for (JointVector q : sols) {
    if (!unwrap_near(model_, reference, q)) continue;
    ++inside;
    const double d = (q - reference).squaredNorm();
    if (d < best && position_error(model_.fk(q), tcp) <= position_tol &&
        rotation_error(model_.fk(q), tcp) <= rotation_tol) {
      best = d;
      r.q = q;
      r.ok = true;
    }
  }
  if (!r.ok)
    r.error = inside == 0 ? "all " + std::to_string(sols.size()) + " IK solutions of the " + model_.name +
                                " are outside its joint limits"
                          : "no IK solution reproduces the pose within tolerance (numerical failure)";
  return r;
}

UrIkSolver::UrIkSolver(RobotModel model) : IkSolver(std::move(model)) {
  const auto& j = model_.joints;
  const bool ur_like = j.size() == 6 && std::abs(j[0].alpha - kPi / 2) < 1e-9 && std::abs(j[1].alpha) < 1e-9 &&
                       std::abs(j[2].alpha) < 1e-9 && std::abs(j[3].alpha - kPi / 2) < 1e-9 &&
                       std::abs(j[4].alpha + kPi / 2) < 1e-9 && std::abs(j[5].alpha) < 1e-9 && j[0].a == 0 &&
                       j[1].d == 0 && j[2].d == 0 && j[3].a == 0 && j[4].a == 0 && j[5].a == 0;
  for (const auto& jt : j)
    if (jt.type != JointType::Revolute || jt.theta_offset != 0) throw std::invalid_argument("UR IK: all joints must be revolute without offsets");
  if (!ur_like) throw std::invalid_argument("UR IK: model '" + model_.name + "' does not have the UR DH structure");
  d1_ = j[0].d, a2_ = j[1].a, a3_ = j[2].a, d4_ = j[3].d, d5_ = j[4].d, d6_ = j[5].d;
  base_inv_ = model_.base.inverse();
  tool_inv_ = model_.tool.inverse();
}

int UrIkSolver::solve_flange(const Eigen::Matrix4d& T, double q6_seed, double out[8][6], std::string* why) const {
  // Wrist centre (origin of frame 5): back from the flange along its z axis by d6.
  const double px = T(0, 3), py = T(1, 3);
  const double p5x = px - d6_ * T(0, 2), p5y = py - d6_ * T(1, 2);
  const double r = std::hypot(p5x, p5y);
  // The wrist centre lies at distance d4 from the plane of the arm (along z1), so it must be at
  // least |d4| from the base axis.
  if (r < std::abs(d4_) - kClampTol || r == 0) {
    if (why) *why = "the wrist centre is " + ik_number(r) + " m from the base axis, closer than d4 = " + ik_number(d4_) + " m";
    return 0;
  }
  double s = d4_ / r;
  clamp_unit(s);
  const double psi = std::atan2(p5y, p5x), as = std::asin(s);
  const double q1s[2] = {psi + as, psi + kPi - as};
  int n = 0;
  std::string reason = "the elbow cannot reach the wrist";
  for (double q1 : q1s) {
    const double s1 = std::sin(q1), c1 = std::cos(q1);
    // z1 = (s1, -c1, 0) seen in the flange frame is (s5 c6, -s5 s6, c5).
    double c5 = T(0, 2) * s1 - T(1, 2) * c1;
    if (!clamp_unit(c5)) continue;
    const double a5 = std::acos(c5);
    for (double q5 : {a5, -a5}) {
      const double s5 = std::sin(q5);
      double q6;
      if (std::abs(s5) < kWristSingular) {
        q6 = q6_seed;  // singular: any q6 works, keep the seed's
      } else {
        const double zx = T(0, 0) * s1 - T(1, 0) * c1, zy = T(0, 1) * s1 - T(1, 1) * c1;
        q6 = std::atan2(-zy / s5, zx / s5);
      }
      // T14 = T01^-1 * T06 * T56^-1 * T45^-1: frame 4 in frame 1, where joints 2-4 are planar.
      const Eigen::Matrix4d T01 = dh_transform(0, kPi / 2, d1_, q1).matrix();
      const Eigen::Matrix4d T45 = dh_transform(0, -kPi / 2, d5_, q5).matrix();
      const Eigen::Matrix4d T56 = dh_transform(0, 0, d6_, q6).matrix();
      const Eigen::Matrix4d T14 = T01.inverse() * T * T56.inverse() * T45.inverse();
      const double x = T14(0, 3), y = T14(1, 3);
      double c3 = (x * x + y * y - a2_ * a2_ - a3_ * a3_) / (2 * a2_ * a3_);
      if (!clamp_unit(c3)) {
        reason = "the target is out of the arm's reach (cos q3 = " + ik_number(c3) + ")";
        continue;
      }
      const double a3 = std::acos(c3);
      for (double q3 : {a3, -a3}) {
        const double q2 = std::atan2(y, x) - std::atan2(a3_ * std::sin(q3), a2_ + a3_ * std::cos(q3));
        const double q4 = std::atan2(T14(1, 0), T14(0, 0)) - q2 - q3;
        double* o = out[n++];
        o[0] = wrap(q1), o[1] = wrap(q2), o[2] = wrap(q3), o[3] = wrap(q4), o[4] = wrap(q5), o[5] = wrap(q6);
      }
    }
  }
  if (n == 0 && why) *why = reason;
  return n;
}

std::vector<JointVector> UrIkSolver::solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                               std::string* why) const {
  const Eigen::Matrix4d flange = (base_inv_ * tcp * tool_inv_).matrix();
  double sols[8][6];
  const int n = solve_flange(flange, seed.size() == 6 ? seed[5] : 0.0, sols, why);
  std::vector<JointVector> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) out.push_back(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(sols[i]));
  return out;
}

DlsIkSolver::DlsIkSolver(RobotModel model, int restarts, int iterations)
    : IkSolver(std::move(model)), restarts_(restarts), iterations_(iterations) {}

std::vector<JointVector> DlsIkSolver::solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed, std::string* why) const {
  const RobotModel& model = model_;
  if (seed.size() != model.dof() || !seed.allFinite() || !tcp.matrix().allFinite()) {
    if (why) *why = "seed or target not finite, or the seed has the wrong number of joints";
    return {};
  }
  std::mt19937 rng(1);  // restarts are reproducible
  std::normal_distribution<double> jitter(0, 0.3);
  const JointVector lo = model.lower(), hi = model.upper();
  for (int attempt = 0; attempt <= restarts_; ++attempt) {
    JointVector q = seed;
    if (attempt > 0)
      for (int j = 0; j < q.size(); ++j) q[j] += jitter(rng);
    q = q.cwiseMax(lo).cwiseMin(hi);
    for (int it = 0; it < iterations_; ++it) {
      const Eigen::Isometry3d T = model.fk(q);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = tcp.translation() - T.translation();
      const Eigen::AngleAxisd r(tcp.linear() * T.linear().transpose());
      e.tail<3>() = r.angle() * r.axis();
      if (e.norm() < 1e-9) break;
      Eigen::MatrixXd J(6, q.size());
      for (int j = 0; j < q.size(); ++j) {
        JointVector a = q, b = q;
        a[j] += 1e-6, b[j] -= 1e-6;
        const Eigen::Isometry3d Ta = model.fk(a), Tb = model.fk(b);
        J.block<3, 1>(0, j) = (Ta.translation() - Tb.translation()) / 2e-6;
        const Eigen::AngleAxisd dr(Ta.linear() * Tb.linear().transpose());
        J.block<3, 1>(3, j) = dr.angle() * dr.axis() / 2e-6;
      }
      // Far from the goal, steps towards a clamped error (5 cm, 0.2 rad) and a larger damping keep
      // the linearisation valid (full steps from 0.35 m away overshoot the WAM into its limits);
      // near it, full Gauss-Newton steps converge quadratically.
      const double far = std::max(e.head<3>().norm() / 0.05, e.tail<3>().norm() / 0.2);
      if (far > 1) e /= far;
      const double lambda = far > 1 ? 0.05 : 1e-3;
      const Eigen::MatrixXd JJt = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(6, 6);
      q += J.transpose() * JJt.ldlt().solve(e);
      q = q.cwiseMax(lo).cwiseMin(hi);
    }
    const Eigen::Isometry3d T = model.fk(q);
    if (position_error(T, tcp) < 1e-7 && rotation_error(T, tcp) < 1e-7) return {q};
  }
  if (why) *why = "numeric IK did not converge from the seed or " + std::to_string(restarts_) + " restarts around it";
  return {};
}

std::shared_ptr<const IkSolver> make_ik_solver(const RobotModel& model) {
  try {
    return std::make_shared<UrIkSolver>(model);
  } catch (const std::invalid_argument&) {
  }
  // The RT100's closed form (rt100_ik.hpp), for a chain of its structure.
  try {
    return std::make_shared<Rt100IkSolver>(model);
  } catch (const std::invalid_argument&) {
  }
  // The WAM's 1-DoF self-motion: KDL's LMA and a walk along the null space to the solution
  // nearest the current pose ([ToF-handover] §II.D step 4; kdl_ik.hpp). Only the WAM: the other
  // chains keep the solver their tests and timings were measured with.
  if (model.name == "wam") return std::make_shared<KdlIkSolver>(model);
  return std::make_shared<DlsIkSolver>(model);
}

}  // namespace graspflow::arms
