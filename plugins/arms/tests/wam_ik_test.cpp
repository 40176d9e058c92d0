// The WAM's IK through Orocos KDL (kdl_ik.hpp): the KDL chain against the DH model's FK, the
// issue's success rate on random reachable poses, the choice of the joint-space-nearest member of
// the 1-DoF self-motion family ([ToF-handover] §II.D step 4), unreachable poses, the handover
// cell's palm-down approach, and concurrent solves.
//
// GRASPFLOW_WAM_IK_POSES sets the number of random poses (default 10,000 in an optimised build,
// 1,000 with assertions, 400 with sanitizers (a sanitized solve is ~40x slower), at the same
// 99.5 % bar).
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>

#include "ik.hpp"
#include "kdl_ik.hpp"
#include "robot_model.hpp"
#include "graspflow/math.hpp"
#include "sanitized.hpp"

namespace graspflow::arms {
namespace {


int pose_count() {
  if (const char* env = std::getenv("GRASPFLOW_WAM_IK_POSES")) return std::max(1, std::atoi(env));
#if defined(GRASPFLOW_SANITIZED)
  return 400;
#elif !defined(NDEBUG)
  return 1000;
#else
  return 10000;
#endif
}

// Within the limits, `margin` (a fraction of each range) away from them.
JointVector random_q(const RobotModel& m, std::mt19937& rng, double margin = 0) {
  JointVector q(m.dof());
  for (int j = 0; j < m.dof(); ++j) {
    const double w = m.joints[j].upper - m.joints[j].lower;
    q[j] = std::uniform_real_distribution<double>(m.joints[j].lower + margin * w, m.joints[j].upper - margin * w)(rng);
  }
  return q;
}

// The WAM with the BarrettHand's TCP (0.16 m past the flange, as the sim's wam_tcp site) and a
// base that is not the identity, so that the chain's fixed segments are exercised too.
RobotModel wam_with_tool() {
  RobotModel m = barrett_wam();
  m.tool = Eigen::Translation3d(0, 0, 0.16) * Eigen::Isometry3d::Identity();
  return m;
}

Eigen::Isometry3d from_kdl(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()[r] = f.p[r];
  }
  return t;
}

// robot_model.hpp's DH is the standard (distal) one: KDL::Frame::DH is its link transform, and
// Frame::DH_Craig1989 (modified DH) is not; then the whole chain, with a base, a tool and a theta
// offset, against RobotModel::fk.
TEST(WamKdlIk, ChainFkEqualsModelFk) {
  for (const DhJoint& j : barrett_wam().joints) {
    const Eigen::Isometry3d ours = dh_transform(j.a, j.alpha, j.d, 0.7);
    EXPECT_LT((from_kdl(KDL::Frame::DH(j.a, j.alpha, j.d, 0.7)).matrix() - ours.matrix()).norm(), 1e-15) << j.name;
    if (j.a != 0 || j.alpha != 0) {
      EXPECT_GT((from_kdl(KDL::Frame::DH_Craig1989(j.a, j.alpha, j.d, 0.7)).matrix() - ours.matrix()).norm(), 1e-3)
          << j.name;
    }
  }
  RobotModel m = wam_with_tool();
  m.base = Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  m.joints[2].theta_offset = 0.3;  // an offset too (the WAM has none)
  const KDL::Chain chain = kdl_chain(m);
  EXPECT_EQ(chain.getNrOfJoints(), 7u);
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937 rng(3);
  KDL::JntArray q(7);
  for (int k = 0; k < 1000; ++k) {
    q.data = random_q(m, rng);
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(q, f), 0);
    const Eigen::Isometry3d a = from_kdl(f), b = m.fk(q.data);
    ASSERT_LT(position_error(a, b), 1e-12) << k;
    ASSERT_LT(rotation_error(a, b), 1e-7) << k;  // acos of the trace: 1e-7 is round-off at zero
    ASSERT_LT((a.linear() - b.linear()).norm(), 1e-12) << k;
  }
}

// By the model's name: the WAM gets KDL, other chains keep their solvers.
TEST(WamKdlIk, MakeIkSolverPicksKdlForTheWam) {
  EXPECT_NE(dynamic_cast<const KdlIkSolver*>(make_ik_solver(barrett_wam()).get()), nullptr);
  EXPECT_EQ(dynamic_cast<const KdlIkSolver*>(make_ik_solver(umi_rt100()).get()), nullptr);
  RobotModel other = barrett_wam();
  other.name = "wam_like";
  EXPECT_NE(dynamic_cast<const DlsIkSolver*>(make_ik_solver(other).get()), nullptr);
}

// CPU time of this thread (us): the build machine is shared, and wall time counts the waits.
double cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

struct Timing {
  std::vector<double> us;
  void report(const char* what) {
    std::sort(us.begin(), us.end());
    double sum = 0;
    for (double u : us) sum += u;
    std::printf("[ WAM IK ] %s: mean %.1f us, median %.1f us, p99 %.1f us, max %.1f us CPU over %zu solves\n", what,
                sum / us.size(), us[us.size() / 2], us[us.size() * 99 / 100], us.back(), us.size());
  }
};

