// Numeric IK through Orocos KDL (Debian liborocos-kdl-dev 1.5) for redundant chains such as the
// 7-DOF Barrett WAM: Levenberg-Marquardt (KDL::ChainIkSolverPos_LMA) onto the pose, from the
// seed and then from random restarts within the joint limits, followed by a walk along the
// self-motion manifold towards the seed.
//
// Why the walk: for the WAM "there will be a 1 DoF set of solutions. The solution closest in
// joint space, in a Euclidean sense, to the WAM's current pose is selected" ([ToF-handover]
// §II.D step 4). LMA from the current pose lands on *a* member of that family (the one its
// damped steps happen to reach), not on the nearest one; the walk moves it to (a local minimum
// of) the joint-space distance to the seed while staying on the pose and within the limits.
#pragma once

#include <kdl/chain.hpp>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ik.hpp"

namespace graspflow::arms {

// The model as a KDL chain: a fixed segment for `base`, one segment per DH joint (a RotZ or
// TransZ joint followed by KDL::Frame::DH(a, alpha, d, theta_offset), the standard/distal
// convention of robot_model.hpp: Rz(theta) Tz(d) Tx(a) Rx(alpha)), a fixed segment for `tool`.
// Its FK is RobotModel::fk (tested in wam_ik_test).
KDL::Chain kdl_chain(const RobotModel& model);

class KdlIkSolver : public IkSolver {
 public:
  struct Options {
    // Random starts (uniform within the limits) when the seed and the starts around it found no
    // solution within the limits; they stop once `wanted` are found (more lets nearest() choose
    // among more of the disconnected solution families, at ~0.1-0.2 ms each).
    int restarts = 40;
    int wanted = 1;
    // Starts around the seed (normal, explore_sigma rad per joint) tried after it when its
    // family's nearest member within the limits is held by a limit: another family may then be
    // nearer. 3 keeps a far-seed solve under 1 ms on average (README, IK).
    int explore = 3;
    double explore_sigma = 0.5;
    int lma_iterations = 200;  // per LMA run
    // Weighted pose error (m and rad alike) at which LMA stops; Gauss-Newton steps on the exact
    // error then take the pose to 1e-13 (see project() in kdl_ik.cpp).
    double lma_eps = 1e-6;
    // Null-space steps towards the seed; each is at most `max_step` rad long.
    int refine_steps = 60;
    double max_step = 0.3;
    double converged_step = 1e-6;  // a projected step shorter than this (rad) ends the walk
  };

  explicit KdlIkSolver(RobotModel model) : KdlIkSolver(std::move(model), Options()) {}
  KdlIkSolver(RobotModel model, Options options);

  // The solution families found (see Options), each refined towards `seed`, revolute joints
  // wrapped to (-pi, pi]. Thread-safe: the KDL solvers, which keep state and a reference to
  // chain_, are made per call.
  std::vector<JointVector> solve_all(const Eigen::Isometry3d& tcp, const JointVector& seed,
                                     std::string* why = nullptr) const override;

  // One LMA run from `start` (no limits, no refinement); true when it reached the pose.
  // Exposed for the tests that compare the refined choice with plain restarts.
  bool lma(const Eigen::Isometry3d& tcp, const JointVector& start, JointVector& q) const;

  const KDL::Chain& chain() const { return chain_; }
  const Options& options() const { return options_; }

 private:
  struct Scratch;
  // LMA from `start`, finished by newton(); true when q reproduces the pose.
  bool project(Scratch& s, const Eigen::Isometry3d& tcp, const JointVector& start, JointVector& q) const;
  // Gauss-Newton (minimum-norm steps) from q onto the pose, at most `iterations` steps; gives up
  // when the pose error is above `reach` (m and rad).
  bool newton(Scratch& s, const Eigen::Isometry3d& tcp, JointVector& q, int iterations, double reach) const;
  // d projected onto the Jacobian's null space at q.
  JointVector null_step(Scratch& s, const JointVector& q, const JointVector& d) const;
  // The walk along the self-motion manifold: into the limits, then towards `reference`.
  // True when it ends at a free local minimum of the distance (not held by a limit).
  bool refine(Scratch& s, const Eigen::Isometry3d& tcp, const JointVector& reference, JointVector& q) const;

  KDL::Chain chain_;
  Options options_;
};

}  // namespace graspflow::arms
