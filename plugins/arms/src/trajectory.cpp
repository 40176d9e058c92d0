#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace graspflow::arms {

CartesianPath plan_cartesian(const IkSolver& ik, const JointVector& start, const Eigen::Isometry3d& goal,
                             const CartesianPathOptions& options) {
  CartesianPath path;
  const RobotModel& m = ik.model();
  const Eigen::Isometry3d from = m.fk(start);
  path.poses.push_back(from);
  path.q.push_back(start);
  const double dist = (goal.translation() - from.translation()).norm();
  const double angle = rotation_error(from, goal);
  if (!(options.step > 0) || !(options.rotation_step > 0)) {
    path.error = "Cartesian step sizes must be positive";
    return path;
  }
  // Bounded: a 10 m path at 1 mm steps is 10^4 waypoints.
  const double steps_f = std::max(std::ceil(dist / options.step), std::ceil(angle / options.rotation_step));
  if (!std::isfinite(steps_f) || steps_f > 100000) {
    path.error = "Cartesian path needs too many waypoints (" + std::to_string(steps_f) + ")";
    return path;
  }
  const int steps = std::max(1, static_cast<int>(steps_f));
  const Eigen::Quaterniond q0(from.linear()), q1(goal.linear());
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.linear() = q0.slerp(s, q1).toRotationMatrix();
    w.translation() = from.translation() + s * (goal.translation() - from.translation());
    const IkResult r = ik.nearest(w, path.q.back());
    std::ostringstream at;
    at.precision(3);
    at << "waypoint " << i << " of " << steps << " at (" << w.translation().x() << ", " << w.translation().y()
       << ", " << w.translation().z() << ")";
    if (!r.ok) {
      path.error = at.str() + ": " + r.error;
      return path;
    }
    const double jump = (r.q - path.q.back()).cwiseAbs().maxCoeff();
    if (options.jump_threshold > 0 && jump > options.jump_threshold) {
      std::ostringstream e;
      e << at.str() << ": a joint would jump " << jump << " rad (threshold " << options.jump_threshold << ")";
      path.error = e.str();
      return path;
    }
    path.poses.push_back(w);
    path.q.push_back(r.q);
    path.fraction = s;
  }
  path.fraction = 1.0;
  return path;
}

JointTrajectory time_parameterize(const std::vector<JointVector>& path, const JointVector& vmax,
                                  const JointVector& amax, double period) {
  JointTrajectory traj;
  if (path.empty()) return traj;
  const int n = static_cast<int>(path.size());
  // Path parameter s: time at full speed. Segment i lasts tau_i = max_j |dq_ij| / vmax_j at unit
  // path speed, so ds/dt <= 1 keeps every joint within its velocity limit, and
  // d2s/dt2 <= min_j amax_j / vmax_j keeps it within its acceleration limit along each segment.
  std::vector<double> s(n, 0.0);
  for (int i = 1; i < n; ++i) {
    const JointVector dq = (path[i] - path[i - 1]).cwiseAbs();
    s[i] = s[i - 1] + dq.cwiseQuotient(vmax).maxCoeff();
  }
  const double total = s.back();
  traj.t.push_back(0);
  traj.q.push_back(path.front());
  if (total <= 0) return traj;
  const double alpha = amax.cwiseQuotient(vmax).minCoeff();
  // Trapezoid (or triangle when too short to reach full speed).
  double v = 1.0, ta = v / alpha;
  if (alpha * ta * ta > total) {
    ta = std::sqrt(total / alpha);
    v = alpha * ta;
  }
  const double tc = (total - alpha * ta * ta) / v, T = 2 * ta + tc;
  auto s_of = [&](double t) {
    if (t <= ta) return 0.5 * alpha * t * t;
    if (t <= ta + tc) return 0.5 * alpha * ta * ta + v * (t - ta);
    const double r = T - t;
    return total - 0.5 * alpha * r * r;
  };
  auto q_of = [&](double sv) {
    const auto it = std::upper_bound(s.begin(), s.end(), sv);
    const int i = std::clamp(static_cast<int>(it - s.begin()), 1, n - 1);
    const double len = s[i] - s[i - 1];
    const double u = len > 0 ? std::clamp((sv - s[i - 1]) / len, 0.0, 1.0) : 1.0;
    return JointVector(path[i - 1] + u * (path[i] - path[i - 1]));
  };
  const long samples = static_cast<long>(std::ceil(T / period));
  for (long k = 1; k < samples; ++k) {
    traj.t.push_back(k * period);
    traj.q.push_back(q_of(s_of(k * period)));
  }
  traj.t.push_back(T);
  traj.q.push_back(path.back());
  return traj;
}

void trajectory_peaks(const JointTrajectory& traj, JointVector& pv, JointVector& pa) {
  const int dof = traj.q.empty() ? 0 : static_cast<int>(traj.q.front().size());
  pv = JointVector::Zero(dof);
  pa = JointVector::Zero(dof);
  JointVector v_prev = JointVector::Zero(dof);
  double dt_prev = 0;
  for (std::size_t k = 1; k < traj.q.size(); ++k) {
    const double dt = traj.t[k] - traj.t[k - 1];
    if (!(dt > 0)) continue;  // the guard rejects such trajectories before looking at peaks
    const JointVector v = (traj.q[k] - traj.q[k - 1]) / dt;
    pv = pv.cwiseMax(v.cwiseAbs());
    // Acceleration between the mid-points of two samples.
    const double h = k == 1 ? dt : 0.5 * (dt + dt_prev);
    pa = pa.cwiseMax(((v - v_prev) / h).cwiseAbs());
    v_prev = v;
    dt_prev = dt;
  }
  if (dt_prev > 0) pa = pa.cwiseMax((v_prev / dt_prev).cwiseAbs());  // back to rest
}

}  // namespace graspflow::arms