// The measure: random configurations within the limits, their FK pose solved to
// 1e-5 m / 1e-4 rad from a far seed (an unrelated configuration) and from a nearby one (the
// previous waypoint of a servoing arm), at >= 99.5 % each.
TEST(WamKdlIk, SolvesRandomReachablePoses) {
  const KdlIkSolver ik(wam_with_tool());
  const RobotModel& m = ik.model();
  const int n = pose_count();
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0, 0.05);
  int far_ok = 0, near_ok = 0;
  Timing far_t, near_t;
  for (int k = 0; k < n; ++k) {
    const JointVector q = random_q(m, rng), far = random_q(m, rng);
    JointVector near = q;
    for (int j = 0; j < 7; ++j) near[j] += jitter(rng);
    near = near.cwiseMax(m.lower()).cwiseMin(m.upper());
    const Eigen::Isometry3d tcp = m.fk(q);
    for (int which = 0; which < 2; ++which) {
      const double t0 = cpu_us();
      const IkResult r = ik.nearest(tcp, which ? near : far, 1e-5, 1e-4);
      (which ? near_t : far_t).us.push_back(cpu_us() - t0);
      if (!r.ok) continue;
      EXPECT_TRUE(m.within_limits(r.q)) << k;
      EXPECT_LT(position_error(m.fk(r.q), tcp), 1e-5) << k;
      EXPECT_LT(rotation_error(m.fk(r.q), tcp), 1e-4) << k;
      ++(which ? near_ok : far_ok);
    }
  }
  std::printf("[ WAM IK ] solved %d / %d from far seeds (%.2f %%), %d / %d from nearby seeds (%.2f %%)\n", far_ok, n,
              100.0 * far_ok / n, near_ok, n, 100.0 * near_ok / n);
  far_t.report("far seed");
  near_t.report("nearby seed");
  EXPECT_GE(far_ok, 0.995 * n);
  EXPECT_GE(near_ok, 0.995 * n);
}

// A pose a small motion away from the reference: the chosen solution is no farther from the
// reference than the motion's own configuration (the family's nearest member is at most that
// far), and for most it is strictly nearer (the motion's self-motion part is removed).
TEST(WamKdlIk, NearestIsNoFartherThanThePerturbedConfiguration) {
  const KdlIkSolver ik(wam_with_tool());
  const RobotModel& m = ik.model();
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0, 0.05);
  int solved = 0, nearer = 0;
  for (int k = 0; k < 200; ++k) {
    const JointVector ref = random_q(m, rng, 0.1);
    JointVector moved = ref;
    for (int j = 0; j < 7; ++j) moved[j] += jitter(rng);
    const IkResult r = ik.nearest(m.fk(moved), ref);
    if (!r.ok) continue;
    ++solved;
    const double got = (r.q - ref).norm(), own = (moved - ref).norm();
    EXPECT_LE(got, own + 1e-6) << k;
    nearer += got < own - 1e-4;
  }
  EXPECT_GE(solved, 199);
  EXPECT_GE(nearer, 150) << "the null-space walk removes the self-motion part of the perturbation";
}

// The refinement against plain restarts, for poses 0.3 rad (per joint) away from the reference:
// the chosen solution is at least as near the reference as every solution LMA finds from 20
// random starts within the limits on the same self-motion family, and nearer than LMA from the
// reference alone for most poses. The WAM's self-motion keeps J4 (the elbow angle sets the
// shoulder-wrist distance), so a restart with another J4 is on another family: near a stretched
// elbow the two elbow families pass close, and the solver, which searches other families only
// when the seed's is held by a limit, may miss a nearer one; that stays rare (<= 2 %; measured
// 0 of 1,000 such poses).
TEST(WamKdlIk, ChoiceIsAtLeastAsNearAsTwentyRandomRestarts) {
  const KdlIkSolver ik(wam_with_tool());
  const RobotModel& m = ik.model();
  std::mt19937 rng(9);
  std::normal_distribution<double> jitter(0, 0.3);
  const int cases = 100;
  int same_family = 0, better_than_plain = 0, beaten_by_other_family = 0;
  for (int k = 0; k < cases; ++k) {
    const JointVector ref = random_q(m, rng, 0.15);
    JointVector target = ref;
    for (int j = 0; j < 7; ++j) target[j] += jitter(rng);
    target = target.cwiseMax(m.lower()).cwiseMin(m.upper());
    const Eigen::Isometry3d tcp = m.fk(target);
    const IkResult r = ik.nearest(tcp, ref);
    ASSERT_TRUE(r.ok) << k << ": " << r.error;
    const double chosen = (r.q - ref).norm();
    JointVector plain;
    if (ik.lma(tcp, ref, plain) && unwrap_near(m, ref, plain))
      better_than_plain += chosen < (plain - ref).norm() - 1e-4;
    bool beaten = false;
    for (int s = 0; s < 20; ++s) {
      JointVector q;
      if (!ik.lma(tcp, random_q(m, rng), q) || !unwrap_near(m, ref, q)) continue;
      const double d = (q - ref).norm();
      if (std::abs(q[3] - r.q[3]) < 1e-6) {
        ++same_family;
        EXPECT_LE(chosen, d + 1e-6) << "case " << k << " restart " << s;
      } else {
        beaten = beaten || d < chosen - 1e-6;
      }
    }
    beaten_by_other_family += beaten;
  }
  std::printf("[ WAM IK ] %d restart solutions on the chosen family, none nearer; %d of %d poses nearer than LMA from "
              "the reference; %d with a nearer solution on another elbow family\n",
              same_family, better_than_plain, cases, beaten_by_other_family);
  EXPECT_GT(same_family, 400);
  EXPECT_GE(better_than_plain, cases / 2) << "LMA from the reference lands on some member, not the nearest";
  EXPECT_LE(beaten_by_other_family, cases / 50);
}

