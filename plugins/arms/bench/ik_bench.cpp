// Microseconds per UR closed-form IK call (all 8 solutions; and the nearest-solution choice
// with unwrapping and the FK check), over random reachable UR5 poses; and the WAM's KDL IK
// (KdlIkSolver::nearest) over random reachable WAM poses, seeded near the answer (a servoing
// arm's current pose) and far from it, beside DlsIkSolver on the same poses as the baseline and
// the cost of making the KDL solvers that every KDL solve makes.
#include <benchmark/benchmark.h>

#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>
#include <vector>

#include "ik.hpp"
#include "kdl_ik.hpp"

namespace {

using graspflow::arms::JointVector;

std::vector<Eigen::Isometry3d> random_poses(const graspflow::arms::RobotModel& m, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.14159, 3.14159);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    JointVector q(6);
    for (int j = 0; j < 6; ++j) q[j] = u(rng);
    poses.push_back(m.fk(q));
  }
  return poses;
}

void BM_UrIkAllSolutions(benchmark::State& state) {
  const graspflow::arms::UrIkSolver ik(graspflow::arms::ur5());
  const auto poses = random_poses(ik.model(), 1024);
  double out[8][6];
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Matrix4d T = poses[i++ % poses.size()].matrix();
    benchmark::DoNotOptimize(ik.solve_flange(T, 0.0, out, nullptr));
  }
}
BENCHMARK(BM_UrIkAllSolutions)->Unit(benchmark::kMicrosecond);

void BM_UrIkNearest(benchmark::State& state) {
  const graspflow::arms::UrIkSolver ik(graspflow::arms::ur5());
  const auto poses = random_poses(ik.model(), 1024);
  const JointVector ref = JointVector::Zero(6);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ik.nearest(poses[i++ % poses.size()], ref));
}
BENCHMARK(BM_UrIkNearest)->Unit(benchmark::kMicrosecond);

// The WAM with the BarrettHand's TCP (0.16 m past the flange, the sim's wam_tcp site).
graspflow::arms::RobotModel wam() {
  graspflow::arms::RobotModel m = graspflow::arms::barrett_wam();
  m.tool = Eigen::Translation3d(0, 0, 0.16) * Eigen::Isometry3d::Identity();
  return m;
}

// Random configurations within the limits, their poses, and two seeds each: the configuration
// moved by N(0, 0.05 rad) per joint (nearby) and an unrelated random configuration (far).
struct WamCases {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<JointVector> near, far;
};
const WamCases& wam_cases() {
  static const WamCases cases = [] {
    const graspflow::arms::RobotModel m = wam();
    std::mt19937 rng(7);
    std::normal_distribution<double> jitter(0, 0.05);
    auto random_q = [&] {
      JointVector q(7);
      for (int j = 0; j < 7; ++j)
        q[j] = std::uniform_real_distribution<double>(m.joints[j].lower, m.joints[j].upper)(rng);
      return q;
    };
    WamCases c;
    for (int i = 0; i < 1024; ++i) {
      const JointVector q = random_q();
      JointVector n = q;
      for (int j = 0; j < 7; ++j) n[j] += jitter(rng);
      c.poses.push_back(m.fk(q));
      c.near.push_back(n.cwiseMax(m.lower()).cwiseMin(m.upper()));
      c.far.push_back(random_q());
    }
    return c;
  }();
  return cases;
}

// Solves per call; the counter `ok` is the fraction that succeeded.
template <class Solver>
void wam_nearest(benchmark::State& state, const Solver& ik, bool far) {
  const WamCases& c = wam_cases();
  std::size_t i = 0, ok = 0, n = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % c.poses.size();
    const graspflow::arms::IkResult r = ik.nearest(c.poses[k], far ? c.far[k] : c.near[k]);
    ok += r.ok, ++n;
    benchmark::DoNotOptimize(r);
  }
  state.counters["ok"] = static_cast<double>(ok) / static_cast<double>(n);
}

using graspflow::arms::DlsIkSolver;
using graspflow::arms::KdlIkSolver;

void BM_WamKdlNearestNearbySeed(benchmark::State& state) { wam_nearest(state, KdlIkSolver(wam()), false); }
BENCHMARK(BM_WamKdlNearestNearbySeed)->Unit(benchmark::kMicrosecond);
void BM_WamKdlNearestFarSeed(benchmark::State& state) { wam_nearest(state, KdlIkSolver(wam()), true); }
BENCHMARK(BM_WamKdlNearestFarSeed)->Unit(benchmark::kMicrosecond);
// The baseline: the solver the WAM had before (central-difference Jacobian, restarts around the
// seed, no null-space choice).
void BM_WamDlsNearestNearbySeed(benchmark::State& state) { wam_nearest(state, DlsIkSolver(wam()), false); }
BENCHMARK(BM_WamDlsNearestNearbySeed)->Unit(benchmark::kMicrosecond);
void BM_WamDlsNearestFarSeed(benchmark::State& state) { wam_nearest(state, DlsIkSolver(wam()), true); }
BENCHMARK(BM_WamDlsNearestFarSeed)->Unit(benchmark::kMicrosecond);

// What every KdlIkSolver::solve_all pays to be thread-safe without a lock: making the LMA and
// Jacobian solvers for the chain.
void BM_KdlSolverConstruction(benchmark::State& state) {
  const KDL::Chain chain = graspflow::arms::kdl_chain(wam());
  const Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  for (auto _ : state) {
    KDL::ChainIkSolverPos_LMA lma(chain, weights, 1e-6, 200);
    KDL::ChainJntToJacSolver jac(chain);
    benchmark::DoNotOptimize(&lma);
    benchmark::DoNotOptimize(&jac);
  }
}
BENCHMARK(BM_KdlSolverConstruction)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