TEST(WamKdlIk, UnreachablePoseGivesAReason) {
  const KdlIkSolver ik(wam_with_tool());
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3, 0, 0);
  const JointVector seed = JointVector::Zero(7);
  const IkResult r = ik.nearest(far, seed);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("unreachable"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("LMA"), std::string::npos) << r.error;
  std::string why;
  EXPECT_TRUE(ik.solve_all(far, seed, &why).empty());
  EXPECT_FALSE(why.empty());
  EXPECT_FALSE(ik.nearest(far, JointVector::Zero(6)).ok);  // wrong joint count
}

// [ToF-handover] §II.D: the hand approaches the object palm down from above. The handover scene
// (plugins/sim/scenes/handover.xml) puts the WAM's DH frame 0 at (0.15, 0, 1.146) world, axes
// along the world's; the user's hand holds the object around x 0.55-0.7, y -0.1..0.15,
// z 0.95-1.1. TCP 5 cm above each corner of that box, tool z down, at two yaws, from the
// scene's start pose (J4 = 1.8, the others 0).
TEST(WamKdlIk, PalmDownAboveTheHandoverWorkspaceIsSolvable) {
  const KdlIkSolver ik(wam_with_tool());
  const RobotModel& m = ik.model();
  const Eigen::Vector3d base(0.15, 0, 1.146);
  JointVector start = JointVector::Zero(7);
  start[3] = 1.8;
  for (double x : {0.55, 0.625, 0.7})
    for (double y : {-0.1, 0.15})
      for (double z : {0.95, 1.1})
        for (double yaw : {0.0, kPi / 2}) {
          Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
          tcp.translation() = Eigen::Vector3d(x, y, z + 0.05) - base;
          const Eigen::AngleAxisd down(kPi, Eigen::Vector3d::UnitX());  // tool z along -z
          tcp.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * down).toRotationMatrix();
          const IkResult r = ik.nearest(tcp, start);
          ASSERT_TRUE(r.ok) << x << " " << y << " " << z << " yaw " << yaw << ": " << r.error;
          EXPECT_TRUE(m.within_limits(r.q));
          EXPECT_LT(position_error(m.fk(r.q), tcp), 1e-6);
        }
}

// solve_all is const and makes its KDL solvers per call: solves from several threads at once
// give what one thread gives (the restarts are seeded, so the results are bit-identical).
TEST(WamKdlIk, ConcurrentSolvesMatchSerialOnes) {
  const KdlIkSolver ik(wam_with_tool());
  const RobotModel& m = ik.model();
  std::mt19937 rng(13);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<JointVector> seeds;
#if defined(GRASPFLOW_SANITIZED)
  const int n = 20;  // the point is the races the sanitizers look for, not the count
#else
  const int n = 100;
#endif
  for (int k = 0; k < n; ++k) {
    poses.push_back(m.fk(random_q(m, rng)));
    seeds.push_back(random_q(m, rng));
  }
  std::vector<IkResult> serial;
  for (int k = 0; k < n; ++k) serial.push_back(ik.nearest(poses[k], seeds[k]));
  std::vector<std::vector<IkResult>> parallel(4, std::vector<IkResult>(static_cast<std::size_t>(n)));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < n; ++k) {
        const int i = (k + n / 4 * t) % n;
        parallel[std::size_t(t)][std::size_t(k)] = ik.nearest(poses[std::size_t(i)], seeds[std::size_t(i)]);
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < n; ++k) {
      const IkResult& a = serial[std::size_t((k + n / 4 * t) % n)];
      const IkResult& b = parallel[t][k];
      ASSERT_EQ(a.ok, b.ok);
      if (a.ok) {
        EXPECT_EQ(a.q, b.q);
      }
    }
}

}  // namespace
}  // namespace graspflow::arms
